//! Drives the `study` binary as a user would: runs bundled studies, reads the tables back with
//! polars, and feeds it bad study files, asserting the messages.

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn study(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).current_dir(dir).output().expect("binary runs")
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
        .finish()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn smoke_study_writes_tables_that_polars_reads() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let out = dir.path().join("out");

    let cases = read(&out.join("cases.parquet"));
    assert_eq!(cases.height(), 2);
    for col in [
        "case_id",
        "case_index",
        "foundation.stiffness",
        "pads.stiffness",
        "status",
        "elapsed_s",
        "stiffness_min_n_per_m",
        "stiffness_max_n_per_m",
        "stiffness_mean_n_per_m",
        "receptance_peak1_hz",
        "pinned_pinned_hz",
    ] {
        assert!(cases.column(col).is_ok(), "cases.parquet lacks {col}: {:?}", cases.get_column_names());
    }
    let kf = cases.column("foundation.stiffness").unwrap().f64().unwrap();
    assert_eq!((kf.get(0), kf.get(1)), (Some(50e6), Some(200e6)));
    let kmean = cases.column("stiffness_mean_n_per_m").unwrap().f64().unwrap();
    assert!(kmean.get(1).unwrap() > kmean.get(0).unwrap(), "stiffer foundation, stiffer track");
    let status = cases.column("status").unwrap().str().unwrap();
    assert!((0..status.len()).all(|i| status.get(i) == Some("ok")));

    // 40 bays x 2 elements: seats 19..23 span 8 elements, 9 rail nodes per case.
    let ts = read(&out.join("track_stiffness.parquet"));
    assert_eq!(ts.height(), 2 * 9);
    assert_eq!(
        ts.get_column_names().iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        ["case_id", "x_m", "stiffness_n_per_m"]
    );

    // 2 cases x 2 excitations x 2 responses x 121 frequencies (0..1200 Hz by 10).
    let r = read(&out.join("receptance.parquet"));
    assert_eq!(r.height(), 2 * 2 * 2 * 121);
    for col in ["case_id", "response", "excitation", "freq_hz", "re_m_per_n", "im_m_per_n", "abs_m_per_n", "phase_rad"]
    {
        assert!(r.column(col).is_ok(), "receptance.parquet lacks {col}");
    }
    let f = read(&out.join("foundation.parquet"));
    assert_eq!(f.height(), 2 * 81);
    assert!(out.join("manifest.json").exists());
    assert!(!std::fs::read_dir(&out).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));
}

fn bad(spec: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.yaml");
    std::fs::write(&file, spec).unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    text(&o)
}

const HEAD: &str = "study: t\nmodel: track2d\nanalyses:\n  track_stiffness: {}\n";

#[test]
fn unknown_key_is_reported_with_location_and_suggestion() {
    let msg = bad(&format!("{HEAD}base:\n  pads:\n    stifness: 40 MN/m\n"));
    assert!(msg.contains("bad.yaml:line 7, column 5"), "{msg}");
    assert!(msg.contains("`base.pads.stifness`") && msg.contains("did you mean `stiffness`"), "{msg}");
}

#[test]
fn wrong_dimension_is_rejected() {
    let msg = bad(&format!("{HEAD}base:\n  pads: {{stiffness: 40 MN}}\n"));
    assert!(
        msg.contains("line 6") && msg.contains("base.pads.stiffness") && msg.contains("dimension N, expected N/m"),
        "{msg}"
    );
}

#[test]
fn non_physical_values_name_the_allowed_range() {
    let msg = bad(&format!(
        "{HEAD}base:\n  foundation: {{stiffness: -5 MN/m^3}}\n  mesh: {{elements_per_bay: 0}}\n  slab: {{mass_per_length: 0}}\n"
    ));
    assert!(msg.contains("3 problem(s)"), "{msg}");
    assert!(msg.contains("base.foundation.stiffness") && msg.contains("(0, inf) N/m^3"), "{msg}");
    assert!(msg.contains("base.mesh.elements_per_bay") && msg.contains("[1, 256]"), "{msg}");
    assert!(msg.contains("base.slab.mass_per_length"), "{msg}");
}

#[test]
fn excitation_seat_and_window_outside_the_track_are_rejected() {
    let msg =
        bad("study: t\nanalyses:\n  track_stiffness: {first_seat: 100, last_seat: 130}\n  receptance: {seat: 121}\n");
    assert!(msg.contains("analyses.track_stiffness.last_seat") && msg.contains("seats 1 to 121"), "{msg}");
    assert!(msg.contains("line 3"), "{msg}");
    assert!(msg.contains("analyses.receptance.seat") && msg.contains("[1, 120]"), "{msg}");
}

#[test]
fn wrong_types_and_yaml_syntax_errors_are_located() {
    let msg = bad(&format!("{HEAD}base:\n  mesh: {{elements_per_bay: four}}\n"));
    assert!(msg.contains("line 6") && msg.contains("expected an integer"), "{msg}");
    let msg = bad("study: t\nbase: [1, 2\n");
    assert!(msg.contains("bad.yaml") && msg.contains("line"), "{msg}");
}

#[test]
fn params_lists_every_parameter_with_unit_and_range() {
    let o = study(&["params"], Path::new("."));
    let out = text(&o);
    assert!(o.status.success());
    assert!(
        out.lines().any(|l| l.starts_with("pads.stiffness")
            && l.contains("N/m")
            && l.contains("40000000")
            && l.contains("(0, inf)")),
        "{out}"
    );
}
