//! Contract: the source tree keeps the shape that README's layout section describes, so that
//! a newcomer finds each idea in one place. No file in `src/` is longer than 800 lines and no
//! function longer than 120; no two files import each other, directly or round a loop (a
//! parent `mod.rs` that declares or re-exports its children does not count); and no module
//! imports a layer above its own: `math`, `error`, `memory`, `input` and `interrupt` at the bottom, then `dem` and
//! `geometry` (which import neither each other nor anything above), `material` and `output`,
//! `fracture`, `scene`, `runner`, the `studies`, `app`, and the command line (`main.rs`,
//! `cli/`) on top.
//!
//! The files are read as text: comments, string and character literals and `#[cfg(test)]`
//! modules are blanked out first, then `use` trees and `crate::`/`super::`/`self::` paths are
//! resolved to the files that define them (through a parent's `pub use` re-exports).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 800;
const MAX_FN_LINES: usize = 120;

/// The layers, bottom first: a module may import its own layer and those below. Two modules
/// of one layer may import each other unless the pair is listed in [`APART`].
const LAYERS: &[&[&str]] = &[
    &["math", "error", "memory", "input", "interrupt"],
    &["dem", "geometry"],
    &["material", "output"],
    &["fracture"],
    &["scene"],
    &["runner"],
    &["studies"],
    &["app"],
    &["cli", "main"],
];

/// Modules of one layer that must not import each other.
const APART: &[(&str, &str)] = &[("dem", "geometry")];

/// A source file: its module path and its text with comments, literals and tests blanked.
struct Source {
    path: PathBuf,
    /// the module path, e.g. `["dem", "crack", "release"]` (the binary's files start with `main`)
    module: Vec<String>,
    /// `mod.rs`, `lib.rs` or `main.rs`: its children are `module + [name]`
    is_dir: bool,
    /// the text, blanked
    code: String,
    /// the raw text
    raw: String,
}

