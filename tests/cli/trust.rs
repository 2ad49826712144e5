//! Hostile but realistic inputs and faults of the newer features (sensitivity designs, plot,
//! report, export, compare, collect): each ends in a located error or a right result, never an
//! abort, a wrong number reported as right, or lost tables.

use super::{read, repo, study, text, write_spec};
use std::path::Path;

const SMALL: &str = "study: small\nmodel: track2d\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n";

/// Runs `spec` (text) as `name` into `out`, expecting `code`; returns what it printed.
fn run_in(dir: &Path, name: &str, spec: &str, out: &str, code: i32) -> String {
    let file = write_spec(dir, name, spec);
    let o = study(&["run", file.to_str().unwrap(), "--out", out], dir);
    assert_eq!(o.status.code(), Some(code), "{}", text(&o));
    text(&o)
}

fn check(dir: &Path, spec: &str) -> (Option<i32>, String, std::time::Duration) {
    let file = write_spec(dir, "check.yaml", spec);
    let start = std::time::Instant::now();
    let o = study(&["check", file.to_str().unwrap()], dir);
    (o.status.code(), text(&o), start.elapsed())
}

/// A folder with another tool's `cases.parquet` (written by polars: no key-value metadata).
fn foreign_folder(dir: &Path) {
    std::fs::create_dir(dir).unwrap();
    let mut df = polars::df!("case_index" => [0i64, 1], "x" => [1.0, 2.0]).unwrap();
    let mut f = std::fs::File::create(dir.join("cases.parquet")).unwrap();
    polars::prelude::ParquetWriter::new(&mut f).finish(&mut df).unwrap();
}

fn bytes_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| (e.file_name().to_string_lossy().to_string(), std::fs::read(e.path()).unwrap()))
        .collect();
    files.sort();
    files
}

/// A grid of 10^4 x 10^4 values, three axes of 10^5 and Sobol' designs past the generator are
/// refused from their sizes alone, in well under a second, with the sizes and the limit; a
/// study may raise the limit with `max_cases:`.
#[test]
fn case_counts_are_limited_before_anything_is_built() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grid = format!(
        "{SMALL}analyses:\n  track_stiffness: {{}}\ngrid:\n  pads.stiffness: {{from: 20 MN/m, to: 80 MN/m, num: 10000}}\n  foundation.stiffness: {{from: 25 MN/m^3, to: 400 MN/m^3, num: 10000}}\n"
    );
    for command in ["check", "plan", "run"] {
        let file = write_spec(d, "big.yaml", &grid);
        let start = std::time::Instant::now();
        let o = study(&[command, file.to_str().unwrap()], d);
        let msg = text(&o);
        assert_eq!(o.status.code(), Some(2), "{command}: {msg}");
        assert!(msg.contains("100000000 cases") && msg.contains("more than the limit of 100000 cases"), "{msg}");
        assert!(msg.contains("pads.stiffness (10000 values) x foundation.stiffness (10000 values)"), "{msg}");
        assert!(msg.contains("max_cases: N") && msg.contains("line 9"), "{msg}");
        assert!(start.elapsed().as_secs_f64() < 5.0, "{command} took {:?}", start.elapsed());
    }
    let three = format!(
        "{SMALL}analyses:\n  track_stiffness: {{}}\ngrid:\n  pads.stiffness: {{from: 20 MN/m, to: 80 MN/m, num: 100000}}\n  foundation.stiffness: {{from: 25 MN/m^3, to: 400 MN/m^3, num: 100000}}\n  pads.damping: {{from: 1 kN s/m, to: 9 kN s/m, num: 100000}}\n"
    );
    let (code, msg, took) = check(d, &three);
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("1000000000000000 cases"), "{msg}");
    assert!(took.as_secs_f64() < 5.0, "{took:?}");
    // The generator has 2^16 points: more samples are refused by the allowed range.
    let sobol = |samples: usize, extra: &str| {
        format!(
            "{SMALL}{extra}analyses:\n  track_stiffness: {{}}\nsensitivity:\n  method: sobol\n  samples: {samples}\n  factors:\n    pads.stiffness: {{from: 20 MN/m, to: 80 MN/m}}\n    foundation.stiffness: {{from: 25 MN/m^3, to: 400 MN/m^3}}\n"
        )
    };
    let (code, msg, _) = check(d, &sobol(1_048_576, ""));
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("sensitivity.samples") && msg.contains("[8, 65536]") && msg.contains("2^16"), "{msg}");
    // 65536 (4 + 2) = 262144 design points: over the default limit, within a raised one.
    let (code, msg, _) = check(d, &sobol(65_536, ""));
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("262144 cases (262144 design points (sobol))"), "{msg}");
    let (code, msg, _) = check(d, &sobol(1024, "max_cases: 5000\n"));
    assert_eq!(code, Some(0), "{msg}");
    assert!(msg.contains("4096 case(s)"), "{msg}");
    let (code, msg, _) = check(d, &sobol(1024, "max_cases: 4095\n"));
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("more than the limit `max_cases: 4095` set in the file"), "{msg}");
    let (code, msg, _) = check(d, &sobol(1024, "max_cases: 0\n"));
    assert_eq!(code, Some(2), "{msg}");
    assert!(msg.contains("`max_cases`") && msg.contains("[1, 100000000]"), "{msg}");
    // Not a power of two: a warning, and the study stands.
    let (code, msg, _) = check(d, &sobol(1000, ""));
    assert_eq!(code, Some(0), "{msg}");
    assert!(msg.contains("warning") && msg.contains("1000 is not a power of two") && msg.contains("1024"), "{msg}");
}

