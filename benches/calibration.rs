//! Calibrating the default 2D track (thesis Table 3.1) as `study run studies/hammer.yaml` does:
//! the pads' and the bed's stiffness and damping (four parameters, log space, the bounds of a
//! hammer-test calibration) against two 591-frequency direct receptances (over seat 61 and at
//! mid-span, 20 to 1200 Hz every 2 Hz; the bundled synthetic data, with 2 % noise); four
//! starts, the fitted case's and the calibration's tables written, a fresh results folder each
//! time (no case from the cache), on the machine's cores.

use criterion::{Criterion, criterion_group, criterion_main};
use slabtrack::exec::{Event, RunOptions, run_calibration};
use std::path::Path;

fn calibration(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/hammer.yaml");
    let text = std::fs::read_to_string(&file).unwrap();
    let plan = slabtrack::study::load_str(&text, &file, &slabtrack::output::measured::Disk, None).unwrap();
    let calibrate = || {
        let dir = tempfile::tempdir().unwrap();
        let opts = RunOptions { out_dir: dir.path().join("hammer"), ..RunOptions::default() };
        let report = run_calibration(&plan, &opts, &|_: Event| {}).unwrap();
        assert!(report.succeeded(), "{:?}", report.problems);
        report
    };
    let report = calibrate();
    let fit = report.fit.as_ref().unwrap();
    let stops: Vec<_> = fit.starts.iter().map(|s| (s.iterations, s.stop.describe())).collect();
    eprintln!("calibration_2d: {} case evaluations; starts (iterations, stop): {stops:?}", report.evaluations);
    let mut g = c.benchmark_group("calibration_2d");
    g.sample_size(10);
    g.bench_function("four_parameters_two_591_freq_receptances_4_starts", |b| {
        b.iter(calibrate);
    });
    g.finish();
}

criterion_group!(benches, calibration);
criterion_main!(benches);
