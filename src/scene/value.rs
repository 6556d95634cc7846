//! A small reader from RON value text to a JSON value tree in serde's externally tagged enum
//! form, for `--set path=value`: `Fcc` → `"Fcc"`, `Steps(5)` → `{"Steps": 5}`,
//! `Viscous(rate: 2)` → `{"Viscous": {"rate": 2}}`, `(1, 2, 3)` → `[1, 2, 3]`,
//! `(a: 1)` → `{"a": 1}`, `Equilibrium()` → `{"Equilibrium": {}}`, `Some(x)` → `x`, `None` →
//! `null`. Strings keep their text as written (any Unicode), with the escapes `\"`, `\\`,
//! `\n`, `\t` and `\r`; values nest at most [`MAX_DEPTH`] deep, as the scene files' reader
//! bounds its recursion.

use serde_json::{Map, Value};

/// The deepest a value may nest (brackets, parentheses, variants): far more than any scene
/// field needs, and far less than the stack holds.
pub const MAX_DEPTH: usize = 64;

/// Parses one RON value.
pub(crate) fn ron_to_json(text: &str) -> Result<Value, String> {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
        depth: 0,
    };
    let v = p.value()?;
    p.ws();
    if p.i != p.s.len() {
        return Err(format!(
            "unexpected `{}` at column {}",
            &text[p.i..],
            text[..p.i].chars().count() + 1
        ));
    }
    Ok(v)
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    /// values open around the one being read
    depth: usize,
}

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }

    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    fn ident(&mut self) -> String {
        self.ws();
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_') {
            self.i += 1;
        }
        String::from_utf8_lossy(&self.s[start..self.i]).into_owned()
    }

    fn value(&mut self) -> Result<Value, String> {
        if self.depth >= MAX_DEPTH {
            return Err(format!("nested more than {MAX_DEPTH} deep"));
        }
        self.depth += 1;
        let v = self.value_here();
        self.depth -= 1;
        v
    }

    fn value_here(&mut self) -> Result<Value, String> {
        match self.peek() {
            None => Err("missing value".into()),
            Some(b'"') => self.string(),
            Some(b'[') => {
                self.i += 1;
                Ok(Value::Array(self.items(b']')?))
            }
            Some(b'(') => {
                self.i += 1;
                self.paren()
            }
            Some(c) if c == b'-' || c == b'+' || c == b'.' || c.is_ascii_digit() => self.number(),
            Some(c) if c.is_ascii_alphabetic() => {
                let id = self.ident();
                match id.as_str() {
                    "true" => return Ok(Value::Bool(true)),
                    "false" => return Ok(Value::Bool(false)),
                    "None" => return Ok(Value::Null),
                    "NaN" | "inf" => return Err(format!("`{id}` is not a usable value")),
                    _ => {}
                }
                if self.eat(b'(') {
                    let empty = self.eat(b')');
                    // `Equilibrium()`: a struct variant with every field at its default.
                    let inner = if empty {
                        Value::Object(Map::new())
                    } else {
                        self.paren()?
                    };
                    if id == "Some" {
                        return Ok(inner);
                    }
                    let mut m = Map::new();
                    m.insert(id, inner);
                    Ok(Value::Object(m))
                } else {
                    Ok(Value::String(id))
                }
            }
            Some(_) => Err(format!("unexpected `{}`", self.rest_char())),
        }
    }

    /// After `(`: a struct body `(a: 1, b: 2)`, a tuple `(1, 2)`, or one value `(x)`.
    fn paren(&mut self) -> Result<Value, String> {
        let save = self.i;
        let id = self.ident();
        let is_struct = !id.is_empty() && self.peek() == Some(b':');
        self.i = save;
        if is_struct {
            let mut m = Map::new();
            loop {
                if self.eat(b')') {
                    return Ok(Value::Object(m));
                }
                let key = self.ident();
                if !self.eat(b':') {
                    return Err(format!("expected `:` after `{key}`"));
                }
                let v = self.value()?;
                m.insert(key, v);
                if !self.eat(b',') && self.peek() != Some(b')') {
                    return Err("expected `,` or `)`".into());
                }
            }
        }
        let mut items = self.items(b')')?;
        Ok(if items.len() == 1 {
            items.pop().unwrap()
        } else {
            Value::Array(items)
        })
    }

    fn items(&mut self, close: u8) -> Result<Vec<Value>, String> {
        let mut v = Vec::new();
        loop {
            if self.eat(close) {
                return Ok(v);
            }
            v.push(self.value()?);
            if !self.eat(b',') && self.peek() != Some(close) {
                return Err(format!("expected `,` or `{}`", close as char));
            }
        }
    }

    fn number(&mut self) -> Result<Value, String> {
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_ascii_alphanumeric() || b"+-._".contains(&self.s[self.i])) {
            self.i += 1;
        }
        let t = String::from_utf8_lossy(&self.s[start..self.i]).replace('_', "");
        if let Ok(n) = t.parse::<u64>() {
            return Ok(Value::from(n));
        }
        if let Ok(n) = t.parse::<i64>() {
            return Ok(Value::from(n));
        }
        t.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(Value::from)
            .ok_or_else(|| format!("`{t}` is not a number"))
    }

    /// The character at the read position (the input is UTF-8, and the position always lies
    /// between characters).
    fn rest_char(&self) -> char {
        std::str::from_utf8(&self.s[self.i..])
            .ok()
            .and_then(|r| r.chars().next())
            .unwrap_or('?')
    }

    fn string(&mut self) -> Result<Value, String> {
        self.i += 1;
        // Bytes, not characters: a multi-byte character passes through whole.
        let mut out: Vec<u8> = Vec::new();
        while self.i < self.s.len() {
            let c = self.s[self.i];
            self.i += 1;
            match c {
                b'"' => {
                    return String::from_utf8(out)
                        .map(Value::String)
                        .map_err(|_| "not UTF-8 text".into());
                }
                b'\\' if self.i < self.s.len() => {
                    let e = self.s[self.i];
                    self.i += 1;
                    out.push(match e {
                        b'"' | b'\\' => e,
                        b'n' => b'\n',
                        b't' => b'\t',
                        b'r' => b'\r',
                        _ if e.is_ascii() => return Err(format!("unknown escape `\\{}` in a string", e as char)),
                        _ => return Err("unknown escape in a string".into()),
                    });
                }
                _ => out.push(c),
            }
        }
        Err("unterminated string".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn reads_the_ron_shapes_scenes_use() {
        assert_eq!(ron_to_json("0.2").unwrap(), json!(0.2));
        assert_eq!(ron_to_json("-3e-3").unwrap(), json!(-3e-3));
        assert_eq!(ron_to_json("12").unwrap(), json!(12));
        assert_eq!(ron_to_json("Fcc").unwrap(), json!("Fcc"));
        assert_eq!(ron_to_json("Steps(5)").unwrap(), json!({"Steps": 5}));
        assert_eq!(ron_to_json("(1.0, 2, 3)").unwrap(), json!([1.0, 2, 3]));
        assert_eq!(
            ron_to_json("Some(Viscous(rate: 2e4))").unwrap(),
            json!({"Viscous": {"rate": 2e4}})
        );
        assert_eq!(ron_to_json("None").unwrap(), json!(null));
        assert_eq!(
            ron_to_json("[Uniform(region: All, velocity: (0, 0, 1))]").unwrap(),
            json!([{"Uniform": {"region": "All", "velocity": [0, 0, 1]}}])
        );
        assert_eq!(ron_to_json("\"a b\"").unwrap(), json!("a b"));
        assert_eq!(
            ron_to_json("[Squeeze(advance: 1e-4), Equilibrium()]").unwrap(),
            json!([{"Squeeze": {"advance": 1e-4}}, {"Equilibrium": {}}])
        );
        assert!(ron_to_json("(1, 2").is_err());
        assert!(ron_to_json("1 2").is_err());
    }

    #[test]
    fn strings_keep_their_unicode_and_escapes() {
        assert_eq!(ron_to_json("\"Rt=0.08 µm Riß ✓\"").unwrap(), json!("Rt=0.08 µm Riß ✓"));
        assert_eq!(ron_to_json(r#""a \"b\" \\ c\n""#).unwrap(), json!("a \"b\" \\ c\n"));
        assert!(ron_to_json(r#""\q""#).unwrap_err().contains("unknown escape"));
        // An error after a multi-byte character names its column in characters.
        assert!(ron_to_json("\"é\" x").unwrap_err().contains("column 5"));
    }

    #[test]
    fn nesting_is_bounded_by_a_named_error() {
        let deep = "(".repeat(100_000);
        assert!(ron_to_json(&deep).unwrap_err().contains("nested more than 64 deep"));
        let variants = "Not(".repeat(100_000) + "All" + &")".repeat(100_000);
        assert!(ron_to_json(&variants).unwrap_err().contains("nested more than"));
        let fine = "Not(".repeat(30) + "All" + &")".repeat(30);
        assert!(ron_to_json(&fine).is_ok());
    }
}
