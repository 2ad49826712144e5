//! Steady-state harmonic response (K + i omega C - omega^2 M) u = F (thesis eq. 3.3) by sparse
//! LU of the complex dynamic stiffness, with the symbolic analysis done once for all frequencies.

use crate::assembly::System;
use crate::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{Mat, c64};
use rayon::prelude::*;

pub struct HarmonicSolver<'a> {
    system: &'a System,
    symbolic: SymbolicLu<usize>,
}

impl<'a> HarmonicSolver<'a> {
    pub fn new(system: &'a System) -> Result<Self> {
        let symbolic = SymbolicLu::try_new(system.stiffness.symbolic()).map_err(|e| Error::Assembly(format!("{e:?}")))?;
        Ok(HarmonicSolver { system, symbolic })
    }

    /// Values of the dynamic stiffness K - omega^2 M + i omega C on the shared pattern.
    fn dynamic_stiffness(&self, omega: f64) -> Vec<c64> {
        let s = self.system;
        let (k, c, m) = (s.stiffness.val(), s.damping.val(), s.mass.val());
        (0..k.len()).map(|i| c64::new(k[i] - omega * omega * m[i], omega * c[i])).collect()
    }

    /// u(f) for every column of `rhs` at frequency `f` [Hz].
    pub fn solve(&self, frequency: f64, rhs: &Mat<c64>) -> Result<Mat<c64>> {
        let values = self.dynamic_stiffness(2.0 * std::f64::consts::PI * frequency);
        let a = SparseColMatRef::new(self.system.stiffness.symbolic(), &values);
        let lu = Lu::try_new_with_symbolic(self.symbolic.clone(), a)
            .map_err(|e| Error::HarmonicSolve { frequency_hz: frequency, reason: format!("{e:?}") })?;
        let u = lu.solve(rhs);
        let finite = (0..u.ncols()).all(|j| (0..u.nrows()).all(|i| u[(i, j)].re.is_finite() && u[(i, j)].im.is_finite()));
        if !finite {
            return Err(Error::HarmonicSolve { frequency_hz: frequency, reason: "non-finite response (singular at this frequency?)".into() });
        }
        Ok(u)
    }

    /// Responses `observe(u)` over many frequencies, computed in parallel, in frequency order.
    pub fn sweep<T: Send>(
        &self,
        frequencies: &[f64],
        rhs: &Mat<c64>,
        observe: impl Fn(&Mat<c64>) -> T + Sync,
    ) -> Result<Vec<T>> {
        frequencies.par_iter().map(|&f| self.solve(f, rhs).map(|u| observe(&u))).collect()
    }
}
