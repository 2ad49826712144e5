//! Every eigenpair of K phi = lambda M phi with lambda below a bound, for sparse symmetric K
//! and M (M positive definite), by shift-invert Lanczos with full reorthogonalization in the
//! M inner product (Ericsson & Ruhe, Math. Comp. 35 (1980) 1251) and spectrum slicing
//! (Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15 (1994) 228).
//!
//! The interval [0, lambda_max) is cut into slices of at most `slice_size` eigenvalues by
//! bisection with Sturm counts: by Sylvester's law the number of negative pivots of
//! LDLᵀ(K - s M) is the number of eigenvalues below s. In each slice, Lanczos runs on
//! (K - sigma M)⁻¹ M from a shift inside it until exactly as many Ritz values as the counts
//! say have converged there, so no mode below lambda_max can be missed. Every returned pair
//! is then checked: ||K phi - lambda M phi|| / ||K phi|| and |Phiᵀ M Phi - I|.

use super::error::{Error, Result, Slice};
use super::ldlt::{Ldlt, LdltSymbolic};
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

#[derive(Debug, Clone, Copy)]
pub struct EigenOptions {
    /// Largest number of eigenvalues per slice.
    pub slice_size: usize,
    /// Bound on ||K phi - lambda M phi|| / ||K phi||.
    pub residual_tol: f64,
    /// Bound on max |Phiᵀ M Phi - I|.
    pub orthogonality_tol: f64,
}

impl Default for EigenOptions {
    fn default() -> Self {
        EigenOptions { slice_size: 30, residual_tol: 1e-8, orthogonality_tol: 1e-10 }
    }
}

/// Eigenvalues ascending, M-orthonormal eigenvectors (columns), and what it cost.
#[derive(Debug, Clone)]
pub struct Modes {
    pub values: Vec<f64>,
    pub vectors: Mat<f64>,
    pub factorizations: usize,
    pub lanczos_steps: usize,
    pub slices: usize,
    pub max_residual: f64,
    pub max_orthogonality_error: f64,
}

/// y = A x for a symmetric CSC matrix holding both triangles: column j of A is its row j, so
/// y_j = Σ_i a_ij x_i is a gather over column j, each y_j written once (no scatter into y).
fn matvec(a: SparseColMatRef<'_, usize, f64>, x: &[f64], y: &mut [f64]) {
    let val = a.val();
    for (j, yj) in y.iter_mut().enumerate() {
        let rows = a.row_idx_of_col_raw(j);
        *yj = rows.iter().zip(&val[a.col_range(j)]).map(|(&i, &v)| v * x[i]).sum();
    }
}

/// Columns of a dense matrix multiplied at once by [`apply`]: each entry of A read from memory
/// serves this many columns.
const BLOCK: usize = 8;

/// Y = A X for a symmetric CSC matrix A holding both triangles, `BLOCK` columns of X at a
/// time: the block is copied row by row, so that the gather y_j = Σ_i a_ij x_i reads the
/// `BLOCK` entries of row i of X together. The blocks run side by side on the rayon pool.
fn apply(a: SparseColMatRef<'_, usize, f64>, x: &Mat<f64>) -> Mat<f64> {
    let n = x.nrows();
    let val = a.val();
    let mut y = Mat::<f64>::zeros(n, x.ncols());
    y.par_col_chunks_mut(BLOCK).enumerate().for_each(|(b, mut yb)| {
        let mut xb = vec![[0.0; BLOCK]; n];
        for c in 0..yb.ncols() {
            xb.iter_mut().zip(col(x, b * BLOCK + c)).for_each(|(row, &v)| row[c] = v);
        }
        let mut rows_out = vec![[0.0; BLOCK]; n];
        for (j, out) in rows_out.iter_mut().enumerate() {
            let mut acc = [0.0; BLOCK];
            for (&i, &v) in a.row_idx_of_col_raw(j).iter().zip(&val[a.col_range(j)]) {
                let xi = &xb[i];
                for c in 0..BLOCK {
                    acc[c] += v * xi[c];
                }
            }
            *out = acc;
        }
        for c in 0..yb.ncols() {
            let column = yb.as_mut().col_mut(c).try_as_col_major_mut().expect("a column of a Mat is contiguous");
            column.as_slice_mut().iter_mut().zip(&rows_out).for_each(|(o, row)| *o = row[c]);
        }
    });
    y
}

