//! Sparse LDLᵀ of a symmetric (possibly indefinite) matrix with its inertia, on faer's
//! simplicial Cholesky machinery (AMD ordering, no pivoting). By Sylvester's law of inertia,
//! the number of negative entries of D equals the number of eigenvalues of the pencil
//! (K, M) below sigma when the factored matrix is K - sigma M (M positive definite): the
//! count that proves an eigen solve missed no mode.

use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::LdltError;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::SupernodalThreshold;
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

impl LdltSymbolic {
    pub fn new(a: SparseColMatRef<'_, usize, f64>) -> Result<Self> {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, params)
            .map_err(|e| Error::Assembly(format!("symbolic LDLt: {e:?}")))?;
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
            .map_err(|LdltError::ZeroPivot { index }| Error::ZeroPivot { equation: index })?;
        let SymbolicCholeskyRaw::Simplicial(s) = self.symbolic.raw() else {
            unreachable!("simplicial factorization was forced")
        };
        // Column j of the simplicial factor starts with its diagonal, which holds D_j.
        let negative = s.col_ptr()[..s.ncols()].iter().filter(|&&p| values[p] < 0.0).count();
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
