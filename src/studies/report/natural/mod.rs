//! `report natural`: the checks of the crack that runs by itself (issue 29, physics.md §9),
//! in four parts, each its own files and a section of `natural.md`: where the crack starts
//! on the K-field plate (`kfield`), what a beam strength means for the body (`strength`), a
//! free crack's speed in a stretched strip against Freund's equation of motion (`speed`), and
//! the spheres crushed until they break (`sphere`).

mod kfield;
mod speed;
mod sphere;
mod strength;

pub use kfield::{
    KFieldCase, PLATE as KFIELD_PLATE, QUICK_PLATE as KFIELD_QUICK_PLATE, case_overrides as kfield_overrides,
    run_case as kfield_case,
};
pub use speed::SpeedCase;
pub use sphere::{SphereCase, SphereSeries, series as sphere_series};
pub use strength::StrengthCase;

use crate::error::{Error, Result};
use std::path::Path;
use std::time::Instant;

/// A part of the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// where the crack starts on the K-field plate
    KField,
    /// strips of the wall pulled until they break
    Strength,
    /// a free crack's speed in a stretched strip
    Speed,
    /// the spheres crushed until they break
    Sphere,
}

impl Part {
    /// Every part, in the order the report runs them.
    pub const ALL: [Part; 4] = [Part::KField, Part::Strength, Part::Speed, Part::Sphere];

    /// The part's name on the command line (`--only NAME`).
    pub fn name(self) -> &'static str {
        match self {
            Self::KField => "kfield",
            Self::Strength => "strength",
            Self::Speed => "speed",
            Self::Sphere => "sphere",
        }
    }

    /// The part named `name`, if any.
    pub fn named(name: &str) -> Option<Part> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// What a report runs: its parts, and of the sphere part only the series `spheres` (every
/// one when empty).
#[derive(Clone, Debug, PartialEq)]
pub struct Selection {
    /// the parts, in any order (they run in `Part::ALL`'s)
    pub parts: Vec<Part>,
    /// keys of the sphere series to run (`sphere::series`)
    pub spheres: Vec<String>,
}

impl Selection {
    /// Every part, every series.
    pub fn all() -> Self {
        Self {
            parts: Part::ALL.to_vec(),
            spheres: Vec::new(),
        }
    }

    /// The selection that `--only` names (`quick`: the quick report's series): each a part
    /// (`kfield`, `strength`, `speed`, `sphere`) or `sphere:KEY`, one sphere series; none: all. `Err`
    /// names what is not a part or a series, and what are.
    pub fn parse(names: &[String], quick: bool) -> std::result::Result<Self, String> {
        if names.is_empty() {
            return Ok(Self::all());
        }
        let mut sel = Self {
            parts: Vec::new(),
            spheres: Vec::new(),
        };
        let keys: Vec<&str> = sphere::series(quick).iter().map(|s| s.key).collect();
        for name in names {
            let part = match name.split_once(':') {
                Some(("sphere", key)) if keys.contains(&key) => {
                    sel.spheres.push(key.to_string());
                    Part::Sphere
                }
                Some(("sphere", key)) => {
                    return Err(format!(
                        "report natural --only {name}: no sphere series {key} (the series{}: {})",
                        if quick { " of --quick" } else { "" },
                        keys.join(", ")
                    ));
                }
                _ => Part::named(name).ok_or_else(|| {
                    let parts: Vec<&str> = Part::ALL.iter().map(|p| p.name()).collect();
                    format!(
                        "report natural --only {name}: no such part (the parts: {}; one sphere series: sphere:KEY)",
                        parts.join(", ")
                    )
                })?,
            };
            if !sel.parts.contains(&part) {
                sel.parts.push(part);
            }
        }
        // `sphere` named whole as well as by series: the whole part.
        if names.iter().any(|n| n == "sphere") {
            sel.spheres.clear();
        }
        Ok(sel)
    }
}

/// What a report found, part by part (empty: not run).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NaturalReport {
    /// the K-field plates
    pub kfield: Vec<KFieldCase>,
    /// the strips
    pub strength: Vec<StrengthCase>,
    /// the strips' free cracks
    pub speed: Vec<SpeedCase>,
    /// the spheres
    pub sphere: Vec<SphereCase>,
}

