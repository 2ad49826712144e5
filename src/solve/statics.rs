//! Static solution K u = f by sparse Cholesky (K symmetric positive definite after the
//! prescribed DOFs are removed), one factorization for many right-hand sides.

use super::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::solvers::Llt;
use faer::{Mat, Side};

pub struct StaticSolver {
    llt: Llt<usize, f64>,
}

impl StaticSolver {
    pub fn new(stiffness: &SparseColMat<usize, f64>) -> Result<Self> {
        let llt = stiffness.sp_cholesky(Side::Lower).map_err(|e| match e {
            faer::sparse::linalg::LltError::Numeric(faer::linalg::solvers::LltError::NonPositivePivot { index }) => {
                Error::NotPositiveDefinite { equation: super::ldlt::cholesky_pivot_equation(stiffness.as_ref(), index) }
            }
            other => Error::Cholesky { source: other },
        })?;
        Ok(StaticSolver { llt })
    }

    /// Solves for every column of `rhs` at once.
    pub fn solve(&self, rhs: &Mat<f64>) -> Mat<f64> {
        self.llt.solve(rhs)
    }
}
