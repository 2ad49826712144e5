//! Sensitivity indices of a study's summaries to its design's factors, computed with polars
//! from the design table (one row per design point, `design.parquet`) joined with the cases
//! table (`cases.parquet`): one row per (output, factor) in `sensitivity.parquet`.
//!
//! - One at a time: the least-squares slope dy/dx through the factor's levels and the base
//!   point (the central difference (y+ - y-) / (x+ - x-) for a symmetric step), and the
//!   elasticity (x0 / y0) dy/dx at the base point.
//! - Morris (Morris 1991; Campolongo et al. 2007): elementary effects EE = (y_k - y_{k-1}) /
//!   Delta_k along each trajectory (Delta_k the signed unit step of the factor changed at step
//!   k), mu = mean EE, mu* = mean |EE|, sigma = std EE (n - 1), in the output's unit per unit
//!   of the normalised factor, and mu*, sigma divided by the output's range over the design.
//!   The confidence half-width of mu* is 1.96 times its bootstrap standard error, in closed form
//!   (the limit of infinitely many resamples of the r effects: s / sqrt(r), s the population
//!   standard deviation of |EE|), where SALib (Herman & Usher, JOSS 2 (2017) 97) draws 100.
//! - Sobol' (Saltelli et al. 2010): with y centred on its mean over all N (k + 2) points and
//!   V = Var([y_A; y_B]), S1_i = mean(y_B (y_ABi - y_A)) / V (Saltelli 2010, Table 2 (b)) and
//!   ST_i = mean((y_A - y_ABi)^2) / (2 V) (Jansen 1999), with bootstrap confidence half-widths
//!   over the N samples (1.96 standard deviations of 100 resamples, each shared by every factor
//!   and both indices, as in SALib).
//!
//! A missing value (a failed case, or a summary its case could not find) never disappears: a
//! one-at-a-time or Morris index that needs it is left empty and its note says how many values
//! are missing and why; the Saltelli design is coupled, so an output with any missing value
//! gets no Sobol' index at all.

use super::error::{Error, Result, TableCause};
use super::table::{Column, Table};
use crate::model::schema::{self, Kind};
use polars::prelude::{self as pl, IntoLazy, col, lit};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::path::Path;

/// Bootstrap resamples for the Sobol' confidence half-widths (SALib's default).
const RESAMPLES: usize = 100;
/// Standard normal quantile of 0.975: half-widths of 95 % intervals.
const Z95: f64 = 1.959_963_984_540_054;

/// Columns of `cases` that are counts of the model or bookkeeping, not results to analyse.
const NOT_OUTPUTS: &[&str] = &[
    "case_index",
    "elapsed_s",
    "error",
    "status",
    "model_equations",
    "solid_nodes_per_bay",
    "vtk_points",
    "vtk_cells",
];

/// The indices, and what could not be analysed (requested outputs that are not numeric
/// summaries of the study).
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    pub table: Table,
    pub unknown_outputs: Vec<String>,
}

fn frame(t: &Table) -> pl::PolarsResult<pl::DataFrame> {
    let columns: Vec<pl::Column> = t
        .columns
        .iter()
        .map(|(name, c)| match c {
            Column::F64(v) => pl::Column::new(name.into(), v),
            Column::I64(v) => pl::Column::new(name.into(), v),
            Column::Str(v) => pl::Column::new(name.into(), v),
        })
        .collect();
    pl::DataFrame::new_infer_height(columns)
}

/// The numeric summaries of a cases table: not parameters, not bookkeeping, not texts.
pub fn numeric_outputs(cases: &Table) -> Vec<String> {
    cases
        .columns
        .iter()
        .filter(|(name, c)| {
            !matches!(c, Column::Str(_))
                && !schema::all_params().any(|p| p.path == name)
                && !NOT_OUTPUTS.contains(&name.as_str())
        })
        .map(|(name, _)| name.clone())
        .collect()
}

/// Why values are missing, for a note: "2 of 20 values missing (case 3fa0...: failed: ...)".
fn missing_note(missing: u32, total: u32, first_case: Option<&str>, first_reason: Option<&str>) -> String {
    let example = match (first_case, first_reason) {
        (Some(c), Some(r)) => format!(" (case {c}: {r})"),
        (Some(c), None) => format!(" (case {c})"),
        _ => String::new(),
    };
    format!("{missing} of {total} values missing{example}")
}