/// Morris over an integer factor whose four levels round to 1, 2, 2, 3: a warning says so,
/// the steps that move nothing are left out and counted in the note, and the effects divide
/// by the step taken (the factor's own values).
#[test]
fn morris_integer_levels_divide_by_the_step_taken() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = format!(
        "{SMALL}analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\nsensitivity:\n  method: morris\n  trajectories: 4\n  levels: 4\n  seed: 3\n  factors:\n    mesh.elements_per_bay: {{from: 1, to: 3}}\n    pads.stiffness: {{from: 20 MN/m, to: 80 MN/m}}\n"
    );
    let msg = run_in(d, "m.yaml", &spec, "out", 0);
    assert!(
        msg.contains(
            "sensitivity.factors.mesh.elements_per_bay: Morris's 4 levels round to 3 distinct values (1, 2, 2, 3)"
        ),
        "{msg}"
    );
    let design = read(&d.join("out/design.parquet"));
    let cases = read(&d.join("out/cases.parquet"));
    let sens = read(&d.join("out/sensitivity.parquet"));
    let col = |df: &polars::prelude::DataFrame, c: &str| df.column(c).unwrap().clone();
    let factor = col(&design, "factor");
    let factor = factor.str().unwrap();
    let taken = col(&design, "delta_taken");
    let taken = taken.f64().unwrap();
    let delta = col(&design, "delta");
    let delta = delta.f64().unwrap();
    let case = col(&design, "case_index");
    let case = case.i64().unwrap();
    let y = col(&cases, "stiffness_mean_n_per_m");
    let y = y.f64().unwrap();
    let (mut effects, mut still) = (Vec::new(), 0);
    for r in 1..design.height() {
        if factor.get(r) != Some("mesh.elements_per_bay") {
            continue;
        }
        let t = taken.get(r).unwrap();
        assert!(t.abs() <= delta.get(r).unwrap().abs() + 1e-15);
        if t == 0.0 {
            still += 1;
            continue;
        }
        // Integer steps of 1 over the range of 2, where the grid's step is 2/3 (dividing by
        // it would make mu 25 % low).
        assert!((t.abs() - 0.5).abs() < 1e-15 && (delta.get(r).unwrap().abs() - 2.0 / 3.0).abs() < 1e-15, "{t}");
        let (a, b) = (case.get(r - 1).unwrap() as usize, case.get(r).unwrap() as usize);
        effects.push((y.get(b).unwrap() - y.get(a).unwrap()) / t);
    }
    // Morris's step of more than half the range always moves an integer factor: the steps
    // taken are 1 of the range's 2, never 0 (levels 1, 2, 2, 3: steps 1 -> 2 and 2 -> 3).
    assert!(still == 0 && !effects.is_empty(), "{still} {effects:?}");
    let mu_expected = effects.iter().sum::<f64>() / effects.len() as f64;
    let row = (0..sens.height())
        .find(|&r| {
            col(&sens, "output").str().unwrap().get(r) == Some("stiffness_mean_n_per_m")
                && col(&sens, "factor").str().unwrap().get(r) == Some("mesh.elements_per_bay")
        })
        .expect("a row for the integer factor");
    let mu = col(&sens, "mu").f64().unwrap().get(row).unwrap();
    assert!((mu - mu_expected).abs() <= 1e-9 * mu_expected.abs(), "{mu} against {mu_expected}");
}

