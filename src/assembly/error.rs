//! Failures of assembly: building the shared sparsity pattern and filling its values.

#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// An entry (i, j) is stored without its mirror (j, i): the blocks are not structurally
    /// symmetric.
    #[error("matrix assembly failed: the sparsity pattern ({n} equations) is not symmetric")]
    Unsymmetric { n: usize },

    /// The blocks scatter another number of entries than those the pattern was built from.
    #[error("matrix assembly failed: {entries} entries for a pattern of {pattern}")]
    EntryCount { entries: usize, pattern: usize },

    /// The elements have other DOFs, or come in another order, than those the pattern was
    /// built from (their fingerprints differ): the pattern is not theirs.
    #[error("matrix assembly failed: the elements do not have the DOFs the sparsity pattern was built from")]
    OtherElements,
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