/// Runs what `sel` chooses of the report into `dir` (`quick`: each part's smallest case;
/// under a minute in all), rewriting `natural.md` after each part.
pub fn report_natural(dir: &Path, quick: bool, sel: &Selection, progress: &dyn Fn(&str)) -> Result<NaturalReport> {
    let parts = &sel.parts;
    std::fs::create_dir_all(dir).map_err(Error::write(dir))?;
    let t = Instant::now();
    let mut r = NaturalReport::default();
    for &part in &Part::ALL {
        if !parts.contains(&part) {
            continue;
        }
        match part {
            Part::KField => r.kfield = kfield::run_cases(dir, quick, progress)?,
            Part::Strength => r.strength = strength::run_cases(dir, quick, progress)?,
            Part::Speed => r.speed = speed::run_cases(dir, quick, progress)?,
            Part::Sphere => r.sphere = sphere::run_cases(dir, quick, &sel.spheres, progress)?,
        }
        let md = dir.join("natural.md");
        let text = markdown(&r, parts, quick, t.elapsed().as_secs_f64());
        crate::output::write_atomic(&md, &text).map_err(Error::write(&md))?;
    }
    Ok(r)
}

/// `natural.md`: the sections of the parts run, and what is not in it.
fn markdown(r: &NaturalReport, parts: &[Part], quick: bool, total: f64) -> String {
    let mut s = format!(
        "# The crack that runs by itself{}\n\n{:.0} s in all.\n\n",
        if quick { " (quick)" } else { "" },
        total
    );
    if !r.kfield.is_empty() {
        s += &kfield::section(&r.kfield);
        s += "\n";
    }
    if !r.strength.is_empty() {
        s += &strength::section(&r.strength);
        s += "\n";
    }
    if !r.speed.is_empty() {
        s += &speed::section(&r.speed);
        s += "\n";
    }
    if !r.sphere.is_empty() {
        s += &sphere::section(&r.sphere);
        s += "\n";
    }
    let left: Vec<&str> = Part::ALL
        .iter()
        .filter(|p| !parts.contains(p))
        .map(|p| p.name())
        .collect();
    if !left.is_empty() {
        s += &format!("Parts not run by this report (`--only`): {}.\n\n", left.join(", "));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(names: &[&str], quick: bool) -> std::result::Result<Selection, String> {
        let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        Selection::parse(&names, quick)
    }

    #[test]
    fn only_names_parts_and_sphere_series() {
        assert_eq!(parse(&[], false).unwrap(), Selection::all());
        let s = parse(&["sphere:B_static_weaker", "kfield", "sphere:A_dynamic"], false).unwrap();
        assert_eq!(s.parts, vec![Part::Sphere, Part::KField]);
        assert_eq!(s.spheres, vec!["B_static_weaker", "A_dynamic"]);
        // The whole part named beside one of its series: the whole part.
        let s = parse(&["sphere:B_static", "sphere"], false).unwrap();
        assert_eq!((s.parts, s.spheres), (vec![Part::Sphere], Vec::<String>::new()));
        assert_eq!(parse(&["sphere:quick"], true).unwrap().spheres, vec!["quick"]);
        let e = parse(&["sphere:B_static"], true).unwrap_err();
        assert!(e.contains("no sphere series B_static") && e.contains("quick"), "{e}");
        let e = parse(&["sphere:C"], false).unwrap_err();
        assert!(e.contains("B_static_stronger") && e.contains("A_dynamic"), "{e}");
        let e = parse(&["spheres"], false).unwrap_err();
        assert!(
            e.contains("no such part") && e.contains("kfield, strength, speed, sphere"),
            "{e}"
        );
    }

    #[test]
    fn every_series_has_its_own_key_and_scene() {
        let all = sphere::series(false);
        for (k, s) in all.iter().enumerate() {
            assert!(all[..k].iter().all(|t| t.key != s.key && t.name != s.name), "{}", s.key);
            let overrides: Vec<String> = s.overrides.iter().map(|o| o.to_string()).collect();
            crate::scene::parse_scene(s.text, Path::new(s.file), &overrides)
                .unwrap_or_else(|e| panic!("{}: {e}", s.key));
        }
    }
}
