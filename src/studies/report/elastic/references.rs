//! The analytic references of `report elastic` (physics.md §8): Kirchhoff's and Mindlin's
//! circular plates under a central force, Reissner's point-loaded thin shell, the shell's
//! dimensions from its thickness ratio, and the crossing time of a pulse at a station.

use std::f64::consts::PI;

/// The edge of the circular plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    /// rim held in position and rotation
    Clamped,
    /// rim held in z only
    SimplySupported,
}

/// Kirchhoff stiffness of a circular plate under a central point force [N/m]: `16πD/a²`
/// clamped, `× (1+ν)/(3+ν)` simply supported, `D = E h³ / (12 (1−ν²))`.
pub fn kirchhoff_plate_stiffness(young: f64, nu: f64, h: f64, a: f64, support: Support) -> f64 {
    let d = young * h.powi(3) / (12.0 * (1.0 - nu * nu));
    let clamped = 16.0 * PI * d / (a * a);
    match support {
        Support::Clamped => clamped,
        Support::SimplySupported => clamped * (1.0 + nu) / (3.0 + nu),
    }
}

/// Reissner's point-load stiffness of one pole of a thin spherical shell [N/m]:
/// `4 E e² / (r_m √(3(1−ν²)))`.
pub fn reissner_pole_stiffness(young: f64, nu: f64, e: f64, r_m: f64) -> f64 {
    4.0 * young * e * e / (r_m * (3.0 * (1.0 - nu * nu)).sqrt())
}

/// Stiffness of a circular plate with the transverse shear deflection of Mindlin's theory
/// added to Kirchhoff's [N/m]: the load spread over radius `c` adds
/// `w_s = P (1/2 + ln(a/c)) / (2π κ G h)` at the centre, κ = 5/6, G = E/(2(1+ν)), whatever
/// the support (the shear force is statically determined).
pub fn mindlin_plate_stiffness(young: f64, nu: f64, h: f64, a: f64, c: f64, support: Support) -> f64 {
    let g = young / (2.0 * (1.0 + nu));
    let shear = (0.5 + (a / c).ln()) / (2.0 * PI * 5.0 / 6.0 * g * h);
    1.0 / (1.0 / kirchhoff_plate_stiffness(young, nu, h, a, support) + shear)
}

/// The first time the series (t, v) reaches `level`, interpolated linearly between samples [s].
pub fn crossing_time(t: &[f64], v: &[f64], level: f64) -> Option<f64> {
    (1..t.len()).find(|&k| v[k] >= level).map(|k| {
        if v[k - 1] >= level {
            return t[k - 1];
        }
        t[k - 1] + (t[k] - t[k - 1]) * (level - v[k - 1]) / (v[k] - v[k - 1])
    })
}

/// Mid-surface radius r_m and wall thickness e of a sphere of outer radius `r_ext` and
/// Rt = e / r_m [m]: `r_ext = r_m + e/2`.
pub fn shell_dimensions(r_ext: f64, rt: f64) -> (f64, f64) {
    let r_m = r_ext / (1.0 + rt / 2.0);
    (r_m, rt * r_m)
}

/// An estimate of the transverse-shear compliance that Reissner's thin-shell stiffness leaves
/// out, relative to it [-]: the plate's `(1/2 + ln(l/c)) / (2π κ G e)` over the bending length
/// `l = √(r_m e) / (3(1−ν²))^¼` of the shell, for a load over radius `c`.
pub fn shell_shear_ratio(young: f64, nu: f64, e: f64, r_m: f64, c: f64) -> f64 {
    let g = young / (2.0 * (1.0 + nu));
    let l = (r_m * e).sqrt() / (3.0 * (1.0 - nu * nu)).powf(0.25);
    (0.5 + (l / c).ln()) / (2.0 * PI * 5.0 / 6.0 * g * e) * reissner_pole_stiffness(young, nu, e, r_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kirchhoff_by_hand() {
        // E = 1 GPa, ν = 0.3, h = 1 mm, a = 100 mm: D = 1/(12·0.91) = 0.0915751 N·m,
        // 16πD/a² = 460.3066 N/m; simply supported × 1.3/3.3 = 181.3329 N/m.
        assert!((kirchhoff_plate_stiffness(1e9, 0.3, 1e-3, 0.1, Support::Clamped) - 460.3066).abs() < 1e-3);
        assert!((kirchhoff_plate_stiffness(1e9, 0.3, 1e-3, 0.1, Support::SimplySupported) - 181.3329).abs() < 1e-3);
    }

    #[test]
    fn mindlin_by_hand() {
        // E = 1 GPa, ν = 0.25 (G = 0.4 GPa), h = 1 mm, a = 100 mm, c = 0.5 mm: Kirchhoff
        // 446.8043 N/m; shear (1/2 + ln 200)/(2π·5/6·0.4e9·1e-3) = 2.768493e-6 m/N; in series
        // 446.2523 N/m.
        assert!((mindlin_plate_stiffness(1e9, 0.25, 1e-3, 0.1, 0.5e-3, Support::Clamped) - 446.2523).abs() < 1e-3);
    }

    #[test]
    fn reissner_by_hand() {
        // E = 1 GPa, ν = 0, e = 1 mm, r_m = 100 mm: 4·1e9·1e-6/(0.1·√3) = 23094.01 N/m.
        assert!((reissner_pole_stiffness(1e9, 0.0, 1e-3, 0.1) - 23094.01).abs() < 1e-2);
        // r_ext = r_m (1 + Rt/2): Rt = 0.08, r_ext = 10.4 mm → r_m = 10 mm, e = 0.8 mm.
        let (r_m, e) = shell_dimensions(10.4e-3, 0.08);
        assert!((r_m - 10e-3).abs() < 1e-12 && (e - 0.8e-3).abs() < 1e-12);
    }

    #[test]
    fn shell_shear_by_hand() {
        // E = 1 GPa, ν = 0 (G = 0.5 GPa), e = 1 mm, r_m = 100 mm, c = 0.5 mm:
        // l = 0.01/3^¼ = 7.59836 mm; (1/2 + ln(l/c))/(2π·5/6·0.5e9·1e-3) × 23094.01 = 0.028414.
        assert!((shell_shear_ratio(1e9, 0.0, 1e-3, 0.1, 0.5e-3) - 0.028414).abs() < 1e-6);
    }

    #[test]
    fn crossing_is_interpolated() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let v = [0.0, 0.2, 0.6, 1.0];
        // 0.5 lies between 0.2 (t = 1) and 0.6 (t = 2): t = 1.75.
        assert_eq!(crossing_time(&t, &v, 0.5), Some(1.75));
        assert_eq!(crossing_time(&t, &v, 2.0), None);
    }
}
