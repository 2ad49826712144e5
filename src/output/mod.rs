//! The only layer that touches files: Parquet tables, written atomically.

pub mod manifest;
pub mod parquet;
pub mod table;

pub use table::{Column, Scalar, Table};
