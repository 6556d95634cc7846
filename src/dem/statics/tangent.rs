//! The assembled tangent stiffness of the lattice: `K = −∂(F, T)/∂(x, φ)` over the free
//! degrees of freedom, φ the world-frame rotation increment of an element (`q ← exp(φ) q`, as
//! the integrator and the static solver turn elements).
//!
//! Per beam, the 12×12 consistent tangent of the co-rotational law at the current
//! configuration comes from the law itself run on dual numbers (`dem::real`), so it is exact
//! to rounding, times the beam's release factor, plus `1 − λ` of its face contact's tangent
//! where it keeps one (`dem::face_contact`); per element in contact with a platen, the
//! penalty spring `k n nᵀ` on its translation. Held components are left out.
//!
//! Storage is by 6×6 element blocks: a block column per element holding the blocks of its
//! neighbours of equal or higher index (every beam ever made, so releasing a beam only zeroes
//! its blocks and the pattern never changes). `K` itself is not symmetric (the rotation
//! increments are not conjugate to a potential away from equilibrium, and the law is
//! energy-consistent to first order in the local rotations only); the factorisation takes its
//! symmetric part, and the Newton iteration corrects with the true residual.

use crate::dem::beam_law::{BeamStiffness, beam_law};
use crate::dem::beams::BeamSet;
use crate::dem::elements::ElementSet;
use crate::dem::face_contact::face_contact_tangent;
use crate::dem::platens::Platen;
use crate::dem::real::{Dual, Q, V3};
use glam::{DQuat, DVec3};
use rayon::prelude::*;

/// A 6×6 block, row-major: `b[r][c]`.
pub type Block = [[f64; 6]; 6];

/// The 12×12 tangent `−∂g/∂u` of one intact beam, `g = (F_i, T_i, F_j, T_j)` the loads on its
/// two elements, `u = (x_i, φ_i, x_j, φ_j)`; `qi`, `qj` are the element orientations and
/// `rest_i`, `rest_j` the beam's rest frames. Units: N/m, N, N·m by block.
pub fn beam_tangent(
    xi: DVec3,
    xj: DVec3,
    qi: DQuat,
    qj: DQuat,
    rest_i: DQuat,
    rest_j: DQuat,
    k: &BeamStiffness,
) -> [[f64; 12]; 12] {
    type D = Dual<12>;
    let var =
        |x: DVec3, first: usize| V3::new(D::input(x.x, first), D::input(x.y, first + 1), D::input(x.z, first + 2));
    // exp(φ) q to first order: (1, φ/2) q, φ = 0 with unit derivative.
    let turn = |q: DQuat, first: usize| {
        let half = V3::new(
            D::input(0.0, first) * 0.5,
            D::input(0.0, first + 1) * 0.5,
            D::input(0.0, first + 2) * 0.5,
        );
        Q {
            v: half,
            w: D::cst_one(),
        } * Q::cst(q)
    };
    let qi_end = turn(qi, 3) * Q::cst(rest_i);
    let qj_end = turn(qj, 9) * Q::cst(rest_j);
    let l = beam_law(var(xi, 0), var(xj, 6), qi_end, qj_end, k);
    let g = [l.force_i, l.torque_i, -l.force_i, l.torque_j];
    let mut out = [[0.0; 12]; 12];
    for (b, v) in g.iter().enumerate() {
        for (c, comp) in [v.x, v.y, v.z].iter().enumerate() {
            out[3 * b + c] = comp.d.map(|x| -x);
        }
    }
    out
}

impl Dual<12> {
    fn cst_one() -> Self {
        <Self as crate::dem::real::Real>::cst(1.0)
    }
}

/// The free components of an element: bits 0–2 its translation x, y, z, bits 3–5 its rotation.
pub type FreeMask = u8;

/// The block pattern and the numbering of the free degrees of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct Pattern {
    /// free components of each element
    pub free: Vec<FreeMask>,
    /// first dof of each element (its free components in order x, y, z, φx, φy, φz)
    pub first: Vec<u32>,
    /// number of free dofs
    pub dofs: usize,
    /// block column `a` holds the blocks of rows `rows[start[a]..start[a + 1]]`, increasing, the
    /// first being `a` itself
    pub start: Vec<u32>,
    /// block row of each stored block
    pub rows: Vec<u32>,
    /// the stored block `(max(i, j), min(i, j))` of each beam
    pub beam_block: Vec<u32>,
}

