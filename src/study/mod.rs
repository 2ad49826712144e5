//! Study files: reading, validation and expansion into cases. Computes nothing.

pub mod calibrate;
pub mod error;
pub mod plan;
pub mod spec;
pub mod summaries;
pub mod yaml;

pub use calibrate::PlannedCalibration;
pub use error::{Error, Result, Span, SpecIssue};
pub use plan::{Case, Plan, PlannedDesign};

/// Engine version: part of every case id, so results of another engine are never reused.
pub const ENGINE_VERSION: &str = env!("CARGO_PKG_VERSION");

use crate::model::measurement::{Measured, MeasuredKind, Select};
use crate::model::vehicle::MeasuredProfile;
use spec::DataSource;
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// What a study reads from the files it names: the study layer touches no files itself, the
/// output layer reads them (`output::measured::Disk`). Errors say what is wrong in the file.
pub trait Files {
    /// A measured rail profile (`irregularity.profile_file`).
    fn profile(&self, path: &Path) -> std::result::Result<MeasuredProfile, String>;
    /// A calibration's measurement file (`calibrate.data[i].file`).
    fn measured(&self, kind: MeasuredKind, path: &Path) -> std::result::Result<Measured, String>;
    /// Case `case`'s computed `kind` in another study's results folder, as a measurement
    /// (`calibrate.data[i].from_study`); `select` picks its rows.
    fn computed(
        &self,
        kind: MeasuredKind,
        folder: &Path,
        case: usize,
        select: Select,
    ) -> std::result::Result<Measured, String>;
}

/// Reads, checks and expands a study given as text; `file` names it in messages, and files the
/// study refers to are resolved against its directory and read through `files` (a profile
/// once); a 3D case whose estimated memory exceeds `memory_bytes` is refused.
pub fn load_str(text: &str, file: &Path, files: &dyn Files, memory_bytes: Option<u64>) -> Result<Plan> {
    let doc = yaml::parse(text).map_err(|message| Error::Yaml { file: file.to_path_buf(), message })?;
    let (spec, mut issues) = spec::read_partial(&doc);
    let dir = file.parent().unwrap_or(Path::new(""));
    let seen: RefCell<HashMap<String, std::result::Result<Arc<MeasuredProfile>, String>>> = RefCell::default();
    let profiles = |name: &str| {
        seen.borrow_mut()
            .entry(name.to_string())
            .or_insert_with(|| {
                let path = dir.join(name);
                files.profile(&path).map(Arc::new).map_err(|e| format!("{}: {e}", path.display()))
            })
            .clone()
    };
    let measured = |d: &spec::DataSpec| match &d.source {
        DataSource::File(name) => {
            let path = dir.join(name);
            files.measured(d.kind, &path).map_err(|e| format!("{}: {e}", path.display()))
        }
        DataSource::Study { folder, case } => {
            let select = match (d.kind, d.excitation) {
                (MeasuredKind::Receptance, Some(e)) => {
                    Select::Receptance { response: d.response.name(), excitation: e.name() }
                }
                (MeasuredKind::ContactForce, _) => Select::Wheelset(d.wheelset),
                _ => Select::All,
            };
            files.computed(d.kind, &dir.join(folder), *case, select)
        }
    };
    // With problems in the file, the planner's checks still run on what could be read, so that
    // every problem is reported at once (but not duplicate cases: a dropped value can make two
    // cases alike).
    let read_cleanly = issues.is_empty();
    match plan::plan(&spec, &profiles, &measured, memory_bytes) {
        Ok(plan) if read_cleanly => Ok(plan),
        Ok(_) => {
            issues.sort_by_key(|i| (i.span.line, i.span.column));
            Err(Error::Spec { file: file.to_path_buf(), issues })
        }
        Err(more) => {
            issues.extend(more.into_iter().filter(|i| read_cleanly || !i.message.starts_with("duplicate of case")));
            issues.sort_by_key(|i| (i.span.line, i.span.column));
            Err(Error::Spec { file: file.to_path_buf(), issues })
        }
    }
}