/// A case's summary `name` as f64, null where the case did not finish ok.
fn summary(name: &str) -> pl::Expr {
    pl::when(col("status").eq(lit("ok")))
        .then(col(name).cast(pl::DataType::Float64))
        .otherwise(lit(pl::NULL).cast(pl::DataType::Float64))
}

/// Per case and output (by index): y, null where the case failed or lacks the summary (why is
/// looked up afterwards, for the notes, by [`reason`]).
fn long_values(cases: &pl::LazyFrame, names: &[String]) -> pl::PolarsResult<pl::LazyFrame> {
    let parts: Vec<pl::LazyFrame> = names
        .iter()
        .enumerate()
        .map(|(id, name)| {
            cases.clone().select([col("case_index"), lit(id as i64).alias("output"), summary(name).alias("y")])
        })
        .collect();
    pl::concat(parts, pl::UnionArgs::default())
}

/// Why case `case_index` has no value of `output`: its error (or status) if it did not finish,
/// else the summary's own `<name>_status` (e.g. a resonance outside its window).
fn reason(cases: &Table, case_index: Option<&str>, output: &str) -> Option<String> {
    let index: i64 = case_index?.parse().ok()?;
    let get = |name: &str| cases.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c);
    let row = match get("case_index")? {
        Column::I64(v) => v.iter().position(|&i| i == Some(index))?,
        _ => return None,
    };
    let text = |name: &str| match get(name) {
        Some(Column::Str(v)) => v[row].clone(),
        _ => None,
    };
    if text("status").as_deref() != Some("ok") {
        return text("error").or_else(|| text("status"));
    }
    let base = output.strip_suffix("_hz").or_else(|| output.strip_suffix("_m_per_n")).unwrap_or(output);
    text(&format!("{base}_status")).or_else(|| text(&format!("{output}_status")))
}

fn abs(e: pl::Expr) -> pl::Expr {
    pl::when(e.clone().lt(lit(0.0))).then(-e.clone()).otherwise(e)
}

/// Reads column `name` of `df` as f64 values.
fn f64s(df: &pl::DataFrame, name: &str) -> pl::PolarsResult<Vec<Option<f64>>> {
    Ok(df.column(name)?.cast(&pl::DataType::Float64)?.f64()?.iter().collect())
}
fn strs(df: &pl::DataFrame, name: &str) -> pl::PolarsResult<Vec<Option<String>>> {
    Ok(df.column(name)?.cast(&pl::DataType::String)?.str()?.iter().map(|s| s.map(String::from)).collect())
}
fn u32s(df: &pl::DataFrame, name: &str) -> pl::PolarsResult<Vec<u32>> {
    Ok(df.column(name)?.cast(&pl::DataType::UInt32)?.u32()?.iter().map(|v| v.unwrap_or(0)).collect())
}

/// The names behind the integer keys of the frames: outputs and factors by index.
struct Names<'a> {
    outputs: &'a [String],
    factors: &'a [String],
    cases: &'a Table,
}

impl Names<'_> {
    fn lookup(df: &pl::DataFrame, column: &str, names: &[String]) -> pl::PolarsResult<Vec<Option<String>>> {
        Ok(df
            .column(column)?
            .cast(&pl::DataType::Int64)?
            .i64()?
            .iter()
            .map(|i| i.and_then(|i| names.get(i as usize).cloned()))
            .collect())
    }
    fn output(&self, df: &pl::DataFrame) -> pl::PolarsResult<Vec<Option<String>>> {
        Self::lookup(df, "output", self.outputs)
    }
    fn factor(&self, df: &pl::DataFrame) -> pl::PolarsResult<Vec<Option<String>>> {
        Self::lookup(df, "factor", self.factors)
    }
}

/// Rows of the output table, built column by column.
#[derive(Default)]
struct Rows {
    output: Vec<Option<String>>,
    factor: Vec<Option<String>>,
    factor_unit: Vec<Option<String>>,
    values: [Vec<Option<f64>>; 12],
    n_cases: Vec<Option<i64>>,
    note: Vec<Option<String>>,
}

