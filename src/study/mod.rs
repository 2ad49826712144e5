//! Study files: reading, validation and expansion into cases. Computes nothing.

pub mod plan;
pub mod spec;
pub mod yaml;

pub use plan::{Case, Plan};

use crate::error::{Error, Result};
use std::path::Path;

/// Reads, checks and expands a study given as text; `file` names it in messages.
pub fn load_str(text: &str, file: &Path) -> Result<Plan> {
    let doc = yaml::parse(text).map_err(|message| Error::Yaml { file: file.to_path_buf(), message })?;
    let spec = spec::read(&doc).map_err(|issues| Error::Spec { file: file.to_path_buf(), issues })?;
    plan::plan(&spec).map_err(|issues| Error::Spec { file: file.to_path_buf(), issues })
}
