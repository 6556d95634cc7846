//! What the viewer shows and how, as plain data (no renderer, so that commands and lessons are
//! testable headless): the colour quantity, the colour range and how it was chosen, the
//! displacement amplification, and the per-element and per-beam colour values of a world.

use crate::dem::{ElementSet, World};
use bevy::prelude::Resource;
use glam::DVec3;

/// What the colour shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ColourBy {
    /// |x − x_ref| [m]
    Displacement,
    /// |v| [m/s]
    Velocity,
    /// largest normal stress of a beam, axial plus bending [Pa]; an element shows the largest
    /// of its beams
    BeamStress,
    /// axial stress of a beam, tension positive [Pa] (diverging map); an element shows that of
    /// its beam with the largest magnitude
    AxialStress,
}

impl ColourBy {
    /// All of them, in the order the V key cycles through.
    pub const ALL: [ColourBy; 4] = [
        ColourBy::Displacement,
        ColourBy::Velocity,
        ColourBy::BeamStress,
        ColourBy::AxialStress,
    ];

    /// The next one in [`ColourBy::ALL`].
    pub fn next(self) -> Self {
        let k = Self::ALL.iter().position(|c| *c == self).unwrap_or(0);
        Self::ALL[(k + 1) % Self::ALL.len()]
    }

    /// Whether it is a quantity of each element's own (|u|, |v|), not of the beams.
    pub fn of_elements(self) -> bool {
        matches!(self, ColourBy::Displacement | ColourBy::Velocity)
    }

    /// Signed quantities take the diverging map over a range symmetric about zero.
    pub fn signed(self) -> bool {
        self == ColourBy::AxialStress
    }

    /// Display unit, the factor from SI to it, and the name on the colour bar.
    pub fn unit(self) -> (&'static str, f64, &'static str) {
        match self {
            ColourBy::Displacement => ("µm", 1e6, "|u|"),
            ColourBy::Velocity => ("mm/s", 1e3, "|v|"),
            ColourBy::BeamStress => ("MPa", 1e-6, "largest beam stress"),
            ColourBy::AxialStress => ("MPa", 1e-6, "axial beam stress (tension +)"),
        }
    }
}

/// How the colour range is chosen.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum RangeMode {
    /// each frame's own values (colours shift as the state changes)
    Frame,
    /// fixed: taken from the state at the crack start (or when the user holds it)
    Held,
    /// fixed: typed in, in SI units [lo, hi]
    Typed(f64, f64),
}

/// The colour range: how it is chosen, the percentile of the values that sets its top (100:
/// the largest), and the range held (for [`RangeMode::Held`]) with where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct ColourRange {
    /// how the range is chosen
    pub mode: RangeMode,
    /// percentile of the values (of their magnitudes for a signed quantity) that sets the top [%]
    pub percentile: f64,
    /// the held range [lo, hi] (SI) and where it came from ("crack start, step 1200")
    pub held: Option<([f64; 2], String)>,
}

impl Default for ColourRange {
    fn default() -> Self {
        Self {
            mode: RangeMode::Frame,
            percentile: 99.0,
            held: None,
        }
    }
}

impl ColourRange {
    /// The range for this frame's `values` of quantity `by` [SI].
    pub fn of(&self, values: &[f64], by: ColourBy) -> [f64; 2] {
        match (self.mode, &self.held) {
            (RangeMode::Typed(lo, hi), _) => [lo, hi],
            (RangeMode::Held, Some((r, _))) => *r,
            _ => range_of(values, by, self.percentile),
        }
    }

    /// What the colour bar says about the range.
    pub fn describe(&self) -> String {
        let pct = if self.percentile >= 100.0 {
            "largest value".to_string()
        } else {
            format!("{}th percentile", self.percentile)
        };
        match (self.mode, &self.held) {
            (RangeMode::Typed(..), _) => "range typed in".into(),
            (RangeMode::Held, Some((_, from))) => format!("range held: {pct} at {from}"),
            _ => format!("range of each frame: {pct}"),
        }
    }

    /// Holds the range of `values` now, saying where it came from.
    pub fn hold(&mut self, values: &[f64], by: ColourBy, from: String) {
        self.held = Some((range_of(values, by, self.percentile), from));
        self.mode = RangeMode::Held;
    }
}