/// Column j of a `Mat` as a slice.
fn col(x: &Mat<f64>, j: usize) -> &[f64] {
    x.col(j).try_as_col_major().expect("a column of a Mat is contiguous").as_slice()
}

/// Column j of a `Mat` as a mutable slice.
fn col_mut(x: &mut Mat<f64>, j: usize) -> &mut [f64] {
    x.col_mut(j).try_as_col_major_mut().expect("a column of a Mat is contiguous").as_slice_mut()
}

/// The columns as a matrix, copied column by column (`Mat::from_fn` fills by rows and would
/// jump between the vectors at every element).
fn to_mat<'a>(n: usize, columns: impl ExactSizeIterator<Item = &'a [f64]>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(n, columns.len());
    for (j, c) in columns.enumerate() {
        out.col_mut(j).iter_mut().zip(c).for_each(|(o, &v)| *o = v);
    }
    out
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

struct Pencil<'a> {
    k: &'a SparseColMat<usize, f64>,
    m: &'a SparseColMat<usize, f64>,
    symbolic: LdltSymbolic,
    factorizations: AtomicUsize,
}

impl<'a> Pencil<'a> {
    fn shifted(&self, sigma: f64) -> Result<Ldlt<'_>> {
        let (k, m) = (self.k.val(), self.m.val());
        let values: Vec<f64> = k.iter().zip(m).map(|(k, m)| k - sigma * m).collect();
        self.factorizations.fetch_add(1, Ordering::Relaxed);
        self.symbolic.factor(SparseColMatRef::new(self.k.symbolic(), &values))
    }

    /// LDLᵀ of K - sigma M, nudging sigma upwards by the relative `nudge` off an eigenvalue if
    /// a pivot vanishes, at most `SHIFT_TRIES` times: a pencil singular at every shift (a DOF
    /// with neither stiffness nor mass) ends in the zero pivot's equation, not a hang.
    fn shifted_near(&self, sigma: f64, nudge: f64) -> Result<(f64, Ldlt<'_>)> {
        let mut s = sigma;
        let mut last = 0;
        for _ in 0..SHIFT_TRIES {
            match self.shifted(s) {
                Ok(f) => return Ok((s, f)),
                Err(Error::ZeroPivot { equation }) => {
                    last = equation;
                    s = if s == 0.0 { nudge } else { s * (1.0 + nudge) };
                }
                Err(e) => return Err(e),
            }
        }
        Err(Error::SingularPencil { equation: last, shift: sigma, tries: SHIFT_TRIES })
    }

    /// Number of eigenvalues below `s` (nudging `s` off an eigenvalue if it hits one).
    fn count(&self, s: f64) -> Result<(f64, usize)> {
        self.shifted_near(s, 1e-9).map(|(s, f)| (s, f.negative))
    }
}

/// Shifts tried before a zero pivot is taken for a singular pencil.
const SHIFT_TRIES: usize = 8;

