//! The direct linear solve of a Newton step: the symmetric part of the assembled tangent,
//! lightly regularised, factorised by faer's sparse (supernodal) Cholesky.
//!
//! Ordering: approximate minimum degree on the element graph (one node per element),
//! expanded so that each element's free components stay together: the supernodes then hold
//! whole 6×6 blocks, and the ordering costs 1/36 of a scalar one. The symbolic analysis
//! depends only on the beams ever made and on which components are free, so it is computed
//! once and shared (`Arc`) by every copy of the world; releasing a beam zeroes its entries
//! and keeps the pattern.
//!
//! Regularisation: `ε · (mean diagonal)` on every free translation and rotation. It makes
//! the factorisation exist where nothing resists a motion that no load drives (the lateral
//! slides of a bar between sliding grips, an element whose beams are all released), and it
//! only slows the Newton iteration elsewhere: the iteration stops on the true residual, so
//! the equilibrium does not depend on ε (measured: see `tests/statics.rs`).

use super::tangent::{Pattern, Tangent};
use crate::dem::params::REGULARISATION;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

/// What a world keeps of the direct solver between its static solves: the symbolic analysis
/// (shared by the world's copies, as long as its pattern fits) and the last factorisation
/// (reused while it still converges fast). Neither is saved in a checkpoint.
#[derive(Clone, Debug, Default)]
pub struct FactorCache {
    /// the ordering and symbolic analysis of the last pattern
    pub symbolic: Option<Arc<Symbolic>>,
    /// the last numeric factorisation
    pub numeric: Option<Arc<Numeric>>,
}

/// The factor's number type.
type Fp = f32;

/// The symbolic part of the factorisation and the pattern it belongs to.
#[derive(Debug)]
pub struct Symbolic {
    /// block pattern and dof numbering
    pub pattern: Pattern,
    /// column pointers of the lower triangle over the free dofs
    col_ptr: Vec<u32>,
    /// row indices of the lower triangle
    row_idx: Vec<u32>,
    /// faer's symbolic Cholesky (ordering, supernodes)
    cholesky: SymbolicCholesky<u32>,
    /// entries of the factor L
    pub factor_entries: usize,
    /// multiply-adds of one numeric factorisation (from the factor's structure)
    pub factor_flops: f64,
    /// wall time of the ordering and symbolic analysis [s]
    pub analysis_s: f64,
}

/// Why the direct solver cannot factorise: the factor does not fit in memory (the
/// matrix-free solver then takes over), or the matrix is not positive definite (a larger
/// shift may help), or the analysis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FactorError {
    /// the factor or its workspace does not fit
    #[error("{0}")]
    Memory(String),
    /// a non-positive pivot: the tangent has lost stability
    #[error("{0}")]
    NotPositiveDefinite(String),
    /// the ordering or the symbolic analysis failed
    #[error("{0}")]
    Analysis(String),
}

impl From<crate::memory::OverLimit> for FactorError {
    fn from(e: crate::memory::OverLimit) -> Self {
        FactorError::Memory(e.to_string())
    }
}