impl Pattern {
    /// The pattern of the beams `b` with the free components `free` of each element (one
    /// mask per element).
    pub fn new(b: &BeamSet, free: Vec<FreeMask>) -> Self {
        let n = free.len();
        let mut neighbours: Vec<Vec<u32>> = (0..n).map(|a| vec![a as u32]).collect();
        for k in 0..b.len() {
            let (i, j) = (b.i[k].min(b.j[k]), b.i[k].max(b.j[k]));
            neighbours[i as usize].push(j);
        }
        let mut start = Vec::with_capacity(n + 1);
        let mut rows = Vec::new();
        for list in neighbours.iter_mut() {
            list.sort_unstable();
            list.dedup();
            start.push(rows.len() as u32);
            rows.extend_from_slice(list);
        }
        start.push(rows.len() as u32);
        let beam_block = (0..b.len())
            .map(|k| {
                let (i, j) = (b.i[k].min(b.j[k]) as usize, b.i[k].max(b.j[k]));
                let col = &rows[start[i] as usize..start[i + 1] as usize];
                start[i] + col.binary_search(&j).expect("every beam has its block") as u32
            })
            .collect();
        let mut first = Vec::with_capacity(n);
        let mut dofs = 0u32;
        for &m in &free {
            first.push(dofs);
            dofs += m.count_ones();
        }
        Self {
            free,
            first,
            dofs: dofs as usize,
            start,
            rows,
            beam_block,
        }
    }

    /// Whether dof `d` is a translation (else a rotation).
    pub fn is_translation(&self, d: usize) -> bool {
        let a = self.first.partition_point(|&f| f as usize <= d) - 1;
        let rank = d - self.first[a] as usize;
        self.components(a).nth(rank).is_some_and(|c| c < 3)
    }

    /// The free components of element `a` as indices 0..6, in order.
    pub fn components(&self, a: usize) -> impl Iterator<Item = usize> + '_ {
        let m = self.free[a];
        (0..6).filter(move |c| m & (1 << c) != 0)
    }
}

/// The assembled tangent on a [`Pattern`]: per stored block `(row b, column a)`, `K_ba` and
/// `K_ab` (the two coincide on the diagonal, where only `lower` is used).
#[derive(Clone, Debug)]
pub struct Tangent {
    /// `K_ba`, rows of `b`, columns of `a` [N/m, N, N·m]
    pub lower: Vec<Block>,
    /// `K_ab`, rows of `a`, columns of `b`
    pub upper: Vec<Block>,
}

/// Beams per batch of the parallel assembly: their 12×12 tangents are computed in parallel,
/// then added in beam order (deterministic for any thread count).
const BATCH: usize = 16_384;