/// All eigenpairs with lambda < lambda_max.
pub fn modes_below(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    lambda_max: f64,
    opts: &EigenOptions,
) -> Result<Modes> {
    if k.symbolic().row_idx() != m.symbolic().row_idx() || k.symbolic().col_ptr() != m.symbolic().col_ptr() {
        return Err(Error::PatternMismatch {
            n: k.nrows(),
            k_entries: k.symbolic().row_idx().len(),
            m_entries: m.symbolic().row_idx().len(),
        });
    }
    let pencil = Pencil { k, m, symbolic: LdltSymbolic::new(k.as_ref())?, factorizations: AtomicUsize::new(0) };
    let (lo, below_lo) = pencil.count(-1e-9 * lambda_max.abs().max(1.0))?;
    if below_lo != 0 {
        return Err(Error::NegativeEigenvalues { count: below_lo, shift: lo });
    }
    let (hi, total) = pencil.count(lambda_max)?;
    // Slices by bisection (in omega) until each holds at most slice_size eigenvalues, level by
    // level: the counts of a level are independent factorizations, side by side on the pool.
    let mut pending = vec![(lo, 0usize, hi, total)];
    let mut slices = Vec::new();
    while !pending.is_empty() {
        let (leaves, split): (Vec<_>, Vec<_>) =
            pending.into_iter().partition(|&(a, ca, b, cb)| cb - ca <= opts.slice_size || b - a < 1e-12 * b.abs());
        slices.extend(leaves.into_iter().filter(|&(_, ca, _, cb)| cb > ca));
        let counts: Vec<(f64, usize)> = split
            .par_iter()
            .map(|&(a, _, b, _)| pencil.count((0.5 * (a.max(0.0).sqrt() + b.sqrt())).powi(2)))
            .collect::<Result<_>>()?;
        pending = split
            .iter()
            .zip(counts)
            .flat_map(|(&(a, ca, b, cb), (mid, cm))| [(a, ca, mid, cm), (mid, cm, b, cb)])
            .collect();
    }
    slices.sort_by(|x, y| x.0.total_cmp(&y.0));
    let n = k.nrows();
    // Slices are independent: they run side by side on the rayon pool when it has idle workers.
    let results: Vec<(Pairs, usize)> = slices
        .par_iter()
        .enumerate()
        .map(|(i, &(a, ca, b, cb))| slice(&pencil, a, b, cb - ca, i as u64))
        .collect::<Result<_>>()?;
    let steps = results.iter().map(|r| r.1).sum();
    let mut pairs: Pairs = results.into_iter().flat_map(|r| r.0).collect();
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut values: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let mut vectors = to_mat(n, pairs.iter().map(|p| p.1.as_slice()));
    drop(pairs);
    let mut mx = orthonormalize_clusters(m.as_ref(), &values, &mut vectors);
    // Rayleigh quotients xᵀ K x (xᵀ M x = 1): accurate to the square of the vector error,
    // where sigma + 1/theta loses digits when the shift lies close to an eigenvalue.
    let mut kx = apply(k.as_ref(), &vectors);
    values.iter_mut().enumerate().for_each(|(j, l)| *l = dot(col(&vectors, j), col(&kx, j)));
    resolve_clusters(k, m, &mut values, &mut vectors, &mut [&mut kx, &mut mx])?;
    if refine_inaccurate(&pencil, &mut values, &mut vectors, (&kx, &mx), 0.1 * opts.residual_tol)? {
        mx = orthonormalize_clusters(m.as_ref(), &values, &mut vectors);
        resolve_clusters(k, m, &mut values, &mut vectors, &mut [&mut mx])?;
    }
    drop(kx);
    orthonormalize_ascending(&mut vectors, &mx);
    drop(mx);
    let (max_residual, max_orthogonality_error) = check(k, m, &values, &vectors);
    if max_residual > opts.residual_tol || max_orthogonality_error > opts.orthogonality_tol {
        return Err(Error::ModesFailChecks {
            max_residual,
            residual_tol: opts.residual_tol,
            max_orthogonality_error,
            orthogonality_tol: opts.orthogonality_tol,
        });
    }
    Ok(Modes {
        values,
        vectors,
        factorizations: pencil.factorizations.load(Ordering::Relaxed),
        lanczos_steps: steps,
        slices: slices.len(),
        max_residual,
        max_orthogonality_error,
    })
}

/// K X and M X for the columns of X.
fn apply_both(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>, x: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    (apply(k.as_ref(), x), apply(m.as_ref(), x))
}

/// Lanczos steps between two convergence tests of a slice (each an eigendecomposition of the
/// tridiagonal matrix, small beside a step; testing every 5 steps saves ~3 % of the steps but
/// moves the converged vectors by more than rounding).
const RITZ_EVERY: usize = 10;

/// Convergence of a Ritz value: |beta_m s_m| <= RITZ_TOL |theta|.
const RITZ_TOL: f64 = 1e-11;

/// Relative width of the eigenvalue window within which vectors are M-orthogonalized.
const CLUSTER: f64 = 0.05;