impl Symbolic {
    /// Orders and analyses the lower triangle of `t` on `pattern`.
    pub fn new(pattern: Pattern, t: &Tangent) -> Result<Self, FactorError> {
        let start = std::time::Instant::now();
        let (col_ptr, row_idx, _) = t.symmetric_lower(&pattern, 0.0, 0.0);
        let n = pattern.dofs;
        // Element graph: block columns of the pattern.
        let ne = pattern.free.len();
        let graph = SymbolicSparseColMatRef::<u32>::new_checked(ne, ne, &pattern.start, None, &pattern.rows);
        let mut fwd = vec![0u32; ne];
        let mut inv = vec![0u32; ne];
        let req = faer::sparse::linalg::amd::order_scratch::<u32>(ne, pattern.rows.len());
        let mut mem = MemBuffer::try_new(req)
            .map_err(|_| FactorError::Memory("out of memory ordering the stiffness matrix".to_string()))?;
        faer::sparse::linalg::amd::order(&mut fwd, &mut inv, graph, Default::default(), MemStack::new(&mut mem))
            .map_err(|e| FactorError::Analysis(format!("ordering the stiffness matrix: {e:?}")))?;
        // Expand the element order to the elements' free components.
        let mut dof_fwd = Vec::with_capacity(n);
        for &el in &fwd {
            let el = el as usize;
            let count = pattern.free[el].count_ones();
            dof_fwd.extend(pattern.first[el]..pattern.first[el] + count);
        }
        let mut dof_inv = vec![0u32; n];
        for (new, &old) in dof_fwd.iter().enumerate() {
            dof_inv[old as usize] = new as u32;
        }
        let perm = faer::perm::PermRef::new_checked(&dof_fwd, &dof_inv, n);
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let cholesky =
            factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Custom(perm), Default::default())
                .map_err(|e| FactorError::Analysis(format!("symbolic factorisation of the stiffness matrix: {e:?}")))?;
        let factor_entries = cholesky.len_val();
        if tracing::enabled!(tracing::Level::DEBUG) {
            tracing::debug!(
                "static: analysis: {n} dofs, factor {factor_entries} entries, {:.2} s",
                start.elapsed().as_secs_f64()
            );
        }
        let factor_flops = factor_flops(&cholesky);
        Ok(Self {
            pattern,
            col_ptr,
            row_idx,
            cholesky,
            factor_entries,
            factor_flops,
            analysis_s: start.elapsed().as_secs_f64(),
        })
    }

    /// Bytes of the factor's values.
    pub fn factor_bytes(&self) -> usize {
        self.factor_entries * std::mem::size_of::<Fp>()
    }
}

/// A numeric factorisation on a [`Symbolic`], and what makes its solves the inverse of the
/// unpinned matrix on the space orthogonal to the free rigid modes (see [`Numeric::precondition`]).
#[derive(Debug)]
pub struct Numeric {
    /// the symbolic part it belongs to
    pub symbolic: Arc<Symbolic>,
    /// values of L
    values: Vec<Fp>,
    /// the relative diagonal shift it was made with (regularisation and Levenberg–Marquardt) [-]
    pub shift: f64,
    /// pinned dofs and their springs' stiffness
    pins: Vec<(usize, f64)>,
    /// the free rigid modes on the dofs (orthonormal)
    modes: Vec<Vec<f64>>,
    /// `F⁻¹ e_p` for each pin p and `F⁻¹ m` for each mode m (F: the factorised matrix)
    z_pins: Vec<Vec<f64>>,
    z_modes: Vec<Vec<f64>>,
    /// LU factors (with row permutation) of the small bordered system of `precondition`
    border: Option<(Vec<Vec<f64>>, Vec<usize>)>,
}

