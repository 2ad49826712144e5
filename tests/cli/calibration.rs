//! Calibration studies as a user runs them: the fit, its tables and what `study summary`
//! prints, fine-tuning from another study's case, exit 1 for a fit that did not converge, and
//! every bad input refused with its line and parameter path.

use super::*;

/// A small 2D track (40 bays, 2 elements per bay) whose receptance over seat 21 costs
/// milliseconds: the "measurement" is this track at pads 60 MN/m and bed 150 MN/m^3.
const TRUTH: &str = "study: truth
model: track2d
base:
  geometry: {bays: 40}
  mesh: {elements_per_bay: 2}
  pads: {stiffness: 60 MN/m}
  foundation: {stiffness: 150 MN/m^3}
analyses:
  track_stiffness: {first_seat: 19, last_seat: 23}
  receptance: {seat: 21, f_min: 50 Hz, f_max: 1000 Hz, f_step: 10 Hz}
";

const HEAD: &str = "study: fit
model: track2d
base:
  geometry: {bays: 40}
  mesh: {elements_per_bay: 2}
analyses:
  track_stiffness: {first_seat: 19, last_seat: 23}
  receptance: {seat: 21, f_min: 50 Hz, f_max: 1000 Hz, f_step: 10 Hz}
";

/// Runs the truth study in `dir/truth` and writes its direct receptance over the seat as a
/// measurement file `dir/seat.csv` (polar form, phase in degrees).
fn truth(dir: &Path) {
    write_spec(dir, "truth.yaml", TRUTH);
    let o = study(&["run", "truth.yaml", "--out", "truth", "-q"], dir);
    assert!(o.status.success(), "{}", text(&o));
    let r = read(&dir.join("truth/receptance.parquet"));
    let col = |n: &str| r.column(n).unwrap().clone();
    let (resp, exc, f, a, p) =
        (col("response"), col("excitation"), col("freq_hz"), col("abs_m_per_n"), col("phase_rad"));
    let mut csv = String::from("# the truth study's receptance\nfreq_hz,abs_m_per_n,phase_deg\n");
    for i in 0..r.height() {
        if resp.str().unwrap().get(i) == Some("rail_direct") && exc.str().unwrap().get(i) == Some("seat") {
            let (f, a, p) =
                (f.f64().unwrap().get(i).unwrap(), a.f64().unwrap().get(i).unwrap(), p.f64().unwrap().get(i).unwrap());
            csv += &format!("{f},{a:e},{}\n", p.to_degrees());
        }
    }
    std::fs::write(dir.join("seat.csv"), csv).unwrap();
}

fn f64_of(df: &DataFrame, column: &str, row: usize) -> f64 {
    df.column(column).unwrap().f64().unwrap().get(row).unwrap()
}