/// Modified Gram–Schmidt in the M inner product of each vector (column of `x`, eigenvalues
/// `values` ascending) against the earlier ones whose eigenvalue lies within `CLUSTER` of its
/// own. Loss of orthogonality between computed eigenvectors grows as residual / gap, so only
/// near neighbours (clusters, and neighbours from adjacent slices) need it; mixing vectors of
/// nearly equal eigenvalues keeps residuals. M X is formed once and carried along
/// (M x_i <- M x_i - c M x_j with every update of x_i); returns it.
fn orthonormalize_clusters(m: SparseColMatRef<'_, usize, f64>, values: &[f64], x: &mut Mat<f64>) -> Mat<f64> {
    let mut mx = apply(m, x);
    let mut first = 0;
    for i in 0..values.len() {
        while values[first] < values[i] * (1.0 - CLUSTER) {
            first += 1;
        }
        let (mut xi, mut mxi) = (col(x, i).to_vec(), col(&mx, i).to_vec());
        for _ in 0..2 {
            for j in first..i {
                let c = dot(col(&mx, j), &xi);
                xi.iter_mut().zip(col(x, j)).for_each(|(a, b)| *a -= c * b);
                mxi.iter_mut().zip(col(&mx, j)).for_each(|(a, b)| *a -= c * b);
            }
        }
        let norm = dot(&xi, &mxi).sqrt();
        col_mut(x, i).iter_mut().zip(&xi).for_each(|(o, a)| *o = a / norm);
        col_mut(&mut mx, i).iter_mut().zip(&mxi).for_each(|(o, a)| *o = a / norm);
    }
    mx
}

/// ||K x - lambda M x|| / ||K x|| from the columns K x and M x.
fn relative_residual(kx: &[f64], mx: &[f64], lambda: f64) -> f64 {
    let (r, norm) =
        kx.iter().zip(mx).fold((0.0, 0.0), |(r, norm), (&k, &m)| (r + (k - lambda * m).powi(2), norm + k * k));
    (r / norm).sqrt()
}

/// Inverse iteration, shifted just off its own Rayleigh quotient, for every pair whose residual
/// (from the columns K X and M X given) exceeds `tol` (Lanczos vectors of eigenvalues far from the slice's shift can carry a small
/// error that the Ritz estimate does not show). Returns whether any pair was refined.
fn refine_inaccurate(
    pencil: &Pencil,
    values: &mut [f64],
    vectors: &mut Mat<f64>,
    (kx, mx): (&Mat<f64>, &Mat<f64>),
    tol: f64,
) -> Result<bool> {
    let n = vectors.nrows();
    let inaccurate: Vec<usize> =
        (0..values.len()).filter(|&j| relative_residual(col(kx, j), col(mx, j), values[j]) > tol).collect();
    // Independent pairs, refined side by side on the rayon pool.
    let refined: Vec<(usize, f64, Vec<f64>)> = inaccurate
        .par_iter()
        .map(|&j| {
            let (_, ldlt) = pencil.shifted_near(values[j] * (1.0 + 1e-9), 1e-9)?;
            let mut x: Vec<f64> = (0..n).map(|i| vectors[(i, j)]).collect();
            let (mut y, mut w) = (vec![0.0; n], Mat::<f64>::zeros(n, 1));
            for _ in 0..2 {
                matvec(pencil.m.as_ref(), &x, &mut y);
                for i in 0..n {
                    w[(i, 0)] = y[i];
                }
                ldlt.solve_in_place(w.as_mut());
                x = (0..n).map(|i| w[(i, 0)]).collect();
                matvec(pencil.m.as_ref(), &x, &mut y);
                let s = dot(&x, &y).sqrt();
                x.iter_mut().for_each(|v| *v /= s);
            }
            matvec(pencil.k.as_ref(), &x, &mut y);
            Ok((j, dot(&x, &y), x))
        })
        .collect::<Result<_>>()?;
    for (j, value, x) in &refined {
        values[*j] = *value;
        for i in 0..n {
            vectors[(i, *j)] = x[i];
        }
    }
    Ok(!refined.is_empty())
}

