//! A 2D study of 54 cases (3 foundation x 3 pad x 2 mesh densities x 3 excitation sets, 301
//! frequencies each) run end to end (planning excluded, tables written) with 1 and 2 worker
//! threads: the wall time and the speed-up of the parallel runner.

use criterion::{Criterion, criterion_group, criterion_main};
use slabtrack::exec::{RunOptions, run_study};

const STUDY: &str = "
study: bench54
analyses:
  track_stiffness: {}
  receptance: {f_max: 1500 Hz, f_step: 5 Hz}
grid:
  foundation.stiffness: [50 MN/m^3, 100 MN/m^3, 200 MN/m^3]
  pads.stiffness: [20 MN/m, 40 MN/m, 80 MN/m]
  mesh.elements_per_bay: [2, 4]
  analyses.receptance.excitations: [[seat], [midspan], [seat, midspan]]
";

fn study(c: &mut Criterion) {
    let plan = slabtrack::study::load_str(
        STUDY,
        std::path::Path::new("bench54.yaml"),
        &slabtrack::output::measured::Disk,
        None,
    )
    .unwrap();
    assert_eq!(plan.cases.len(), 54);
    let dir = tempfile::tempdir().unwrap();
    let mut g = c.benchmark_group("study54");
    g.sample_size(10);
    for threads in [1, 2] {
        let opts = RunOptions {
            out_dir: dir.path().join(format!("j{threads}")),
            threads: Some(threads),
            force: true,
            ..Default::default()
        };
        g.bench_function(format!("threads_{threads}"), |b| b.iter(|| run_study(&plan, &opts, &|_| {}).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, study);
criterion_main!(benches);
