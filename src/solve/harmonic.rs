//! Steady-state harmonic response (K + i omega C - omega^2 M) u = F (thesis eq. 3.3), one
//! factorization per frequency for all right-hand sides. A thin banded system (the 2D track)
//! goes to the banded LU of [`super::banded`]; any other to faer's sparse LU, whose symbolic
//! analysis is done once for all frequencies.

use super::banded::{BandLu, bandwidths};
use super::error::{Error, HarmonicCause, Result, Symbolic};
use crate::assembly::System;
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMatRef;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{Mat, c64};
use rayon::prelude::*;

/// Which factorization to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Banded when the bandwidth is small, sparse LU otherwise.
    Auto,
    Banded,
    SparseLu,
}

/// Largest kl + ku for which [`Method::Auto`] picks the banded solver.
const MAX_AUTO_BANDWIDTH: usize = 64;

enum Factorization {
    Banded { kl: usize, ku: usize },
    Sparse(SymbolicLu<usize>),
}

pub struct HarmonicSolver<'a> {
    system: &'a System,
    factorization: Factorization,
}

/// Per-thread storage reused from one frequency to the next.
pub struct Workspace {
    band: Option<BandLu>,
    values: Vec<c64>,
}

impl<'a> HarmonicSolver<'a> {
    pub fn new(system: &'a System) -> Result<Self> {
        Self::with_method(system, Method::Auto)
    }

    pub fn with_method(system: &'a System, method: Method) -> Result<Self> {
        let (kl, ku) = bandwidths(system.stiffness.symbolic());
        let banded = match method {
            Method::Auto => kl + ku <= MAX_AUTO_BANDWIDTH,
            Method::Banded => true,
            Method::SparseLu => false,
        };
        let factorization = if banded {
            Factorization::Banded { kl, ku }
        } else {
            Factorization::Sparse(
                SymbolicLu::try_new(system.stiffness.symbolic())
                    .map_err(|source| Error::Symbolic { operation: Symbolic::Lu, source })?,
            )
        };
        Ok(HarmonicSolver { system, factorization })
    }

    pub fn workspace(&self) -> Workspace {
        let n = self.system.n();
        let band = match self.factorization {
            Factorization::Banded { kl, ku } => Some(BandLu::new(n, kl, ku)),
            Factorization::Sparse(_) => None,
        };
        Workspace { band, values: Vec::new() }
    }

    /// u(f) for every column of `rhs` at frequency `f` [Hz].
    pub fn solve(&self, ws: &mut Workspace, frequency: f64, rhs: &Mat<c64>) -> Result<Mat<c64>> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let s = self.system;
        let (k, c, m) = (s.stiffness.val(), s.damping.val(), s.mass.val());
        ws.values.clear();
        ws.values.extend((0..k.len()).map(|i| c64::new(k[i] - omega * omega * m[i], omega * c[i])));
        let a = SparseColMatRef::new(s.stiffness.symbolic(), &ws.values);
        let fail = |cause: HarmonicCause| Error::HarmonicSolve { frequency_hz: frequency, cause };
        let u = match (&self.factorization, ws.band.as_mut()) {
            (Factorization::Banded { .. }, Some(lu)) => {
                lu.factor(a).map_err(|e| fail(HarmonicCause::SingularBand { column: e.column }))?;
                let mut u = rhs.clone();
                for j in 0..u.ncols() {
                    let col = u.col_mut(j).try_as_col_major_mut().expect("owned columns are contiguous").as_slice_mut();
                    lu.solve_in_place(col);
                }
                u
            }
            (Factorization::Sparse(symbolic), _) => {
                Lu::try_new_with_symbolic(symbolic.clone(), a).map_err(|e| fail(HarmonicCause::Lu(e)))?.solve(rhs)
            }
            (Factorization::Banded { .. }, None) => unreachable!("workspace made by this solver"),
        };
        let finite =
            (0..u.ncols()).all(|j| (0..u.nrows()).all(|i| u[(i, j)].re.is_finite() && u[(i, j)].im.is_finite()));
        if !finite {
            return Err(fail(HarmonicCause::NonFinite));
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
        frequencies
            .par_iter()
            .map_init(|| self.workspace(), |ws, &f| self.solve(ws, f, rhs).map(|u| observe(&u)))
            .collect()
    }
}