/// M-orthonormalization to first order in eigenvalue order (the columns ascending): each
/// vector loses its components along the vectors of lower eigenvalue and is rescaled,
/// Phi <- Phi (I - N) with N_ji = E_ij for j < i, N_ii = E_ii / 2 and N_ij = 0 for j > i,
/// where E = Phiᵀ M Phi - I (`mphi` = M Phi). Then (I - N)ᵀ (I + E) (I - N) = I + O(E²): the
/// remaining non-orthogonality (of order 1e-10) leaves a second-order error below 1e-19.
///
/// The order matters for the residuals: adding e x_j to x_i changes the relative residual of
/// x_i by about e |lambda_j - lambda_i| / lambda_i. A symmetric (Löwdin) correction adds the
/// higher modes to the lower ones, which amplifies e by lambda_high / lambda_low (about 3000
/// across a 3D basis to 1500 Hz, enough to take a 1e-10 error to a 3e-8 residual); in
/// ascending order the amplification is at most 1.
fn orthonormalize_ascending(phi: &mut Mat<f64>, mphi: &Mat<f64>) {
    if phi.ncols() == 0 {
        return;
    }
    let mut e = gram_lower(phi, mphi);
    for j in 0..e.ncols() {
        e[(j, j)] = 0.5 * (e[(j, j)] - 1.0);
        for i in j + 1..e.nrows() {
            e[(j, i)] = e[(i, j)];
            e[(i, j)] = 0.0;
        }
    }
    // Phi N with N upper triangular: half the products of a full one.
    let mut correction = Mat::<f64>::zeros(phi.nrows(), phi.ncols());
    triangular::matmul(
        correction.as_mut(),
        BlockStructure::Rectangular,
        Accum::Replace,
        phi.as_ref(),
        BlockStructure::Rectangular,
        e.as_ref(),
        BlockStructure::TriangularUpper,
        1.0,
        faer::get_global_parallelism(),
    );
    *phi -= correction;
}

/// The lower triangle (diagonal included) of Xᵀ Y, for Xᵀ Y symmetric (X and Y = M X with
/// M symmetric); the strict upper triangle is zero.
fn gram_lower(x: &Mat<f64>, y: &Mat<f64>) -> Mat<f64> {
    let mut g = Mat::<f64>::zeros(x.ncols(), y.ncols());
    triangular::matmul(
        g.as_mut(),
        BlockStructure::TriangularLower,
        Accum::Replace,
        x.transpose(),
        BlockStructure::Rectangular,
        y,
        BlockStructure::Rectangular,
        1.0,
        faer::get_global_parallelism(),
    );
    g
}

/// Eigenvalues closer than this (relative) form a cluster, whose Ritz vectors may be mixtures.
const TIGHT: f64 = 1e-3;

/// Rayleigh–Ritz inside each cluster of nearly equal eigenvalues: the small pencil
/// (X_cᵀ K X_c, X_cᵀ M X_c) separates the eigenvectors that Lanczos returned mixed. The
/// rotation stays in the cluster's span, so orthogonality to the other vectors is kept; the
/// matrices `along` (products A X of the vectors) are rotated with them.
fn resolve_clusters(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    values: &mut [f64],
    vectors: &mut Mat<f64>,
    along: &mut [&mut Mat<f64>],
) -> Result<()> {
    let mut start = 0;
    while start < values.len() {
        let mut end = start + 1;
        while end < values.len() && values[end] - values[end - 1] <= TIGHT * values[end] {
            end += 1;
        }
        if end - start > 1 {
            let x = vectors.subcols(start, end - start).to_owned();
            let (kx, mx) = apply_both(k, m, &x);
            let sym = |a: Mat<f64>| Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
            let (v, y) = super::eigen::dense_generalized(&sym(x.transpose() * &kx), &sym(x.transpose() * &mx))?;
            let refined = &x * &y;
            vectors.subcols_mut(start, end - start).copy_from(&refined);
            for a in along.iter_mut() {
                let rotated = a.subcols(start, end - start) * &y;
                a.subcols_mut(start, end - start).copy_from(&rotated);
            }
            values[start..end].copy_from_slice(&v);
        }
        start = end;
    }
    Ok(())
}

