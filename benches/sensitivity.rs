//! Index computation of a large sensitivity study: 10^5 design points x 30 outputs (test
//! functions of the unit coordinates), Morris (9091 trajectories of 10 factors) and Sobol'
//! (N = 8333, 10 factors), each timed `SLABTRACK_RUNS` times (default 5), medians printed.
//! What is timed is `sensitivity::indices`: polars joins, sorts, windows and group-bys
//! over 3 x 10^6 (point, output) rows, and the bootstrap of the intervals.

use slabtrack::model::schema::Value;
use slabtrack::sensitivity::design::{self, Factor, Mapping};
use slabtrack::sensitivity::evaluate_design;
use slabtrack::sensitivity::indices;
use std::time::Instant;

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let runs: usize = std::env::var("SLABTRACK_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    let factors: Vec<Factor> =
        (0..10).map(|i| Factor { name: format!("x{i}"), mapping: Mapping::Linear { from: 0.0, to: 1.0 } }).collect();
    let names: Vec<String> = (0..30).map(|j| format!("y{j}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let f = |v: &[Value]| -> Vec<f64> {
        let x: Vec<f64> = v.iter().map(|x| if let Value::Real(x) = x { *x } else { 0.0 }).collect();
        (0..30).map(|j| x.iter().enumerate().map(|(i, xi)| ((i + j) % 7) as f64 * xi * xi + xi).sum()).collect()
    };
    for (name, d) in [("morris", design::morris(&factors, 9091, 4, 1)), ("sobol", design::sobol(&factors, 8333, 1))] {
        let (_, cases30, _) = evaluate_design(&d, &refs, f, 1).expect("design");
        let mut times = Vec::new();
        for _ in 0..runs {
            let t = Instant::now();
            let idx = indices(&d, &(0..d.points.len()).collect::<Vec<_>>(), &cases30, None, 1).expect("indices");
            times.push(t.elapsed().as_secs_f64());
            assert_eq!(idx.table.rows(), 300);
        }
        times.sort_by(f64::total_cmp);
        println!(
            "{name:<8} {} points x 30 outputs: median {:.3} s (runs {times:.3?})",
            d.points.len(),
            times[times.len() / 2]
        );
    }
}