/// Values a percentile below the 100th is taken over at most: of more, every k-th one
/// (k = ⌈n / 8192⌉), a sample whose nearest-rank percentile lies within about 0.1 percentile
/// points of the whole's. The range of each frame is taken anew every frame; an exact selection
/// over the 60 000 elements of the thin sphere took 0.45 ms of the main thread's frame.
pub const PERCENTILE_SAMPLE: usize = 8192;

/// The `p`-th percentile of `values` [0–100] by the nearest rank (NaNs ignored; 0 when empty):
/// exact for the 100th (the largest) and for up to [`PERCENTILE_SAMPLE`] values, else that of
/// an evenly strided sample.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    percentile_of(values, p, |x| x)
}

/// The `p`-th percentile of `f(x)` over `values`, as [`percentile`] says.
fn percentile_of(values: &[f64], p: f64, f: impl Fn(f64) -> f64) -> f64 {
    let p = p.clamp(0.0, 100.0);
    let finite = values.iter().map(|&x| f(x)).filter(|x| !x.is_nan());
    if p >= 100.0 {
        return finite.reduce(f64::max).unwrap_or(0.0);
    }
    let stride = values.len().div_ceil(PERCENTILE_SAMPLE).max(1);
    let mut v: Vec<f64> = finite.step_by(stride).collect();
    if v.is_empty() {
        return 0.0;
    }
    let n = v.len();
    let rank = ((p / 100.0) * n as f64).ceil().max(1.0) as usize - 1;
    let (_, x, _) = v.select_nth_unstable_by(rank.min(n - 1), f64::total_cmp);
    *x
}

/// The colour range of `values` [SI]: [0, top] for a magnitude, [−top, top] for a signed
/// quantity (top from the magnitudes), the top at the `p`-th percentile.
pub fn range_of(values: &[f64], by: ColourBy, p: f64) -> [f64; 2] {
    if by.signed() {
        let top = percentile_of(values, p, f64::abs);
        [-top, top]
    } else {
        [0.0, percentile(values, p)]
    }
}

/// The colour values of a state: per element, and per beam for the beam stresses.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ColourField {
    /// one value per element [SI]
    pub element: Vec<f64>,
    /// one value per beam (the stresses), or None: beams show their end elements' values
    pub beam: Option<Vec<f64>>,
}

/// The colour value of element `k`, displaced by `d` [m], for a quantity of the element's own:
/// |u| [m] or |v| [m/s]; None for the beam stresses, which come from the beams
/// ([`colour_field`]).
#[inline]
pub fn element_value(e: &ElementSet, by: ColourBy, k: usize, d: DVec3) -> Option<f64> {
    match by {
        ColourBy::Displacement => Some(d.length()),
        ColourBy::Velocity => Some(e.velocity[k].length()),
        ColourBy::BeamStress | ColourBy::AxialStress => None,
    }
}

/// The colour values of `w` for quantity `by`.
pub fn colour_field(w: &World, by: ColourBy) -> ColourField {
    let e = &w.elements;
    let per_element = |stress: Vec<f64>, pick: fn(f64, f64) -> bool| {
        let b = &w.beams;
        let mut element = vec![0.0f64; e.len()];
        for (k, &s) in stress.iter().enumerate() {
            for end in [b.i[k] as usize, b.j[k] as usize] {
                if pick(s, element[end]) {
                    element[end] = s;
                }
            }
        }
        ColourField {
            element,
            beam: Some(stress),
        }
    };
    match by {
        ColourBy::Displacement | ColourBy::Velocity => ColourField {
            element: (0..e.len())
                .map(|k| element_value(e, by, k, e.displacement(k)).unwrap_or(0.0))
                .collect(),
            beam: None,
        },
        ColourBy::BeamStress => per_element(w.beam_stresses(), |s, old| s > old),
        ColourBy::AxialStress => per_element(w.beam_axial_stresses(), |s, old| s.abs() > old.abs()),
    }
}

/// The amplification that shows the largest displacement `u_max` [m] as `diameters` element
/// diameters of mean diameter `d` [m], within 1–1e5 (100 when nothing has moved).
pub fn amplification_for(u_max: f64, d: f64, diameters: f64) -> f32 {
    if u_max.is_nan() || d.is_nan() || u_max <= 0.0 || d <= 0.0 {
        return 100.0;
    }
    (diameters * d / u_max).clamp(1.0, 1e5) as f32
}