/// Largest relative residual and largest deviation of Phiᵀ M Phi from the identity.
pub fn check(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>, values: &[f64], phi: &Mat<f64>) -> (f64, f64) {
    let (kphi, mphi) = apply_both(k, m, phi);
    let residual =
        (0..phi.ncols()).map(|j| relative_residual(col(&kphi, j), col(&mphi, j), values[j])).fold(0.0, f64::max);
    drop(kphi);
    // Phiᵀ M Phi is symmetric: its lower triangle holds every entry.
    let g = gram_lower(phi, &mphi);
    let mut orth: f64 = 0.0;
    for j in 0..g.ncols() {
        for i in j..g.nrows() {
            orth = orth.max((g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs());
        }
    }
    (residual, orth)
}

/// Lanczos on (K - sigma M)⁻¹ M for the `want` eigenvalues in [a, b); returns them with
/// their vectors and the number of Lanczos steps taken.
/// Eigenpairs (value, vector) found in a slice.
type Pairs = Vec<(f64, Vec<f64>)>;

fn slice(pencil: &Pencil, a: f64, b: f64, want: usize, seed: u64) -> Result<(Pairs, usize)> {
    let n = pencil.k.nrows();
    let (sigma, ldlt) = pencil.shifted_near((0.5 * (a.max(0.0).sqrt() + b.sqrt())).powi(2), 1e-7)?;
    let m = pencil.m.as_ref();
    let max_steps = n.min(4 * want + 80);
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed ^ seed);
    // Lanczos vectors and their M-images as columns, for classical Gram–Schmidt with the DGKS
    // second pass (reorthogonalize), done with matrix–vector kernels.
    // Columns are allocated as the basis grows (most slices converge in under 2 want + 20 steps).
    let mut q = Mat::<f64>::zeros(n, max_steps.min(2 * want + 20));
    let mut mq = Mat::<f64>::zeros(n, q.ncols());
    let mut len = 0;
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut v: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
    let mut mv = vec![0.0; n];
    matvec(m, &v, &mut mv);
    loop {
        let mut norm = dot(&v, &mv).sqrt();
        if len > 0 {
            norm = reorthogonalize(m, q.subcols(0, len), mq.subcols(0, len), &mut v, &mut mv, norm);
            beta.push(norm);
        }
        let steps = len;
        let invariant = norm <= 1e-12 * alpha.iter().fold(1e-300_f64, |s: f64, x: &f64| s.max(x.abs()));
        if steps >= want && (steps % RITZ_EVERY == 0 || invariant || steps == max_steps) {
            let (found, residual) = ritz(&alpha, &beta, sigma, a, b, invariant);
            let converged = found.len();
            if converged == want {
                return Ok((purify(pencil, &ldlt, ritz_vectors(&q, len, found))?, steps));
            }
            let slice = Slice { wanted: want, lower: a, upper: b, shift: sigma, steps };
            if converged > want {
                return Err(Error::TooManyRitzValues { converged, slice });
            }
            if invariant || steps == max_steps {
                return Err(Error::LanczosNotConverged { converged, residual, slice });
            }
        }
        if invariant {
            return Err(Error::LanczosBreakdown {
                slice: Slice { wanted: want, lower: a, upper: b, shift: sigma, steps },
            });
        }
        if len == q.ncols() {
            let cols = max_steps.min(q.ncols() + q.ncols() / 2 + 1);
            q.resize_with(n, cols, |_, _| 0.0);
            mq.resize_with(n, cols, |_, _| 0.0);
        }
        col_mut(&mut q, len).iter_mut().zip(&v).for_each(|(o, &x)| *o = x / norm);
        col_mut(&mut mq, len).iter_mut().zip(&mv).for_each(|(o, &x)| *o = x / norm);
        // w = (K - sigma M)⁻¹ M q_j, then the three-term recurrence; w becomes the next v.
        v.copy_from_slice(col(&mq, len));
        ldlt.solve_in_place(MatMut::from_column_major_slice_mut(&mut v, n, 1));
        let a_j = dot(col(&mq, len), &v);
        alpha.push(a_j);
        let q_j = col(&q, len);
        if len > 0 {
            let (b_j, q_prev) = (beta[len - 1], col(&q, len - 1));
            v.iter_mut().zip(q_j.iter().zip(q_prev)).for_each(|(w, (&x, &y))| *w = *w - a_j * x - b_j * y);
        } else {
            v.iter_mut().zip(q_j).for_each(|(w, &x)| *w -= a_j * x);
        }
        len += 1;
        matvec(m, &v, &mut mv);
    }
}

