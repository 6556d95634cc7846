//! Static equilibrium by Newton steps on the lattice's true residual (everything the dynamic
//! step sees: beams with their release factors, platen contacts), with a choice of linear
//! solve for each step:
//!
//! - `Direct` (the default): the assembled tangent stiffness (`tangent`), its symmetric part
//!   factorised by a sparse Cholesky (`direct`). The factorisation is reused while it still
//!   contracts the residual fast (across Newton steps and across the solves of one world, as
//!   the increments of a quasi-static growth), and made anew when it does not (`assembly`).
//! - `NewtonCg`: the matrix-free conjugate gradients with a block-Jacobi preconditioner
//!   (`newton_cg`), kept to measure the direct solver against.
//!
//! Both share the residual measure (‖unbalanced load‖ over ‖beam forces‖), the step limit and
//! backtracking (`line_search`), the Levenberg–Marquardt shift after a failed step and the
//! stagnation stop (`solve`), so that they reach the same equilibrium.
//!
//! Degrees of freedom: translation and rotation of free elements, all but the prescribed axis
//! of sliding ones; held and driven elements stay where they are. The rigid motions nothing
//! resists between frictionless platens (slides, the spin and the rolls, see `problem`) are
//! projected out. A body nothing holds (no held element, no platen contact), or a piece of
//! one, is refused with a message: its equilibrium is not defined. `relax` reaches an
//! equilibrium the slow way instead, by damped dynamics.
//!
//! At the `debug` log level (`RUST_LOG=shellcrack::dem::statics=debug`) every solve logs its
//! start, each Newton step's residual and, where free modes are left out, the net force and
//! moment that leaves unbalanced.

mod assembly;
pub mod direct;
pub mod krylov;
mod line_search;
mod newton_cg;
mod problem;
pub mod relax;
mod solve;
pub mod tangent;

pub use relax::Relaxation;
pub use solve::StaticSolve;

#[cfg(test)]
mod tests {
    use super::problem::dot;
    use crate::dem::{BeamMaterial, BeamSet, ElementSet, Motion, World};
    use glam::DVec3;

    /// A cantilever of 11 elements along x, clamped at x = 0.
    fn cantilever() -> World {
        let mut e = ElementSet::default();
        for k in 0..11 {
            e.push(DVec3::new(k as f64 * 1e-3, 0.0, 0.0), 0.5e-3, 1e-6);
        }
        e.motion[0] = Motion::Fixed;
        let pairs: Vec<(usize, usize)> = (0..10).map(|k| (k, k + 1)).collect();
        let b = BeamSet::from_pairs(
            &e,
            &pairs,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.5,
            },
        );
        World::new(e, b, 0.3)
    }

    #[test]
    fn cantilever_tip_deflection_matches_beam_theory() {
        // Tip element pulled down by a held tip displacement: clamp the tip at δ and compare the
        // clamping force with 3EI δ / L³ (no rotation constraint at the tip: a free rotation).
        let mut w = cantilever();
        let delta = 1e-5;
        w.elements.position[10].z -= delta;
        w.elements.motion[10] = Motion::Slide { axis: 2, velocity: 0.0 };
        w.refresh_motions();
        let s = w.solve_static(1e-9, 2000);
        assert!(s.converged, "{s:?}");
        let k = &w.beams.stiffness[0];
        let l = 10e-3;
        let expected = 3.0 * k.ei() * delta / (l * l * l);
        let got = w.elements.force[10].z;
        assert!(
            (got - expected).abs() < 1e-4 * expected,
            "reaction {got} vs 3EIδ/L³ = {expected}"
        );
        // Tip slope of a tip-loaded cantilever: θ = PL²/(2EI) = 3δ/(2L).
        let slope = (w.elements.orientation[10] * DVec3::X).z;
        assert!(
            (slope + 1.5 * delta / l).abs() < 1e-3 * 1.5 * delta / l,
            "slope {slope}"
        );
        // The solve released energy, booked as damping.
        assert!(s.released > 0.0 && (w.ledger.damping() - s.released).abs() < 1e-30);
    }

    #[test]
    fn free_modes_between_platens_are_slide_spin_and_roll() {
        // Four elements of a tetrahedron, beams on all six edges.
        let mut e = ElementSet::default();
        for x in [
            DVec3::ZERO,
            DVec3::new(1e-3, 0.0, 0.0),
            DVec3::new(0.0, 1e-3, 0.0),
            DVec3::new(0.0, 0.0, 1e-3),
        ] {
            e.push(x, 0.4e-3, 1e-6);
        }
        let pairs = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
        let b = BeamSet::from_pairs(
            &e,
            &pairs,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.5,
            },
        );
        let mut w = World::new(e, b, 0.3);
        let modes = |w: &World| w.free_rigid_modes(&w.dof_masks(), &w.inert());
        // A free body: three translations and three rotations.
        assert_eq!(modes(&w).len(), 6);
        // Between two platens along z: no translation along z, the rest stays (the spin about
        // z, and the rolls about x and y that frictionless platens hardly resist).
        let platen = |z: f64, n: DVec3| crate::dem::Platen {
            origin: DVec3::new(0.0, 0.0, z),
            normal: n,
            velocity: DVec3::ZERO,
            stiffness: 1e5,
            start: DVec3::new(0.0, 0.0, z),
        };
        w.set_platens(vec![platen(-0.4e-3, DVec3::Z), platen(1.4e-3, DVec3::NEG_Z)]);
        let m = modes(&w);
        assert_eq!(m.len(), 5);
        for (a, x) in m.iter().enumerate() {
            // Orthonormal, and none moves anything along z as a translation of the whole.
            for (b, y) in m.iter().enumerate() {
                let d = dot(x, y);
                assert!(
                    (d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12,
                    "modes {a}, {b}: {d}"
                );
            }
            let net_z: f64 = x.iter().map(|v| v[0].z).sum();
            assert!(net_z.abs() < 1e-9, "mode {a} translates along z: {net_z}");
        }
        // A held element: nothing is free.
        w.elements.motion[0] = Motion::Fixed;
        w.refresh_motions();
        assert!(modes(&w).is_empty());
    }
}
