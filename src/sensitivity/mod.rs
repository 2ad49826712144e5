//! Sensitivity of a study's summaries to its factors: the designs ([`design`]), the design as a
//! table ([`design_table`], written as `design.parquet`), and the indices, computed with polars
//! from the typed design joined with the cases table (`cases.parquet`): one row per (output,
//! factor), written as `sensitivity.parquet`. No files are touched here.
//!
//! - One at a time ([`oat`]): the least-squares slope dy/dx through the factor's levels and the base
//!   point (the central difference (y+ - y-) / (x+ - x-) for a symmetric step), and the
//!   elasticity (x0 / y0) dy/dx at the base point.
//! - Morris ([`morris`]; Morris 1991; Campolongo et al. 2007): elementary effects EE = (y_k - y_{k-1}) /
//!   Delta_k along each trajectory (Delta_k the signed unit step of the factor changed at step
//!   k), mu = mean EE, mu* = mean |EE|, sigma = std EE (n - 1), in the output's unit per unit
//!   of the normalised factor, and mu*, sigma divided by the output's range over the design.
//!   The confidence half-width of mu* is 1.96 times its bootstrap standard error, in closed form
//!   (the limit of infinitely many resamples of the r effects: s / sqrt(r), s the population
//!   standard deviation of |EE|), where SALib (Herman & Usher, JOSS 2 (2017) 97) draws 100.
//! - Sobol' ([`sobol`], [`bootstrap`]; Saltelli et al. 2010): with y centred on its mean over all N (k + 2) points and
//!   V = Var([y_A; y_B]), S1_i = mean(y_B (y_ABi - y_A)) / V (Saltelli 2010, Table 2 (b)) and
//!   ST_i = mean((y_A - y_ABi)^2) / (2 V) (Jansen 1999), with bootstrap confidence half-widths
//!   over the N samples (1.96 standard deviations of 100 resamples, each shared by every factor
//!   and both indices, as in SALib).
//!
//! A missing value (a failed case, or a summary its case could not find) never disappears: a
//! one-at-a-time or Morris index that needs it is left empty and its note says how many values
//! are missing and why; the Saltelli design is coupled, so an output with any missing value
//! gets no Sobol' index at all.

pub mod bootstrap;
pub mod design;
pub mod error;
pub mod morris;
pub mod oat;
pub mod sobol;

pub use error::{Error, Result};

use crate::model::schema::{self, Kind, Value};
use crate::results::table::{Column, Scalar, Table};
use design::{Design, Matrix, Method, Role};
use polars::prelude::{self as pl, IntoLazy, col, lit};

/// Standard normal quantile of 0.975: half-widths of 95 % intervals.
const Z95: f64 = 1.959_963_984_540_054;

/// Columns of `cases` that are counts of the model or bookkeeping, not results to analyse.
const NOT_OUTPUTS: &[&str] = &[
    "case_index",
    "elapsed_s",
    "error",
    "error_kind",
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

/// The indices of `design` for the summaries of `cases` (the `cases.parquet` table; design
/// point p is the case with `case_index` = `case_of_point[p]`): `outputs` or, by default,
/// every numeric summary. `seed` seeds the bootstrap.
pub fn indices(
    design: &Design,
    case_of_point: &[usize],
    cases: &Table,
    outputs: Option<&[String]>,
    seed: u64,
) -> Result<Indices> {
    let known = numeric_outputs(cases);
    let (names, unknown_outputs): (Vec<String>, Vec<String>) = match outputs {
        None => (known.clone(), Vec::new()),
        Some(list) => list.iter().cloned().partition(|o| known.contains(o)),
    };
    let factors = &design.factors;
    let mut rows = Rows::default();
    for o in &unknown_outputs {
        for f in factors {
            let note = format!("`{o}` is not a numeric summary of this study (known: {})", known.join(", "));
            rows.push(o, f, Vec::new(), 0, Some(note));
        }
    }
    if !names.is_empty() {
        let design_lf = keyed(design, case_of_point)?.lazy();
        let cases_lf = frame(cases)?.lazy();
        let values = long_values(&cases_lf, &names)?;
        let join = |d: pl::LazyFrame| {
            d.join(values.clone(), [col("case_index")], [col("case_index")], pl::JoinArgs::new(pl::JoinType::Inner))
        };
        let names = Names { outputs: &names, factors, cases };
        match design.method {
            Method::Oat => oat::oat(join(design_lf), &names, &mut rows)?,
            Method::Morris => morris::morris(design_lf, cases_lf, &names, &mut rows)?,
            Method::Sobol => sobol::sobol(design_lf, cases_lf, &names, &mut rows, seed)?,
        }
    }
    Ok(Indices { table: rows.table(design.method.name()), unknown_outputs })
}

/// A parameter value as a number (none for a choice).
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Real(x) => Some(*x),
        Value::Int(i) => Some(*i as f64),
        _ => None,
    }
}

