//! Steady-state harmonic response (K + i omega C - omega^2 M) u = F (thesis eq. 3.3), one
//! factorization per frequency for all right-hand sides. A thin banded system (the 2D track)
//! goes to the banded LU of [`super::banded`]; any other to faer's sparse LU, whose symbolic
//! analysis is done once for all frequencies. A sweep over a thin symmetric band factors eight
//! frequencies at a time by the twisted band LDLᵀ of [`super::band_ldlt`] on the rows it is
//! asked for (the equations read and the loaded ones), and solves any frequency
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

    /// Number of equations.
    pub fn n(&self) -> usize {
        self.system.n()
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
    /// `observe` reads the solution through [`Solution::get`], at the equations `reads` only.
    pub fn sweep<T: Send>(
        &self,
        frequencies: &[f64],
        rhs: &Mat<c64>,
        reads: &[usize],
        observe: impl Fn(&Solution<'_>) -> T + Sync,
    ) -> Result<Vec<T>> {
        let Some(band) = &self.ldlt else {
            return frequencies
                .par_iter()
                .map_init(|| self.workspace(), |ws, &f| self.solve(ws, f, rhs).map(|u| observe(&Solution::Full(&u))))
                .collect();
        };
        let (n, columns) = (rhs.nrows(), rhs.ncols());
        let (first, last) = window(n, band.half_bandwidth(), rhs, reads);
        let columns_of_rhs: Vec<(Vec<f64>, Vec<f64>)> = (0..columns)
            .map(|j| {
                ((first..=last).map(|i| rhs[(i, j)].re).collect(), (first..=last).map(|i| rhs[(i, j)].im).collect())
            })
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
                    let accepted = band.solve_window(batch, &omega, (first, last), &columns_of_rhs);
                    let mut out = Vec::with_capacity(chunk.len());
                    for (lane, &f) in chunk.iter().enumerate() {
                        let finite = batch.x.iter().all(|z| z.re[lane].is_finite() && z.im[lane].is_finite());
                        if accepted[lane] && finite {
                            out.push(observe(&Solution::Lane { x: &batch.x, columns, lane, rows: first..last + 1 }));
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

/// The rows a sweep solves for: every equation read and every non-zero row of the
/// right-hand sides, widened symmetrically to the b + 1 rows that the twisted factorization
/// needs (or to the whole matrix).
fn window(n: usize, b: usize, rhs: &Mat<c64>, reads: &[usize]) -> (usize, usize) {
    let loaded = (0..n).filter(|&i| (0..rhs.ncols()).any(|j| rhs[(i, j)] != c64::new(0.0, 0.0)));
    let rows = || reads.iter().copied().chain(loaded.clone());
    let (mut first, mut last) = match (rows().min(), rows().max()) {
        (Some(a), Some(z)) => (a, z),
        _ => (0, 0),
    };
    while last + 1 - first < (b + 1).min(n) {
        first = first.saturating_sub(1);
        if last + 1 - first < (b + 1).min(n) && last + 1 < n {
            last += 1;
        }
    }
    (first, last)
}

/// The solution u of one frequency of a sweep, for every right-hand side.
pub enum Solution<'a> {
    Full(&'a Mat<c64>),
    /// One lane of the batched LDLᵀ solutions on the window `rows`: equation i, column j at
    /// `x[(i - rows.start) * columns + j]`.
    Lane {
        x: &'a [Z],
        columns: usize,
        lane: usize,
        rows: std::ops::Range<usize>,
    },
}

impl Solution<'_> {
    /// u[equation] of right-hand side `column`.
    pub fn get(&self, equation: usize, column: usize) -> c64 {
        match self {
            Solution::Full(u) => u[(equation, column)],
            Solution::Lane { x, columns, lane, rows } => {
                assert!(rows.contains(&equation), "equation {equation} read outside the sweep's rows {rows:?}");
                let z = &x[(equation - rows.start) * columns + column];
                c64::new(z.re[*lane], z.im[*lane])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::window;
    use faer::{Mat, c64};

    /// The sweep's rows hold every equation read and every loaded row, and at least b + 1 rows
    /// (the whole matrix when it is smaller), inside the matrix.
    #[test]
    fn the_window_holds_the_rows_read_and_loaded() {
        let loads = |n: usize, rows: &[usize]| {
            let mut f = Mat::<c64>::zeros(n, 1);
            rows.iter().for_each(|&i| f[(i, 0)] = c64::new(1.0, 0.0));
            f
        };
        assert_eq!(window(40, 5, &loads(40, &[12]), &[10, 11]), (8, 13));
        assert_eq!(window(40, 2, &loads(40, &[30]), &[10]), (10, 30));
        assert_eq!(window(40, 5, &loads(40, &[0]), &[1]), (0, 5));
        assert_eq!(window(40, 5, &loads(40, &[39]), &[]), (34, 39));
        assert_eq!(window(3, 5, &loads(3, &[1]), &[1]), (0, 2));
    }
}