fn sources() -> Vec<Source> {
    let mut files = Vec::new();
    collect(Path::new(env!("CARGO_MANIFEST_DIR")).join("src").as_path(), &mut files);
    files.sort();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    files
        .into_iter()
        .map(|path| {
            let rel = path.strip_prefix(&root).unwrap().with_extension("");
            let mut module: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            let last = module.last().cloned().unwrap_or_default();
            let raw = std::fs::read_to_string(&path).unwrap();
            let code = without_tests(&blank(&raw));
            // A folder's module file: mod.rs, the crate roots, or a.rs beside a/ declaring its children.
            let is_dir = matches!(last.as_str(), "mod" | "lib" | "main") || !children(&code).is_empty();
            if last == "mod" || last == "lib" {
                module.pop();
            }
            // The binary's modules (declared in main.rs) live under `main`.
            if module.first().is_some_and(|m| m == "cli") {
                module.insert(0, "main".into());
            }
            Source {
                path,
                module,
                is_dir,
                code,
                raw,
            }
        })
        .collect()
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The text with comments and the insides of string and character literals replaced by
/// spaces (line breaks kept, so that line numbers stay).
fn blank(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    let blank_range = |out: &mut String, from: usize, to: usize| {
        for &c in &b[from..to] {
            out.push(if c == b'\n' { '\n' } else { ' ' });
        }
    };
    while i < b.len() {
        let ident_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if b[i..].starts_with(b"//") {
            let end = s[i..].find('\n').map_or(b.len(), |k| i + k);
            blank_range(&mut out, i, end);
            i = end;
        } else if b[i..].starts_with(b"/*") {
            let end = s[i + 2..].find("*/").map_or(b.len(), |k| i + 2 + k + 2);
            blank_range(&mut out, i, end);
            i = end;
        } else if !ident_before
            && (b[i..].starts_with(b"r#") || b[i..].starts_with(b"r\"") || b[i..].starts_with(b"br"))
        {
            // A raw string: r"..", r#".."#, br"..".
            let start = if b[i] == b'b' { i + 2 } else { i + 1 };
            let hashes = b[start..].iter().take_while(|&&c| c == b'#').count();
            if b.get(start + hashes) != Some(&b'"') {
                out.push(b[i] as char);
                i += 1;
                continue;
            }
            let close = format!("\"{}", "#".repeat(hashes));
            let body = start + hashes + 1;
            let end = s[body..].find(&close).map_or(b.len(), |k| body + k + close.len());
            out.push('"');
            blank_range(&mut out, i + 1, end - 1);
            out.push('"');
            i = end;
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            out.push('"');
            blank_range(&mut out, i + 1, j.min(b.len()));
            out.push('"');
            i = j + 1;
        } else if b[i] == b'\'' {
            // A character literal ('x', '\n', '\u{..}'), not a lifetime ('a).
            let len = if b.get(i + 1) == Some(&b'\\') {
                s[i + 2..].find('\'').map(|k| k + 3)
            } else {
                let c = s[i + 1..].chars().next().map_or(1, char::len_utf8);
                (b.get(i + 1 + c) == Some(&b'\'')).then_some(c + 2)
            };
            match len {
                Some(n) => {
                    out.push_str("' '");
                    blank_range(&mut out, i + 3.min(n), i + n);
                    i += n;
                }
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            let c = s[i..].chars().next().unwrap();
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

/// The index of the brace that closes the one at `open`.
fn closing(code: &str, open: usize) -> usize {
    let mut depth = 0usize;
    for (k, c) in code[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return open + k;
                }
            }
            _ => {}
        }
    }
    code.len() - 1
}

/// The code without its `#[cfg(test)]` items (modules, functions, `use` lines).
fn without_tests(code: &str) -> String {
    let mut out = code.to_string();
    let mut from = 0;
    while let Some(k) = out[from..].find("#[cfg(test)]") {
        let at = from + k;
        let rest = &out[at..];
        let brace = rest.find('{');
        let semi = rest.find(';');
        let end = match (brace, semi) {
            (Some(b), Some(s)) if s < b => at + s,
            (Some(b), _) => closing(&out, at + b),
            (None, Some(s)) => at + s,
            (None, None) => out.len() - 1,
        };
        let blanked: String = out[at..=end]
            .chars()
            .map(|c| if c == '\n' { '\n' } else { ' ' })
            .collect();
        out.replace_range(at..=end, &blanked);
        from = end + 1;
    }
    out
}

/// The `use` trees of `code`, expanded to paths (`a::{b, c::d}` → `a::b`, `a::c::d`; an
/// alias cut off), each with whether it is a `pub use` (a re-export).
fn use_paths(code: &str) -> Vec<(Vec<String>, bool)> {
    let mut out = Vec::new();
    for (at, end) in use_statements(code) {
        let head = code[..at].trim_end();
        let public = head.ends_with("pub")
            || (head.ends_with(')') && head.rsplit("pub").next().is_some_and(|r| r.starts_with('(')));
        // Aliases become `@name`, then the whitespace goes.
        let words: Vec<&str> = code[at + 4..end].split_whitespace().collect();
        let mut tree = String::new();
        for (n, w) in words.iter().enumerate() {
            if *w == "as" && n > 0 {
                tree.push('@');
            } else {
                tree.push_str(w);
            }
        }
        for p in expand(&tree) {
            let p = p.split('@').next().unwrap();
            let segs: Vec<String> = p.split("::").filter(|s| !s.is_empty()).map(String::from).collect();
            out.push((segs, public));
        }
    }
    out
}

/// Where each `use` statement of `code` lies: from its `use` to its `;` (excluded).
fn use_statements(code: &str) -> Vec<(usize, usize)> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("use ") {
        let at = from + k;
        from = at + 4;
        if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
            continue;
        }
        let Some(end) = code[at..].find(';') else { break };
        out.push((at, at + end));
        from = at + end;
    }
    out
}

