//! The only layer that touches files: Parquet tables, written atomically.

pub mod cache;
pub mod compare;
pub mod files;
pub mod parquet;
pub mod profile;
pub mod summary;
pub mod table;

pub use cache::CaseOutput;
pub use table::{Column, Scalar, Table};
