//! Reading scenes: RON parsing (the version first), command-line overrides (`--set
//! path=value`), then validation ([`super::validate`]), with errors that name the file, the
//! line and the field.

use super::schema::{SCENE_VERSION, Scene};
use super::validate::{validate, warnings};
pub use crate::error::SceneError;
use std::path::{Path, PathBuf};

/// A scene and the file it came from.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// the scene, overrides applied and validated
    pub scene: Scene,
    /// the scene file (for error messages and relative paths)
    pub file: PathBuf,
    /// what runs but may not mean what was meant, with the reason ([`warnings`])
    pub warnings: Vec<String>,
    /// the `--set` overrides applied, as given
    pub overrides: Vec<String>,
}

impl LoadedScene {
    /// The error for a bad value of `field`: the override's when one set it, else the file's.
    pub fn invalid(&self, field: &str, message: String) -> SceneError {
        field_error(&self.file, None, &self.overrides, field, message)
    }

    /// Resolves a path written in the scene relative to the scene file's folder.
    pub fn resolve(&self, p: &str) -> PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.file.parent().unwrap_or(Path::new(".")).join(p)
        }
    }
}

/// Reads, overrides and validates a scene file.
pub fn load_scene(file: &Path, overrides: &[String]) -> Result<LoadedScene, SceneError> {
    let text = crate::input::read_text(file).map_err(|source| SceneError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    parse_scene(&text, file, overrides)
}

/// Parses, overrides and validates scene text; `file` names it in errors.
pub fn parse_scene(text: &str, file: &Path, overrides: &[String]) -> Result<LoadedScene, SceneError> {
    let file = file.to_path_buf();
    // Read the version first, so that a newer file says so rather than failing on new fields.
    #[derive(serde::Deserialize)]
    struct Probe {
        #[serde(default)]
        version: u32,
    }
    let syntax = |e: ron::error::SpannedError| SceneError::Syntax {
        file: file.clone(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    };
    // `implicit_some`: optional fields may be written with or without `Some(..)`.
    let ron_options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let probe: Probe = ron_options.from_str(text).map_err(syntax)?;
    match probe.version {
        SCENE_VERSION => {}
        0 => {
            return Err(SceneError::Invalid {
                file,
                line: None,
                field: "version".into(),
                message: format!("missing; write `version: {SCENE_VERSION}`"),
            });
        }
        found => {
            return Err(SceneError::Version {
                file,
                found,
                reads: SCENE_VERSION,
            });
        }
    }
    let mut scene: Scene = ron_options.from_str(text).map_err(syntax)?;
    if !overrides.is_empty() {
        scene = apply_overrides(scene, overrides)?;
    }
    validate(&scene).map_err(|(field, message)| field_error(&file, Some(text), overrides, &field, message))?;
    let warnings = warnings(&scene);
    Ok(LoadedScene {
        scene,
        file,
        warnings,
        overrides: overrides.to_vec(),
    })
}

/// The error for a bad value of `field`: a value set on the command line is the override's
/// fault, not the file's; else the file's, at the field's line when `text` shows it.
fn field_error(file: &Path, text: Option<&str>, overrides: &[String], field: &str, message: String) -> SceneError {
    // The last override of a field is the one that took effect.
    if let Some(spec) = overrides.iter().rev().find(|o| {
        let path = o.split('=').next().unwrap_or("").trim();
        within(field, path) || within(path, field)
    }) {
        return SceneError::Override {
            spec: spec.clone(),
            message: format!("{field}: {message}"),
        };
    }
    SceneError::Invalid {
        file: file.to_path_buf(),
        line: text.and_then(|t| find_line(t, field)),
        field: field.into(),
        message,
    }
}

/// Whether field path `inner` is `outer` or lies inside it (`crack.speed` in `crack`,
/// `size[0]` in `size`).
fn within(inner: &str, outer: &str) -> bool {
    !outer.is_empty()
        && inner
            .strip_prefix(outer)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('.') || rest.starts_with('['))
}

/// The line of the last segment of `field` in the source, when it occurs once.
fn find_line(text: &str, field: &str) -> Option<usize> {
    let last = field.rsplit('.').next()?;
    let name = last.split('[').next()?;
    let hits: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            let code = l.split("//").next().unwrap_or("");
            code.match_indices(name).any(|(p, _)| {
                let before = code[..p].chars().last();
                let after = code[p + name.len()..].trim_start();
                !before.is_some_and(|c| c.is_alphanumeric() || c == '_') && after.starts_with(':')
            })
        })
        .map(|(n, _)| n + 1)
        .collect();
    (hits.len() == 1).then(|| hits[0])
}

/// Applies `path=value` overrides (value in RON syntax) through the scene's serde tree.
pub fn apply_overrides(scene: Scene, overrides: &[String]) -> Result<Scene, SceneError> {
    let mut tree = serde_json::to_value(&scene).expect("scenes serialise");
    for spec in overrides {
        let bad = |m: String| SceneError::Override {
            spec: spec.clone(),
            message: m,
        };
        let (path, value) = spec
            .split_once('=')
            .ok_or_else(|| bad("expected path=value, e.g. time_step.safety=0.2".into()))?;
        if path.trim() == "version" {
            // The version says how the file is written; an override cannot change that.
            return Err(bad(format!(
                "the version is the scene file's own (this build reads version {SCENE_VERSION}); it cannot be overridden"
            )));
        }
        let value = parse_value(value.trim()).map_err(bad)?;
        set_path(&mut tree, path.trim(), value).map_err(bad)?;
        // Re-type after each override so a bad one is reported as itself.
        let typed: Scene = serde_json::from_value(tree.clone()).map_err(|e| bad(format!("wrong type: {e}")))?;
        tree = serde_json::to_value(&typed).expect("scenes serialise");
    }
    Ok(serde_json::from_value(tree).expect("checked above"))
}

