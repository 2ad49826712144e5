//! One at a time: per (output, factor), the least-squares slope dy/dx through the factor's
//! levels and the base point (the central difference (y+ - y-) / (x+ - x-) for a symmetric
//! step), and the elasticity (x0 / y0) dy/dx at the base point.

use super::{Names, Rows, f64s, missing_note, reason, strs, u32s};
use polars::prelude::{self as pl, col};

/// One-at-a-time: per (output, factor), the slope through the levels and the base point.
pub(super) fn oat(joined: pl::LazyFrame, names: &Names, rows: &mut Rows) -> pl::PolarsResult<()> {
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