/// A table that cannot be written (here: a folder where `receptance.parquet` goes, as a full
/// disk would fail it) after `cases.parquet` was replaced leaves the folder marked unfinished:
/// `summary`, `plot` and `report` refuse it with the reason; the next run completes it.
#[test]
fn a_run_that_fails_while_writing_is_never_read_as_complete() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = |levels: &str| {
        format!(
            "{SMALL}analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\n  receptance: {{seat: 21, f_max: 200 Hz, f_step: 20 Hz}}\ngrid:\n  foundation.stiffness: [{levels}]\n"
        )
    };
    run_in(d, "s.yaml", &spec("50 MN/m^3, 200 MN/m^3"), "out", 0);
    let out = d.join("out");
    std::fs::remove_file(out.join("receptance.parquet")).unwrap();
    std::fs::create_dir_all(out.join("receptance.parquet/blocked")).unwrap();
    let msg = run_in(d, "s.yaml", &spec("50 MN/m^3, 100 MN/m^3, 200 MN/m^3"), "out", 3);
    assert!(msg.contains("receptance.parquet"), "{msg}");
    assert_eq!(read(&out.join("cases.parquet")).height(), 3, "the new cases table was written");
    for args in [vec!["summary", "out"], vec!["plot", "out", "--out", "figs"], vec!["report", "out"]] {
        let o = study(&args, d);
        let msg = text(&o);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {msg}");
        assert!(msg.contains("not a complete results folder") && msg.contains("did not finish"), "{msg}");
    }
    std::fs::remove_dir_all(out.join("receptance.parquet")).unwrap();
    run_in(d, "s.yaml", &spec("50 MN/m^3, 100 MN/m^3, 200 MN/m^3"), "out", 0);
    let o = study(&["summary", "out"], d);
    assert!(o.status.success(), "{}", text(&o));
}

/// Tables and manifest of different runs are refused by the readers: a manifest whose study
/// file hash is not the tables', a drawing the manifest lists that is gone.
#[test]
fn tables_and_manifest_must_be_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = format!("{SMALL}analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\n");
    run_in(d, "a.yaml", &spec, "out", 0);
    let manifest = d.join("out/manifest.json");
    let text0 = std::fs::read_to_string(&manifest).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text0).unwrap();
    json["provenance"]["spec_sha256"] = serde_json::json!("0000");
    std::fs::write(&manifest, json.to_string()).unwrap();
    let o = study(&["summary", "out"], d);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("of different runs"), "{}", text(&o));
    json["provenance"]["spec_sha256"] =
        serde_json::from_str::<serde_json::Value>(&text0).unwrap()["provenance"]["spec_sha256"].clone();
    json["drawings"] = serde_json::json!(["gone.vtu"]);
    std::fs::write(&manifest, json.to_string()).unwrap();
    let o = study(&["summary", "out"], d);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    assert!(text(&o).contains("vtk/gone.vtu, listed in its manifest.json, is missing"), "{}", text(&o));
}

