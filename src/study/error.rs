//! Failures of reading a study file: the file cannot be read, is not YAML, or holds problems
//! (each located by line, column and parameter path).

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

    /// A YAML syntax error; `message` is the parser's, located (`line L, column C: ...`).
    #[error("{}:{message}", file.display())]
    Yaml { file: PathBuf, message: String },

    #[error("{}: {} problem(s):\n{}", file.display(), issues.len(), issues.iter().map(|i| format!("  {}:{i}", file.display())).collect::<Vec<_>>().join("\n"))]
    Spec { file: PathBuf, issues: Vec<SpecIssue> },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
