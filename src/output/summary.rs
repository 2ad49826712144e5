//! `study summary`: the case table of a finished study, read and trimmed with polars.

use super::error::{Error, Result, TableCause};
use polars::prelude as pl;
use polars::prelude::SerReader;
use std::path::Path;

/// The `cases` table of a results folder: id, index, the varied parameters, status and the
/// summaries (every parameter that did not vary is left out).
pub fn cases(dir: &Path) -> Result<pl::DataFrame> {
    let path = dir.join("cases.parquet");
    let fail = |cause: TableCause| Error::Table { action: "read", path: path.clone(), cause };
    let file = std::fs::File::open(&path).map_err(super::files::io("read", &path))?;
    let df = pl::ParquetReader::new(file).finish().map_err(|e| fail(e.into()))?;
    let varied = varied_paths(dir)?;
    let keep: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|c| c.to_string())
        .filter(|c| !crate::model::schema::PARAMS.iter().any(|p| p.path == c) || varied.contains(c))
        .filter(|c| c != "error" || df.column("error").map(|e| e.null_count() < df.height()).unwrap_or(false))
        .collect();
    df.select(keep).map_err(|e| fail(e.into()))
}

/// The parameter paths a study varies, from its `manifest.json`.
pub fn varied_paths(dir: &Path) -> Result<Vec<String>> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(super::files::io("read", &path))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Table {
        action: "read",
        path: path.clone(),
        cause: e.into(),
    })?;
    Ok(json["varied"].as_array().into_iter().flatten().filter_map(|v| v.as_str().map(String::from)).collect())
}