/// The guard against another study's folder has a second witness: with `manifest.json`
/// deleted or corrupted, the tables' metadata still names their study; a `cases.parquet` of
/// another tool is of unknown origin. `--overwrite` replaces them.
#[test]
fn another_studys_tables_are_guarded_without_their_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let a = format!("{SMALL}analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\n");
    let b = a.replace("study: small", "study: other");
    run_in(d, "a.yaml", &a, "out", 0);
    let before = bytes_of(&d.join("out"));
    std::fs::remove_file(d.join("out/manifest.json")).unwrap();
    let msg = run_in(d, "b.yaml", &b, "out", 4);
    assert!(msg.contains("holds the tables of study `small`, not of `other`"), "{msg}");
    std::fs::write(d.join("out/manifest.json"), "{ not json").unwrap();
    let msg = run_in(d, "b.yaml", &b, "out", 4);
    assert!(msg.contains("holds the tables of study `small`"), "{msg}");
    let after: Vec<_> = bytes_of(&d.join("out")).into_iter().filter(|(n, _)| n != "manifest.json").collect();
    let before: Vec<_> = before.into_iter().filter(|(n, _)| n != "manifest.json").collect();
    assert_eq!(after, before, "the tables are untouched");
    // Another tool's table (polars, no key-value metadata) in a folder without a manifest.
    foreign_folder(&d.join("foreign"));
    let msg = run_in(d, "b.yaml", &b, "foreign", 4);
    assert!(msg.contains("tables of unknown origin") && msg.contains("no slabtrack metadata"), "{msg}");
    let file = write_spec(d, "b.yaml", &b);
    let o = study(&["run", file.to_str().unwrap(), "--out", "foreign", "--overwrite"], d);
    assert!(o.status.success(), "{}", text(&o));
}

/// `collect` of a finished folder whose cache is gone would mark every case `not_run`: it
/// refuses and keeps the tables, byte for byte.
#[test]
fn collect_never_replaces_results_it_cannot_rebuild() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = repo("studies/smoke.yaml");
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o));
    let before = bytes_of(&d.join("out"));
    std::fs::remove_dir_all(d.join("out/cache")).unwrap();
    let o = study(&["collect", spec.to_str().unwrap(), "--out", "out"], d);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(3), "{msg}");
    assert!(msg.contains("would mark 2 case(s) `not_run`") && msg.contains("the tables are kept"), "{msg}");
    let after: Vec<_> = bytes_of(&d.join("out")).into_iter().filter(|(n, _)| n != ".slabtrack.lock").collect();
    let before: Vec<_> = before.into_iter().filter(|(n, _)| n != ".slabtrack.lock").collect();
    assert_eq!(after, before);
    let o = study(&["summary", "out"], d);
    assert!(o.status.success(), "{}", text(&o));
}

/// `compare` matches on every parameter either run varies, one to one: a 2 x 2 grid against
/// the same study with one axis dropped matches the two cases at the base value and lists the
/// two others; runs of different studies are said to be so, and never identical.
#[test]
fn compare_matches_whole_parameter_sets_one_to_one() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let head = format!("{SMALL}analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\n");
    let both =
        format!("{head}grid:\n  foundation.stiffness: [50 MN/m^3, 200 MN/m^3]\n  pads.stiffness: [40 MN/m, 80 MN/m]\n");
    let one = format!("{head}grid:\n  foundation.stiffness: [50 MN/m^3, 200 MN/m^3]\n");
    run_in(d, "both.yaml", &both, "old", 0);
    run_in(d, "one.yaml", &one, "new", 0);
    let o = study(&["compare", "old", "new"], d);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(msg.contains("2 case(s) matched on foundation.stiffness, pads.stiffness"), "{msg}");
    assert!(msg.contains("2 only in the old run, 0 only in the new"), "{msg}");
    assert!(msg.contains("pads.stiffness=80000000"), "{msg}");
    assert!(!msg.contains("different studies"), "{msg}");
    let renamed = one.replace("study: small", "study: renamed");
    run_in(d, "renamed.yaml", &renamed, "renamed", 0);
    let o = study(&["compare", "new", "renamed"], d);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(msg.contains("warning: the runs are of different studies: `small` (old) and `renamed` (new)"), "{msg}");
    let o = study(&["compare", "new", "renamed", "--json", "-"], d);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(json["identical"], false);
    assert_eq!(json["studies"]["old"], "small");
}

