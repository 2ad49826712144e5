//! Sparse LDLᵀ of a symmetric (possibly indefinite) matrix with its inertia, on faer's
//! Cholesky machinery (AMD ordering, simplicial or supernodal as faer chooses, no pivoting). By Sylvester's law of inertia,
//! the number of negative entries of D equals the number of eigenvalues of the pencil
//! (K, M) below sigma when the factored matrix is K - sigma M (M positive definite): the
//! count that proves an eigen solve missed no mode.

use super::error::{Error, Result, Symbolic};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::LdltError;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLdltRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::{Conj, MatMut, Par, Side};

/// The symbolic analysis, reusable for every matrix with the same pattern (every shift).
pub struct LdltSymbolic {
    symbolic: SymbolicCholesky<usize>,
}

pub struct Ldlt<'a> {
    symbolic: &'a SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// Number of negative pivots.
    pub negative: usize,
}

/// The equation (row of the matrix as given) of column `permuted` of the fill-reducing
/// ordering the factor works in: faer reports pivots in the permuted order.
fn original_index(symbolic: &SymbolicCholesky<usize>, permuted: usize) -> usize {
    symbolic.perm().map_or(permuted, |p| p.arrays().0[permuted])
}

/// The equation of a pivot `permuted` reported by faer's Cholesky of `a` with its default
/// symbolic analysis (as [`faer::sparse::SparseColMat::sp_cholesky`] does): the analysis is
/// repeated (it is deterministic) to read its ordering. Only for error reports.
pub fn cholesky_pivot_equation(a: SparseColMatRef<'_, usize, f64>, permuted: usize) -> usize {
    factorize_symbolic_cholesky(a.symbolic(), Side::Lower, Default::default(), Default::default())
        .map_or(permuted, |s| original_index(&s, permuted))
}

impl LdltSymbolic {
    pub fn new(a: SparseColMatRef<'_, usize, f64>) -> Result<Self> {
        Self::with_threshold(a, SupernodalThreshold::AUTO)
    }

    fn with_threshold(a: SparseColMatRef<'_, usize, f64>, threshold: SupernodalThreshold) -> Result<Self> {
        let params = CholeskySymbolicParams { supernodal_flop_ratio_threshold: threshold, ..Default::default() };
        let symbolic = factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .map_err(|source| Error::Symbolic { operation: Symbolic::Ldlt, source })?;
        Ok(LdltSymbolic { symbolic })
    }

    /// Factors `a` (same pattern as the analysed matrix); `Err` on a zero pivot.
    pub fn factor(&self, a: SparseColMatRef<'_, usize, f64>) -> Result<Ldlt<'_>> {
        let mut values = vec![0.0; self.symbolic.len_val()];
        let mut mem = MemBuffer::new(self.symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default()));
        self.symbolic
            .factorize_numeric_ldlt(
                &mut values,
                a,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|LdltError::ZeroPivot { index }| Error::ZeroPivot {
                equation: original_index(&self.symbolic, index),
            })?;
        let negative = match self.symbolic.raw() {
            // Column j of the simplicial factor starts with its diagonal, which holds D_j.
            SymbolicCholeskyRaw::Simplicial(s) => s.col_ptr()[..s.ncols()].iter().filter(|&&p| values[p] < 0.0).count(),
            // Each supernode's block starts with its square diagonal block, whose diagonal holds D.
            SymbolicCholeskyRaw::Supernodal(s) => {
                let f = SupernodalLdltRef::<'_, usize, f64>::new(s, &values);
                (0..s.n_supernodes())
                    .map(|k| {
                        let v = f.supernode(k).val();
                        (0..v.ncols()).filter(|&i| v[(i, i)] < 0.0).count()
                    })
                    .sum()
            }
        };
        Ok(Ldlt { symbolic: &self.symbolic, values, negative })
    }
}

impl Ldlt<'_> {
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        let ldlt = LdltRef::<'_, usize, f64>::new(self.symbolic, &self.values);
        let mut mem = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq));
        ldlt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// An indefinite 2D grid operator (Laplacian minus a shift): the simplicial and the
    /// supernodal factorizations give the inertia of the dense eigenvalues and the same solution.
    #[test]
    fn inertia_and_solution_simplicial_and_supernodal() {
        let (nx, ny, shift) = (30usize, 23usize, 1.3);
        let id = |i: usize, j: usize| i * ny + j;
        let mut t = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                t.push(Triplet::new(id(i, j), id(i, j), 4.0 - shift));
                if i + 1 < nx {
                    t.push(Triplet::new(id(i, j), id(i + 1, j), -1.0));
                    t.push(Triplet::new(id(i + 1, j), id(i, j), -1.0));
                }
                if j + 1 < ny {
                    t.push(Triplet::new(id(i, j), id(i, j + 1), -1.0));
                    t.push(Triplet::new(id(i, j + 1), id(i, j), -1.0));
                }
            }
        }
        let n = nx * ny;
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &t).unwrap();
        let dense = a.to_dense().self_adjoint_eigenvalues(Side::Lower).unwrap();
        let expected = dense.iter().filter(|&&l| l < 0.0).count();
        assert!(expected > 10 && expected < n - 10);
        let b = faer::Mat::<f64>::from_fn(n, 1, |i, _| (i % 7) as f64 - 3.0);
        for threshold in [SupernodalThreshold::FORCE_SIMPLICIAL, SupernodalThreshold::FORCE_SUPERNODAL] {
            let sym = LdltSymbolic::with_threshold(a.as_ref(), threshold).unwrap();
            let f = sym.factor(a.as_ref()).unwrap();
            assert_eq!(f.negative, expected, "{threshold:?}");
            let mut x = b.clone();
            f.solve_in_place(x.as_mut());
            let r = &a * &x - &b;
            assert!(r.norm_l2() < 1e-9 * b.norm_l2(), "{threshold:?}: residual {}", r.norm_l2());
        }
    }
}
