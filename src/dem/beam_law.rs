//! The co-rotational 3D Euler–Bernoulli beam law: a pure function from the two end states to
//! forces, torques and the stored strain energy split by mode (physics.md §3).
//!
//! Frames. At creation each beam stores, for each end, the rotation `r` that takes the
//! element's orientation to the beam's rest frame (local x along the chord). The current end
//! frames are `Q_i = q_i r_i` and `Q_j = q_j r_j`. The co-rotational frame `Q_c` is their
//! quaternion midpoint, turned by the shortest arc that puts its x axis on the current chord.
//! Each end's rotation relative to that frame is measured by the small-rotation vector
//! `θ = 2 vec(Q_c⁻¹ Q)` (exact to first order, zero under any rigid motion).
//!
//! Local laws (small strain, in the co-rotational frame, axis x along the chord):
//! - axial: `N = k_a (L − L0)` with `k_a = E A / L0`;
//! - bending about y and about z: `U = k_b (θ_i² + θ_i θ_j + θ_j²)` with `k_b = 2 E I / L0`, so
//!   the end moments are `M_i = k_b (2θ_i + θ_j)`, `M_j = k_b (θ_i + 2θ_j)`;
//! - shear from moment balance, `(M_i + M_j) / L`;
//! - torsion: `T = k_t (θ_jx − θ_ix)` with `k_t = G J / L0`.
//!
//! The forces are the gradient of the stored energy to first order in the local rotations,
//! which is what makes the undamped integrator conserve energy (tests below and in `tests/`).
//!
//! One law, [`beam_law`], over any [`Real`]: `f64` for one beam ([`beam_load`] wraps it in glam
//! types), `dem::lanes::F4` for four beams at once in the time step (bit for bit the `f64`
//! law in each lane), and `dem::real`'s dual numbers for the exact tangent stiffness of the
//! static solver.

use super::real::{Q, Real, V3, mat_vec};
use glam::{DQuat, DVec3};
use std::ops::{Mul, Neg};

/// Stiffness constants of a beam, fixed at creation: `S = f64` for one beam, `F4` for a batch
/// of four.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stiffness<S> {
    /// axial stiffness `E A / L0` [N/m]
    pub k_axial: S,
    /// bending constant `2 E I / L0` [N·m]
    pub k_bend: S,
    /// torsional stiffness `G J / L0` [N·m]
    pub k_torsion: S,
    /// rest length `L0` [m]
    pub l0: S,
}

/// The stiffness constants of one beam.
pub type BeamStiffness = Stiffness<f64>;

/// What the law's constants can be for the real type `T`: `f64` (for `f64` and dual
/// numbers) or `T` itself (for lanes).
pub trait Constant<T>: Copy + Neg<Output = Self> + Mul<f64, Output = Self> + Into<T> {}
impl<T, S: Copy + Neg<Output = S> + Mul<f64, Output = S> + Into<T>> Constant<T> for S {}

impl BeamStiffness {
    /// Constants of a beam of circular section of radius `r_b` [m], Young's modulus `e` [Pa],
    /// Poisson ratio `nu` [-] and rest length `l0` [m].
    pub fn circular(e: f64, nu: f64, r_b: f64, l0: f64) -> Self {
        let area = std::f64::consts::PI * r_b * r_b;
        let i = std::f64::consts::PI * r_b.powi(4) / 4.0;
        let j = 2.0 * i;
        let g = e / (2.0 * (1.0 + nu));
        Self {
            k_axial: e * area / l0,
            k_bend: 2.0 * e * i / l0,
            k_torsion: g * j / l0,
            l0,
        }
    }

    /// The same beam with its Young's modulus times `s` (ν kept: every stiffness scales).
    pub fn stiffened(self, s: f64) -> Self {
        Self {
            k_axial: self.k_axial * s,
            k_bend: self.k_bend * s,
            k_torsion: self.k_torsion * s,
            l0: self.l0,
        }
    }

    /// `E I` [N·m²]
    pub fn ei(&self) -> f64 {
        0.5 * self.k_bend * self.l0
    }

    /// `G J` [N·m²]
    pub fn gj(&self) -> f64 {
        self.k_torsion * self.l0
    }
}

/// Strain energy of one beam split by mode [J].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrainEnergy {
    /// axial (traction/compression) [J]
    pub axial: f64,
    /// bending, both planes [J]
    pub bending: f64,
    /// torsion [J]
    pub torsion: f64,
}