/// The code with its `use` statements blanked (their paths are read by [`use_paths`]).
fn without_uses(code: &str) -> String {
    let mut out = code.to_string();
    for (at, end) in use_statements(code) {
        let blanked: String = code[at..end]
            .chars()
            .map(|c| if c == '\n' { '\n' } else { ' ' })
            .collect();
        out.replace_range(at..end, &blanked);
    }
    out
}

/// `a::{b,c::{d,e}}` → `a::b`, `a::c::d`, `a::c::e`.
fn expand(tree: &str) -> Vec<String> {
    let Some(open) = tree.find('{') else {
        return vec![tree.to_string()];
    };
    let prefix = &tree[..open];
    let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let mut parts = Vec::new();
    let (mut depth, mut cur) = (0, String::new());
    for c in inner.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            parts.push(std::mem::take(&mut cur));
        } else {
            cur.push(c);
        }
    }
    parts.push(cur);
    parts
        .into_iter()
        .filter(|p| !p.is_empty())
        .flat_map(|p| expand(&p).into_iter().map(move |q| format!("{prefix}{q}")))
        .collect()
}

/// Paths written in code outside `use`: `crate::a::b`, `super::a`, `self::a`, `child::a`
/// for a declared child module, and `shellcrack::a` in the binary.
fn inline_paths(code: &str, kids: &BTreeSet<String>) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let roots = ["crate", "super", "self", "shellcrack"]
        .into_iter()
        .map(String::from)
        .chain(kids.iter().cloned())
        .map(|r| r + "::");
    for root in roots {
        let root = root.as_str();
        let mut from = 0;
        while let Some(k) = code[from..].find(root) {
            let at = from + k;
            from = at + root.len();
            if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_' || bytes[at - 1] == b':') {
                continue;
            }
            let mut end = at;
            while end < bytes.len() && (bytes[end].is_ascii_alphanumeric() || bytes[end] == b'_' || bytes[end] == b':')
            {
                end += 1;
            }
            let segs: Vec<String> = code[at..end]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            out.push(segs);
        }
    }
    out
}

/// The declared child modules of a file (`mod x;` / `pub mod x;`, not inline test modules).
fn children(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in code.lines() {
        let t = line.trim();
        let t = t
            .strip_prefix("pub ")
            .or_else(|| t.strip_prefix("pub(crate) "))
            .unwrap_or(t);
        if let Some(name) = t.strip_prefix("mod ").and_then(|r| r.strip_suffix(';')) {
            out.insert(name.trim().to_string());
        }
    }
    out
}

struct Tree {
    /// module path → file index
    files: BTreeMap<Vec<String>, usize>,
    /// per file: re-exported name → the path it re-exports
    reexports: Vec<BTreeMap<String, Vec<String>>>,
}

impl Tree {
    /// The file that defines `path` (absolute module segments): the longest module prefix,
    /// followed through a `pub use` of the next segment when that prefix is a parent module.
    fn resolve(&self, path: &[String], depth: usize) -> Option<usize> {
        for n in (0..=path.len()).rev() {
            if let Some(&f) = self.files.get(&path[..n]) {
                if depth < 8
                    && n < path.len()
                    && let Some(target) = self.reexports[f].get(&path[n])
                {
                    let mut full = target.clone();
                    full.extend_from_slice(&path[n + 1..]);
                    return self.resolve(&full, depth + 1).or(Some(f));
                }
                return Some(f);
            }
        }
        None
    }
}

/// Makes `segs`, written in file `s`, absolute: `crate::` from the crate root, `super::`
/// from the parent, `self::` and a declared child from the file's own module; None for paths
/// into other crates.
fn absolute(s: &Source, segs: &[String], kids: &BTreeSet<String>) -> Option<Vec<String>> {
    let first = segs.first()?;
    let crate_root: Vec<String> = if s.module.first().is_some_and(|m| m == "main") {
        vec!["main".into()]
    } else {
        vec![]
    };
    let own = s.module.clone();
    // `super` of module a::b is a, whether b is a file or a folder with its mod.rs.
    let parent_of_file = |m: &[String]| -> Vec<String> { m[..m.len().saturating_sub(1)].to_vec() };
    let (mut base, rest) = match first.as_str() {
        "crate" => (crate_root, &segs[1..]),
        "shellcrack" if s.module.first().is_some_and(|m| m == "main") => (vec![], &segs[1..]),
        "self" => (own.clone(), &segs[1..]),
        "super" => {
            let mut b = parent_of_file(&own);
            let mut r = &segs[1..];
            while r.first().is_some_and(|x| x == "super") {
                b = parent_of_file(&b);
                r = &r[1..];
            }
            (b, r)
        }
        name if kids.contains(name) => (own.clone(), segs),
        _ => return None,
    };
    base.extend_from_slice(rest);
    Some(base)
}