impl Numeric {
    /// Factorises `F = (K + Kᵀ)/2 + shift · (mean diagonal)` of `t` (shift: the
    /// regularisation plus the Levenberg–Marquardt shift), plus a spring of the
    /// mean diagonal's stiffness on each dof of `pins` (one per free rigid mode of `modes`,
    /// see `statics::pin_dofs`). Fails when the matrix is not positive definite (a negative
    /// pivot: the tangent has lost stability).
    pub fn factorise(
        symbolic: &Arc<Symbolic>,
        t: &Tangent,
        mu: f64,
        pins: &[usize],
        modes: &[Vec<f64>],
    ) -> Result<Self, FactorError> {
        let clock = std::time::Instant::now();
        let p = &symbolic.pattern;
        let (dt, dr) = t.diagonal_scales(p);
        let s = REGULARISATION + mu;
        let (_, _, mut val) = t.symmetric_lower(p, s * dt, s * dr);
        let pins: Vec<(usize, f64)> = pins
            .iter()
            .map(|&d| (d, if p.is_translation(d) { dt } else { dr }))
            .collect();
        // The diagonal entry leads its column (rows increase, the lower triangle starts there).
        for &(d, k) in &pins {
            val[symbolic.col_ptr[d] as usize] += k;
        }
        let n = p.dofs;
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &symbolic.col_ptr, None, &symbolic.row_idx);
        let val: Vec<Fp> = val.iter().map(|&x| x as Fp).collect();
        let a = SparseColMatRef::new(sym, &val);
        // Under overcommit a reservation succeeds and the process is killed later: compare
        // with the memory limit first.
        crate::memory::check(
            &format!("the stiffness matrix's factor ({} entries)", symbolic.factor_entries),
            symbolic.factor_bytes() as f64,
        )?;
        let mut values = Vec::new();
        values.try_reserve_exact(symbolic.factor_entries).map_err(|_| {
            FactorError::Memory(format!(
                "out of memory: the factor needs {:.1} GiB",
                symbolic.factor_bytes() as f64 / 1073741824.0
            ))
        })?;
        values.resize(symbolic.factor_entries, 0.0);
        let par = Par::rayon(0);
        let req = symbolic
            .cholesky
            .factorize_numeric_llt_scratch::<Fp>(par, Default::default());
        let mut mem = MemBuffer::try_new(req)
            .map_err(|_| FactorError::Memory("out of memory factorising the stiffness matrix".to_string()))?;
        symbolic
            .cholesky
            .factorize_numeric_llt(
                &mut values,
                a,
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|e| {
                let faer::linalg::solvers::LltError::NonPositivePivot { index } = e;
                let dof = symbolic
                    .cholesky
                    .perm()
                    .map_or(index, |perm| perm.arrays().0[index] as usize);
                let a = p.first.partition_point(|&f| f as usize <= dof) - 1;
                FactorError::NotPositiveDefinite(format!(
                    "the stiffness matrix is not positive definite (pivot {index}: element {a}, its dof {})",
                    dof - p.first[a] as usize
                ))
            })?;
        let mut f = Self {
            symbolic: symbolic.clone(),
            values,
            shift: mu,
            pins,
            modes: modes.to_vec(),
            z_pins: Vec::new(),
            z_modes: Vec::new(),
            border: None,
        };
        f.prepare_border();
        if tracing::enabled!(tracing::Level::DEBUG) {
            tracing::debug!(
                "static: factorised {} dofs in {:.3} s",
                n,
                clock.elapsed().as_secs_f64()
            );
        }
        Ok(f)
    }

    /// The bordered system that takes the pins back out: with `S = F − U D Uᵀ` (U the pinned
    /// unit vectors, D their springs) and M the modes, the solution of `S x + M λ = v`,
    /// `Mᵀ x = 0` is `x = F⁻¹ v + Z_U μ − Z_M λ` (`Z = F⁻¹ U`, `F⁻¹ M`) with μ = D Uᵀ x and λ
    /// from
    /// `[UᵀZ_U − D⁻¹, −UᵀZ_M; MᵀZ_U, −MᵀZ_M] [μ; λ] = −[Uᵀ F⁻¹ v; Mᵀ F⁻¹ v]`.
    fn prepare_border(&mut self) {
        let m = self.pins.len();
        if m == 0 || self.modes.len() != m {
            return;
        }
        let n = self.symbolic.pattern.dofs;
        // All 2m right-hand sides in one pass through the factor.
        let mut rhs = vec![0.0; 2 * m * n];
        for (j, &(d, _)) in self.pins.iter().enumerate() {
            rhs[j * n + d] = 1.0;
        }
        for (j, md) in self.modes.iter().enumerate() {
            rhs[(m + j) * n..(m + j + 1) * n].copy_from_slice(md);
        }
        self.solve_many(&mut rhs, 2 * m);
        let mut cols = rhs.chunks_exact(n).map(|c| c.to_vec());
        self.z_pins = cols.by_ref().take(m).collect();
        self.z_modes = cols.collect();
        let dotv = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let mut a = vec![vec![0.0; 2 * m]; 2 * m];
        for i in 0..m {
            let (pin, k) = self.pins[i];
            for j in 0..m {
                a[i][j] = self.z_pins[j][pin] - if i == j { 1.0 / k } else { 0.0 };
                a[i][m + j] = -self.z_modes[j][pin];
                a[m + i][j] = dotv(&self.modes[i], &self.z_pins[j]);
                a[m + i][m + j] = -dotv(&self.modes[i], &self.z_modes[j]);
            }
        }
        self.border = lu(a);
    }

    /// The preconditioner of the inner solve: `x` with `S x + M λ = v`, `Mᵀ x = 0` (the
    /// inverse of the factorised matrix without its pins, on the space orthogonal to the
    /// free rigid modes); `F⁻¹ v` where there are no pins.
    pub fn precondition(&self, v: &[f64]) -> Vec<f64> {
        let mut y = v.to_vec();
        self.solve(&mut y);
        let Some((lu_a, perm)) = &self.border else { return y };
        let m = self.pins.len();
        let mut rhs: Vec<f64> = self.pins.iter().map(|&(d, _)| -y[d]).collect();
        rhs.extend(
            self.modes
                .iter()
                .map(|md| -md.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>()),
        );
        let c = lu_solve(lu_a, perm, rhs);
        for j in 0..m {
            let (mu, la) = (c[j], c[m + j]);
            y.iter_mut()
                .zip(&self.z_pins[j])
                .zip(&self.z_modes[j])
                .for_each(|((y, zu), zm)| *y += mu * zu - la * zm);
        }
        y
    }

    /// Solves `F x = b` in place (b indexed by dof).
    pub fn solve(&self, b: &mut [f64]) {
        self.solve_many(b, 1);
    }

    /// Solves `F X = B` in place for the `k` columns of `b` (column-major, each indexed by dof).
    fn solve_many(&self, b: &mut [f64], k: usize) {
        let c = &self.symbolic.cholesky;
        let par = Par::rayon(0);
        let mut mem = MemBuffer::new(c.solve_in_place_scratch::<Fp>(k, par));
        let llt = LltRef::<u32, Fp>::new(c, &self.values);
        let n = b.len() / k;
        let mut x: Vec<Fp> = b.iter().map(|&v| v as Fp).collect();
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x, n, k),
            par,
            MemStack::new(&mut mem),
        );
        b.iter_mut().zip(&x).for_each(|(b, x)| *b = *x as f64);
    }
}