/// With neither pad nor bed damping the receptance is a comb of the finite track's mode lines:
/// no resonance is reported, each with the reason; with damping they are found.
#[test]
fn an_undamped_track_reports_no_resonances() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = "study: undamped\nmodel: track2d\nbase:\n  pads: {damping: 0}\n  foundation: {damping: 0}\nanalyses:\n  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}\n";
    run_in(d, "u.yaml", spec, "out", 0);
    let cases = read(&d.join("out/cases.parquet"));
    for name in ["receptance_peak1", "receptance_peak2", "pinned_pinned", "pinned_pinned_dip"] {
        let status = cases.column(&format!("{name}_status")).unwrap().str().unwrap().get(0).map(String::from);
        assert_eq!(status.as_deref(), Some("undamped"), "{name}");
        assert_eq!(cases.column(&format!("{name}_hz")).unwrap().f64().unwrap().get(0), None, "{name}");
    }
    // Nearly undamped: the sampled maxima would be mode lines (91 Hz for the in-phase peak,
    // 818 Hz for the pinned-pinned one); with the bundled studies' damping all four are found.
    let spec = "study: light\nmodel: track2d\nbase:\n  foundation: {damping: 1 N s/m^3}\nanalyses:\n  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}\ncases:\n  - {pads.damping: 0.1 N s/m}\n  - {pads.damping: 1 kN s/m}\n  - {foundation.damping: 41 kN s/m^3, pads.damping: 5 kN s/m}\n";
    run_in(d, "l.yaml", spec, "light", 0);
    let cases = read(&d.join("light/cases.parquet"));
    let status = |name: &str, row: usize| {
        cases.column(&format!("{name}_status")).unwrap().str().unwrap().get(row).unwrap_or("").to_string()
    };
    for row in 0..2 {
        assert_eq!(status("receptance_peak1", row), "lightly_damped", "case {row}");
    }
    assert_eq!(status("pinned_pinned", 0), "lightly_damped");
    for name in ["receptance_peak1", "receptance_peak2", "pinned_pinned", "pinned_pinned_dip"] {
        assert_eq!(status(name, 2), "found", "{name}");
    }
}

/// The reading commands on what is not a results folder: a file, another tool's folder; a
/// failed `plot` leaves no lock file behind, and reading a folder creates none.
#[test]
fn reading_commands_refuse_what_is_not_a_results_folder() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("afile.txt"), "x").unwrap();
    for args in [vec!["plot", "afile.txt"], vec!["report", "afile.txt"], vec!["summary", "afile.txt"]] {
        let o = study(&args, d);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("afile.txt is not a complete results folder: it is a file"), "{}", text(&o));
    }
    let foreign = d.join("pandas");
    foreign_folder(&foreign);
    for args in [vec!["plot", "pandas"], vec!["report", "pandas"]] {
        let o = study(&args, d);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {}", text(&o));
        assert!(text(&o).contains("no manifest.json"), "{}", text(&o));
    }
    assert!(!foreign.join(".slabtrack.lock").exists(), "a failed plot leaves no lock file");
    assert!(!foreign.join("figures").exists() && !foreign.join("report.html").exists());
    // A finished folder copied without its lock file is read without creating one.
    let spec = repo("studies/smoke.yaml");
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], d);
    assert!(o.status.success(), "{}", text(&o));
    std::fs::remove_file(d.join("out/.slabtrack.lock")).unwrap();
    let o = study(&["plot", "out", "--out", "figs"], d);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!d.join("out/.slabtrack.lock").exists());
}

/// An export into a folder that holds another case's export replaces it whole: no file of the
/// earlier case is left beside the new one's.
#[test]
fn export_into_a_reused_folder_leaves_no_earlier_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let spec = repo("studies/smoke_export.yaml");
    let o = study(&["export", spec.to_str().unwrap(), "--case", "0", "--out", "x"], d);
    assert!(o.status.success(), "{}", text(&o));
    assert!(d.join("x/mesh.vtu").exists() && d.join("x/model.inp").exists());
    let o = study(&["export", spec.to_str().unwrap(), "--case", "1", "--out", "x", "--format", "mtx"], d);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!d.join("x/mesh.vtu").exists() && !d.join("x/model.inp").exists(), "case 0's files are gone");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("x/case.json")).unwrap()).unwrap();
    assert_eq!(json["case_index"], 1);
    assert!(d.join("x/K.mtx").exists());
}

