//! Colour maps, pure, in f32 sRGB: viridis (perceptual and sequential, matplotlib's values at
//! 11 stops, linear in between) for magnitudes, and Moreland's cool–warm (diverging, blue
//! through grey to red) for signed quantities such as the axial beam stress.

/// Viridis at t = 0, 0.1, …, 1 (sRGB, 0–1).
const VIRIDIS: [[f32; 3]; 11] = [
    [0.267004, 0.004874, 0.329415],
    [0.282623, 0.140926, 0.457517],
    [0.253935, 0.265254, 0.529983],
    [0.206756, 0.371758, 0.553117],
    [0.163625, 0.471133, 0.558148],
    [0.127568, 0.566949, 0.550556],
    [0.134692, 0.658636, 0.517649],
    [0.266941, 0.748751, 0.440573],
    [0.477504, 0.821444, 0.318195],
    [0.741388, 0.873449, 0.149561],
    [0.993248, 0.906157, 0.143936],
];

/// The viridis colour at `t` in [0, 1] (clamped; NaN maps to 0), sRGB components in [0, 1].
pub fn viridis(t: f64) -> [f32; 3] {
    along(&VIRIDIS, if t.is_nan() { 0.0 } else { t })
}

/// Linear interpolation at `t` in [0, 1] (clamped) between evenly spaced `stops`.
fn along(stops: &[[f32; 3]], t: f64) -> [f32; 3] {
    let n = stops.len() - 1;
    let x = t.clamp(0.0, 1.0) as f32 * n as f32;
    let k = (x.floor() as usize).min(n - 1);
    let f = x - k as f32;
    let (a, b) = (stops[k], stops[k + 1]);
    [
        a[0] + f * (b[0] - a[0]),
        a[1] + f * (b[1] - a[1]),
        a[2] + f * (b[2] - a[2]),
    ]
}

/// Moreland's cool–warm map at t = 0, 0.25, …, 1 (sRGB, 0–1): blue, light blue, grey, salmon,
/// red.
const COOL_WARM: [[f32; 3]; 5] = [
    [0.230, 0.299, 0.754],
    [0.552, 0.690, 0.996],
    [0.865, 0.865, 0.865],
    [0.958, 0.604, 0.482],
    [0.706, 0.016, 0.150],
];

/// The diverging cool–warm colour at `t` in [0, 1] (0.5 is the neutral grey; clamped; NaN maps
/// to 0.5), sRGB components in [0, 1].
pub fn cool_warm(t: f64) -> [f32; 3] {
    along(&COOL_WARM, if t.is_nan() { 0.5 } else { t })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_midpoint() {
        assert_eq!(viridis(0.0), VIRIDIS[0]);
        assert_eq!(viridis(1.0), VIRIDIS[10]);
        assert_eq!(viridis(2.0), VIRIDIS[10]);
        assert_eq!(viridis(f64::NAN), VIRIDIS[0]);
        let m = viridis(0.55);
        for c in 0..3 {
            assert!((m[c] - 0.5 * (VIRIDIS[5][c] + VIRIDIS[6][c])).abs() < 1e-6);
        }
    }

    #[test]
    fn cool_warm_is_blue_grey_red_and_symmetric_in_lightness() {
        assert_eq!(cool_warm(0.0), COOL_WARM[0]);
        assert_eq!(cool_warm(0.5), COOL_WARM[2]);
        assert_eq!(cool_warm(f64::NAN), COOL_WARM[2]);
        assert_eq!(cool_warm(-3.0), COOL_WARM[0]);
        let (blue, red) = (cool_warm(0.0), cool_warm(1.0));
        assert!(blue[2] > blue[0] && red[0] > red[2]);
        // Lightness peaks at the middle and falls off to both ends.
        let luma = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        for k in 0..50 {
            let (t0, t1) = (k as f64 / 100.0, (k + 1) as f64 / 100.0);
            assert!(luma(cool_warm(t0)) <= luma(cool_warm(t1)) + 1e-6, "{t0}");
        }
        assert!(luma(cool_warm(0.5)) > luma(cool_warm(0.0)) && luma(cool_warm(0.5)) > luma(cool_warm(1.0)));
    }

    #[test]
    fn lightness_increases() {
        // Viridis is perceptually ordered: luma rises monotonically.
        let luma = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        for k in 0..100 {
            assert!(luma(viridis(k as f64 / 100.0)) < luma(viridis((k + 1) as f64 / 100.0)));
        }
    }
}