/// The amplification chosen from a state: its largest displacement shown as two element
/// diameters (a crack opening of a few diameters once the crack has run).
pub fn auto_amplification(w: &World) -> f32 {
    let e = &w.elements;
    let u = (0..e.len()).map(|k| e.displacement(k).length()).fold(0.0, f64::max);
    let d = 2.0 * e.radius.iter().sum::<f64>() / e.len().max(1) as f64;
    amplification_for(u, d, 2.0)
}

/// Display options.
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct ViewOptions {
    /// draw elements
    pub show_elements: bool,
    /// draw beams
    pub show_beams: bool,
    /// displacement amplification factor [-]
    pub amplification: f32,
    /// pick the amplification from the state at the crack start (until the user sets it)
    pub auto_amplification: bool,
    /// what the colour shows
    pub colour_by: ColourBy,
    /// the colour range
    pub range: ColourRange,
    /// hold the colour range at the crack start (so that the frames of a crack run compare)
    pub hold_at_crack_start: bool,
    /// clipping plane across `clip_axis` at this fraction of the box: what lies beyond it is
    /// not drawn (1 = no clipping)
    pub clip: f32,
    /// axis of the clipping plane's normal (0 x, 1 y, 2 z)
    pub clip_axis: usize,
    /// help window open
    pub help: bool,
    /// draw fully released beams (dark red) instead of hiding them
    pub show_released: bool,
    /// the energy plot's lines (None: all; Some(name): that one, the others faint)
    pub energy_focus: Option<String>,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            show_elements: true,
            show_beams: false,
            amplification: 100.0,
            auto_amplification: true,
            colour_by: ColourBy::Displacement,
            range: ColourRange::default(),
            hold_at_crack_start: false,
            clip: 1.0,
            clip_axis: 1,
            help: false,
            show_released: false,
            energy_focus: None,
        }
    }
}