/// Parses an override value written in RON (see [`super::value`]).
fn parse_value(s: &str) -> Result<serde_json::Value, String> {
    super::value::ron_to_json(s).map_err(|e| {
        format!("cannot read value `{s}`: {e} (write RON: 0.2, true, \"text\", (x, y, z), Fcc, Steps(1000))")
    })
}

fn set_path(tree: &mut serde_json::Value, path: &str, value: serde_json::Value) -> Result<(), String> {
    let mut node = tree;
    let segments: Vec<&str> = path.split('.').collect();
    for (n, seg) in segments.iter().enumerate() {
        let last = n + 1 == segments.len();
        // Step through an enum tag (`{"Lattice": {...}}`) when the field is inside it.
        let through_tag = matches!(&*node, serde_json::Value::Object(map)
            if !map.contains_key(*seg)
                && map.len() == 1
                && map.keys().next().is_some_and(|k| k.starts_with(|c: char| c.is_ascii_uppercase())));
        if through_tag {
            node = node.as_object_mut().unwrap().values_mut().next().unwrap();
        }
        node = match node {
            serde_json::Value::Object(map) => {
                if !map.contains_key(*seg) {
                    let mut fields: Vec<&String> = map.keys().collect();
                    fields.sort();
                    let names: Vec<&str> = fields.iter().map(|s| s.as_str()).collect();
                    return Err(format!("no field `{seg}` here (fields: {})", names.join(", ")));
                }
                map.get_mut(*seg).unwrap()
            }
            serde_json::Value::Array(list) => {
                let k: usize = seg
                    .parse()
                    .map_err(|_| format!("`{seg}` is not an index into a list"))?;
                let len = list.len();
                list.get_mut(k)
                    .ok_or_else(|| format!("index {k} out of range (length {len})"))?
            }
            _ => return Err(format!("`{seg}`: the field before it has no fields")),
        };
        if last {
            *node = value;
            return Ok(());
        }
    }
    Err("empty path".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::CrackSpeed;
    use crate::scene::schema::{Geometry, RunLength};

    const MINIMAL: &str = r#"(
        version: 1,
        material: Beam(young: 1e9, poisson: 0.3, radius_ratio: 0.5, density: 1000.0),
        geometry: Lattice(kind: SimpleCubic, size: (3e-3, 1e-3, 1e-3), spacing: 1e-3),
        run: Steps(10),
    )"#;

    #[test]
    fn a_bare_crack_speed_is_a_fraction_of_c_r() {
        let scene = include_str!("../../scenes/plate_crack.ron");
        let speed = |v: &str| {
            parse_scene(scene, Path::new("p.ron"), &[format!("crack.speed={v}")]).map(|l| l.scene.crack.unwrap().speed)
        };
        assert_eq!(speed("0.3").unwrap(), CrackSpeed::Fraction(0.3));
        assert_eq!(speed("Fraction(0.4)").unwrap(), CrackSpeed::Fraction(0.4));
        assert_eq!(
            speed("MetresPerSecond(250.0)").unwrap(),
            CrackSpeed::MetresPerSecond(250.0)
        );
        assert!(
            speed("Fast(2)")
                .unwrap_err()
                .to_string()
                .contains("a crack speed: a fraction of c_R")
        );
    }

    #[test]
    fn minimal_scene_gets_defaults() {
        let s = parse_scene(MINIMAL, Path::new("m.ron"), &[]).unwrap().scene;
        assert_eq!(s.time_step.safety, 0.3);
        assert_eq!(s.record.every, 100);
    }

    #[test]
    fn overrides_reach_nested_and_enum_fields() {
        let o = [
            "time_step.safety=0.2".to_string(),
            "geometry.spacing=2e-3".into(),
            "geometry.kind=Fcc".into(),
            "run=Steps(5)".into(),
        ];
        let s = parse_scene(MINIMAL, Path::new("m.ron"), &o).unwrap().scene;
        assert_eq!(s.time_step.safety, 0.2);
        assert_eq!(s.run, Some(RunLength::Steps(5)));
        match s.geometry {
            Geometry::Lattice { spacing, kind, .. } => {
                assert_eq!(spacing, 2e-3);
                assert_eq!(kind, crate::geometry::LatticeKind::Fcc);
            }
            _ => panic!(),
        }
    }

    #[test]
    fn overrides_are_validated() {
        let err = parse_scene(MINIMAL, Path::new("m.ron"), &["time_step.safety=1.5".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("time_step.safety") && err.contains("(0, 1)"), "{err}");
        let err = parse_scene(MINIMAL, Path::new("m.ron"), &["time_step.safty=0.1".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("no field `safty`") && err.contains("safety"), "{err}");
        let err = parse_scene(MINIMAL, Path::new("m.ron"), &["material.young=\"soft\"".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("wrong type"), "{err}");
    }

    #[test]
    fn invalid_value_names_field_and_line() {
        let text = MINIMAL.replace("young: 1e9", "young: -1e9");
        let err = parse_scene(&text, Path::new("m.ron"), &[]).unwrap_err().to_string();
        assert_eq!(
            err,
            "m.ron:3: material.young: must be positive and finite, got -1000000000"
        );
    }
}
