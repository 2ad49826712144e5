//! Writes designs evaluated on test functions with known sensitivity indices, as a study's
//! results folder would hold them (`design.parquet`, `cases.parquet`, `sensitivity.parquet`),
//! for an independent check of the design and the indices against SALib
//! (`scripts/check_sensitivity.py DIR/<folder> --known ishigami|gfun`):
//! Ishigami (Ishigami & Homma 1990; a = 7, b = 0.1, x on [-pi, pi]) and Sobol's G function
//! (Sobol' 1998; a = 0, 1, 4.5, 9, 99, 99, 99, 99, x on [0, 1]), each by Morris and Sobol'.
//!
//! Usage: `sensitivity_functions OUT_DIR`

use slabtrack::model::schema::Value;
use slabtrack::output::parquet::write;
use slabtrack::sensitivity::design::{self, Factor, Mapping};
use slabtrack::sensitivity::evaluate_design;
use std::f64::consts::PI;
use std::path::PathBuf;

/// A test function of the design's values.
type Function<'a> = &'a dyn Fn(&[Value]) -> Vec<f64>;

fn main() {
    let Some(out) = std::env::args().nth(1).map(PathBuf::from) else {
        eprintln!("usage: sensitivity_functions OUT_DIR");
        std::process::exit(2);
    };
    let reals = |v: &[Value]| -> Vec<f64> { v.iter().map(|x| if let Value::Real(x) = x { *x } else { 0.0 }).collect() };
    let factors = |k: usize, from: f64, to: f64| -> Vec<Factor> {
        (1..=k).map(|i| Factor { name: format!("x{i}"), mapping: Mapping::Linear { from, to } }).collect()
    };
    let ishigami = move |v: &[Value]| {
        let x = reals(v);
        vec![x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()]
    };
    let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0];
    let gfun = move |v: &[Value]| {
        vec![reals(v).iter().zip(&a).map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a)).product()]
    };
    let runs: [(&str, design::Design, Function); 4] = [
        ("ishigami_morris", design::morris(&factors(3, -PI, PI), 40, 4, 1), &ishigami),
        ("ishigami_sobol", design::sobol(&factors(3, -PI, PI), 4096, 1), &ishigami),
        ("gfun_morris", design::morris(&factors(8, 0.0, 1.0), 40, 4, 2), &gfun),
        ("gfun_sobol", design::sobol(&factors(8, 0.0, 1.0), 4096, 2), &gfun),
    ];
    for (name, d, f) in runs {
        let dir = out.join(name);
        std::fs::create_dir_all(&dir).expect("create the output folder");
        let (design, cases, idx) = evaluate_design(&d, &["y"], f, 1).expect("indices");
        write(&dir.join("design.parquet"), &design, &[]).expect("write design");
        write(&dir.join("cases.parquet"), &cases, &[]).expect("write cases");
        write(&dir.join("sensitivity.parquet"), &idx.table, &[]).expect("write indices");
        println!("{}: {} points", dir.display(), d.points.len());
    }
}
