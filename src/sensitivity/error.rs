//! Errors of the sensitivity layer.

/// The indices could not be computed (a polars join, sort or group-by failed).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot compute the sensitivity indices: {0}")]
    Compute(#[from] polars::prelude::PolarsError),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
