//! A crack front's speed as a scene, a sweep, the viewer or a report gives it: a fraction of
//! the Rayleigh wave speed c_R or metres per second ([`CrackSpeed`]). It is resolved to m/s,
//! and told back as v/c_R, here and nowhere else, with one bound: a front runs at most at c_R.

use serde::{Deserialize, Serialize};

/// A crack speed. A bare number is a fraction of c_R (`--set crack.speed=0.3`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "SpeedInput")]
pub enum CrackSpeed {
    /// a fraction of the Rayleigh wave speed c_R [-]
    Fraction(f64),
    /// metres per second [m/s]
    MetresPerSecond(f64),
}

/// How a speed may be written: `Fraction(f)`, `MetresPerSecond(v)` or a bare fraction.
#[derive(Deserialize)]
#[serde(
    untagged,
    expecting = "a crack speed: a fraction of c_R (0.3 or Fraction(0.3)) or MetresPerSecond(v)"
)]
enum SpeedInput {
    Bare(f64),
    Tagged(SpeedTagged),
}

#[derive(Deserialize)]
enum SpeedTagged {
    Fraction(f64),
    MetresPerSecond(f64),
}

impl From<SpeedInput> for CrackSpeed {
    fn from(s: SpeedInput) -> Self {
        match s {
            SpeedInput::Bare(f) | SpeedInput::Tagged(SpeedTagged::Fraction(f)) => CrackSpeed::Fraction(f),
            SpeedInput::Tagged(SpeedTagged::MetresPerSecond(v)) => CrackSpeed::MetresPerSecond(v),
        }
    }
}

impl CrackSpeed {
    /// The fastest a front may run, as a fraction of c_R: a crack runs below the Rayleigh
    /// speed [-].
    pub const MAX_FRACTION: f64 = 1.0;

    /// What is wrong with the number itself, whatever c_R is: a fraction outside
    /// (0, [`MAX_FRACTION`](Self::MAX_FRACTION)], a speed that is not positive and finite.
    pub fn check(self) -> Result<(), String> {
        match self {
            CrackSpeed::Fraction(f) if !(f > 0.0 && f <= Self::MAX_FRACTION) => {
                Err(format!("Fraction of c_R must lie in (0, 1], got {f}"))
            }
            CrackSpeed::MetresPerSecond(v) if !(v.is_finite() && v > 0.0) => {
                Err(format!("must be positive and finite, got {v}"))
            }
            _ => Ok(()),
        }
    }

    /// The speed [m/s], `c_r` being the Rayleigh speed it refers to [m/s] (None: not known,
    /// as for a lattice that is not packed). Refused: a fraction without c_R, a speed above
    /// c_R, and what [`check`](Self::check) refuses.
    pub fn resolve(self, c_r: Option<f64>) -> Result<f64, String> {
        self.check()?;
        match (self, c_r) {
            (CrackSpeed::Fraction(f), Some(cr)) => Ok(f * cr),
            (CrackSpeed::Fraction(_), None) => {
                Err("Fraction of c_R needs the lattice's wave speeds (a Packing geometry)".into())
            }
            (CrackSpeed::MetresPerSecond(v), Some(cr)) if v > Self::MAX_FRACTION * cr => Err(format!(
                "{v} m/s is {:.3} c_R (c_R = {cr:.1} m/s here): a crack runs below the Rayleigh speed",
                v / cr
            )),
            (CrackSpeed::MetresPerSecond(v), _) => Ok(v),
        }
    }

    /// The speed brought within the bound: a fraction at most
    /// [`MAX_FRACTION`](Self::MAX_FRACTION), a speed in m/s at most that of c_R when `c_r` is
    /// known [m/s]. None for a speed that is not positive and finite.
    pub fn within_bound(self, c_r: Option<f64>) -> Option<Self> {
        match self {
            CrackSpeed::Fraction(f) if f.is_finite() && f > 0.0 => {
                Some(CrackSpeed::Fraction(f.min(Self::MAX_FRACTION)))
            }
            CrackSpeed::MetresPerSecond(v) if v.is_finite() && v > 0.0 => Some(CrackSpeed::MetresPerSecond(
                c_r.map_or(v, |cr| v.min(Self::MAX_FRACTION * cr)),
            )),
            _ => None,
        }
    }

    /// A front speed `v` [m/s] as the viewer and the reports tell it: a fraction of c_R when
    /// `c_r` is known [m/s], else m/s.
    pub fn of(v: f64, c_r: Option<f64>) -> Self {
        match c_r {
            Some(cr) => CrackSpeed::Fraction(v / cr),
            None => CrackSpeed::MetresPerSecond(v),
        }
    }

    /// v/c_R of a front speed `v` [m/s] against the Rayleigh speed `c_r` [m/s].
    pub fn fraction_of(v: f64, c_r: f64) -> f64 {
        v / c_r
    }
}

impl std::fmt::Display for CrackSpeed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CrackSpeed::Fraction(v) => write!(f, "{v:.2} c_R"),
            CrackSpeed::MetresPerSecond(v) => write!(f, "{v:.0} m/s"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fraction_is_resolved_against_c_r_and_told_back() {
        let v = CrackSpeed::Fraction(0.25).resolve(Some(800.0)).unwrap();
        assert_eq!(v, 200.0);
        assert_eq!(CrackSpeed::of(v, Some(800.0)), CrackSpeed::Fraction(0.25));
        assert_eq!(CrackSpeed::of(v, None), CrackSpeed::MetresPerSecond(200.0));
        assert_eq!(CrackSpeed::fraction_of(200.0, 800.0), 0.25);
        assert_eq!(CrackSpeed::MetresPerSecond(120.0).resolve(None), Ok(120.0));
        assert_eq!(CrackSpeed::Fraction(0.25).to_string(), "0.25 c_R");
    }

    #[test]
    fn one_bound_a_front_runs_at_most_at_c_r() {
        assert_eq!(CrackSpeed::Fraction(1.0).resolve(Some(800.0)), Ok(800.0));
        assert!(CrackSpeed::Fraction(1.01).check().unwrap_err().contains("(0, 1]"));
        assert!(CrackSpeed::Fraction(0.0).check().is_err());
        let fast = CrackSpeed::MetresPerSecond(900.0).resolve(Some(800.0)).unwrap_err();
        assert!(fast.contains("1.125 c_R"), "{fast}");
        assert!(
            CrackSpeed::Fraction(0.5)
                .resolve(None)
                .unwrap_err()
                .contains("wave speeds")
        );
        assert!(CrackSpeed::MetresPerSecond(f64::NAN).check().is_err());
        // The viewer's commands are brought within the same bound.
        assert_eq!(
            CrackSpeed::Fraction(1.7).within_bound(Some(800.0)),
            Some(CrackSpeed::Fraction(1.0))
        );
        assert_eq!(
            CrackSpeed::MetresPerSecond(900.0).within_bound(Some(800.0)),
            Some(CrackSpeed::MetresPerSecond(800.0))
        );
        assert_eq!(CrackSpeed::Fraction(-0.2).within_bound(Some(800.0)), None);
    }

    #[test]
    fn a_bare_number_reads_as_a_fraction() {
        let bare: CrackSpeed = ron::from_str("0.3").unwrap();
        let tagged: CrackSpeed = ron::from_str("MetresPerSecond(250.0)").unwrap();
        assert_eq!(
            (bare, tagged),
            (CrackSpeed::Fraction(0.3), CrackSpeed::MetresPerSecond(250.0))
        );
    }
}