impl Tangent {
    /// The tangent of the elements `e` and beams `b` between the `platens` at `time` [s], in
    /// their current configuration (release factors and platen contacts as they are now) on
    /// `p`. Held components are included in the blocks and ignored by the users of the
    /// pattern.
    pub fn assemble(e: &ElementSet, b: &BeamSet, platens: &[Platen], time: f64, p: &Pattern) -> Self {
        let mut lower = vec![[[0.0; 6]; 6]; p.rows.len()];
        let mut upper = lower.clone();
        let active: Vec<usize> = (0..b.len()).filter(|&k| b.factor[k] != 0.0 || b.contact[k]).collect();
        for batch in active.chunks(BATCH) {
            let tangents: Vec<[[f64; 12]; 12]> = batch
                .par_iter()
                .with_min_len(256)
                .map(|&k| {
                    let (i, j) = (b.i[k] as usize, b.j[k] as usize);
                    let f = b.factor[k];
                    let mut kb = if f == 0.0 {
                        [[0.0; 12]; 12]
                    } else {
                        let kb = beam_tangent(
                            e.position[i],
                            e.position[j],
                            e.orientation[i],
                            e.orientation[j],
                            b.rest_i[k],
                            b.rest_j[k],
                            &b.stiffness[k],
                        );
                        if f == 1.0 { kb } else { kb.map(|r| r.map(|x| x * f)) }
                    };
                    if b.contact[k] && f != 1.0 {
                        let kc = (1.0 - f) * face_contact_tangent(e.position[i], e.position[j], &b.stiffness[k]);
                        for r in 0..3 {
                            for c in 0..3 {
                                let v = kc.col(c)[r];
                                kb[r][c] += v;
                                kb[6 + r][6 + c] += v;
                                kb[r][6 + c] -= v;
                                kb[6 + r][c] -= v;
                            }
                        }
                    }
                    kb
                })
                .collect();
            for (&k, kb) in batch.iter().zip(&tangents) {
                let (i, j) = (b.i[k] as usize, b.j[k] as usize);
                let sub = |r0: usize, c0: usize| -> Block {
                    std::array::from_fn(|r| std::array::from_fn(|c| kb[r0 + r][c0 + c]))
                };
                add(&mut lower[p.start[i] as usize], &sub(0, 0));
                add(&mut lower[p.start[j] as usize], &sub(6, 6));
                let slot = p.beam_block[k] as usize;
                // Block (max, min) below the diagonal, (min, max) above.
                let (lo, up) = if i < j {
                    (sub(6, 0), sub(0, 6))
                } else {
                    (sub(0, 6), sub(6, 0))
                };
                add(&mut lower[slot], &lo);
                add(&mut upper[slot], &up);
            }
        }
        for pl in platens {
            let point = pl.point(time);
            let n = pl.normal.to_array();
            for k in 0..e.len() {
                if crate::dem::platens::overlap(e.position[k], e.radius[k], point, pl.normal) > 0.0 {
                    let d = &mut lower[p.start[k] as usize];
                    for r in 0..3 {
                        for c in 0..3 {
                            d[r][c] += pl.stiffness * n[r] * n[c];
                        }
                    }
                }
            }
        }
        Self { lower, upper }
    }

    /// `y = K x` on the free dofs of `p` (x and y indexed by dof).
    pub fn apply(&self, p: &Pattern, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; p.dofs];
        let n = p.free.len();
        for a in 0..n {
            for s in p.start[a] as usize..p.start[a + 1] as usize {
                let bb = p.rows[s] as usize;
                // lower[s] = K_{b a}: y_b += K_ba x_a; upper[s] = K_{a b}: y_a += K_ab x_b.
                block_apply(p, &self.lower[s], bb, a, x, &mut y);
                if bb != a {
                    block_apply(p, &self.upper[s], a, bb, x, &mut y);
                }
            }
        }
        y
    }

    /// The lower triangle of the symmetric part `(K + Kᵀ)/2` plus `shift_t` on every free
    /// translation and `shift_r` on every free rotation diagonal entry, as compressed columns
    /// over the free dofs: (column pointers, row indices, values). The structure depends on
    /// `p` only.
    pub fn symmetric_lower(&self, p: &Pattern, shift_t: f64, shift_r: f64) -> (Vec<u32>, Vec<u32>, Vec<f64>) {
        let mut col_ptr = Vec::with_capacity(p.dofs + 1);
        let mut row_idx = Vec::new();
        let mut val = Vec::new();
        for a in 0..p.free.len() {
            for ca in p.components(a) {
                col_ptr.push(row_idx.len() as u32);
                for s in p.start[a] as usize..p.start[a + 1] as usize {
                    let bb = p.rows[s] as usize;
                    for (rank, cb) in p.components(bb).enumerate() {
                        if bb == a && cb < ca {
                            continue;
                        }
                        let v = if bb == a {
                            let d = &self.lower[s];
                            let shift = if cb == ca {
                                if ca < 3 { shift_t } else { shift_r }
                            } else {
                                0.0
                            };
                            0.5 * (d[cb][ca] + d[ca][cb]) + shift
                        } else {
                            // (K_ba + (K_ab)ᵀ)/2 at row cb, column ca.
                            0.5 * (self.lower[s][cb][ca] + self.upper[s][ca][cb])
                        };
                        row_idx.push(p.first[bb] + rank as u32);
                        val.push(v);
                    }
                }
            }
        }
        col_ptr.push(row_idx.len() as u32);
        (col_ptr, row_idx, val)
    }

    /// Mean diagonal entry of the translations and of the rotations over the free dofs
    /// [N/m, N·m]: the scales of the solver's regularisation.
    pub fn diagonal_scales(&self, p: &Pattern) -> (f64, f64) {
        let (mut st, mut nt, mut sr, mut nr) = (0.0, 0usize, 0.0, 0usize);
        for a in 0..p.free.len() {
            let d = &self.lower[p.start[a] as usize];
            for c in p.components(a) {
                if c < 3 {
                    st += d[c][c].abs();
                    nt += 1;
                } else {
                    sr += d[c][c].abs();
                    nr += 1;
                }
            }
        }
        (
            if nt > 0 { st / nt as f64 } else { 0.0 },
            if nr > 0 { sr / nr as f64 } else { 0.0 },
        )
    }
}

