//! `study summary`: the case table of a finished study, read and trimmed with polars.

use super::error::{Error, Result, TableCause};
use crate::sensitivity::design::Method;
use polars::prelude as pl;
use polars::prelude::SerReader;
use std::path::Path;

/// The `cases` table of a results folder: id, index, the varied parameters, status and the
/// summaries (every parameter that did not vary is left out).
pub fn cases(dir: &Path) -> Result<pl::DataFrame> {
    super::folder::check_results(dir)?;
    let path = dir.join("cases.parquet");
    let fail = |cause: TableCause| Error::Table { action: "read", path: path.clone(), cause };
    let file = std::fs::File::open(&path).map_err(super::files::io("read", &path))?;
    let df = pl::ParquetReader::new(file).finish().map_err(|e| fail(e.into()))?;
    let varied = varied_paths(dir)?;
    let keep: Vec<String> = df
        .get_column_names()
        .iter()
        .map(|c| c.to_string())
        .filter(|c| !crate::model::schema::all_params().any(|p| p.path == c) || varied.contains(c))
        .filter(|c| {
            !["error", "error_kind"].contains(&c.as_str())
                || df.column(c).map(|e| e.null_count() < df.height()).unwrap_or(false)
        })
        .collect();
    df.select(keep).map_err(|e| fail(e.into()))
}

/// The method a `sensitivity.parquet` names; any other text is an error naming the file.
pub fn method_of(path: &Path, name: &str) -> Result<Method> {
    Method::from_name(name).ok_or_else(|| Error::Table {
        action: "read",
        path: path.to_path_buf(),
        cause: TableCause::Format { message: format!("method `{name}` is not one of {}", Method::NAMES.join(", ")) },
    })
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

/// The ranking of a sensitivity study's factors per output, largest effect first (from its
/// `sensitivity.parquet`; `None` for a study without a design): one-at-a-time by |elasticity|,
/// Morris by mu* over the output's range, Sobol' by the total index; rows without an index
/// (their note says why) last.
pub fn ranking(dir: &Path) -> Result<Option<pl::DataFrame>> {
    use pl::{IntoLazy, col, lit};
    let path = dir.join("sensitivity.parquet");
    if !path.exists() {
        return Ok(None);
    }
    let fail = |cause: TableCause| Error::Table { action: "read", path: path.clone(), cause };
    let file = std::fs::File::open(&path).map_err(super::files::io("read", &path))?;
    let df = pl::ParquetReader::new(file).finish().map_err(|e| fail(e.into()))?;
    let abs = |e: pl::Expr| pl::when(e.clone().lt(lit(0.0))).then(-e.clone()).otherwise(e);
    let first = df.column("method").ok().and_then(|m| m.str().ok()?.get(0).map(String::from));
    let Some(first) = first else { return Ok(None) };
    let method = method_of(&path, &first)?;
    let ranking = method.ranking();
    let effect = if ranking.magnitude { abs(col(ranking.column)) } else { col(ranking.column) };
    let shown: Vec<pl::Expr> = match method {
        Method::Oat => vec![col("elasticity"), col("derivative"), col("factor_unit")],
        Method::Morris => vec![col("mu_star"), col("sigma"), col("mu_star_conf")],
        Method::Sobol => vec![col("s1"), col("s1_conf"), col("st_conf")],
    };
    let mut select = vec![col("output"), col("factor"), col("effect").alias(ranking.short)];
    select.extend(shown);
    select.extend([col("n_cases"), col("note")]);
    let ranked = df
        .lazy()
        .with_column(effect.alias("effect"))
        .sort_by_exprs(
            [col("output"), col("effect")],
            pl::SortMultipleOptions::default().with_order_descending_multi([false, true]).with_nulls_last(true),
        )
        .select(select)
        .collect()
        .map_err(|e| fail(e.into()))?;
    Ok(Some(ranked))
}
