//! Failures of assembly: building the shared sparsity pattern and filling its values.

use faer::sparse::{CreationError, FaerError};

/// One of the three assembled matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    Stiffness,
    Damping,
    Mass,
}

impl std::fmt::Display for Matrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Matrix::Stiffness => "stiffness",
            Matrix::Damping => "damping",
            Matrix::Mass => "mass",
        })
    }
}

#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// faer refused the pattern of `entries` scattered entries of an n x n matrix.
    #[error("matrix assembly failed: the sparsity pattern of {entries} entries ({n} equations): {source:?}")]
    Pattern { n: usize, entries: usize, source: CreationError },

    /// An entry (i, j) is stored without its mirror (j, i): the blocks are not structurally
    /// symmetric.
    #[error("matrix assembly failed: the sparsity pattern ({n} equations) is not symmetric")]
    Unsymmetric { n: usize },

    /// The blocks scatter another number of entries than those the pattern was built from.
    #[error("matrix assembly failed: {entries} entries for a pattern of {pattern}")]
    EntryCount { entries: usize, pattern: usize },

    #[error("matrix assembly failed: the {matrix} values: {source:?}")]
    Values { matrix: Matrix, source: FaerError },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