/// An unusable SLABTRACK_MEMORY_GIB is an error naming the variable and its form.
#[test]
fn an_unparseable_memory_limit_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    for value in ["64G", "abc", "-1"] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["check", spec.to_str().unwrap()])
            .env("SLABTRACK_MEMORY_GIB", value)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let msg = text(&o);
        assert_eq!(o.status.code(), Some(2), "{value}: {msg}");
        assert!(
            msg.contains(&format!("SLABTRACK_MEMORY_GIB = `{value}`")) && msg.contains("positive number of GiB"),
            "{msg}"
        );
    }
}

/// The messages of the hostile probe: suggestions across paths, empty output lists, repeated
/// levels, a problem once, log ranges, solid sections longer than the track or on a
/// continuous design range, no spurious duplicates, and located 3D refusals.
#[test]
fn hostile_inputs_get_precise_messages() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let failing = |spec: &str| {
        let (code, msg, _) = check(d, spec);
        assert_eq!(code, Some(2), "{msg}");
        msg
    };
    let msg = failing("study: t\nanalyses:\n  modes: {f_max: 500 Hz}\n");
    assert!(msg.contains("analyses.modes.f_max") && msg.contains("`modes.f_max`"), "{msg}");
    let msg = failing("study: t\nanalyses:\n  contact: {speed: 100 km/h}\n");
    assert!(msg.contains("analyses.contact.speed") && msg.contains("did you mean `vehicle.speed`"), "{msg}");
    let sens = |body: &str| format!("study: t\nanalyses:\n  track_stiffness: {{}}\nsensitivity:\n{body}");
    let msg = failing(&sens("  method: oat\n  factors: [pads.stiffness]\n  outputs: []\n"));
    assert!(msg.contains("sensitivity.outputs") && msg.contains("the list is empty"), "{msg}");
    assert!(!msg.contains("found a list"), "{msg}");
    let msg = failing(&sens(
        "  method: morris\n  factors:\n    foundation.formulation: {values: [consistent, lumped, consistent]}\n    pads.stiffness: {from: 20 MN/m, to: 80 MN/m}\n",
    ));
    assert!(msg.contains("`consistent` is listed twice (first as item 0)"), "{msg}");
    let msg = failing(&sens("  method: oat\n  step: 150 %\n  factors: [pads.stiffness, pads.damping]\n"));
    assert_eq!(msg.matches("a relative step is a percentage").count(), 1, "{msg}");
    let msg = failing(&sens(
        "  method: morris\n  factors:\n    analyses.contact.hht_alpha: {from: -0.3, to: -0.1, scale: log}\n    pads.stiffness: {from: 20 MN/m, to: 80 MN/m}\n",
    ));
    assert!(msg.contains("a log scale needs positive ends; `from` is -0.3:"), "{msg}");
    let msg =
        failing("study: t\nmodel: track3d\nbase:\n  solid: {length: 100.3 m}\nanalyses:\n  track_stiffness: {}\n");
    assert!(msg.contains("solid.length") && msg.contains("longer than the track"), "{msg}");
    let msg = failing(
        "study: t\nmodel: track3d\nanalyses:\n  track_stiffness: {}\nsensitivity:\n  method: morris\n  trajectories: 2\n  factors:\n    solid.length: {from: 0 m, to: 6.5 m}\n    pads.stiffness: {from: 20 MN/m, to: 80 MN/m}\n",
    );
    assert!(msg.contains("solid.length") && msg.contains("values: [...]"), "{msg}");
    let msg =
        failing("study: t\nmodel: track2d\nanalyses:\n  track_stiffness: {}\ngrid:\n  solid.length: [0 m, 1.3 m]\n");
    assert!(msg.contains("is a parameter of model track3d") && !msg.contains("duplicate of case"), "{msg}");
}