/// The starting view options from the command line: colour `displacement`, `velocity`,
/// `stress` or `axial`; clipping plane `AXIS:FRACTION` (x, y or z; 0–1 across the box); beams
/// shown; a colour range `LO:HI` in SI units, or `crack-start` (held at the crack start).
pub fn view_options(
    colour: &str,
    clip: Option<&str>,
    beams: bool,
    range: Option<&str>,
) -> crate::error::Result<ViewOptions> {
    let bad = |m: String| crate::Error::Input(m);
    let colour_by = match colour {
        "displacement" => ColourBy::Displacement,
        "velocity" => ColourBy::Velocity,
        "stress" => ColourBy::BeamStress,
        "axial" => ColourBy::AxialStress,
        other => {
            return Err(bad(format!(
                "--colour {other}: expected displacement, velocity, stress or axial"
            )));
        }
    };
    let (clip, clip_axis) = match clip {
        None => (1.0, 1),
        Some(c) => {
            let bad = || {
                bad(format!(
                    "--clip {c}: expected AXIS:FRACTION with AXIS x, y or z and FRACTION in [0, 1], e.g. y:0.5"
                ))
            };
            let (axis, f) = c.split_once(':').ok_or_else(bad)?;
            let axis = ["x", "y", "z"].iter().position(|a| *a == axis).ok_or_else(bad)?;
            let f: f32 = f.parse().map_err(|_| bad())?;
            if !(0.0..=1.0).contains(&f) {
                return Err(bad());
            }
            (f, axis)
        }
    };
    let mut r = ColourRange::default();
    let hold_at_crack_start = range == Some("crack-start");
    if let Some(text) = range.filter(|_| !hold_at_crack_start) {
        let bad = || {
            bad(format!(
                "--range {text}: expected crack-start, or LO:HI in SI units with LO < HI, e.g. 0:2e-5 (metres) or -5e6:5e6 (pascals)"
            ))
        };
        let (lo, hi) = text.split_once(':').ok_or_else(bad)?;
        let (lo, hi): (f64, f64) = (lo.parse().map_err(|_| bad())?, hi.parse().map_err(|_| bad())?);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad());
        }
        r.mode = RangeMode::Typed(lo, hi);
    }
    Ok(ViewOptions {
        colour_by,
        clip,
        clip_axis,
        show_beams: beams,
        range: r,
        hold_at_crack_start,
        ..ViewOptions::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_options_from_the_command_line() {
        let o = view_options("stress", Some("z:0.25"), true, None).unwrap();
        assert_eq!(
            (o.colour_by, o.clip, o.clip_axis, o.show_beams),
            (ColourBy::BeamStress, 0.25, 2, true)
        );
        let o = view_options("axial", None, false, Some("-5e6:5e6")).unwrap();
        assert_eq!((o.colour_by, o.clip), (ColourBy::AxialStress, 1.0));
        assert_eq!(o.range.mode, RangeMode::Typed(-5e6, 5e6));
        let o = view_options("velocity", None, false, Some("crack-start")).unwrap();
        assert!(o.hold_at_crack_start && o.range.mode == RangeMode::Frame);
        for (c, clip, range) in [
            ("purple", None, None),
            ("velocity", Some("w:0.5"), None),
            ("velocity", Some("y"), None),
            ("velocity", Some("y:1.5"), None),
            ("velocity", Some("y:half"), None),
            ("velocity", None, Some("2:1")),
            ("velocity", None, Some("0:inf")),
            ("velocity", None, Some("1e-5")),
        ] {
            assert!(view_options(c, clip, false, range).is_err(), "{c} {clip:?} {range:?}");
        }
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(percentile(&v, 100.0), 10.0);
        assert_eq!(percentile(&v, 90.0), 9.0);
        assert_eq!(percentile(&v, 50.0), 5.0);
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&[f64::NAN, 2.0], 100.0), 2.0);
        assert_eq!(percentile(&[], 50.0), 0.0);
    }

    #[test]
    fn percentiles_of_many_values_come_from_a_sample_within_a_tenth_of_a_point() {
        // 1 ..= 100 000 in a scrambled order (7919 is prime to 100 000) and sorted: the exact
        // 99th percentile is 99 000, the 50th 50 000; the sample of every 13th value (7 693 of
        // them) lands within 0.1 percentile points (100 values) of both, and the largest is
        // exact.
        let n = 100_000u64;
        let scrambled: Vec<f64> = (0..n).map(|k| ((k * 7919) % n + 1) as f64).collect();
        let sorted: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        for v in [&scrambled, &sorted] {
            assert!(
                (percentile(v, 99.0) - 99_000.0).abs() <= 100.0,
                "{}",
                percentile(v, 99.0)
            );
            assert!(
                (percentile(v, 50.0) - 50_000.0).abs() <= 100.0,
                "{}",
                percentile(v, 50.0)
            );
            assert_eq!(percentile(v, 100.0), 100_000.0);
        }
        let signed: Vec<f64> = scrambled.iter().map(|x| -x).collect();
        assert_eq!(range_of(&signed, ColourBy::AxialStress, 100.0), [-100_000.0, 100_000.0]);
    }

    #[test]
    fn signed_quantities_get_a_symmetric_range() {
        let v = [-4.0, 1.0, 2.0];
        assert_eq!(range_of(&v, ColourBy::AxialStress, 100.0), [-4.0, 4.0]);
        assert_eq!(range_of(&[1.0, 3.0], ColourBy::Displacement, 100.0), [0.0, 3.0]);
    }

    #[test]
    fn a_held_range_stays_while_the_values_change() {
        let mut r = ColourRange {
            percentile: 100.0,
            ..ColourRange::default()
        };
        assert_eq!(r.of(&[1.0, 2.0], ColourBy::Velocity), [0.0, 2.0]);
        r.hold(&[1.0, 2.0], ColourBy::Velocity, "crack start, step 10".into());
        assert_eq!(r.of(&[1.0, 7.0], ColourBy::Velocity), [0.0, 2.0]);
        assert_eq!(r.describe(), "range held: largest value at crack start, step 10");
        r.mode = RangeMode::Typed(-1.0, 1.0);
        assert_eq!(r.of(&[5.0], ColourBy::Velocity), [-1.0, 1.0]);
        assert_eq!(r.describe(), "range typed in");
    }

    #[test]
    fn amplification_shows_the_largest_displacement_as_a_few_diameters() {
        // d = 1 mm, u_max = 10 µm: two diameters is 2 mm, 200 ×.
        assert!((amplification_for(1e-5, 1e-3, 2.0) - 200.0).abs() < 1e-3);
        assert_eq!(amplification_for(0.0, 1e-3, 2.0), 100.0);
        assert_eq!(amplification_for(1e-12, 1e-3, 2.0), 1e5);
        assert_eq!(amplification_for(1.0, 1e-3, 2.0), 1.0);
    }

    #[test]
    fn the_colour_cycle_visits_each_quantity_once() {
        let mut c = ColourBy::Displacement;
        let mut seen = vec![];
        for _ in 0..4 {
            seen.push(c);
            c = c.next();
        }
        assert_eq!(c, ColourBy::Displacement);
        assert_eq!(seen, ColourBy::ALL);
    }
}