/// The design columns a method reads, one row per design point, with integer keys for the
/// joins and group-bys (the factor's index; the matrix A = 0, B = 1, AB_i = 2).
fn keyed(d: &Design, case_of_point: &[usize]) -> pl::PolarsResult<pl::DataFrame> {
    let case_index = Column::I64(case_of_point.iter().map(|&c| Some(c as i64)).collect());
    let mut t = Table::default();
    let index = |i: Option<usize>| i.map(|i| i as i64);
    match d.method {
        Method::Oat => {
            let centre = &d.points[0].values;
            let (mut factor, mut x, mut x0) = (Vec::new(), Vec::new(), Vec::new());
            for p in &d.points {
                let Role::Oat { factor: f, .. } = p.role else { continue };
                factor.push(index(f));
                x.push(f.and_then(|f| number(&p.values[f])));
                x0.push(f.and_then(|f| number(&centre[f])));
            }
            t = t
                .with("case_index", case_index)
                .with("factor", Column::I64(factor))
                .with("x", Column::F64(x))
                .with("x0", Column::F64(x0));
        }
        Method::Morris => {
            let (mut trajectory, mut step, mut factor, mut taken) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for p in &d.points {
                let Role::Morris { trajectory: tr, step: st, factor: f, taken: tk, .. } = p.role else { continue };
                trajectory.push(Some(tr as i64));
                step.push(Some(st as i64));
                factor.push(index(f));
                taken.push(f.map(|_| tk));
            }
            t = t
                .i64("point", (0..d.points.len() as i64).collect())
                .with("case_index", case_index)
                .with("trajectory", Column::I64(trajectory))
                .with("step", Column::I64(step))
                .with("factor", Column::I64(factor))
                .with("delta_taken", Column::F64(taken));
        }
        Method::Sobol => {
            let (mut matrix, mut sample, mut factor) = (Vec::new(), Vec::new(), Vec::new());
            for p in &d.points {
                let Role::Sobol { matrix: m, sample: j } = p.role else { continue };
                let (key, f) = match m {
                    Matrix::A => (0, None),
                    Matrix::B => (1, None),
                    Matrix::Ab(i) => (2, Some(i)),
                };
                matrix.push(Some(key));
                sample.push(Some(j as i64));
                factor.push(index(f));
            }
            t = t
                .with("case_index", case_index)
                .with("matrix", Column::I64(matrix))
                .with("sample", Column::I64(sample))
                .with("factor", Column::I64(factor));
        }
    }
    frame(&t)
}