/// Each file's imports: the files its code uses.
fn imports(srcs: &[Source]) -> Vec<BTreeSet<usize>> {
    let kids: Vec<BTreeSet<String>> = srcs.iter().map(|s| children(&s.code)).collect();
    let mut tree = Tree {
        files: srcs.iter().enumerate().map(|(k, s)| (s.module.clone(), k)).collect(),
        reexports: vec![BTreeMap::new(); srcs.len()],
    };
    // The binary root is `main`; the library root is the empty path.
    for (k, s) in srcs.iter().enumerate() {
        for (segs, public) in use_paths(&s.code) {
            if !public {
                continue;
            }
            let Some(abs) = absolute(s, &segs, &kids[k]) else {
                continue;
            };
            if let Some(name) = abs.last() {
                tree.reexports[k].insert(name.clone(), abs.clone());
            }
        }
    }
    srcs.iter()
        .enumerate()
        .map(|(k, s)| {
            let mut deps = BTreeSet::new();
            let uses = use_paths(&s.code);
            let paths = uses.iter().map(|(p, public)| (p.clone(), *public)).chain(
                inline_paths(&without_uses(&s.code), &kids[k])
                    .into_iter()
                    .map(|p| (p, false)),
            );
            for (segs, public) in paths {
                let Some(abs) = absolute(s, &segs, &kids[k]) else {
                    continue;
                };
                let Some(f) = tree.resolve(&abs, 0) else { continue };
                // A parent's re-export of its own descendants does not count.
                let descendant = srcs[f].module.starts_with(&s.module) && srcs[f].module.len() > s.module.len();
                if f != k && !(s.is_dir && public && descendant) {
                    deps.insert(f);
                }
            }
            deps
        })
        .collect()
}

fn rel(p: &Path) -> String {
    p.strip_prefix(env!("CARGO_MANIFEST_DIR"))
        .unwrap_or(p)
        .display()
        .to_string()
}

#[test]
fn no_source_file_is_over_800_lines() {
    let long: Vec<String> = sources()
        .iter()
        .filter(|s| s.raw.lines().count() > MAX_FILE_LINES)
        .map(|s| format!("{} ({} lines)", rel(&s.path), s.raw.lines().count()))
        .collect();
    assert!(long.is_empty(), "over {MAX_FILE_LINES} lines: {long:#?}");
}

/// Each `fn` with a body: (name, first line, lines from its `fn` to its closing brace).
fn functions(code: &str) -> Vec<(String, usize, usize)> {
    let bytes = code.as_bytes();
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("fn ") {
        let at = from + k;
        from = at + 3;
        if at > 0 && (bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_') {
            continue;
        }
        let name: String = code[at + 3..]
            .trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // The body: the first `{` outside brackets before any `;`.
        let mut depth = 0i32;
        let mut open = None;
        for (j, c) in code[at..].char_indices() {
            match c {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                ';' if depth <= 0 => break,
                '{' if depth <= 0 => {
                    open = Some(at + j);
                    break;
                }
                _ => {}
            }
        }
        let Some(open) = open else { continue };
        let close = closing(code, open);
        let first = code[..at].matches('\n').count() + 1;
        let last = code[..close].matches('\n').count() + 1;
        out.push((name, first, last - first + 1));
    }
    out
}