/// Noise-free data of the product's own track: the fit returns the truth (1e-6 relative, the
/// phase written with 15 digits), writes the five calibration tables and the fitted case's,
/// `study summary` prints the estimates, and a rerun computes no case (the cache answers).
#[test]
fn calibration_recovers_the_truth_and_writes_its_tables() {
    let dir = tempfile::tempdir().unwrap();
    truth(dir.path());
    let spec = format!(
        "{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n\
         \x20   foundation.stiffness: {{from: 20 MN/m^3, to: 800 MN/m^3}}\n  data:\n\
         \x20   - {{kind: receptance, excitation: seat, file: seat.csv, f_min: 60 Hz}}\n  starts: 2\n"
    );
    write_spec(dir.path(), "fit.yaml", &spec);
    let o = study(&["check", "fit.yaml"], dir.path());
    assert!(
        text(&o).contains("calibration of 2 parameter(s) against 1 data set(s) (190 residuals), 2 start(s)"),
        "{}",
        text(&o)
    );
    let o = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("calibration converged"), "{}", text(&o));
    let out = dir.path().join("out");
    let c = read(&out.join("calibration.parquet"));
    assert_eq!(c.height(), 2);
    for (row, truth) in [(0, 60e6), (1, 150e6)] {
        let v = f64_of(&c, "value", row);
        assert!(((v - truth) / truth).abs() < 1e-6, "row {row}: {v} against {truth}");
    }
    assert_eq!(c.column("unit").unwrap().str().unwrap().get(1), Some("N/m^3"));
    for name in ["calibration_correlation", "calibration_iterations", "calibration_residuals", "calibration_starts"] {
        assert!(read(&out.join(format!("{name}.parquet"))).height() > 0, "{name}");
    }
    // The fitted case's own tables, as any case writes them.
    let cases = read(&out.join("cases.parquet"));
    assert_eq!(cases.height(), 1);
    assert!(((f64_of(&cases, "pads.stiffness", 0) - 60e6) / 60e6).abs() < 1e-6);
    assert!(read(&out.join("receptance.parquet")).height() > 0);
    let residuals = read(&out.join("calibration_residuals.parquet"));
    assert_eq!(residuals.height(), 190);
    let s = study(&["summary", "out"], dir.path());
    assert!(s.status.success() && text(&s).contains("calibration.parquet: the fitted parameters"), "{}", text(&s));
    let before = cache_entries(&out);
    let again = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert!(again.status.success(), "{}", text(&again));
    assert_eq!(cache_entries(&out), before, "the rerun computed new cases");
    assert_eq!(read(&out.join("calibration.parquet")), c);
}

/// Fine-tuning from another study's case: the truth study's track stiffness as the
/// measurement. Alone it cannot separate the pads from the bed (they act in series under a
/// static load), so with a small noise the estimates come with their note, never as a
/// confident fit; `study run` warns of it.
#[test]
fn track_stiffness_alone_flags_pads_and_bed_as_not_identified() {
    let dir = tempfile::tempdir().unwrap();
    truth(dir.path());
    let spec = format!(
        "{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n\
         \x20   foundation.stiffness: {{from: 20 MN/m^3, to: 800 MN/m^3}}\n  data:\n\
         \x20   - {{kind: track_stiffness, from_study: truth, case: 0}}\n"
    );
    write_spec(dir.path(), "fit.yaml", &spec);
    let o = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert!(text(&o).contains("warning: pads.stiffness: not identified"), "{}", text(&o));
    let c = read(&out_of(dir.path()).join("calibration.parquet"));
    let notes = c.column("note").unwrap().str().unwrap().clone();
    for row in 0..2 {
        assert!(notes.get(row).is_some_and(|n| n.contains("not identified")), "{:?}", notes.get(row));
    }
}

fn out_of(dir: &Path) -> PathBuf {
    dir.join("out")
}