/// The design of a sensitivity study as a table (`design.parquet`): one row per design point
/// with its case, its role in the design, its unit coordinates (`x_unit.<factor>`, Morris and
/// Sobol') and values (`x.<factor>`, SI; empty for a choice).
pub fn design_table(d: &Design, case_ids: &[String], case_indices: &[usize]) -> Table {
    let n = d.points.len();
    let name = |i: Option<usize>| i.map(|i| d.factors[i].clone());
    let mut t = Table::default()
        .i64("point", (0..n as i64).collect())
        .str("case_id", case_ids.to_vec())
        .i64("case_index", case_indices.iter().map(|&c| c as i64).collect())
        .str("method", vec![d.method.name().to_string(); n]);
    let roles = d.points.iter().map(|p| p.role);
    match d.method {
        Method::Oat => {
            let (mut factor, mut level, mut x, mut x0) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let centre = &d.points[0].values;
            for p in &d.points {
                let Role::Oat { factor: f, level: l } = p.role else { continue };
                factor.push(name(f));
                level.push(Some(l as i64));
                x.push(f.and_then(|f| number(&p.values[f])));
                x0.push(f.and_then(|f| number(&centre[f])));
            }
            t = t
                .with("factor", Column::Str(factor))
                .with("level", Column::I64(level))
                .with("x", Column::F64(x))
                .with("x0", Column::F64(x0));
        }
        Method::Morris => {
            let (mut tr, mut st, mut factor, mut delta, mut taken) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for r in roles {
                let Role::Morris { trajectory, step, factor: f, delta: dl, taken: tk } = r else { continue };
                tr.push(Some(trajectory as i64));
                st.push(Some(step as i64));
                factor.push(name(f));
                delta.push(f.map(|_| dl));
                taken.push(f.map(|_| tk));
            }
            t = t
                .with("trajectory", Column::I64(tr))
                .with("step", Column::I64(st))
                .with("factor", Column::Str(factor))
                .with("delta", Column::F64(delta))
                .with("delta_taken", Column::F64(taken))
                .with("levels", Column::I64(vec![d.levels.map(|l| l as i64); n]));
        }
        Method::Sobol => {
            let (mut matrix, mut sample, mut factor) = (Vec::new(), Vec::new(), Vec::new());
            for r in roles {
                let Role::Sobol { matrix: m, sample: j } = r else { continue };
                let (label, f) = match m {
                    Matrix::A => ("A", None),
                    Matrix::B => ("B", None),
                    Matrix::Ab(i) => ("AB", Some(i)),
                };
                matrix.push(Some(label.to_string()));
                sample.push(Some(j as i64));
                factor.push(name(f));
            }
            t = t
                .with("matrix", Column::Str(matrix))
                .with("sample", Column::I64(sample))
                .with("factor", Column::Str(factor));
        }
    }
    if d.method != Method::Oat {
        for (i, f) in d.factors.iter().enumerate() {
            t = t.f64(&format!("x_unit.{f}"), d.points.iter().map(|p| p.unit[i]).collect());
        }
    }
    for (i, f) in d.factors.iter().enumerate() {
        t = t.with(&format!("x.{f}"), Column::F64(d.points.iter().map(|p| number(&p.values[i])).collect()));
    }
    t
}

/// A design evaluated outside a study (a test function, another program's model): `f` gives
/// the outputs `names` at each point's values; returns the design table, a cases table (one
/// case per point, ids `p<point>`) and the indices, as a study would write them.
pub fn evaluate_design(
    d: &Design,
    names: &[&str],
    f: impl Fn(&[Value]) -> Vec<f64>,
    seed: u64,
) -> Result<(Table, Table, Indices)> {
    let ids: Vec<String> = (0..d.points.len()).map(|i| format!("p{i}")).collect();
    let points: Vec<usize> = (0..d.points.len()).collect();
    let design = design_table(d, &ids, &points);
    let records: Vec<Vec<(String, Scalar)>> = d
        .points
        .iter()
        .zip(&ids)
        .enumerate()
        .map(|(i, (p, id))| {
            let mut rec = vec![
                ("case_id".to_string(), Scalar::Str(id.clone())),
                ("case_index".to_string(), Scalar::I64(i as i64)),
                ("status".into(), Scalar::Str("ok".into())),
            ];
            rec.push(("error".into(), Scalar::Null));
            rec.extend(names.iter().zip(f(&p.values)).map(|(n, y)| (n.to_string(), Scalar::F64(y))));
            rec
        })
        .collect();
    let cases = Table::from_records(&records);
    let idx = indices(d, &points, &cases, None, seed)?;
    Ok((design, cases, idx))
}
