//! Typed errors of the library. Every variant carries the values that explain it.

use std::path::PathBuf;

/// A location in a study file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Span {
    pub line: u64,
    pub column: u64,
}

/// One problem found while reading a study file.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecIssue {
    pub span: Span,
    /// Full parameter path, e.g. `base.pads.stiffness`.
    pub path: String,
    pub message: String,
}

impl std::fmt::Display for SpecIssue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}, column {}: `{}`: {}", self.span.line, self.span.column, self.path, self.message)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{}: cannot read: {source}", file.display())]
    Read { file: PathBuf, source: std::io::Error },

    #[error("{}:{message}", file.display())]
    Yaml { file: PathBuf, message: String },

    #[error("{}: {} problem(s):\n{}", file.display(), issues.len(), issues.iter().map(|i| format!("  {}:{i}", file.display())).collect::<Vec<_>>().join("\n"))]
    Spec { file: PathBuf, issues: Vec<SpecIssue> },

    #[error("invalid parameter `{path}` = {value}: {reason}")]
    InvalidParameter { path: String, value: String, reason: String },

    #[error(
        "the model would have {equations} equations, more than the limit of {limit}: reduce geometry.bays or mesh.elements_per_bay"
    )]
    TooLarge { equations: usize, limit: usize },

    #[error("matrix assembly failed: {0}")]
    Assembly(String),

    #[error("the stiffness matrix is not positive definite (pivot of equation {equation}); is the track supported?")]
    NotPositiveDefinite { equation: usize },

    #[error("zero pivot in the LDLt factorization (equation {equation}): the shift hits an eigenvalue")]
    ZeroPivot { equation: usize },

    #[error(
        "every shift tried near {shift:e} ({tries} of them) gives a zero pivot at equation {equation}: the pencil K - sigma M is singular there (a DOF with neither stiffness nor mass?)"
    )]
    SingularPencil { equation: usize, shift: f64, tries: usize },

    #[error("{source} (equation {equation} is node {node}, {dof:?})")]
    AtDof { equation: usize, node: usize, dof: crate::mesh::Dof, source: Box<Error> },

    #[error("the contact run diverged: {reason}")]
    Diverged { reason: String, t_s: f64 },

    #[error("eigen solver: {0}")]
    Eigen(String),

    #[error("linear solve failed at {frequency_hz} Hz: {reason}")]
    HarmonicSolve { frequency_hz: f64, reason: String },

    #[error(
        "time-step control: the contact force still changes by {estimate_n:.1} N RMS (tolerance {tolerance_n:.1} N) between dt = {dt_s:e} s and dt / 2 after {halvings} halvings; lower analyses.contact.dt or raise step_tolerance"
    )]
    StepControl { estimate_n: f64, tolerance_n: f64, dt_s: f64, halvings: usize },

    #[error("non-finite result in {what}")]
    NonFinite { what: String },

    /// A file or folder could not be read or written; `action` says what was being done
    /// (e.g. `create results folder`, `write`, `read`).
    #[error("cannot {action} {}: {source}", path.display())]
    Io { action: &'static str, path: PathBuf, source: std::io::Error },

    /// A table could not be encoded or decoded (`action`: `write` or `read`).
    #[error("cannot {action} table {}: {reason}", path.display())]
    Table { action: &'static str, path: PathBuf, reason: String },

    /// Another process holds the lock of a results folder.
    #[error("results folder {} is in use by {holder}; {advice}", dir.display())]
    Locked { dir: PathBuf, holder: String, advice: &'static str },

    /// The results folder holds the tables of another study.
    #[error(
        "results folder {} holds the tables of study `{found}` (its manifest.json), not of `{study}`: choose another --out, or pass --overwrite to replace them",
        dir.display()
    )]
    ForeignStudy { dir: PathBuf, found: String, study: String },

    #[error("cannot start the worker threads: {0}")]
    ThreadPool(String),
}

/// What kind of failure an error is, for the caller's exit status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The study file (or a file it names) cannot be read, or is invalid.
    Input,
    /// A computation failed (recorded per case; a whole command does not fail for it).
    Computation,
    /// A file or folder of the results (tables, cache) cannot be read or written, or another
    /// failure of the system.
    Storage,
    /// The results folder is locked by another process, or belongs to another study.
    Conflict,
}

impl Error {
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Read { .. } | Error::Yaml { .. } | Error::Spec { .. } | Error::InvalidParameter { .. } => {
                ErrorKind::Input
            }
            Error::TooLarge { .. }
            | Error::Assembly(_)
            | Error::NotPositiveDefinite { .. }
            | Error::ZeroPivot { .. }
            | Error::Eigen(_)
            | Error::HarmonicSolve { .. }
            | Error::StepControl { .. }
            | Error::NonFinite { .. }
            | Error::SingularPencil { .. }
            | Error::AtDof { .. }
            | Error::Diverged { .. } => ErrorKind::Computation,
            Error::Io { .. } | Error::Table { .. } | Error::ThreadPool(_) => ErrorKind::Storage,
            Error::Locked { .. } | Error::ForeignStudy { .. } => ErrorKind::Conflict,
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
