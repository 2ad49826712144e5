//! `study compare OLD NEW`: what changed between two runs of a study (last night's sweep and
//! tonight's, or before and after a change of the code or of the base parameters). Cases are
//! matched on the parameters the new run varies; every other parameter that differs between
//! the runs is reported, then every numeric summary whose relative change exceeds a tolerance.

use super::error::Result;
use super::parquet;
use super::table::{Column, Table};
use crate::model::schema::PARAMS;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The largest change of one summary column over the matched cases where both runs have a
/// value (a value that appears or disappears is a [`Presence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    pub column: String,
    /// |new - old| / max(|old|, |new|).
    pub relative: f64,
    /// The case where it is largest, by its varied parameters.
    pub case: String,
    pub old: Option<f64>,
    pub new: Option<f64>,
}

/// A numeric summary found in one run and missing (null) in the other for a case, with the
/// reason the run that misses it gives (its `<summary>_status` column, e.g. a resonance not
/// found in its window), if it has one.
#[derive(Debug, Clone, PartialEq)]
pub struct Presence {
    pub column: String,
    pub case: String,
    pub old: Option<f64>,
    pub new: Option<f64>,
    pub reason: Option<String>,
}

/// A text summary (a status, the sources of a spectrum) that differs for a case.
#[derive(Debug, Clone, PartialEq)]
pub struct TextChange {
    pub column: String,
    pub case: String,
    pub old: String,
    pub new: String,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Comparison {
    pub matched: usize,
    /// Cases (by varied parameters) found in one run only.
    pub only_old: Vec<String>,
    pub only_new: Vec<String>,
    /// Parameters not varied that differ between the runs: (path, old, new).
    pub parameters: Vec<(String, String, String)>,
    /// Cases whose status changed: (case, old, new).
    pub status: Vec<(String, String, String)>,
    /// Summaries changed beyond the tolerance, largest first.
    pub changes: Vec<Change>,
    /// Numeric summaries present in one run and missing in the other, by column and case.
    pub presence: Vec<Presence>,
    /// Text summaries that differ, by column and case.
    pub text: Vec<TextChange>,
}

impl Comparison {
    pub fn identical(&self) -> bool {
        self.only_old.is_empty()
            && self.only_new.is_empty()
            && self.parameters.is_empty()
            && self.status.is_empty()
            && self.changes.is_empty()
            && self.presence.is_empty()
            && self.text.is_empty()
    }
}

/// Text of a cell, for keys and parameter values.
fn cell(c: &Column, row: usize) -> String {
    match c {
        Column::F64(v) => v[row].map_or("null".into(), |x| format!("{x}")),
        Column::I64(v) => v[row].map_or("null".into(), |x| x.to_string()),
        Column::Str(v) => v[row].clone().unwrap_or_else(|| "null".into()),
    }
}

fn number(c: &Column, row: usize) -> Option<Option<f64>> {
    match c {
        Column::F64(v) => Some(v[row]),
        Column::I64(v) => Some(v[row].map(|x| x as f64)),
        Column::Str(_) => None,
    }
}

/// Columns that are neither parameters nor bookkeeping.
fn is_summary(name: &str) -> bool {
    !PARAMS.iter().any(|p| p.path == name) && !["case_id", "case_index", "elapsed_s", "status", "error"].contains(&name)
}

pub fn compare(old_dir: &Path, new_dir: &Path, tolerance: f64) -> Result<Comparison> {
    let (old, new) = (parquet::read(&old_dir.join("cases.parquet"))?, parquet::read(&new_dir.join("cases.parquet"))?);
    let keys = super::summary::varied_paths(new_dir)?;
    let column = |t: &Table, name: &str| t.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c.clone());
    let key_of = |t: &Table, row: usize| -> String {
        let parts: Vec<String> =
            keys.iter().map(|k| format!("{k}={}", column(t, k).map_or("absent".into(), |c| cell(&c, row)))).collect();
        if parts.is_empty() { "the case".into() } else { parts.join(", ") }
    };
    let index = |t: &Table| -> BTreeMap<String, usize> { (0..t.rows()).map(|r| (key_of(t, r), r)).collect() };
    let (old_rows, new_rows) = (index(&old), index(&new));
    let mut out = Comparison {
        only_old: old_rows.keys().filter(|k| !new_rows.contains_key(*k)).cloned().collect(),
        only_new: new_rows.keys().filter(|k| !old_rows.contains_key(*k)).cloned().collect(),
        ..Default::default()
    };
    let pairs: Vec<(&String, usize, usize)> =
        new_rows.iter().filter_map(|(k, &n)| old_rows.get(k).map(|&o| (k, o, n))).collect();
    out.matched = pairs.len();
    for p in PARAMS.iter().filter(|p| !keys.iter().any(|k| k == p.path)) {
        if let (Some(a), Some(b)) = (column(&old, p.path), column(&new, p.path)) {
            let values: HashMap<String, String> = pairs.iter().map(|&(_, o, n)| (cell(&a, o), cell(&b, n))).collect();
            for (x, y) in values.into_iter().filter(|(x, y)| x != y) {
                out.parameters.push((p.path.to_string(), x, y));
            }
        }
    }
    if let (Some(a), Some(b)) = (column(&old, "status"), column(&new, "status")) {
        for &(k, o, n) in &pairs {
            if cell(&a, o) != cell(&b, n) {
                out.status.push((k.clone(), cell(&a, o), cell(&b, n)));
            }
        }
    }
    for (name, b) in new.columns.iter().filter(|(n, _)| is_summary(n)) {
        let Some(a) = column(&old, name) else { continue };
        if let (Column::Str(_), Column::Str(_)) = (&a, b) {
            for &(k, o, n) in &pairs {
                let (x, y) = (cell(&a, o), cell(b, n));
                if x != y {
                    out.text.push(TextChange { column: name.clone(), case: k.clone(), old: x, new: y });
                }
            }
            continue;
        }
        let status = |t: &Table, row: usize| -> Option<String> {
            // A resonance's `_hz` and `_m_per_n` share its `_status`.
            let base = ["_hz", "_m_per_n"].iter().find_map(|unit| name.strip_suffix(unit))?;
            column(t, &format!("{base}_status")).map(|c| cell(&c, row))
        };
        let mut worst: Option<Change> = None;
        for &(k, o, n) in &pairs {
            let (Some(x), Some(y)) = (number(&a, o), number(b, n)) else { break };
            let relative = match (x, y) {
                (Some(x), Some(y)) if x == y => 0.0,
                (Some(x), Some(y)) => (y - x).abs() / x.abs().max(y.abs()),
                (None, None) => 0.0,
                (Some(_), None) | (None, Some(_)) => {
                    let reason = if y.is_none() { status(&new, n) } else { status(&old, o) };
                    out.presence.push(Presence { column: name.clone(), case: k.clone(), old: x, new: y, reason });
                    continue;
                }
            };
            if relative > tolerance && worst.as_ref().is_none_or(|w| relative > w.relative) {
                worst = Some(Change { column: name.clone(), relative, case: k.clone(), old: x, new: y });
            }
        }
        out.changes.extend(worst);
    }
    out.changes.sort_by(|a, b| b.relative.total_cmp(&a.relative));
    Ok(out)
}