/// Classical Gram–Schmidt of v against the Lanczos vectors Q in the M inner product,
/// v <- v - Q c with c = (M Q)ᵀ v, repeated once when the pass removed most of v (the DGKS
/// criterion ||v'||_M <= ||v||_M / √2; Daniel, Gragg, Kaufman & Stewart, Math. Comp. 30 (1976)
/// 772). M v is carried along as M v - (M Q) c, so that a Lanczos step needs one product with M;
/// after a pass that removed most of v the update has lost the digits that cancelled, and M v
/// is formed again. `norm` is ||v||_M on entry; returns ||v||_M after.
fn reorthogonalize(
    m: SparseColMatRef<'_, usize, f64>,
    q: MatRef<'_, f64>,
    mq: MatRef<'_, f64>,
    v: &mut [f64],
    mv: &mut [f64],
    mut norm: f64,
) -> f64 {
    let n = v.len();
    let mut c = Mat::<f64>::zeros(q.ncols(), 1);
    for _ in 0..2 {
        matmul(c.as_mut(), Accum::Replace, mq.transpose(), MatRef::from_column_major_slice(v, n, 1), 1.0, Par::Seq);
        matmul(MatMut::from_column_major_slice_mut(v, n, 1), Accum::Add, q, &c, -1.0, Par::Seq);
        matmul(MatMut::from_column_major_slice_mut(mv, n, 1), Accum::Add, mq, &c, -1.0, Par::Seq);
        let before = norm;
        norm = dot(v, mv).sqrt();
        if norm > std::f64::consts::FRAC_1_SQRT_2 * before {
            break;
        }
        matvec(m, v, mv);
        norm = dot(v, mv).sqrt();
    }
    norm
}

/// Purifies the converged vectors of a slice: one application of (K - sigma M)⁻¹ M, which damps
/// the rounding noise that every Lanczos vector carries in the high-frequency modes (and that
/// K amplifies in the residual) by (lambda - sigma) / (lambda_high - sigma); then a
/// Rayleigh–Ritz step on the slice's vectors, whose eigenvalues span a narrow range, removes
/// what the purification mixed in from the slice's other modes.
fn purify(pencil: &Pencil, ldlt: &Ldlt, found: Vec<(f64, Vec<f64>)>) -> Result<Vec<(f64, Vec<f64>)>> {
    let n = pencil.k.nrows();
    if found.is_empty() {
        return Ok(found);
    }
    let mut x = apply(pencil.m.as_ref(), &to_mat(n, found.iter().map(|p| p.1.as_slice())));
    ldlt.solve_in_place(x.as_mut());
    let (kx, mxx) = apply_both(pencil.k, pencil.m, &x);
    let sym = |a: Mat<f64>| Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let (values, y) = super::eigen::dense_generalized(&sym(x.transpose() * &kx), &sym(x.transpose() * &mxx))?;
    let refined = &x * &y;
    Ok(values.into_iter().enumerate().map(|(j, l)| (l, (0..n).map(|i| refined[(i, j)]).collect())).collect())
}

/// Converged Ritz values of the Lanczos tridiagonal in [a, b): those whose residual bound
/// |beta_m s_m| is below `RITZ_TOL` |theta|, as (lambda, s), s the eigenvector of T; and the
/// largest relative bound |beta_m s_m| / |theta| of the Ritz values in [a, b) that have not
/// converged (0 if none), for the report of a slice that does not converge.
fn ritz(alpha: &[f64], beta: &[f64], sigma: f64, a: f64, b: f64, exact: bool) -> (Vec<(f64, Vec<f64>)>, f64) {
    let m = alpha.len();
    let t = Mat::from_fn(m, m, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 || j == i + 1 {
            beta[i.min(j)]
        } else {
            0.0
        }
    });
    let Ok(evd) = t.self_adjoint_eigen(Side::Lower) else { return (Vec::new(), f64::INFINITY) };
    let (s, u) = (evd.S(), evd.U());
    let tail = if exact { 0.0 } else { beta.get(m - 1).copied().unwrap_or(0.0) };
    let mut unconverged: f64 = 0.0;
    let found = (0..m)
        .filter_map(|i| {
            let theta = s[i];
            let lambda = sigma + 1.0 / theta;
            let bound = (tail * u[(m - 1, i)]).abs();
            let converged = bound <= RITZ_TOL * theta.abs();
            let inside = theta.abs() > 1e-300 && lambda >= a && lambda < b;
            if inside && !converged {
                unconverged = unconverged.max(bound / theta.abs());
            }
            (inside && converged).then(|| (lambda, (0..m).map(|j| u[(j, i)]).collect()))
        })
        .collect();
    (found, unconverged)
}