/// A fit stopped by its iteration limit is not a result: exit 1, and the reason on stderr.
#[test]
fn a_fit_that_does_not_converge_exits_1_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    truth(dir.path());
    let spec = format!(
        "{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n  data:\n\
         \x20   - {{kind: receptance, excitation: seat, file: seat.csv}}\n  starts: 1\n  max_iterations: 1\n"
    );
    write_spec(dir.path(), "fit.yaml", &spec);
    let o = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("start 0: iteration limit reached (not converged)"), "{}", text(&o));
    let estimates = read(&dir.path().join("out/calibration.parquet"));
    let note = estimates.column("note").unwrap().str().unwrap().get(0).unwrap_or("").to_string();
    assert!(note.starts_with("the fit did not converge"), "{note}");
    let starts = read(&dir.path().join("out/calibration_starts.parquet"));
    assert_eq!(starts.column("stop").unwrap().str().unwrap().get(0), Some("max_iterations"));
    for command in
        [&["collect", "fit.yaml"][..], &["slurm", "fit.yaml", "--shards", "4"], &["run", "fit.yaml", "--shard", "0/2"]]
    {
        let o = study(command, dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("is a calibration"), "{}", text(&o));
    }
    // One task on a cluster: no array, no shard, the run with the task's CPUs.
    let o = study(&["slurm", "fit.yaml", "--shards", "1", "--out", "cluster"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let script = String::from_utf8_lossy(&o.stdout);
    assert!(
        !script.contains("--array") && !script.contains("--shard") && script.contains("-j \"$SLURM_CPUS_PER_TASK\""),
        "{script}"
    );
}

/// Every bad input of a calibration is refused before any case runs, with the file, line,
/// parameter path and what is allowed: the measured file missing, empty, unsorted, with NaN
/// or with the wrong columns; a band that misses the sweep or the data; a frequency off the
/// sweep; a parameter no analysis reads, or bounds of the wrong dimension or without a unit; a
/// data kind without its analysis; `calibrate` beside `grid`; another study's missing case.
#[test]
fn bad_calibration_input_is_located() {
    let dir = tempfile::tempdir().unwrap();
    truth(dir.path());
    let files = [
        ("empty.csv", ""),
        ("unsorted.csv", "freq_hz,abs_m_per_n,phase_rad\n100,1e-9,0\n90,1e-9,0\n"),
        ("nan.csv", "freq_hz,re_m_per_n,im_m_per_n\n100,1e-9,0\n110,NaN,0\n"),
        ("columns.csv", "f,abs\n100,1e-9\n"),
        ("high.csv", "freq_hz,abs_m_per_n,phase_rad\n1100,1e-9,0\n1200,1e-9,0\n"),
        ("off.csv", "freq_hz,abs_m_per_n,phase_rad\n55,1e-9,0\n65,1e-9,0\n"),
    ];
    for (name, body) in files {
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    let data = |set: &str| {
        format!(
            "{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n  data:\n    - {set}\n"
        )
    };
    let cases: Vec<(String, Vec<&str>)> = vec![
        (data("{kind: receptance, excitation: seat, file: missing.csv}"), vec!["line 13", "calibrate.data[0].file", "missing.csv", "cannot read"]),
        (data("{kind: receptance, excitation: seat, file: empty.csv}"), vec!["calibrate.data[0].file", "empty"]),
        (data("{kind: receptance, excitation: seat, file: unsorted.csv}"), vec!["unsorted.csv: line 3", "not greater"]),
        (data("{kind: receptance, excitation: seat, file: nan.csv}"), vec!["nan.csv: line 3", "re_m_per_n `NaN`"]),
        (data("{kind: receptance, excitation: seat, file: columns.csv}"), vec!["columns.csv: line 1", "`f`"]),
        (data("{kind: receptance, excitation: seat, file: high.csv}"), vec!["do not overlap the receptance's sweep [50, 1000] Hz"]),
        (data("{kind: receptance, excitation: seat, file: seat.csv, f_min: 2 kHz}"), vec!["calibrate.data[0]", "holds 0 of the measured frequencies"]),
        (data("{kind: receptance, excitation: seat, file: off.csv}"), vec!["55 Hz is not on the receptance's sweep"]),
        (data("{kind: receptance, excitation: midspan, file: seat.csv, x_min: 1 m}"), vec!["calibrate.data[0].x_min", "does not apply"]),
        (data("{kind: receptance, excitation: seat, from_study: truth, case: 4}"), vec!["calibrate.data[0].from_study", "no case 4"]),
        (data("{kind: modal, file: seat.csv}"), vec!["calibrate.data[0].kind", "`modal` is not one of receptance, track_stiffness"]),
        (
            format!("{HEAD}calibrate:\n  parameters:\n    vehicle.speed: {{from: 10 m/s, to: 90 m/s}}\n  data:\n    - {{kind: track_stiffness, file: k.csv}}\n"),
            vec!["calibrate.parameters.vehicle.speed", "no requested analysis reads it"],
        ),
        (
            format!("{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m^3, to: 200 MN/m}}\n  data:\n    - {{kind: track_stiffness, file: k.csv}}\n"),
            vec!["line 11", "calibrate.parameters.pads.stiffness.from", "expected N/m"],
        ),
        (
            format!("{HEAD}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10, to: 200 MN/m}}\n  data:\n    - {{kind: track_stiffness, file: k.csv}}\n"),
            vec!["calibrate.parameters.pads.stiffness.from", "need their unit"],
        ),
        (
            "study: fit\nmodel: track2d\nanalyses:\n  receptance: {}\ncalibrate:\n  parameters:\n    pads.stiffness: {from: 10 MN/m, to: 200 MN/m}\n  data:\n    - {kind: track_stiffness, file: k.csv}\n".to_string(),
            vec!["line 9", "calibrate.data[0].kind", "needs `analyses.track_stiffness`"],
        ),
        (
            format!("{}grid:\n  pads.damping: [1 kN s/m, 2 kN s/m]\n", data("{kind: receptance, excitation: seat, file: seat.csv}")),
            vec!["line 14", "`grid`", "cannot be combined with `calibrate:`"],
        ),
    ];
    for (spec, words) in cases {
        write_spec(dir.path(), "bad.yaml", &spec);
        let o = study(&["check", "bad.yaml"], dir.path());
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{spec}\n{t}");
        assert!(t.contains("bad.yaml:"), "{t}");
        assert!(words.iter().all(|w| t.contains(w)), "{spec}\nexpected {words:?} in:\n{t}");
    }
}

/// A bogie over a rough rail (ISO 3095 spectrum, seed 3) on the small track at 200 km/h: the
/// "instrumented wheelset" is the leading wheel of the track at pads 60 MN/m.
const ROUGH: &str = "model: track2d
base:
  geometry: {bays: 40}
  mesh: {elements_per_bay: 2}
  vehicle: {speed: 200 km/h}
  irregularity: {kind: iso3095, seed: 3}
analyses:
  contact: {distance: 12 m, method: direct}
";

/// The wheel force measured against position (a CSV file written from the truth's run) fits the
/// pad stiffness back to 60 MN/m (1e-6) on its one-third-octave band RMS from 20 to 1000 Hz,
/// without any phase alignment; a speed other than the model's, and a band without its ends,
/// are refused before anything runs.
#[test]
fn a_measured_wheel_force_fits_the_pads_on_its_band_rms() {
    let dir = tempfile::tempdir().unwrap();
    write_spec(
        dir.path(),
        "truth.yaml",
        &format!(
            "study: truth\n{}",
            ROUGH.replace("mesh: {elements_per_bay: 2}", "mesh: {elements_per_bay: 2}\n  pads: {stiffness: 60 MN/m}")
        ),
    );
    let o = study(&["run", "truth.yaml", "--out", "truth", "-q"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let c = read(&dir.path().join("truth/contact_force.parquet"));
    let (w, x, f) =
        (c.column("wheelset").unwrap().clone(), c.column("x_m").unwrap().clone(), c.column("force_n").unwrap().clone());
    let mut csv = String::from("# the leading wheel\nx_m,force_n\n");
    for i in 0..c.height() {
        if w.i64().unwrap().get(i) == Some(1) {
            csv += &format!("{:.6},{:e}\n", x.f64().unwrap().get(i).unwrap(), f.f64().unwrap().get(i).unwrap());
        }
    }
    std::fs::write(dir.path().join("wheel.csv"), csv).unwrap();
    let fit = |data: &str| {
        format!(
            "study: fit\n{ROUGH}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n  data:\n    - {data}\n  starts: 2\n"
        )
    };
    write_spec(
        dir.path(),
        "fit.yaml",
        &fit("{kind: contact_force, file: wheel.csv, speed: 200 km/h, f_min: 20 Hz, f_max: 1000 Hz}"),
    );
    let o = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let est = read(&dir.path().join("out/calibration.parquet"));
    let v = f64_of(&est, "value", 0);
    assert!(((v - 60e6) / 60e6).abs() < 1e-6, "{v}");
    let r = read(&dir.path().join("out/calibration_residuals.parquet"));
    assert_eq!(r.height(), 17, "the bands 20 to 1000 Hz");
    for (data, words) in [
        (
            "{kind: contact_force, file: wheel.csv, speed: 250 km/h, f_min: 20 Hz, f_max: 1000 Hz}",
            &["calibrate.data[0].speed", "vehicle.speed"][..],
        ),
        (
            "{kind: contact_force, file: wheel.csv, speed: 200 km/h, f_max: 1000 Hz}",
            &["calibrate.data[0].f_min", "missing"],
        ),
        (
            "{kind: contact_force, file: wheel.csv, speed: 200 km/h, f_min: 20 Hz, f_max: 8 kHz}",
            &["calibrate.data[0].f_max", "Nyquist"],
        ),
        (
            "{kind: contact_force, file: wheel.csv, speed: 200 km/h, f_min: 1 Hz, f_max: 100 Hz}",
            &["calibrate.data[0].f_min", "holds no measured force"],
        ),
    ] {
        write_spec(dir.path(), "bad.yaml", &fit(data));
        let o = study(&["check", "bad.yaml"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{data}: {}", text(&o));
        assert!(words.iter().all(|w| text(&o).contains(w)), "{data}: {}", text(&o));
    }
}

/// Measured natural frequencies and damping ratios (three well-separated complex modes of the
/// truth's track, written to a file) fit the pad stiffness and damping back to the truth (1e-6): each measured
/// mode is paired with the model's nearest; a mode above `modes.f_max` is refused.
#[test]
fn measured_modes_fit_the_pads() {
    let dir = tempfile::tempdir().unwrap();
    let track = "model: track2d\nbase:\n  geometry: {bays: 20}\n  mesh: {elements_per_bay: 2}\n  modes: {f_max: 400 Hz}\nanalyses:\n  modes: {}\n";
    let truth = format!(
        "study: truth\n{}",
        track.replace("  modes: {f_max", "  pads: {stiffness: 60 MN/m, damping: 15 kN s/m}\n  modes: {f_max")
    );
    write_spec(dir.path(), "truth.yaml", &truth);
    let o = study(&["run", "truth.yaml", "--out", "truth", "-q"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let m = read(&dir.path().join("truth/modes.parquet"));
    let (kind, f, z) = (
        m.column("kind").unwrap().clone(),
        m.column("freq_hz").unwrap().clone(),
        m.column("damping_ratio").unwrap().clone(),
    );
    let mut complex: Vec<(f64, f64)> = (0..m.height())
        .filter(|&i| kind.str().unwrap().get(i) == Some("complex"))
        .map(|i| (f.f64().unwrap().get(i).unwrap(), z.f64().unwrap().get(i).unwrap()))
        .collect();
    complex.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Three modes of the lowest branch, well apart (the 20-bay track's modes come in close
    // pairs higher up, where the nearest mode is not a stable pairing).
    let picked = [complex[0], complex[4], complex[8]];
    let csv: String = picked.iter().map(|(f, z)| format!("{f:.15e},{z:.15e}\n")).collect();
    std::fs::write(dir.path().join("modes.csv"), format!("freq_hz,damping_ratio\n{csv}")).unwrap();
    let fit = |data: &str| {
        format!(
            "study: fit\n{track}calibrate:\n  parameters:\n    pads.stiffness: {{from: 10 MN/m, to: 200 MN/m}}\n    pads.damping: {{from: 1 kN s/m, to: 100 kN s/m}}\n  data:\n    - {data}\n  starts: 2\n"
        )
    };
    write_spec(dir.path(), "fit.yaml", &fit("{kind: modes, file: modes.csv}"));
    let o = study(&["run", "fit.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let est = read(&dir.path().join("out/calibration.parquet"));
    for (row, truth) in [(0, 60e6), (1, 15e3)] {
        let v = f64_of(&est, "value", row);
        assert!(((v - truth) / truth).abs() < 1e-6, "row {row}: {v} against {truth}");
    }
    std::fs::write(dir.path().join("high.csv"), "freq_hz\n450\n").unwrap();
    write_spec(dir.path(), "bad.yaml", &fit("{kind: modes, file: high.csv}"));
    let o = study(&["check", "bad.yaml"], dir.path());
    assert!(o.status.code() == Some(2) && text(&o).contains("not below `modes.f_max` = 400 Hz"), "{}", text(&o));
}
