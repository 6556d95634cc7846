//! Frictionless contact across the released crack faces (physics.md §7): a released path beam
//! keeps its axial force while its two elements are closer than the beam's rest length, and
//! nothing else. Pressed faces then carry the compression they carried before the crack, and
//! cannot pass through each other; opening faces feel nothing.
//!
//! Per path beam with release factor λ, the contact is the unilateral axial spring
//! `N_c = k_a min(L − L0, 0)` along the chord, weighted by `1 − λ`, with energy
//! `U_c = ½ k_a min(L − L0, 0)²` (`k_a = E A / L0`, the beam's own axial stiffness, so an
//! intact or partly released beam in compression has the same axial stiffness as before and the
//! critical time step is unchanged). It is the contact of two frictionless spheres along the
//! line of their centres, with the beam's rest length as the contact distance: the elements
//! touch at the start, where the beam was made. Releasing `dλ` then removes `(U_b − U_c) dλ`
//! into the crack energy D instead of `U_b dλ`.

use super::beam_law::{BeamLoad, BeamStiffness, StrainEnergy};
use glam::{DMat3, DVec3};

/// The face contact of a path beam between centres `xi`, `xj` [m], unweighted: the force on
/// `i` [N] (the force on `j` is its opposite; no torques) and its energy, booked as axial
/// strain energy [J]. Zero when `|xj − xi| ≥ L0`.
#[inline]
pub fn face_contact(xi: DVec3, xj: DVec3, k: &BeamStiffness) -> BeamLoad {
    let d = xj - xi;
    let len = d.length();
    let gap = len - k.l0;
    if gap >= 0.0 || len == 0.0 {
        return BeamLoad::default();
    }
    BeamLoad {
        force_i: (k.k_axial * gap / len) * d,
        energy: StrainEnergy {
            axial: 0.5 * k.k_axial * gap * gap,
            ..StrainEnergy::default()
        },
        ..BeamLoad::default()
    }
}

/// The translational tangent `K = −∂F_j/∂x_j` of [`face_contact`] [N/m]: the two elements'
/// blocks are `K_ii = K_jj = K`, `K_ij = K_ji = −K`. With `n` the unit chord,
/// `K = k_a [n nᵀ + (1 − L0/L)(I − n nᵀ)]` while in contact, zero otherwise.
pub fn face_contact_tangent(xi: DVec3, xj: DVec3, k: &BeamStiffness) -> DMat3 {
    let d = xj - xi;
    let len = d.length();
    if len >= k.l0 || len == 0.0 {
        return DMat3::ZERO;
    }
    let n = d / len;
    let nn = DMat3::from_cols(n * n.x, n * n.y, n * n.z);
    k.k_axial * (nn + (1.0 - k.l0 / len) * (DMat3::IDENTITY - nn))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stiffness() -> BeamStiffness {
        // k_a = E A / L0 = 2e9 · 1e-8 / 1e-3 = 2e4 N/m
        BeamStiffness {
            k_axial: 2e4,
            k_bend: 1.0,
            k_torsion: 1.0,
            l0: 1e-3,
        }
    }

    #[test]
    fn pushes_apart_when_closer_than_the_rest_length_by_hand() {
        let k = stiffness();
        // 1 µm closer than L0 along x: force on i = −k_a δ along x = −0.02 N, U = ½ k_a δ² = 1e-8 J.
        let l = face_contact(DVec3::ZERO, DVec3::new(0.999e-3, 0.0, 0.0), &k);
        assert!((l.force_i.x + 0.02).abs() < 1e-12, "{}", l.force_i);
        assert_eq!((l.force_i.y, l.force_i.z), (0.0, 0.0));
        assert!((l.energy.axial - 1e-8).abs() < 1e-20);
        assert_eq!(l.torque_i + l.torque_j, DVec3::ZERO);
        // Apart: nothing at all.
        assert_eq!(
            face_contact(DVec3::ZERO, DVec3::new(0.0, 1.001e-3, 0.0), &k),
            BeamLoad::default()
        );
    }

    #[test]
    fn tangent_is_the_derivative_of_the_force() {
        let k = stiffness();
        let (xi, xj) = (
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(0.1 + 0.6e-3, 0.2 - 0.5e-3, 0.3 + 0.4e-3),
        );
        assert!((xj - xi).length() < k.l0);
        let kt = face_contact_tangent(xi, xj, &k);
        let h = 1e-10;
        for c in 0..3 {
            let mut u = DVec3::ZERO;
            u[c] = h;
            // F_j = −force_i.
            let fd = -(-face_contact(xi, xj + u, &k).force_i + face_contact(xi, xj - u, &k).force_i) / (2.0 * h);
            for r in 0..3 {
                assert!(
                    (kt.col(c)[r] - fd[r]).abs() < 1e-6 * k.k_axial,
                    "K[{r}][{c}] {} vs {}",
                    kt.col(c)[r],
                    fd[r]
                );
            }
        }
        assert_eq!(
            face_contact_tangent(xi, xi + DVec3::new(2e-3, 0.0, 0.0), &k),
            DMat3::ZERO
        );
    }
}
