//! Steady-state harmonic response (K + i omega C - omega^2 M) u = F (thesis eq. 3.3), one
//! factorization per frequency for all right-hand sides. A thin banded system (the 2D track)
//! goes to the banded LU of [`super::banded`]; any other to faer's sparse LU, whose symbolic
//! analysis is done once for all frequencies. A sweep over a thin symmetric band factors eight
//! frequencies at a time by the band LDLᵀ of [`super::band_ldlt`], and solves any frequency
//! whose LDLᵀ it does not accept by the pivoted LU.

use super::band_ldlt::{LANES, SymmetricBand, Z};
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
    /// The band of K, M and C for the batched LDLᵀ of [`Self::sweep`] (banded and symmetric).
    ldlt: Option<SymmetricBand>,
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
        let ldlt = match (&factorization, method) {
            (Factorization::Banded { kl, ku }, Method::Auto) if kl == ku => {
                SymmetricBand::new(system.stiffness.as_ref(), system.mass.as_ref(), system.damping.as_ref(), *kl)
            }
            _ => None,
        };
        Ok(HarmonicSolver { system, factorization, ldlt })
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

    /// Responses `observe(u)` over many frequencies, computed in parallel, in frequency order;
    /// `observe` reads the solution through [`Solution::get`].
    pub fn sweep<T: Send>(
        &self,
        frequencies: &[f64],
        rhs: &Mat<c64>,
        observe: impl Fn(&Solution<'_>) -> T + Sync,
    ) -> Result<Vec<T>> {
        let Some(band) = &self.ldlt else {
            return frequencies
                .par_iter()
                .map_init(|| self.workspace(), |ws, &f| self.solve(ws, f, rhs).map(|u| observe(&Solution::Full(&u))))
                .collect();
        };
        let (n, columns) = (rhs.nrows(), rhs.ncols());
        let columns_of_rhs: Vec<(Vec<f64>, Vec<f64>)> = (0..columns)
            .map(|j| ((0..n).map(|i| rhs[(i, j)].re).collect(), (0..n).map(|i| rhs[(i, j)].im).collect()))
            .collect();
        // rayon calls the init once per split task, not per thread: the pivoted LU's storage
        // is made only when a frequency falls back to it.
        let chunks: Vec<Vec<T>> = frequencies
            .par_chunks(LANES)
            .map_init(
                || (None, band.batch()),
                |(ws, batch), chunk| -> Result<Vec<T>> {
                    // The last chunk repeats its last frequency in the unused lanes.
                    let omega: [f64; LANES] =
                        std::array::from_fn(|l| 2.0 * std::f64::consts::PI * chunk[l.min(chunk.len() - 1)]);
                    let accepted = band.factor(batch, &omega);
                    band.solve(batch, &columns_of_rhs);
                    let mut out = Vec::with_capacity(chunk.len());
                    for (lane, &f) in chunk.iter().enumerate() {
                        let finite = batch.x.iter().all(|z| z.re[lane].is_finite() && z.im[lane].is_finite());
                        if accepted[lane] && finite {
                            out.push(observe(&Solution::Lane { x: &batch.x, columns, lane }));
                        } else {
                            let ws = ws.get_or_insert_with(|| self.workspace());
                            out.push(observe(&Solution::Full(&self.solve(ws, f, rhs)?)));
                        }
                    }
                    Ok(out)
                },
            )
            .collect::<Result<_>>()?;
        Ok(chunks.into_iter().flatten().collect())
    }
}

/// The solution u of one frequency of a sweep, for every right-hand side.
pub enum Solution<'a> {
    Full(&'a Mat<c64>),
    /// One lane of the batched LDLᵀ solutions: row i, column j at `x[i * columns + j]`.
    Lane {
        x: &'a [Z],
        columns: usize,
        lane: usize,
    },
}

impl Solution<'_> {
    /// u[equation] of right-hand side `column`.
    pub fn get(&self, equation: usize, column: usize) -> c64 {
        match self {
            Solution::Full(u) => u[(equation, column)],
            Solution::Lane { x, columns, lane } => {
                let z = &x[equation * columns + column];
                c64::new(z.re[*lane], z.im[*lane])
            }
        }
    }
}