fn add(a: &mut Block, b: &Block) {
    for r in 0..6 {
        for c in 0..6 {
            a[r][c] += b[r][c];
        }
    }
}

/// `y_row += B x_col` over the free components of the two elements.
fn block_apply(p: &Pattern, blk: &Block, row: usize, col: usize, x: &[f64], y: &mut [f64]) {
    for (ri, r) in p.components(row).enumerate() {
        let mut s = 0.0;
        for (ci, c) in p.components(col).enumerate() {
            s += blk[r][c] * x[p.first[col] as usize + ci];
        }
        y[p.first[row] as usize + ri] += s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::beam_law::{beam_load, rest_frame};

    #[test]
    fn beam_tangent_is_the_derivative_of_the_law() {
        // A deformed beam with arbitrary element orientations: the dual-number tangent against
        // central differences of the f64 law, column by column.
        let k = BeamStiffness::circular(4.5e9, 0.3, 0.3e-3, 1e-3);
        let (xi, xj0) = (DVec3::new(0.1, -0.2, 0.3), DVec3::new(0.1007, -0.1994, 0.3003));
        let frame = rest_frame((xj0 - xi).normalize());
        let (qi, qj) = (
            DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
            DQuat::from_axis_angle(DVec3::new(-1.0, 0.5, 2.0).normalize(), -1.9),
        );
        let (ri, rj) = (qi.conjugate() * frame, qj.conjugate() * frame);
        // Deform: stretch, bend and twist by a few 1e-3.
        let xj = xj0 + DVec3::new(2e-6, -1e-6, 1.5e-6);
        let qi = DQuat::from_scaled_axis(DVec3::new(2e-3, -1e-3, 3e-3)) * qi;
        let qj = DQuat::from_scaled_axis(DVec3::new(-1e-3, 2.5e-3, 1e-3)) * qj;
        let kt = beam_tangent(xi, xj, qi, qj, ri, rj, &k);
        let loads = |u: &[f64; 12]| {
            let v = |o: usize| DVec3::new(u[o], u[o + 1], u[o + 2]);
            let l = beam_load(
                xi + v(0),
                xj + v(6),
                DQuat::from_scaled_axis(v(3)) * qi * ri,
                DQuat::from_scaled_axis(v(9)) * qj * rj,
                &k,
            );
            let mut g = [0.0; 12];
            for (o, w) in [(0, l.force_i), (3, l.torque_i), (6, -l.force_i), (9, l.torque_j)] {
                g[o..o + 3].copy_from_slice(&w.to_array());
            }
            g
        };
        let kmax = kt.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for c in 0..12 {
            let h = if c % 6 < 3 { 1e-9 } else { 1e-6 };
            let (mut up, mut um) = ([0.0; 12], [0.0; 12]);
            up[c] = h;
            um[c] = -h;
            let (gp, gm) = (loads(&up), loads(&um));
            for r in 0..12 {
                let fd = -(gp[r] - gm[r]) / (2.0 * h);
                // Rows and columns of rotations carry a length more or less: compare in the
                // units of the largest entry, scaled by the rest length.
                let unit = k.l0.powi((r % 6 >= 3) as i32 + (c % 6 >= 3) as i32);
                assert!(
                    (kt[r][c] - fd).abs() < 1e-6 * kmax * unit,
                    "K[{r}][{c}]: dual {} vs FD {fd}",
                    kt[r][c]
                );
            }
        }
    }
}
