//! The calibration's fit on the finite-element track, through the study runner (`exec::
//! calibrate::CaseModel` over `exec::evaluations::Evaluations`): the 2D track's own direct
//! receptance at known parameters is the measurement, and the fit of the pads' and the bed's
//! stiffness from other values must return them.
//!
//! Model: the default 2D track (thesis Table 3.1, 120 bays, 4 elements per bay), the direct
//! receptance over seat 61 from 50 to 1000 Hz every 10 Hz, the measurement made at pads
//! 60 MN/m and bed 150 MN/m^3 (not the defaults); the fit in log space within [10, 200] MN/m
//! and [20, 800] MN/m^3 from two starts. Noise-free data: the truth within 1e-6 (relative),
//! the residual vanishing there (the stopping rules are 1e-12). A second fit in the same
//! results folder computes no case: every point is the cache's, so a killed calibration
//! resumes where it stopped.
//!
//! Coverage on the FE track itself (a 40-bay track, 2 elements per bay, the direct receptance
//! over seat 21 from 50 to 1000 Hz every 10 Hz): with 2 % multiplicative noise on |H| and
//! 0.02 rad on the phase, over 20 seeds, each stiffness's 95 % interval covers the truth in
//! 17 to 20 of the 20 fits (the binomial range of a true 95 % interval: P(X <= 16) = 1.6 % for
//! X ~ B(20, 0.95)), and every estimate is identified.

use slabtrack::analysis::receptance::Response;
use slabtrack::calibration::{DataSet, Observation, Parameter, Settings, fit};
use slabtrack::exec::calibrate::CaseModel;
use slabtrack::exec::evaluations::Evaluations;
use slabtrack::exec::{Event, RunOptions};
use slabtrack::model::CaseConfig;
use slabtrack::model::analyses::Excitation;
use slabtrack::model::measurement::{MeasuredReceptance, Weights};
use slabtrack::model::schema::{self, Value};
use slabtrack::output::Column;
use std::sync::atomic::{AtomicUsize, Ordering};

fn base() -> CaseConfig {
    let mut c = CaseConfig::default();
    schema::enable_analysis(&mut c, "receptance");
    let r = c.analyses.receptance.as_mut().unwrap();
    (r.excitations, r.f_min, r.f_max, r.f_step) = (vec![Excitation::Seat], 50.0, 1000.0, 10.0);
    schema::centre_on_track(&mut c, &|_| false);
    c
}

/// The direct receptance over the seat of `config`, as a measurement file would give it.
fn measure(evaluations: &Evaluations, config: CaseConfig) -> MeasuredReceptance {
    let result = evaluations.run(&[config]).unwrap().remove(0);
    let slabtrack::exec::runner::Outcome::Done(out) = result.outcome else { panic!("the truth's case failed") };
    let table = &out.tables.iter().find(|(n, _)| n == "receptance").unwrap().1;
    let column = |name: &str| &table.columns.iter().find(|(n, _)| n == name).unwrap().1;
    let Column::Str(response) = column("response") else { panic!("response is not text") };
    let direct: Vec<usize> = (0..table.rows()).filter(|&i| response[i].as_deref() == Some("rail_direct")).collect();
    let f64s = |name: &str| match column(name) {
        Column::F64(v) => direct.iter().map(|&i| v[i].unwrap()).collect::<Vec<f64>>(),
        _ => panic!("{name} is not numeric"),
    };
    MeasuredReceptance {
        freq_hz: f64s("freq_hz"),
        re_m_per_n: f64s("re_m_per_n"),
        im_m_per_n: f64s("im_m_per_n"),
        weights: Weights::Equal,
        sha256: String::new(),
    }
}