impl StrainEnergy {
    /// Sum of the three parts [J].
    pub fn total(&self) -> f64 {
        self.axial + self.bending + self.torsion
    }

    /// Every part multiplied by `s`.
    pub fn scaled(self, s: f64) -> Self {
        Self {
            axial: self.axial * s,
            bending: self.bending * s,
            torsion: self.torsion * s,
        }
    }
}

impl std::ops::AddAssign for StrainEnergy {
    fn add_assign(&mut self, o: Self) {
        self.axial += o.axial;
        self.bending += o.bending;
        self.torsion += o.torsion;
    }
}

/// What a beam does to its two elements. The force on `j` is `-force_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeamLoad {
    /// force on element i [N]
    pub force_i: DVec3,
    /// torque on element i [N·m]
    pub torque_i: DVec3,
    /// torque on element j [N·m]
    pub torque_j: DVec3,
    /// stored strain energy [J]
    pub energy: StrainEnergy,
}

impl BeamLoad {
    /// The load and energy times `s` (a partly released beam).
    pub fn scaled(self, s: f64) -> Self {
        Self {
            force_i: s * self.force_i,
            torque_i: s * self.torque_i,
            torque_j: s * self.torque_j,
            energy: self.energy.scaled(s),
        }
    }
}

/// The small-rotation vector of a unit quaternion, `2 vec(q)` taken in the hemisphere w ≥ 0 [rad].
#[inline]
pub fn small_rotation(q: DQuat) -> DVec3 {
    let v = DVec3::new(q.x, q.y, q.z);
    if q.w >= 0.0 { 2.0 * v } else { -2.0 * v }
}

/// `small_rotation(a⁻¹ b)` for unit quaternions, without forming the scalar part's product
/// beyond its sign.
#[inline]
pub fn relative_small_rotation(a: DQuat, b: DQuat) -> DVec3 {
    relative_small_rotation_of(Q::<f64>::cst(a), Q::cst(b)).value()
}

#[inline(always)]
fn relative_small_rotation_of<T: Real>(a: Q<T>, b: Q<T>) -> V3<T> {
    let w = a.w * b.w + a.v.dot(b.v);
    let v = b.v.scale(a.w) - a.v.scale(b.w) - a.v.cross(b.v);
    v.scale(w.sign() * 2.0)
}

/// The rotation of least angle taking unit vector `a` to unit vector `b`. Unlike glam's
/// `from_rotation_arc` it has no dead zone near `a = b` (a dead zone there turns the
/// co-rotational frame off the chord by up to 3e-8 rad, and injects energy into small
/// vibrations).
#[inline]
pub fn shortest_arc(a: DVec3, b: DVec3) -> DQuat {
    shortest_arc_of(V3::<f64>::cst(a), V3::cst(b)).value()
}

#[inline(always)]
fn shortest_arc_of<T: Real>(a: V3<T>, b: V3<T>) -> Q<T> {
    let w = T::cst(1.0) + a.dot(b);
    let arc = Q { v: a.cross(b), w }.normalize();
    if !w.any_below(1e-12) {
        return arc;
    }
    // `a` and `b` opposite: a half turn about an axis normal to `a`.
    let half_turn = Q {
        v: any_normal(a),
        w: T::cst(0.0),
    };
    Q::where_below(w, 1e-12, half_turn, arc)
}

/// A unit vector normal to the unit vector `a` (the construction of Duff et al. 2017,
/// "Building an orthonormal basis, revisited", as in glam).
#[inline(always)]
fn any_normal<T: Real>(a: V3<T>) -> V3<T> {
    let sign = a.z.sign();
    let k = T::cst(-1.0) / (sign + a.z);
    V3::new(a.x * a.y * k, sign + a.y * a.y * k, -a.y)
}

/// Rest-frame rotation of a beam whose chord points along `dir` (unit): any rotation taking
/// the local x axis to `dir`.
pub fn rest_frame(dir: DVec3) -> DQuat {
    DQuat::from_rotation_arc(DVec3::X, dir)
}

/// What a beam does to its two elements, over any [`Real`] (see [`BeamLoad`]).
#[derive(Clone, Copy, Debug)]
pub struct LoadOf<T> {
    /// force on element i [N]
    pub force_i: V3<T>,
    /// torque on element i [N·m]
    pub torque_i: V3<T>,
    /// torque on element j [N·m]
    pub torque_j: V3<T>,
    /// stored strain energy: axial, bending, torsion [J]
    pub energy: [T; 3],
}

