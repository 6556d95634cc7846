//! The gradual release law of the path beams (physics.md §7): `λ = (1 − ξ)^p` as the front
//! crosses a release length Δ around a beam's crossing, or abrupt (Δ = 0).

/// The release factor of a beam whose crossing is at front coordinate `s` [m] when the front
/// is at `a` [m]: `ξ = clamp((a − s + Δ/2)/Δ, 0, 1)`, `λ = (1 − ξ)^p`; with `Δ = 0` the beam is
/// released abruptly as the front passes it (`λ = 1` for `a < s`, 0 otherwise).
pub fn release_factor(s: f64, a: f64, delta: f64, p: f64) -> f64 {
    if delta <= 0.0 {
        return if a < s { 1.0 } else { 0.0 };
    }
    let xi = ((a - s + 0.5 * delta) / delta).clamp(0.0, 1.0);
    (1.0 - xi).powf(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn release_law_by_hand() {
        // Δ = 2, s = 5: release from a = 4 to a = 6; half way at a = 5.
        assert_eq!(release_factor(5.0, 3.9, 2.0, 1.0), 1.0);
        assert_eq!(release_factor(5.0, 5.0, 2.0, 1.0), 0.5);
        assert!((release_factor(5.0, 5.5, 2.0, 1.0) - 0.25).abs() < 1e-15);
        assert!((release_factor(5.0, 5.5, 2.0, 0.5) - 0.5).abs() < 1e-15);
        assert_eq!(release_factor(5.0, 6.1, 2.0, 1.0), 0.0);
        // Abrupt.
        assert_eq!(release_factor(5.0, 4.999, 0.0, 1.0), 1.0);
        assert_eq!(release_factor(5.0, 5.0, 0.0, 1.0), 0.0);
    }
}