/// The Ritz vectors Q s of converged Ritz values (Q: the first `len` columns of `q`).
fn ritz_vectors(q: &Mat<f64>, len: usize, found: Vec<(f64, Vec<f64>)>) -> Vec<(f64, Vec<f64>)> {
    found
        .into_iter()
        .map(|(lambda, s)| {
            let x = q.subcols(0, len) * Mat::from_fn(len, 1, |i, _| s[i]);
            (lambda, (0..q.nrows()).map(|i| x[(i, 0)]).collect())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// K and M on different patterns are refused with the sizes of both.
    #[test]
    fn different_patterns_are_refused() {
        let diagonal = |n: usize| {
            let t: Vec<_> = (0..n).map(|i| Triplet::new(i, i, 1.0)).collect();
            SparseColMat::try_new_from_triplets(3, 3, &t).unwrap()
        };
        let e = modes_below(&diagonal(3), &diagonal(2), 1.0, &EigenOptions::default()).unwrap_err();
        assert!(matches!(e, Error::PatternMismatch { n: 3, k_entries: 3, m_entries: 2 }), "{e:?}");
    }

    /// The final orthonormalization leaves a low mode's residual alone when a high mode carries
    /// a component along it: exact eigenvectors of K = diag(1, ..., 1e4), M = I, with 1e-10 of
    /// the lowest added to the highest. In ascending order the lowest stays exact (residual
    /// below 1e-15) and the highest is restored (1e-15); orthogonality to 1e-15. A symmetric
    /// correction would give the lowest a residual of about 0.5e-10 x 1e4 = 5e-7.
    #[test]
    fn ascending_orthonormalization_keeps_low_residuals() {
        let n = 6;
        let values: Vec<f64> = (0..n).map(|i| 10f64.powf(0.8 * i as f64)).collect();
        let diagonal = |v: &[f64]| {
            let t: Vec<_> = v.iter().enumerate().map(|(i, &x)| Triplet::new(i, i, x)).collect();
            SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t).unwrap()
        };
        let (k, m) = (diagonal(&values), diagonal(&vec![1.0; n]));
        let mut phi = Mat::<f64>::identity(n, n);
        phi[(0, n - 1)] = 1e-10;
        let mphi = apply(m.as_ref(), &phi);
        orthonormalize_ascending(&mut phi, &mphi);
        let (kphi, mphi) = apply_both(&k, &m, &phi);
        for j in 0..n {
            let r = relative_residual(col(&kphi, j), col(&mphi, j), values[j]);
            assert!(r < 1e-15, "mode {j}: residual {r:e}");
        }
        let (_, orth) = check(&k, &m, &values, &phi);
        assert!(orth < 1e-15, "orthogonality error {orth:e}");
    }

    /// Fixed–fixed spring chain with lumped masses: lambda_k = (2 k/m)(1 - cos(k pi/(n+1)))
    /// (closed form). Every eigenvalue below the bound is found, in several slices.
    #[test]
    fn spring_chain_closed_form() {
        let (n, stiff, mass) = (400, 3.0, 2.0);
        let mut tk = Vec::new();
        let mut tm = Vec::new();
        for i in 0..n {
            tk.push(Triplet::new(i, i, 2.0 * stiff));
            tm.push(Triplet::new(i, i, mass));
            if i + 1 < n {
                tk.push(Triplet::new(i, i + 1, -stiff));
                tk.push(Triplet::new(i + 1, i, -stiff));
                tm.push(Triplet::new(i, i + 1, 0.0));
                tm.push(Triplet::new(i + 1, i, 0.0));
            }
        }
        let k = SparseColMat::try_new_from_triplets(n, n, &tk).unwrap();
        let m = SparseColMat::try_new_from_triplets(n, n, &tm).unwrap();
        let exact: Vec<f64> = (1..=n)
            .map(|j| 2.0 * stiff / mass * (1.0 - (j as f64 * std::f64::consts::PI / (n + 1) as f64).cos()))
            .collect();
        let bound = 0.5 * (exact[119] + exact[120]);
        let modes = modes_below(&k, &m, bound, &EigenOptions { slice_size: 30, ..Default::default() }).unwrap();
        assert_eq!(modes.values.len(), 120);
        assert!(modes.slices >= 4);
        for (got, want) in modes.values.iter().zip(&exact) {
            assert!((got - want).abs() < 1e-10 * want, "{got} vs {want}");
        }
    }
}