/// The co-rotational beam law on one beam in glam types.
///
/// `xi`, `xj`: element centres [m]; `qi_end`, `qj_end`: the current end frames
/// `q_i r_i`, `q_j r_j`; `k`: the beam's stiffness constants.
#[inline]
pub fn beam_load(xi: DVec3, xj: DVec3, qi_end: DQuat, qj_end: DQuat, k: &BeamStiffness) -> BeamLoad {
    beam_law(V3::<f64>::cst(xi), V3::cst(xj), Q::cst(qi_end), Q::cst(qj_end), k).into()
}

impl From<LoadOf<f64>> for BeamLoad {
    fn from(l: LoadOf<f64>) -> Self {
        Self {
            force_i: l.force_i.value(),
            torque_i: l.torque_i.value(),
            torque_j: l.torque_j.value(),
            energy: StrainEnergy {
                axial: l.energy[0],
                bending: l.energy[1],
                torsion: l.energy[2],
            },
        }
    }
}

/// The co-rotational beam law over any [`Real`] `T`, with constants `S` (see [`Constant`]).
#[inline(always)]
pub fn beam_law<T, S>(xi: V3<T>, xj: V3<T>, qi_end: Q<T>, qj_end: Q<T>, k: &Stiffness<S>) -> LoadOf<T>
where
    T: Real + Mul<S, Output = T>,
    S: Constant<T>,
{
    let d = xj - xi;
    let len = d.length();
    let inv_len = T::cst(1.0) / len;
    let e = V3::new(d.x / len, d.y / len, d.z / len);
    // Midpoint of the end frames (same hemisphere), then aligned to the chord.
    let qj_h = qj_end.scale(qi_end.dot(qj_end).sign());
    let qm = (qi_end + qj_h).normalize();
    let qc = shortest_arc_of(qm.axis_x(), e) * qm;
    let ti = relative_small_rotation_of(qc, qi_end);
    let tj = relative_small_rotation_of(qc, qj_h);

    let stretch = len - k.l0.into();
    let n = stretch * k.k_axial;
    let twist = tj.x - ti.x;
    let t = twist * k.k_torsion;
    // τ = −∂U/∂θ for each bending plane.
    let tau_yi = (ti.y * 2.0 + tj.y) * -k.k_bend;
    let tau_yj = (ti.y + tj.y * 2.0) * -k.k_bend;
    let tau_zi = (ti.z * 2.0 + tj.z) * -k.k_bend;
    let tau_zj = (ti.z + tj.z * 2.0) * -k.k_bend;

    let f_local = V3::new(n, (tau_zi + tau_zj) * inv_len, -((tau_yi + tau_yj) * inv_len));
    let ti_local = V3::new(t, tau_yi, tau_zi);
    let tj_local = V3::new(-t, tau_yj, tau_zj);
    let r = qc.matrix();

    let energy = [
        stretch * stretch * (k.k_axial * 0.5),
        (ti.y * ti.y + ti.y * tj.y + tj.y * tj.y + ti.z * ti.z + ti.z * tj.z + tj.z * tj.z) * k.k_bend,
        twist * twist * (k.k_torsion * 0.5),
    ];
    LoadOf {
        force_i: mat_vec(&r, f_local),
        torque_i: mat_vec(&r, ti_local),
        torque_j: mat_vec(&r, tj_local),
        energy,
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrix code reads best with indices
mod tests {
    use super::*;
    use glam::DMat3;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn rand_unit(rng: &mut ChaCha8Rng) -> DVec3 {
        loop {
            let v = DVec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            if v.length_squared() > 0.01 && v.length_squared() < 1.0 {
                return v.normalize();
            }
        }
    }

    fn rand_quat(rng: &mut ChaCha8Rng) -> DQuat {
        DQuat::from_axis_angle(rand_unit(rng), rng.random_range(-3.1..3.1))
    }

    /// A beam between two elements with arbitrary orientations, as the world stores it.
    struct Setup {
        xi: DVec3,
        xj: DVec3,
        qi: DQuat,
        qj: DQuat,
        ri: DQuat,
        rj: DQuat,
        k: BeamStiffness,
    }

    impl Setup {
        fn new(rng: &mut ChaCha8Rng) -> Self {
            let xi = DVec3::new(0.1, -0.2, 0.3);
            let xj = xi + 1e-3 * rand_unit(rng);
            let (qi, qj) = (rand_quat(rng), rand_quat(rng));
            let frame = rest_frame((xj - xi).normalize());
            let k = BeamStiffness::circular(4.5e9, 0.3, 0.3e-3, 1e-3);
            Self {
                xi,
                xj,
                qi,
                qj,
                ri: qi.conjugate() * frame,
                rj: qj.conjugate() * frame,
                k,
            }
        }
        fn load(&self, xi: DVec3, xj: DVec3, qi: DQuat, qj: DQuat) -> BeamLoad {
            beam_load(xi, xj, qi * self.ri, qj * self.rj, &self.k)
        }
    }

    #[test]
    fn stiffness_constants_by_hand() {
        // r = 1 mm, E = 1 GPa, ν = 0.25, L0 = 2 mm.
        let k = BeamStiffness::circular(1e9, 0.25, 1e-3, 2e-3);
        let pi = std::f64::consts::PI;
        assert!((k.k_axial - 1e9 * pi * 1e-6 / 2e-3).abs() < 1e-6 * k.k_axial);
        assert!((k.ei() - 1e9 * pi * 1e-12 / 4.0).abs() < 1e-9 * k.ei());
        assert!((k.gj() - 4e8 * pi * 1e-12 / 2.0).abs() < 1e-9 * k.gj());
    }

    #[test]
    fn rest_state_is_unloaded() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let s = Setup::new(&mut rng);
        let l = s.load(s.xi, s.xj, s.qi, s.qj);
        assert!(l.force_i.length() < 1e-9 && l.torque_i.length() < 1e-12 && l.torque_j.length() < 1e-12);
        assert!(l.energy.total() < 1e-25);
    }

    #[test]
    fn rigid_motions_give_no_load() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..200 {
            let s = Setup::new(&mut rng);
            let rot = rand_quat(&mut rng);
            let shift = DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 5.0);
            let centre = 0.5 * (s.xi + s.xj);
            let move_pt = |x: DVec3| centre + shift + rot * (x - centre);
            let l = s.load(move_pt(s.xi), move_pt(s.xj), rot * s.qi, rot * s.qj);
            // Scale: the force a 1e-9 relative strain would give.
            let f_scale = s.k.k_axial * s.k.l0 * 1e-9;
            assert!(l.force_i.length() < f_scale, "force {:?}", l.force_i);
            assert!(l.torque_i.length() < f_scale * s.k.l0 && l.torque_j.length() < f_scale * s.k.l0);
            assert!(l.energy.total() < 1e-20);
        }
    }

    #[test]
    fn action_reaction_under_random_deformation() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let s = Setup::new(&mut rng);
            let xj = s.xj + 2e-5 * rand_unit(&mut rng);
            let qi = DQuat::from_scaled_axis(0.02 * rand_unit(&mut rng)) * s.qi;
            let qj = DQuat::from_scaled_axis(0.02 * rand_unit(&mut rng)) * s.qj;
            let l = s.load(s.xi, xj, qi, qj);
            let force_j = -l.force_i;
            let moment = l.torque_i + l.torque_j + (xj - s.xi).cross(force_j);
            let scale = l.force_i.length() * s.k.l0 + l.torque_i.length() + l.torque_j.length();
            assert!(moment.length() < 1e-12 * scale, "moment balance {moment:?} vs {scale}");
        }
    }

    /// The 6 generalised displacements of one end: translation and world rotation vector.
    fn perturbed(s: &Setup, dof: usize, h: f64) -> BeamLoad {
        let mut u = [0.0; 12];
        u[dof] = h;
        let dv = |o: usize| DVec3::new(u[o], u[o + 1], u[o + 2]);
        s.load(
            s.xi + dv(0),
            s.xj + dv(6),
            DQuat::from_scaled_axis(dv(3)) * s.qi,
            DQuat::from_scaled_axis(dv(9)) * s.qj,
        )
    }

    fn generalised_forces(l: &BeamLoad) -> [f64; 12] {
        let mut g = [0.0; 12];
        for (o, v) in [(0, l.force_i), (3, l.torque_i), (6, -l.force_i), (9, l.torque_j)] {
            g[o] = v.x;
            g[o + 1] = v.y;
            g[o + 2] = v.z;
        }
        g
    }

    fn numerical_stiffness(s: &Setup) -> [[f64; 12]; 12] {
        let h = 1e-9;
        let mut kmat = [[0.0; 12]; 12];
        for col in 0..12 {
            let hp = if col % 6 < 3 { h } else { h / s.k.l0 };
            let gp = generalised_forces(&perturbed(s, col, hp));
            let gm = generalised_forces(&perturbed(s, col, -hp));
            for row in 0..12 {
                kmat[row][col] = -(gp[row] - gm[row]) / (2.0 * hp);
            }
        }
        kmat
    }

    #[test]
    fn small_displacement_stiffness_is_the_classical_frame_matrix() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for case in 0..4 {
            let mut s = Setup::new(&mut rng);
            let rot = if case == 0 {
                DQuat::IDENTITY
            } else {
                rand_quat(&mut rng)
            };
            // Beam along rot·x, so that K_world = R K_local Rᵀ.
            s.xj = s.xi + rot * DVec3::new(s.k.l0, 0.0, 0.0);
            let frame = rot;
            s.ri = s.qi.conjugate() * frame;
            s.rj = s.qj.conjugate() * frame;
            let kl = crate::dem::timestep::frame_stiffness(&s.k);
            let kn = numerical_stiffness(&s);
            let r = DMat3::from_quat(rot);
            let kmax = kl.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            for bi in 0..4 {
                for bj in 0..4 {
                    // 3×3 block (bi, bj) of R K Rᵀ.
                    let blk = DMat3::from_cols_array_2d(&std::array::from_fn(|c| {
                        std::array::from_fn(|rr| kl[bi * 3 + rr][bj * 3 + c])
                    }));
                    let w = r * blk * r.transpose();
                    for rr in 0..3 {
                        for c in 0..3 {
                            let expect = w.col(c)[rr];
                            let got = kn[bi * 3 + rr][bj * 3 + c];
                            let tol = 2e-5 * kmax * scale_for(bi, bj, s.k.l0);
                            assert!(
                                (got - expect).abs() < tol,
                                "case {case} K[{}][{}]: {got} vs {expect}",
                                bi * 3 + rr,
                                bj * 3 + c
                            );
                        }
                    }
                }
            }
        }
    }

    /// Translational and rotational dofs differ in units by a length: scale tolerances.
    fn scale_for(bi: usize, bj: usize, l: f64) -> f64 {
        let rot = |b: usize| b == 1 || b == 3;
        l.powi(rot(bi) as i32 + rot(bj) as i32)
    }

    #[test]
    fn forces_are_minus_the_energy_gradient() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..50 {
            let mut s = Setup::new(&mut rng);
            // A deformed state: a few 1e-3 of strain and rotation.
            s.xj += 2e-6 * rand_unit(&mut rng);
            let (qi0, qj0) = (s.qi, s.qj);
            s.qi = DQuat::from_scaled_axis(3e-3 * rand_unit(&mut rng)) * qi0;
            s.qj = DQuat::from_scaled_axis(3e-3 * rand_unit(&mut rng)) * qj0;
            let g = generalised_forces(&s.load(s.xi, s.xj, s.qi, s.qj));
            let gmax = g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for dof in 0..12 {
                let h = if dof % 6 < 3 { 1e-10 } else { 1e-10 / s.k.l0 };
                let up = perturbed(&s, dof, h).energy.total();
                let um = perturbed(&s, dof, -h).energy.total();
                let grad = (up - um) / (2.0 * h);
                let unit = if dof % 6 < 3 { 1.0 } else { s.k.l0 };
                // Consistent to first order in the local rotations (~3e-3 here).
                assert!(
                    (g[dof] + grad).abs() * unit < 2e-2 * gmax * s.k.l0.max(unit),
                    "dof {dof}: force {} vs -dU {}",
                    g[dof],
                    -grad
                );
            }
        }
    }

    /// Newton solve of a cantilever: i clamped, load on j; returns the tip displacement and rotation.
    fn cantilever(s: &Setup, force: DVec3, torque: DVec3) -> (DVec3, DVec3) {
        let (mut u, mut th) = (DVec3::ZERO, DVec3::ZERO);
        for _ in 0..20 {
            let load = |u: DVec3, th: DVec3| s.load(s.xi, s.xj + u, s.qi, DQuat::from_scaled_axis(th) * s.qj);
            let l = load(u, th);
            let res: [f64; 6] = {
                let a = force - l.force_i; // external + internal force on j (−force_i)
                let b = torque + l.torque_j;
                [a.x, a.y, a.z, b.x, b.y, b.z]
            };
            if res.iter().all(|r| r.abs() < 1e-14) {
                break;
            }
            // Tangent by finite differences.
            let mut kt = [[0.0; 6]; 6];
            for c in 0..6 {
                let h = if c < 3 { 1e-10 } else { 1e-7 };
                let mut du = DVec3::ZERO;
                let mut dt = DVec3::ZERO;
                if c < 3 {
                    du[c] = h
                } else {
                    dt[c - 3] = h
                }
                let lp = load(u + du, th + dt);
                let lm = load(u - du, th - dt);
                for r in 0..3 {
                    kt[r][c] = ((lp.force_i[r]) - (lm.force_i[r])) / (2.0 * h);
                    kt[r + 3][c] = -(lp.torque_j[r] - lm.torque_j[r]) / (2.0 * h);
                }
            }
            let du = solve6(kt, res);
            u += DVec3::new(du[0], du[1], du[2]);
            th += DVec3::new(du[3], du[4], du[5]);
        }
        (u, th)
    }

    fn solve6(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> [f64; 6] {
        for c in 0..6 {
            let p = (c..6).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs())).unwrap();
            a.swap(c, p);
            b.swap(c, p);
            for r in c + 1..6 {
                let f = a[r][c] / a[c][c];
                for k in c..6 {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
        let mut x = [0.0; 6];
        for c in (0..6).rev() {
            let s: f64 = (c + 1..6).map(|k| a[c][k] * x[k]).sum();
            x[c] = (b[c] - s) / a[c][c];
        }
        x
    }

    fn along_x(rng: &mut ChaCha8Rng) -> Setup {
        let mut s = Setup::new(rng);
        s.xj = s.xi + DVec3::new(s.k.l0, 0.0, 0.0);
        s.ri = s.qi.conjugate();
        s.rj = s.qj.conjugate();
        s
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn cantilever_end_force() {
        let s = along_x(&mut ChaCha8Rng::seed_from_u64(6));
        let (l, ei) = (s.k.l0, s.k.ei());
        let p = 1e-4 * ei / (l * l); // tip rotation 5e-5 rad
        let (u, th) = cantilever(&s, DVec3::new(0.0, p, 0.0), DVec3::ZERO);
        assert!(
            close(u.y, p * l.powi(3) / (3.0 * ei), 1e-3),
            "deflection {} vs {}",
            u.y,
            p * l.powi(3) / (3.0 * ei)
        );
        assert!(close(th.z, p * l * l / (2.0 * ei), 1e-3), "rotation {}", th.z);
        // And in the other plane: a force along z turns the tip about −y.
        let (u, th) = cantilever(&s, DVec3::new(0.0, 0.0, p), DVec3::ZERO);
        assert!(close(u.z, p * l.powi(3) / (3.0 * ei), 1e-3) && close(-th.y, p * l * l / (2.0 * ei), 1e-3));
    }

    #[test]
    fn cantilever_end_moment_and_torque() {
        let s = along_x(&mut ChaCha8Rng::seed_from_u64(7));
        let (l, ei, gj) = (s.k.l0, s.k.ei(), s.k.gj());
        let m = 1e-4 * ei / l;
        let (u, th) = cantilever(&s, DVec3::ZERO, DVec3::new(0.0, 0.0, m));
        assert!(close(u.y, m * l * l / (2.0 * ei), 1e-3), "deflection {}", u.y);
        assert!(close(th.z, m * l / ei, 1e-3), "rotation {}", th.z);
        let t = 1e-4 * gj / l;
        let (u, th) = cantilever(&s, DVec3::ZERO, DVec3::new(t, 0.0, 0.0));
        assert!(close(th.x, t * l / gj, 1e-3), "twist {}", th.x);
        assert!(u.length() < 1e-9 * l);
        // Axial: a tension P stretches by P L / (E A).
        let p = 1e-4 * s.k.k_axial * l;
        let (u, _) = cantilever(&s, DVec3::new(p, 0.0, 0.0), DVec3::ZERO);
        assert!(close(u.x, p / s.k.k_axial, 1e-6));
    }

    #[test]
    fn four_beams_in_lanes_are_each_beam_alone_bit_for_bit() {
        use crate::dem::lanes::{F4, Lanes4};
        // Deformed beams in batches of four; in every batch one lane has the other end frame
        // in the opposite hemisphere, and in the last one lane is the shortest arc's
        // degenerate case (the mid frame's x axis against the chord).
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for batch in 0..50 {
            let beams: Vec<(DVec3, DVec3, DQuat, DQuat, BeamStiffness)> = (0..4)
                .map(|lane| {
                    let s = Setup::new(&mut rng);
                    let xj = s.xj + 3e-5 * rand_unit(&mut rng);
                    let qi = DQuat::from_scaled_axis(0.05 * rand_unit(&mut rng)) * s.qi * s.ri;
                    let qj = DQuat::from_scaled_axis(0.05 * rand_unit(&mut rng)) * s.qj * s.rj;
                    let qj = if lane == batch % 4 { -qj } else { qj };
                    if batch == 49 && lane == 2 {
                        let half = DQuat::from_rotation_z(std::f64::consts::PI);
                        return (s.xi, s.xi + DVec3::new(s.k.l0, 0.0, 0.0), half, half, s.k);
                    }
                    (s.xi, xj, qi, qj, s.k)
                })
                .collect();
            let v3 = |f: &dyn Fn(usize) -> DVec3| {
                V3::new(
                    F4::from_fn(|l| f(l).x),
                    F4::from_fn(|l| f(l).y),
                    F4::from_fn(|l| f(l).z),
                )
            };
            let q4 = |f: &dyn Fn(usize) -> DQuat| Q {
                v: v3(&|l| f(l).xyz()),
                w: F4::from_fn(|l| f(l).w),
            };
            let k = Stiffness {
                k_axial: F4::from_fn(|l| beams[l].4.k_axial),
                k_bend: F4::from_fn(|l| beams[l].4.k_bend),
                k_torsion: F4::from_fn(|l| beams[l].4.k_torsion),
                l0: F4::from_fn(|l| beams[l].4.l0),
            };
            let all = beam_law(
                v3(&|l| beams[l].0),
                v3(&|l| beams[l].1),
                q4(&|l| beams[l].2),
                q4(&|l| beams[l].3),
                &k,
            );
            for (l, &(xi, xj, qi, qj, k)) in beams.iter().enumerate() {
                let one = beam_load(xi, xj, qi, qj, &k);
                let lane = |v: V3<F4>| DVec3::new(v.x.lanes()[l], v.y.lanes()[l], v.z.lanes()[l]);
                assert_eq!(one.force_i, lane(all.force_i), "batch {batch} lane {l}");
                assert_eq!(one.torque_i, lane(all.torque_i), "batch {batch} lane {l}");
                assert_eq!(one.torque_j, lane(all.torque_j), "batch {batch} lane {l}");
                let e = one.energy;
                assert_eq!([e.axial, e.bending, e.torsion], all.energy.map(|x| x.lanes()[l]));
                assert!(one.force_i.is_finite() && one.torque_i.is_finite());
            }
        }
    }

    #[test]
    fn relative_rotation_matches_the_quaternion_product() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..100 {
            let (a, b) = (rand_quat(&mut rng), rand_quat(&mut rng));
            let d = relative_small_rotation(a, b) - small_rotation(a.conjugate() * b);
            assert!(d.length() < 1e-14);
        }
    }

    #[test]
    fn shortest_arc_is_smooth_near_identity() {
        for angle in [1e-12f64, 1e-9, 1e-6, 0.3, 3.0] {
            let b = DVec3::new(angle.cos(), angle.sin(), 0.0);
            let q = shortest_arc(DVec3::X, b);
            assert!((q * DVec3::X - b).length() < 1e-15, "angle {angle}");
            assert!((small_rotation(q).z - 2.0 * (0.5 * angle).sin()).abs() < 1e-15);
        }
        assert!((shortest_arc(DVec3::X, DVec3::NEG_X) * DVec3::X - DVec3::NEG_X).length() < 1e-15);
    }

    #[test]
    fn small_rotation_takes_short_hemisphere() {
        let q = DQuat::from_axis_angle(DVec3::Z, 0.01);
        assert!((small_rotation(q).z - 2.0 * (0.005f64).sin()).abs() < 1e-15);
        assert!((small_rotation(-q).z - 2.0 * (0.005f64).sin()).abs() < 1e-15);
    }
}