const INDEX_COLUMNS: [&str; 12] = [
    "elasticity",
    "derivative",
    "mu",
    "mu_star",
    "sigma",
    "mu_star_conf",
    "mu_star_normalised",
    "sigma_normalised",
    "s1",
    "s1_conf",
    "st",
    "st_conf",
];

/// Index values of one row, by name (others empty).
type Values = Vec<(&'static str, Option<f64>)>;

impl Rows {
    fn push(&mut self, output: &str, factor: &str, values: Values, n: u32, note: Option<String>) {
        self.output.push(Some(output.to_string()));
        self.factor.push(Some(factor.to_string()));
        let unit = schema::find(factor).and_then(|d| match d.kind {
            Kind::Real { dim, .. } => Some(dim.si_unit().to_string()),
            Kind::Int { .. } => Some("1".to_string()),
            _ => None,
        });
        self.factor_unit.push(unit);
        for (name, column) in INDEX_COLUMNS.iter().zip(&mut self.values) {
            let v = values.iter().find(|(n, _)| n == name).and_then(|(_, v)| *v);
            column.push(v.filter(|x| x.is_finite()));
        }
        self.n_cases.push(Some(i64::from(n)));
        self.note.push(note);
    }

    fn table(self, method: &str) -> Table {
        let n = self.output.len();
        let mut t = Table::default()
            .with("output", Column::Str(self.output))
            .with("factor", Column::Str(self.factor))
            .with("method", Column::Str(vec![Some(method.to_string()); n]))
            .with("factor_unit", Column::Str(self.factor_unit));
        for (name, v) in INDEX_COLUMNS.iter().zip(self.values) {
            t = t.with(name, Column::F64(v));
        }
        t.with("n_cases", Column::I64(self.n_cases)).with("note", Column::Str(self.note))
    }
}

/// The indices of a study's design (`design`, as written to `design.parquet`) for the
/// summaries of `cases` (the `cases.parquet` table): `outputs` or, by default, every numeric
/// summary. `seed` seeds the bootstrap; `path` names the table in errors.
pub fn indices(design: &Table, cases: &Table, outputs: Option<&[String]>, seed: u64, path: &Path) -> Result<Indices> {
    let fail =
        |e: pl::PolarsError| Error::Table { action: "compute", path: path.to_path_buf(), cause: TableCause::from(e) };
    let known = numeric_outputs(cases);
    let (names, unknown_outputs): (Vec<String>, Vec<String>) = match outputs {
        None => (known.clone(), Vec::new()),
        Some(list) => list.iter().cloned().partition(|o| known.contains(o)),
    };
    let method = match design.columns.iter().find(|(n, _)| n == "method").map(|(_, c)| c) {
        Some(Column::Str(v)) => v.first().cloned().flatten().unwrap_or_default(),
        _ => String::new(),
    };
    let factors: Vec<String> =
        design.columns.iter().filter_map(|(n, _)| n.strip_prefix("x.").map(String::from)).collect();
    let mut rows = Rows::default();
    for o in &unknown_outputs {
        for f in &factors {
            let note = format!("`{o}` is not a numeric summary of this study (known: {})", known.join(", "));
            rows.push(o, f, Vec::new(), 0, Some(note));
        }
    }
    if !names.is_empty() {
        // Integer keys for the joins and group-bys: the factor's index and the matrix.
        let text = |name: &str| match design.columns.iter().find(|(n, _)| n == name) {
            Some((_, Column::Str(v))) => v.clone(),
            _ => vec![None; design.rows()],
        };
        let factor_id: Vec<Option<i64>> = text("factor")
            .iter()
            .map(|f| f.as_ref().and_then(|f| factors.iter().position(|g| g == f)).map(|i| i as i64))
            .collect();
        let matrix_id: Vec<Option<i64>> = text("matrix")
            .iter()
            .map(|m| {
                m.as_deref().map(|m| match m {
                    "A" => 0,
                    "B" => 1,
                    _ => 2,
                })
            })
            .collect();
        let mut keyed = design.clone();
        keyed.columns.retain(|(n, _)| n != "factor" && n != "matrix");
        let keyed = keyed.with("factor", Column::I64(factor_id)).with("matrix", Column::I64(matrix_id));
        let design_lf = frame(&keyed).map_err(fail)?.lazy();
        let cases_lf = frame(cases).map_err(fail)?.lazy();
        let values = long_values(&cases_lf, &names).map_err(fail)?;
        // Only the design columns the method reads travel through the joins (integer keys).
        let keep: &[&str] = match method.as_str() {
            "oat" => &["case_index", "factor", "x", "x0"],
            "morris" => &["point", "case_index", "trajectory", "step", "factor", "delta_taken"],
            _ => &["case_index", "matrix", "sample", "factor"],
        };
        let design_lf = design_lf.select(keep.iter().map(|c| col(*c)).collect::<Vec<_>>());
        let join = |d: pl::LazyFrame| {
            d.join(values.clone(), [col("case_index")], [col("case_index")], pl::JoinArgs::new(pl::JoinType::Inner))
        };
        match method.as_str() {
            "oat" => {
                oat(join(design_lf), &Names { outputs: &names, factors: &factors, cases }, &mut rows).map_err(fail)?
            }
            "morris" => morris(design_lf, cases_lf, &Names { outputs: &names, factors: &factors, cases }, &mut rows)
                .map_err(fail)?,
            "sobol" => {
                sobol(design_lf, cases_lf, &Names { outputs: &names, factors: &factors, cases }, &mut rows, seed)
                    .map_err(fail)?
            }
            _ => {}
        }
    }
    Ok(Indices { table: rows.table(&method), unknown_outputs })
}

/// One-at-a-time: per (output, factor), the slope through the levels and the base point.
fn oat(joined: pl::LazyFrame, names: &Names, rows: &mut Rows) -> pl::PolarsResult<()> {
    let centre = joined.clone().filter(col("factor").is_null()).select([
        col("output"),
        col("y").alias("y0"),
        col("case_index").alias("centre_id"),
    ]);
    let levels = joined.filter(col("factor").is_not_null()).select([
        col("output"),
        col("factor"),
        col("x"),
        col("x0"),
        col("y"),
        col("case_index"),
    ]);
    // The base point belongs to every factor's line.
    let with_centre =
        levels.clone().join(centre.clone(), [col("output")], [col("output")], pl::JoinArgs::new(pl::JoinType::Inner));
    let base_rows = with_centre
        .clone()
        .group_by([col("output"), col("factor")])
        .agg([
            col("x0").first().alias("x"),
            col("x0").first(),
            col("y0").first().alias("y"),
            col("centre_id").first().alias("case_index"),
        ])
        .select([col("output"), col("factor"), col("x"), col("x0"), col("y"), col("case_index")]);
    let points = pl::concat([levels, base_rows], pl::UnionArgs::default())?;
    let dx = col("x") - col("x").mean();
    let dy = col("y") - col("y").mean();
    let df = points
        .group_by([col("output"), col("factor")])
        .agg([
            ((dx.clone() * dy).sum() / (dx.clone() * dx).sum()).alias("slope"),
            col("x0").first(),
            col("y").is_null().sum().alias("missing"),
            col("y").len().alias("total"),
            col("x").is_null().sum().alias("x_missing"),
            col("case_index").filter(col("y").is_null()).first().alias("missing_case"),
        ])
        .join(centre, [col("output")], [col("output")], pl::JoinArgs::new(pl::JoinType::Left))
        .sort(["output", "factor"], Default::default())
        .collect()?;
    let (output, factor) = (names.output(&df)?, names.factor(&df)?);
    let (slope, x0, y0) = (f64s(&df, "slope")?, f64s(&df, "x0")?, f64s(&df, "y0")?);
    let (missing, total, x_missing) = (u32s(&df, "missing")?, u32s(&df, "total")?, u32s(&df, "x_missing")?);
    let mcase = strs(&df, "missing_case")?;
    let mreason: Vec<Option<String>> = (0..df.height())
        .map(|i| reason(names.cases, mcase[i].as_deref(), output[i].as_deref().unwrap_or("")))
        .collect();
    for i in 0..df.height() {
        let (o, f) = (output[i].as_deref().unwrap_or(""), factor[i].as_deref().unwrap_or(""));
        if missing[i] > 0 {
            let note = missing_note(missing[i], total[i], mcase[i].as_deref(), mreason[i].as_deref());
            rows.push(o, f, Vec::new(), total[i] - missing[i], Some(note));
            continue;
        }
        if x_missing[i] > 0 {
            rows.push(o, f, Vec::new(), total[i], Some("the levels are not numeric: compare the cases".into()));
            continue;
        }
        let Some(slope_i) = slope[i].filter(|s| s.is_finite()) else {
            rows.push(o, f, Vec::new(), total[i], Some("no derivative: the levels do not move the factor".into()));
            continue;
        };
        let elasticity = match (x0[i], y0[i]) {
            (Some(x), Some(y)) if y != 0.0 => Some(slope_i * x / y),
            _ => None,
        };
        let note = (elasticity.is_none()).then(|| "no elasticity: the base value of the output is 0".to_string());
        rows.push(o, f, vec![("derivative", Some(slope_i)), ("elasticity", elasticity)], total[i], note);
    }
    Ok(())
}

/// Morris: elementary effects along the trajectories, then mu, mu*, sigma per factor. Each
/// step joins its point's value and the previous point's (design rows in point order).
fn morris(design: pl::LazyFrame, cases: pl::LazyFrame, names: &Names, rows: &mut Rows) -> pl::PolarsResult<()> {
    // Wide: one row per design point with every output as a column (null where the case
    // failed), in point order, so that each step's previous point is the row before.
    let y = |j: usize| format!("__y{j}");
    let ee = |j: usize| format!("__ee{j}");
    // The case to blame for a missing effect: the step's end if its value is missing, else its start.
    let blame = |j: usize| format!("__blame{j}");
    let mut columns = vec![col("point"), col("case_index"), col("step"), col("factor"), col("delta_taken")];
    columns.extend(names.outputs.iter().enumerate().map(|(j, name)| summary(name).alias(y(j))));
    let points = design
        .join(cases, [col("case_index")], [col("case_index")], pl::JoinArgs::new(pl::JoinType::Inner))
        .select(columns)
        .sort(["point"], Default::default());
    // The output's range over the design's points.
    let range = points
        .clone()
        .select((0..names.outputs.len()).map(|j| (col(y(j)).max() - col(y(j)).min()).alias(y(j))).collect::<Vec<_>>())
        .collect()?;
    let mut effects = vec![
        col("case_index"),
        col("step"),
        col("factor"),
        col("delta_taken"),
        col("case_index").shift(lit(1)).alias("previous"),
    ];
    // Divided by the step the factor's value took (integer levels round), not the grid's.
    effects.extend(
        (0..names.outputs.len()).map(|j| ((col(y(j)) - col(y(j)).shift(lit(1))) / col("delta_taken")).alias(ee(j))),
    );
    effects.extend((0..names.outputs.len()).map(|j| {
        pl::when(col(y(j)).is_null()).then(col("case_index")).otherwise(col("case_index").shift(lit(1))).alias(blame(j))
    }));
    let all_steps = points.select(effects).filter(col("step").gt(lit(0)));
    // Steps between two levels that round to one value move nothing: they are not effects.
    let still = all_steps
        .clone()
        .filter(col("delta_taken").eq(lit(0.0)))
        .group_by([col("factor")])
        .agg([col("step").len().alias("still")])
        .collect()?;
    let still: std::collections::HashMap<i64, u32> = {
        let f = still.column("factor")?.cast(&pl::DataType::Int64)?;
        let n = still.column("still")?.cast(&pl::DataType::UInt32)?;
        f.i64()?.iter().zip(n.u32()?.iter()).filter_map(|(f, n)| Some((f?, n?))).collect()
    };
    let steps = all_steps.filter(col("delta_taken").neq(lit(0.0))).collect()?;
    let mut aggs = Vec::new();
    for j in 0..names.outputs.len() {
        let e = || col(ee(j));
        aggs.extend([
            e().mean().alias(format!("mu{j}")),
            abs(e()).mean().alias(format!("mu_star{j}")),
            e().std(1).alias(format!("sigma{j}")),
            abs(e()).std(0).alias(format!("spread{j}")),
            e().is_null().sum().alias(format!("missing{j}")),
            col(blame(j)).filter(e().is_null()).first().alias(blame(j)),
        ]);
    }
    aggs.push(col("case_index").len().alias("total"));
    let df = steps.clone().lazy().group_by([col("factor")]).agg(aggs).sort(["factor"], Default::default()).collect()?;
    let factor = names.factor(&df)?;
    let total = u32s(&df, "total")?;
    // Cases behind a factor's effects: both ends of each step (shared ends counted once), over
    // the steps whose effect exists.
    let step_factor: Vec<Option<i64>> = steps.column("factor")?.cast(&pl::DataType::Int64)?.i64()?.iter().collect();
    let ends: Vec<[Option<i64>; 2]> = {
        let a = steps.column("case_index")?.cast(&pl::DataType::Int64)?;
        let b = steps.column("previous")?.cast(&pl::DataType::Int64)?;
        a.i64()?.iter().zip(b.i64()?.iter()).map(|(a, b)| [a, b]).collect()
    };
    let used = |f: Option<i64>, kept: &dyn Fn(usize) -> bool| -> u32 {
        let mut ids: Vec<i64> = (0..ends.len())
            .filter(|&r| step_factor[r] == f && kept(r))
            .flat_map(|r| ends[r].into_iter().flatten())
            .collect();
        ids.sort_unstable();
        ids.dedup();
        ids.len() as u32
    };
    let factor_ids: Vec<Option<i64>> = df.column("factor")?.cast(&pl::DataType::Int64)?.i64()?.iter().collect();
    let all_used: Vec<u32> = factor_ids.iter().map(|&f| used(f, &|_| true)).collect();
    // Factors every step of which moved nothing have no row in `df`.
    for (&f, &n) in &still {
        if !factor_ids.contains(&Some(f)) {
            let name = names.factors.get(f as usize).map_or("", String::as_str);
            for o in names.outputs {
                let note = format!(
                    "no effect: all {n} steps of this factor move nothing (its levels round to one value on Morris's grid); give it fewer levels or a wider range"
                );
                rows.push(o, name, Vec::new(), 0, Some(note));
            }
        }
    }
    let still_note = |f: Option<i64>, total: u32| -> Option<String> {
        let n = *still.get(&f?)?;
        Some(format!(
            "{n} of {} steps of this factor move nothing (its levels round to one value on Morris's grid) and are left out: mu, mu* and sigma are over the other {total}",
            n + total
        ))
    };
    for (j, o) in names.outputs.iter().enumerate() {
        let (mu, mu_star, sigma) =
            (f64s(&df, &format!("mu{j}"))?, f64s(&df, &format!("mu_star{j}"))?, f64s(&df, &format!("sigma{j}"))?);
        let spread = f64s(&df, &format!("spread{j}"))?;
        let missing = u32s(&df, &format!("missing{j}"))?;
        let blamed = strs(&df, &blame(j))?;
        let r = f64s(&range, &y(j))?.first().copied().flatten();
        for i in 0..df.height() {
            let f = factor[i].as_deref().unwrap_or("");
            if missing[i] > 0 {
                let values = steps.column(&ee(j))?.f64()?.clone();
                let n = used(factor_ids[i], &|row| values.get(row).is_some());
                let note = format!(
                    "{} of {} elementary effects need a missing value{}",
                    missing[i],
                    total[i],
                    missing_note(0, 0, blamed[i].as_deref(), reason(names.cases, blamed[i].as_deref(), o).as_deref())
                        .trim_start_matches("0 of 0 values missing")
                );
                rows.push(o, f, Vec::new(), n, Some(note));
                continue;
            }
            let norm = |v: Option<f64>| match (v, r) {
                (Some(v), Some(r)) if r > 0.0 => Some(v / r),
                (Some(_), Some(_)) => Some(0.0),
                _ => None,
            };
            // The bootstrap standard error of a mean in closed form: the limit of infinitely
            // many resamples, s / sqrt(r) with s the population standard deviation of |EE|.
            let conf = match spread[i] {
                Some(s) if total[i] >= 2 => Some(Z95 * s / f64::from(total[i]).sqrt()),
                _ => None,
            };
            rows.push(
                o,
                f,
                vec![
                    ("mu", mu[i]),
                    ("mu_star", mu_star[i]),
                    ("sigma", sigma[i]),
                    ("mu_star_conf", conf),
                    ("mu_star_normalised", norm(mu_star[i])),
                    ("sigma_normalised", norm(sigma[i])),
                ],
                all_used[i],
                still_note(factor_ids[i], total[i]),
            );
        }
    }
    Ok(())
}

/// Sobol': first-order and total indices from A, B and AB_i per output.
fn sobol(
    design: pl::LazyFrame,
    cases: pl::LazyFrame,
    names: &Names,
    rows: &mut Rows,
    seed: u64,
) -> pl::PolarsResult<()> {
    // Wide: one row per design point with every output as a column (null where the case failed).
    let no = names.outputs.len();
    let y = |j: usize| format!("__y{j}");
    let mut columns = vec![col("case_index"), col("matrix"), col("sample"), col("factor")];
    columns.extend(names.outputs.iter().enumerate().map(|(j, name)| summary(name).alias(y(j))));
    let points = design
        .join(cases, [col("case_index")], [col("case_index")], pl::JoinArgs::new(pl::JoinType::Inner))
        .select(columns);
    let mut health = vec![col("case_index").n_unique().alias("cases"), col("case_index").len().alias("total")];
    for j in 0..no {
        health.push(col(y(j)).is_null().sum().alias(format!("missing{j}")));
        health.push(col("case_index").filter(col(y(j)).is_null()).first().alias(format!("missing_case{j}")));
    }
    let health = points.clone().select(health).collect()?;
    // Centred on the mean over all N (k + 2) points (SALib's standardisation; the estimators
    // are scale-free but S1 is not shift-free).
    let centred = points.with_columns((0..no).map(|j| (col(y(j)) - col(y(j)).mean()).alias(y(j))).collect::<Vec<_>>());
    let part = |m: i64, prefix: &str, keys: &[&str]| {
        let mut c: Vec<pl::Expr> = keys.iter().map(|k| col(*k)).collect();
        c.extend((0..no).map(|j| col(y(j)).alias(format!("{prefix}{j}"))));
        centred.clone().filter(col("matrix").eq(lit(m))).select(c)
    };
    let inner = || pl::JoinArgs::new(pl::JoinType::Inner);
    let joined = part(2, "__fab", &["sample", "factor"])
        .join(part(0, "__fa", &["sample"]), [col("sample")], [col("sample")], inner())
        .join(part(1, "__fb", &["sample"]), [col("sample")], [col("sample")], inner())
        .sort(["factor", "sample"], Default::default())
        .collect()?;
    let (fa, fb, fab) =
        (|j: usize| col(format!("__fa{j}")), |j: usize| col(format!("__fb{j}")), |j: usize| col(format!("__fab{j}")));
    let mut aggs = vec![col("sample").len().alias("n")];
    for j in 0..no {
        let two_n = (col(format!("__fa{j}")).len() * lit(2u32)).cast(pl::DataType::Float64);
        let mean = (fa(j).sum() + fb(j).sum()) / two_n.clone();
        aggs.extend([
            (fb(j) * (fab(j) - fa(j))).mean().alias(format!("s1_num{j}")),
            ((fa(j) - fab(j)) * (fa(j) - fab(j))).mean().alias(format!("st_num{j}")),
            // Var([A; B]) (population) from the sums over both matrices.
            ((fa(j) * fa(j) + fb(j) * fb(j)).sum() / two_n - mean.clone() * mean).alias(format!("v{j}")),
        ]);
    }
    let df =
        joined.clone().lazy().group_by([col("factor")]).agg(aggs).sort(["factor"], Default::default()).collect()?;
    let factor = names.factor(&df)?;
    let k = df.height();
    let n_rows = u32s(&df, "n")?;
    let (cases_used, total) = (u32s(&health, "cases")?[0], u32s(&health, "total")?[0]);
    // Each factor's rows, in sample order, so that one resample picks the same samples for
    // every factor.
    let bounds: Vec<(usize, usize)> = n_rows
        .iter()
        .scan(0usize, |at, &n| {
            let b = (*at, *at + n as usize);
            *at = b.1;
            Some(b)
        })
        .collect();
    let values = |name: String| -> pl::PolarsResult<Vec<f64>> {
        Ok(f64s(&joined, &name)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
    };
    let data: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> = (0..no)
        .map(|j| Ok((values(format!("__fa{j}"))?, values(format!("__fb{j}"))?, values(format!("__fab{j}"))?)))
        .collect::<pl::PolarsResult<_>>()?;
    // Bootstrap per output: each resample of the N samples serves every factor and both
    // indices (as in SALib), and Var([A; B]) is computed once per resample.
    let confs: Vec<Vec<(f64, f64)>> = data
        .par_iter()
        .enumerate()
        .map(|(j, (fa, fb, fab))| {
            let Some(&(lo0, hi0)) = bounds.first() else { return Vec::new() };
            let (a, b) = (&fa[lo0..hi0], &fb[lo0..hi0]);
            let n = a.len();
            if n < 2 || bounds.iter().any(|(lo, hi)| hi - lo != n) {
                return vec![(f64::NAN, f64::NAN); k];
            }
            let lo = j * k;
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (lo as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
            // The AB values sample by sample (row j holds every factor's), so that one pass over
            // the samples serves all factors.
            let by_sample: Vec<f64> = (0..n).flat_map(|j| bounds.iter().map(move |&(flo, _)| fab[flo + j])).collect();
            // A resample of n draws with replacement as the count of each sample in it: the sums
            // over the resample are then one pass over the samples drawn, weighted by the counts.
            let mut counts = vec![0u32; n];
            let mut s1 = vec![Vec::with_capacity(RESAMPLES); k];
            let mut st = vec![Vec::with_capacity(RESAMPLES); k];
            let (mut x, mut y) = (vec![0.0; k], vec![0.0; k]);
            for _ in 0..RESAMPLES {
                counts.iter_mut().for_each(|c| *c = 0);
                for _ in 0..n {
                    counts[rng.random_range(0..n)] += 1;
                }
                let (mut sum, mut squares) = (0.0, 0.0);
                x.iter_mut().chain(y.iter_mut()).for_each(|v| *v = 0.0);
                for j in (0..n).filter(|&j| counts[j] > 0) {
                    let c = f64::from(counts[j]);
                    let (aj, bj) = (a[j], b[j]);
                    sum += c * (aj + bj);
                    squares += c * (aj * aj + bj * bj);
                    for ((xf, yf), &abf) in x.iter_mut().zip(y.iter_mut()).zip(&by_sample[j * k..(j + 1) * k]) {
                        let d = abf - aj;
                        *xf += c * bj * d;
                        *yf += c * d * d;
                    }
                }
                let mean = sum / (2 * n) as f64;
                let v = squares / (2 * n) as f64 - mean * mean;
                for f in 0..k {
                    s1[f].push(x[f] / n as f64 / v);
                    st[f].push(y[f] / n as f64 / (2.0 * v));
                }
            }
            let half = |s: &[f64]| {
                let m = s.iter().sum::<f64>() / s.len() as f64;
                Z95 * (s.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (s.len() - 1) as f64).sqrt()
            };
            (0..k).map(|f| (half(&s1[f]), half(&st[f]))).collect()
        })
        .collect();
    for (j, o) in names.outputs.iter().enumerate() {
        let missing = u32s(&health, &format!("missing{j}"))?[0];
        let missing_case = strs(&health, &format!("missing_case{j}"))?[0].clone();
        let (s1n, stn, v) =
            (f64s(&df, &format!("s1_num{j}"))?, f64s(&df, &format!("st_num{j}"))?, f64s(&df, &format!("v{j}"))?);
        for i in 0..k {
            let f = factor[i].as_deref().unwrap_or("");
            if missing > 0 {
                let why = reason(names.cases, missing_case.as_deref(), o);
                let note = format!(
                    "no Sobol' indices: the Saltelli design is coupled and {}",
                    missing_note(missing, total, missing_case.as_deref(), why.as_deref())
                );
                rows.push(o, f, Vec::new(), cases_used, Some(note));
                continue;
            }
            let (s1, st) = match (s1n[i], stn[i], v[i]) {
                (Some(a), Some(b), Some(v)) if v > 0.0 => (Some(a / v), Some(0.5 * b / v)),
                _ => {
                    rows.push(o, f, Vec::new(), cases_used, Some("no Sobol' indices: the output does not vary".into()));
                    continue;
                }
            };
            let conf = confs[j].get(i).copied().unwrap_or((f64::NAN, f64::NAN));
            rows.push(
                o,
                f,
                vec![("s1", s1), ("s1_conf", Some(conf.0)), ("st", st), ("st_conf", Some(conf.1))],
                cases_used,
                None,
            );
        }
    }
    Ok(())
}
