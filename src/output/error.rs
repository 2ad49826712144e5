//! Failures of the file layer: I/O on a path, a table that cannot be encoded or decoded, and
//! a results folder that is locked or belongs to another study.

use std::path::PathBuf;

/// Why a table could not be encoded or decoded: the library's error.
#[derive(Debug, thiserror::Error)]
pub enum TableCause {
    #[error(transparent)]
    Arrow(#[from] arrow::error::ArrowError),
    #[error(transparent)]
    Parquet(#[from] parquet::errors::ParquetError),
    #[error(transparent)]
    Polars(#[from] polars::prelude::PolarsError),
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A file that does not follow its format (a Matrix Market file we did not write).
    #[error("{message}")]
    Format { message: String },
    /// A column of a type the tables do not use (only Float64, Int64 and Utf8).
    #[error("column `{name}` has unsupported type {data_type}")]
    UnsupportedColumn { name: String, data_type: arrow::datatypes::DataType },
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file or folder could not be read or written; `action` says what was being done
    /// (e.g. `create results folder`, `write`, `read`).
    #[error("cannot {action} {}: {source}", path.display())]
    Io { action: &'static str, path: PathBuf, source: std::io::Error },

    /// A table could not be encoded or decoded (`action`: `write` or `read`).
    #[error("cannot {action} table {}: {cause}", path.display())]
    Table { action: &'static str, path: PathBuf, cause: TableCause },

    /// Another process holds the lock of a results folder.
    #[error("results folder {} is in use by {holder}; {advice}", dir.display())]
    Locked { dir: PathBuf, holder: String, advice: &'static str },

    /// A figure could not be drawn (the plotting library's message).
    #[error("cannot draw figure `{name}`: {message}")]
    Figure { name: String, message: String },

    /// The results folder holds the tables of another study.
    #[error(
        "results folder {} holds the tables of study `{found}`, not of `{study}`: choose another --out, or pass --overwrite to replace them",
        dir.display()
    )]
    ForeignStudy { dir: PathBuf, found: String, study: String },

    /// The results folder holds tables whose study cannot be told (a `cases.parquet` that is
    /// not the tool's, or that cannot be read, and no readable manifest).
    #[error(
        "results folder {} holds tables of unknown origin ({why}): choose another --out, or pass --overwrite to replace them",
        dir.display()
    )]
    UnknownOwner { dir: PathBuf, why: String },

    /// A folder a reading command was pointed at is not a complete results folder of the tool:
    /// no folder, another tool's tables, a write that did not finish, or tables and manifest
    /// of different runs.
    #[error("{} is not a complete results folder: {why}", dir.display())]
    NotResults { dir: PathBuf, why: String },

    /// `study collect` would replace results the tables hold with `not_run`.
    #[error(
        "`study collect` would mark {count} case(s) `not_run` that the tables of {} hold as `ok` (their cache entries are gone: {ids}); the tables are kept as they are. Run `study run` to recompute those cases (it rewrites the tables), or remove the tables to collect only what the cache holds",
        dir.display()
    )]
    WouldLoseResults { dir: PathBuf, count: usize, ids: String },

    /// An environment variable the tool reads has a value it cannot use.
    #[error("environment variable {variable} = `{value}`: {expected}")]
    Environment { variable: &'static str, value: String, expected: &'static str },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
