//! Failures of the linear-algebra layer. They speak of equations, shifts, pivots and
//! eigenvalues, never of what the matrices model; each carries the numbers that explain it.

use faer::c64;
use faer::linalg::solvers::{EvdError, LltError as DenseLltError};
use faer::sparse::FaerError;
use faer::sparse::linalg::{LltError, LuError};

/// A symbolic (structure-only) step on a sparse matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symbolic {
    /// The fill-reducing ordering and elimination tree of an LDLᵀ factorization.
    Ldlt,
    /// The symbolic analysis of a sparse LU factorization.
    Lu,
    /// A copy of a sparsity pattern.
    CopyPattern,
    /// The extraction of a principal submatrix.
    Submatrix,
}

impl std::fmt::Display for Symbolic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Symbolic::Ldlt => "symbolic LDLt",
            Symbolic::Lu => "symbolic LU",
            Symbolic::CopyPattern => "copy of the sparsity pattern",
            Symbolic::Submatrix => "extraction of a principal submatrix",
        })
    }
}

/// A dense symmetric or general eigenproblem solved by faer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DenseProblem {
    /// The reduced generalized problem K phi = lambda M phi ([`super::eigen::dense_generalized`]).
    Generalized,
    /// The first-order (state-space) form of the complex modes ([`super::modal::complex_modes`]).
    StateSpace,
    /// A Gram or projected stiffness matrix of the Ritz extension ([`super::modal::ritz_extension`]).
    Augmentation,
}

impl std::fmt::Display for DenseProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DenseProblem::Generalized => "dense eigen solver",
            DenseProblem::StateSpace => "state-space eigenproblem",
            DenseProblem::Augmentation => "augmentation",
        })
    }
}

/// Why the solve at one frequency of a harmonic sweep failed.
#[derive(Debug, Clone, Copy)]
pub enum HarmonicCause {
    /// The banded LU met a zero pivot.
    SingularBand { column: usize },
    /// faer's sparse LU failed.
    Lu(LuError),
    /// The solution holds a NaN or an infinity.
    NonFinite,
}

impl std::fmt::Display for HarmonicCause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HarmonicCause::SingularBand { column } => {
                write!(f, "singular dynamic stiffness (zero pivot in column {column})")
            }
            HarmonicCause::Lu(e) => write!(f, "sparse LU: {e:?}"),
            HarmonicCause::NonFinite => f.write_str("non-finite response (singular at this frequency?)"),
        }
    }
}

/// A slice [lower, upper) of the spectrum as shift-invert Lanczos left it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    /// Eigenvalues in the slice by the Sturm counts.
    pub wanted: usize,
    pub lower: f64,
    pub upper: f64,
    pub shift: f64,
    /// Lanczos steps taken.
    pub steps: usize,
}

impl std::fmt::Display for Slice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{:.4e}, {:.4e}) after {} steps (shift {:e})", self.lower, self.upper, self.steps, self.shift)
    }
}

/// `a + b i` with both parts in exponent notation.
struct Complex(c64);

impl std::fmt::Display for Complex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:e} {} {:e} i", self.0.re, if self.0.im < 0.0 { '-' } else { '+' }, self.0.im.abs())
    }
}

#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    #[error("{operation} failed: {source:?}")]
    Symbolic { operation: Symbolic, source: FaerError },

    #[error(
        "the stiffness matrix is not positive definite (pivot of equation {equation}): is the structure supported against every rigid-body motion?"
    )]
    NotPositiveDefinite { equation: usize },

    /// A sparse Cholesky failure other than a non-positive pivot (memory, index overflow).
    #[error("Cholesky factorization failed: {source:?}")]
    Cholesky { source: LltError },

    #[error("zero pivot in the LDLt factorization (equation {equation}): the shift hits an eigenvalue")]
    ZeroPivot { equation: usize },

    #[error(
        "every shift tried near {shift:e} ({tries} of them) gives a zero pivot at equation {equation}: the pencil K - sigma M is singular there (a DOF with neither stiffness nor mass?)"
    )]
    SingularPencil { equation: usize, shift: f64, tries: usize },

    /// The dense mass matrix of a reduced generalized eigenproblem has no Cholesky factor.
    #[error("mass matrix (order {order}) is not positive definite: {source:?}")]
    MassNotPositiveDefinite { order: usize, source: DenseLltError },

    #[error("{problem} (order {order}): {error:?}")]
    DenseEigen { problem: DenseProblem, order: usize, error: EvdError },

    #[error("K and M must share one sparsity pattern (K: {k_entries} entries, M: {m_entries} entries, both {n} x {n})")]
    PatternMismatch { n: usize, k_entries: usize, m_entries: usize },

    /// The Sturm count below a shift just under zero is not zero.
    #[error("{count} negative eigenvalue(s) (Sturm count below the shift {shift:e}): K is not positive semi-definite")]
    NegativeEigenvalues { count: usize, shift: f64 },

    #[error("{converged} Ritz values in {slice} but the Sturm count says {}", slice.wanted)]
    TooManyRitzValues { converged: usize, slice: Slice },

    /// `residual`: the largest relative residual bound of the Ritz values not converged.
    #[error(
        "shift-invert Lanczos found {converged} of {} eigenvalues in {slice}, largest Ritz residual bound {residual:.1e}",
        slice.wanted
    )]
    LanczosNotConverged { converged: usize, residual: f64, slice: Slice },

    #[error(
        "Lanczos broke down before the slice converged: an invariant subspace, {} eigenvalues wanted in {slice}",
        slice.wanted
    )]
    LanczosBreakdown { slice: Slice },

    #[error(
        "modes fail their checks: residual {max_residual:.1e} (limit {residual_tol:.0e}), M-orthonormality {max_orthogonality_error:.1e} (limit {orthogonality_tol:.0e})"
    )]
    ModesFailChecks { max_residual: f64, residual_tol: f64, max_orthogonality_error: f64, orthogonality_tol: f64 },

    #[error("complex modes need positive eigenvalues, got {value:e} (eigenvalue {index} of {count})")]
    NonPositiveEigenvalue { index: usize, count: usize, value: f64 },

    #[error(
        "complex mode {index} (lambda = {}) has zero Foss normalisation a = {} (defective system)",
        Complex(*eigenvalue),
        Complex(*normalisation)
    )]
    DefectiveMode { index: usize, eigenvalue: c64, normalisation: c64 },

    #[error("linear solve failed at {frequency_hz} Hz: {cause}")]
    HarmonicSolve { frequency_hz: f64, cause: HarmonicCause },

    #[error("invalid parameter `hht_alpha` = {alpha}: HHT-α needs -1/3 <= α <= 0")]
    InvalidHhtAlpha { alpha: f64 },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