#[test]
fn fit_through_the_runner_recovers_the_track_and_resumes_from_the_cache() {
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions { out_dir: dir.path().join("hammer"), threads: Some(2), ..RunOptions::default() };
    let began = AtomicUsize::new(0);
    let on_event = |e: Event| {
        if let Event::Began { .. } = e {
            began.fetch_add(1, Ordering::SeqCst);
        }
    };
    let truth = [60e6, 150e6];
    let paths = ["pads.stiffness", "foundation.stiffness"];
    let defs: Vec<_> = paths.iter().map(|p| schema::find(p).unwrap()).collect();
    let params = vec![
        Parameter { name: paths[0].into(), lower: 10e6, upper: 200e6, log: true, initial: Some(30e6) },
        Parameter { name: paths[1].into(), lower: 20e6, upper: 800e6, log: true, initial: Some(300e6) },
    ];
    let settings = Settings { starts: 2, ..Settings::default() };
    let run = || {
        let evaluations = Evaluations::open("hammer", &opts, &on_event).unwrap();
        let mut truth_case = base();
        for (def, &x) in defs.iter().zip(&truth) {
            (def.set)(&mut truth_case, Value::Real(x));
        }
        let data = vec![DataSet {
            label: "receptance rail_direct seat".into(),
            source: "the truth's case".into(),
            observation: Observation::Receptance {
                response: Response::RailDirect,
                excitation: Excitation::Seat,
                measured: measure(&evaluations, truth_case),
            },
            weight: 1.0,
        }];
        let model = CaseModel::new(base(), defs.clone(), data, &evaluations);
        let result = fit(&model, &params, &settings).unwrap();
        assert!(model.take_failure().is_none());
        (result, evaluations.count())
    };
    let (first, evaluated) = run();
    assert!(first.converged(), "{:?}", first.starts[first.best]);
    for (e, t) in first.estimates.iter().zip(truth) {
        assert!(((e.value - t) / t).abs() < 1e-6, "{}: {} against {t}", e.name, e.value);
        assert!(e.identified(), "{}: {:?}", e.name, e.notes);
    }
    let computed = began.swap(0, Ordering::SeqCst);
    assert!(computed > 0 && computed <= evaluated, "{computed} computed of {evaluated}");
    let (second, _) = run();
    assert_eq!(began.load(Ordering::SeqCst), 0, "the second fit computed cases: it should resume from the cache");
    assert_eq!(second.estimates, first.estimates);
}

/// The small track of the coverage test, its receptance over seat 21 at 96 frequencies.
fn small() -> CaseConfig {
    let mut c = base();
    c.track.geometry.bays = 40;
    c.track.mesh.elements_per_bay = 2;
    let r = c.analyses.receptance.as_mut().unwrap();
    (r.seat, r.f_min, r.f_max, r.f_step) = (21, 50.0, 1000.0, 10.0);
    c
}

#[test]
fn intervals_cover_the_truth_on_the_fe_track_under_noise() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions { out_dir: dir.path().join("coverage"), threads: Some(2), ..RunOptions::default() };
    let quiet = |_: Event| {};
    let evaluations = Evaluations::open("coverage", &opts, &quiet).unwrap();
    let truth = [60e6, 150e6];
    let paths = ["pads.stiffness", "foundation.stiffness"];
    let defs: Vec<_> = paths.iter().map(|p| schema::find(p).unwrap()).collect();
    let mut truth_case = small();
    for (def, &x) in defs.iter().zip(&truth) {
        (def.set)(&mut truth_case, Value::Real(x));
    }
    let exact = measure(&evaluations, truth_case);
    let params = vec![
        Parameter { name: paths[0].into(), lower: 10e6, upper: 200e6, log: true, initial: Some(40e6) },
        Parameter { name: paths[1].into(), lower: 20e6, upper: 800e6, log: true, initial: Some(100e6) },
    ];
    let settings = Settings { starts: 1, ..Settings::default() };
    let mut covered = [0; 2];
    for seed in 0..20u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut noisy = exact.clone();
        for i in 0..noisy.freq_hz.len() {
            let h = faer::c64::new(exact.re_m_per_n[i], exact.im_m_per_n[i]);
            let a: f64 = StandardNormal.sample(&mut rng);
            let p: f64 = StandardNormal.sample(&mut rng);
            let h = faer::c64::from_polar(h.norm() * (0.02 * a).exp(), h.arg() + 0.02 * p);
            (noisy.re_m_per_n[i], noisy.im_m_per_n[i]) = (h.re, h.im);
        }
        let data = vec![DataSet {
            label: "receptance rail_direct seat".into(),
            source: format!("the truth with noise, seed {seed}"),
            observation: Observation::Receptance {
                response: Response::RailDirect,
                excitation: Excitation::Seat,
                measured: noisy,
            },
            weight: 1.0,
        }];
        let model = CaseModel::new(small(), defs.clone(), data, &evaluations);
        let result = fit(&model, &params, &settings).unwrap();
        assert!(result.converged(), "seed {seed}: {:?}", result.starts[0]);
        for (j, (e, t)) in result.estimates.iter().zip(truth).enumerate() {
            assert!(e.identified(), "seed {seed}: {}: {:?}", e.name, e.notes);
            if (e.ci95_low..=e.ci95_high).contains(&t) {
                covered[j] += 1;
            }
        }
    }
    eprintln!("coverage of the 95 % intervals over 20 seeds: {paths:?} {covered:?}");
    for (j, n) in covered.iter().enumerate() {
        assert!((17..=20).contains(n), "{}: the 95 % interval covered the truth in {n} of 20", paths[j]);
    }
}
