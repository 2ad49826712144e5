//! The library's top-level error: each layer's own error ([`crate::solve::Error`],
//! [`crate::assembly::Error`], [`crate::analysis::Error`], [`crate::dynamics::Error`],
//! [`crate::study::Error`], [`crate::output::Error`]) wrapped as it is, and the failures of
//! running cases ([`crate::exec`]). [`Error::kind`] sorts them for the caller's exit status.

use crate::{analysis, assembly, dynamics, output, solve, study};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Study(#[from] study::Error),

    #[error(transparent)]
    Assembly(#[from] assembly::Error),

    #[error(transparent)]
    Solve(#[from] solve::Error),

    #[error(transparent)]
    Analysis(#[from] analysis::Error),

    #[error(transparent)]
    Dynamics(#[from] dynamics::Error),

    #[error(transparent)]
    Output(#[from] output::Error),

    #[error(transparent)]
    Sensitivity(#[from] crate::sensitivity::Error),

    #[error("calibration: {0}")]
    Calibration(#[from] crate::calibration::Error),

    /// The modal basis of a case's track could not be computed (it is shared by every case on
    /// the same track, so each of them reports it).
    #[error("eigen solver: {0}")]
    ModalBasis(analysis::Error),

    #[error("cannot start the worker threads: {0}")]
    ThreadPool(#[source] rayon::ThreadPoolBuildError),

    /// A case named on the command line is not in the study.
    #[error(
        "study `{study}` has no case `{given}`: give a case index 0 to {} or a case id, as `study plan` lists them",
        cases.saturating_sub(1)
    )]
    UnknownCase { study: String, given: String, cases: usize },

    /// A case panicked (a bug); `message` is the panic's payload.
    #[error("internal error (panic): {message}")]
    Panic { message: String },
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

impl ErrorKind {
    /// The name a failed case's `error_kind` holds.
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Input => "input",
            ErrorKind::Computation => "computation",
            ErrorKind::Storage => "storage",
            ErrorKind::Conflict => "conflict",
        }
    }

    /// The kind of a name written by [`Self::name`]; `None` for any other text.
    pub fn from_name(name: &str) -> Option<ErrorKind> {
        [ErrorKind::Input, ErrorKind::Computation, ErrorKind::Storage, ErrorKind::Conflict]
            .into_iter()
            .find(|k| k.name() == name)
    }
}

fn solve_kind(e: &solve::Error) -> ErrorKind {
    match e {
        solve::Error::InvalidHhtAlpha { .. } => ErrorKind::Input,
        _ => ErrorKind::Computation,
    }
}

fn analysis_kind(e: &analysis::Error) -> ErrorKind {
    match e {
        analysis::Error::OutsideTrack { .. } | analysis::Error::NotAvailable { .. } => ErrorKind::Input,
        analysis::Error::Solve(e) => solve_kind(e),
        analysis::Error::TooLarge { .. }
        | analysis::Error::AtDof { .. }
        | analysis::Error::NonFiniteStiffness { .. }
        | analysis::Error::Assembly(_) => ErrorKind::Computation,
    }
}

impl Error {
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Study(_) | Error::UnknownCase { .. } => ErrorKind::Input,
            Error::Calibration(crate::calibration::Error::AllStartsFailed { .. }) => ErrorKind::Computation,
            Error::Calibration(_) => ErrorKind::Input,
            Error::Solve(e) => solve_kind(e),
            Error::Analysis(e) => analysis_kind(e),
            Error::Dynamics(dynamics::Error::Analysis(e)) => analysis_kind(e),
            Error::Dynamics(dynamics::Error::Solve(e)) => solve_kind(e),
            Error::Assembly(_)
            | Error::Dynamics(_)
            | Error::ModalBasis(_)
            | Error::Sensitivity(_)
            | Error::Panic { .. } => ErrorKind::Computation,
            Error::Output(output::Error::Io { .. } | output::Error::Table { .. } | output::Error::Figure { .. })
            | Error::ThreadPool(_) => ErrorKind::Storage,
            Error::Output(
                output::Error::Locked { .. } | output::Error::ForeignStudy { .. } | output::Error::UnknownOwner { .. },
            ) => ErrorKind::Conflict,
            Error::Output(output::Error::NotResults { .. } | output::Error::WouldLoseResults { .. }) => {
                ErrorKind::Storage
            }
            Error::Output(output::Error::Environment { .. }) => ErrorKind::Input,
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    /// Each layer's failure keeps its kind when it is wrapped, also inside another layer's.
    #[test]
    fn kinds_follow_the_wrapped_error() {
        let alpha = || solve::Error::InvalidHhtAlpha { alpha: 0.5 };
        let outside = || analysis::Error::OutsideTrack { line: "rail", x_m: 50.0, length_m: 40.0 };
        let pivot = solve::Error::ZeroPivot { equation: 3 };
        assert_eq!(Error::from(alpha()).kind(), ErrorKind::Input);
        assert_eq!(Error::from(analysis::Error::from(alpha())).kind(), ErrorKind::Input);
        assert_eq!(Error::from(dynamics::Error::from(alpha())).kind(), ErrorKind::Input);
        assert_eq!(Error::from(dynamics::Error::from(outside())).kind(), ErrorKind::Input);
        assert_eq!(Error::from(pivot.clone()).kind(), ErrorKind::Computation);
        assert_eq!(Error::ModalBasis(analysis::Error::from(pivot)).kind(), ErrorKind::Computation);
        let diverged = dynamics::Error::Diverged {
            t_s: 1.5,
            created_j: 2.0,
            tolerance_j: 1.0,
            static_j: 50.0,
            throughput_j: 10.0,
            max_force_n: 250e3,
        };
        let text = diverged.to_string();
        assert!(text.starts_with("the contact run diverged: the integration created 2.000e0 J"), "{text}");
        assert!(text.contains("t = 1.5000 s") && text.contains("250.0 kN"), "{text}");
        assert_eq!(Error::from(diverged).kind(), ErrorKind::Computation);
        let locked = output::Error::Locked { dir: "r".into(), holder: "pid 1".into(), advice: "wait" };
        assert_eq!(Error::from(locked).kind(), ErrorKind::Conflict);
    }
}