/// Multiply-adds of a numeric factorisation with the structure `c`: per supernode of `w`
/// columns and `r` rows below its diagonal block, `w³/3 + w² r + w r²` (its dense
/// factorisation, the triangular solve of the rows below and the update of its ancestors);
/// per column of a simplicial factor, its count squared.
fn factor_flops(c: &SymbolicCholesky<u32>) -> f64 {
    match c.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => (0..s.n_supernodes())
            .map(|k| {
                let w = (s.supernode_end()[k] - s.supernode_begin()[k]) as f64;
                let r = (s.col_ptr_for_row_idx()[k + 1] - s.col_ptr_for_row_idx()[k]) as f64;
                w * w * w / 3.0 + w * w * r + w * r * r
            })
            .sum(),
        SymbolicCholeskyRaw::Simplicial(s) => s.col_ptr().windows(2).map(|w| ((w[1] - w[0]) as f64).powi(2)).sum(),
    }
}

/// LU factorisation with partial pivoting of a small dense matrix (rows of `a`); None when
/// it is singular.
#[allow(clippy::needless_range_loop)] // matrix code reads best with indices
fn lu(mut a: Vec<Vec<f64>>) -> Option<(Vec<Vec<f64>>, Vec<usize>)> {
    let n = a.len();
    let mut perm: Vec<usize> = (0..n).collect();
    let scale = a.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
    for c in 0..n {
        let p = (c..n).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))?;
        if a[p][c].abs() <= 1e-14 * scale {
            return None;
        }
        a.swap(c, p);
        perm.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            a[r][c] = f;
            for k in c + 1..n {
                a[r][k] -= f * a[c][k];
            }
        }
    }
    Some((a, perm))
}

/// Solves with the factors of [`lu`].
#[allow(clippy::needless_range_loop)]
fn lu_solve(a: &[Vec<f64>], perm: &[usize], b: Vec<f64>) -> Vec<f64> {
    let n = a.len();
    let mut x: Vec<f64> = perm.iter().map(|&p| b[p]).collect();
    for r in 0..n {
        for k in 0..r {
            x[r] -= a[r][k] * x[k];
        }
    }
    for r in (0..n).rev() {
        for k in r + 1..n {
            x[r] -= a[r][k] * x[k];
        }
        x[r] /= a[r][r];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_lu_by_hand() {
        // [[0, 2], [3, 1]] x = (4, 5): x = (1, 2); the zero first pivot needs the swap.
        let (a, p) = lu(vec![vec![0.0, 2.0], vec![3.0, 1.0]]).unwrap();
        let x = lu_solve(&a, &p, vec![4.0, 5.0]);
        assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15, "{x:?}");
        assert!(lu(vec![vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
    }
}