#[test]
fn no_function_is_over_120_lines() {
    let mut long = Vec::new();
    for s in sources() {
        // Tests count too: read them from the raw text blanked, tests kept.
        for (name, line, n) in functions(&blank(&s.raw)) {
            if n > MAX_FN_LINES {
                long.push(format!("{}:{line} fn {name} ({n} lines)", rel(&s.path)));
            }
        }
    }
    assert!(long.is_empty(), "over {MAX_FN_LINES} lines: {long:#?}");
}

/// The strongly connected groups of more than one file (Tarjan).
fn cycles(deps: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
    struct T<'a> {
        deps: &'a [BTreeSet<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        stack: Vec<usize>,
        on: Vec<bool>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(t: &mut T, v: usize) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in t.deps[v].iter() {
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut group = Vec::new();
            loop {
                let w = t.stack.pop().unwrap();
                t.on[w] = false;
                group.push(w);
                if w == v {
                    break;
                }
            }
            if group.len() > 1 {
                t.out.push(group);
            }
        }
    }
    let n = deps.len();
    let mut t = T {
        deps,
        index: vec![None; n],
        low: vec![0; n],
        stack: Vec::new(),
        on: vec![false; n],
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn no_import_cycle_between_files() {
    let srcs = sources();
    let deps = imports(&srcs);
    let found: Vec<String> = cycles(&deps)
        .iter()
        .map(|group| {
            let edges: Vec<String> = group
                .iter()
                .flat_map(|&a| {
                    deps[a]
                        .iter()
                        .filter(|b| group.contains(b))
                        .map(move |&b| (a, b))
                        .collect::<Vec<_>>()
                })
                .map(|(a, b)| format!("{} → {}", rel(&srcs[a].path), rel(&srcs[b].path)))
                .collect();
            edges.join("; ")
        })
        .collect();
    assert!(found.is_empty(), "import cycles: {found:#?}");
}

/// The layer of a top-level module, and its name.
fn layer(module: &[String]) -> Option<(usize, &str)> {
    let top = module.first().map_or("lib", |m| m.as_str());
    LAYERS
        .iter()
        .position(|l| l.contains(&top))
        .map(|k| (k, LAYERS[k].iter().find(|m| **m == top).copied().unwrap()))
}

#[test]
fn no_module_imports_a_layer_above_its_own() {
    let srcs = sources();
    let deps = imports(&srcs);
    let mut wrong = Vec::new();
    for (a, ds) in deps.iter().enumerate() {
        let Some((la, ma)) = layer(&srcs[a].module) else {
            // lib.rs declares the modules: it sits above them all.
            assert!(
                srcs[a].module.is_empty(),
                "{} belongs to no layer: add its module to LAYERS",
                rel(&srcs[a].path)
            );
            continue;
        };
        for &b in ds {
            let Some((lb, mb)) = layer(&srcs[b].module) else {
                continue;
            };
            let apart = APART.iter().any(|&(x, y)| (x, y) == (ma, mb) || (y, x) == (ma, mb));
            if lb > la || (ma != mb && apart) {
                wrong.push(format!("{} ({ma}) → {} ({mb})", rel(&srcs[a].path), rel(&srcs[b].path)));
            }
        }
    }
    assert!(wrong.is_empty(), "imports against the layers: {wrong:#?}");
}

#[test]
fn the_reader_finds_the_imports_of_a_known_file() {
    // The checks above are only as good as the reader: it must see what a file imports.
    let srcs = sources();
    let deps = imports(&srcs);
    let find = |m: &[&str]| {
        srcs.iter()
            .position(|s| s.module == m)
            .unwrap_or_else(|| panic!("no module {m:?}"))
    };
    let program = find(&["dem", "program"]);
    let world = find(&["dem", "world"]);
    assert!(deps[program].contains(&world), "dem/program.rs uses World");
    // A blanked literal hides its braces and its paths.
    let code = blank("let s = \"crate::scene::x {\"; // crate::app\nfn f() { '{'; }");
    assert!(inline_paths(&code, &BTreeSet::new()).is_empty());
    assert_eq!(functions(&code), vec![("f".to_string(), 2, 1)]);
}
