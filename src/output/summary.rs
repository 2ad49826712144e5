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

/// A calibration's results, read with polars from its folder (`None` for a study without
/// one): the estimates (`calibration.parquet`), how each start stopped
/// (`calibration_starts.parquet`) and the fit per data set and quantity: points, the RMS and
/// the largest |residual|, and the RMS at the first start (what the fit improved on),
/// aggregated from `calibration_residuals.parquet`.
pub struct CalibrationSummary {
    pub estimates: pl::DataFrame,
    pub starts: pl::DataFrame,
    pub residuals: Option<pl::DataFrame>,
}

/// The [`CalibrationSummary`] of a results folder.
pub fn calibration(dir: &Path) -> Result<Option<CalibrationSummary>> {
    use pl::{IntoLazy, col};
    let path = dir.join("calibration.parquet");
    if !path.exists() {
        return Ok(None);
    }
    let read = |path: &Path| -> Result<pl::DataFrame> {
        let file = std::fs::File::open(path).map_err(super::files::io("read", path))?;
        pl::ParquetReader::new(file).finish().map_err(|e| Error::Table {
            action: "read",
            path: path.to_path_buf(),
            cause: e.into(),
        })
    };
    let fail = |path: &Path| {
        let path = path.to_path_buf();
        move |e: pl::PolarsError| Error::Table { action: "read", path: path.clone(), cause: e.into() }
    };
    let estimates = read(&path)?
        .lazy()
        .select([
            col("parameter"),
            col("unit"),
            col("initial"),
            col("value"),
            col("std_error"),
            col("ci95_low"),
            col("ci95_high"),
            col("at_bound"),
            col("note"),
        ])
        .collect()
        .map_err(fail(&path))?;
    let starts_path = dir.join("calibration_starts.parquet");
    let starts = read(&starts_path)?
        .lazy()
        .select([
            col("start"),
            col("stop"),
            col("stop_reason"),
            col("iterations"),
            col("cost"),
            col("best"),
            col("failure"),
        ])
        .collect()
        .map_err(fail(&starts_path))?;
    let residuals_path = dir.join("calibration_residuals.parquet");
    let residuals = if residuals_path.exists() {
        let squared = col("residual") * col("residual");
        let mut r = read(&residuals_path)?
            .lazy()
            .group_by_stable([col("data_set"), col("quantity")])
            .agg([
                col("residual").count().alias("points"),
                (col("initial_residual") * col("initial_residual")).mean().alias("rms_initial_residual"),
                squared.clone().mean().alias("rms_residual"),
                squared.max().alias("max_abs_residual"),
            ])
            .collect()
            .map_err(fail(&residuals_path))?;
        // The root of the mean (and of the largest) square.
        for name in ["rms_initial_residual", "rms_residual", "max_abs_residual"] {
            let root: Vec<Option<f64>> = r
                .column(name)
                .and_then(|c| c.f64().map(|v| v.iter().map(|x| x.map(f64::sqrt)).collect()))
                .map_err(fail(&residuals_path))?;
            r.with_column(pl::Column::from(<pl::Series as pl::NamedFrom<_, _>>::new(name.into(), root)))
                .map_err(fail(&residuals_path))?;
        }
        Some(r)
    } else {
        None
    };
    Ok(Some(CalibrationSummary { estimates, starts, residuals }))
}
