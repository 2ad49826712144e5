//! Drives the `study` binary as a user would: runs bundled studies, reads the tables back with
//! polars, and feeds it bad study files, asserting the messages.

use polars::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Hostile inputs and partial failures of the newer commands.
#[path = "cli/trust.rs"]
mod trust;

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

    let o = study(&["summary", "out"], dir.path());
    let summary = text(&o);
    assert!(o.status.success(), "{summary}");
    let ids = cases.column("case_id").unwrap().str().unwrap();
    assert!(summary.contains(ids.get(0).unwrap()) && summary.contains("foundation.stiffness"), "{summary}");
    assert!(!summary.contains("pads.stiffness"), "parameters that do not vary are left out: {summary}");
}

/// Every bundled study is valid.
#[test]
fn bundled_studies_check() {
    for entry in std::fs::read_dir(repo("studies")).unwrap().flatten() {
        let o = study(&["check", entry.path().to_str().unwrap()], Path::new("."));
        assert!(o.status.success(), "{}: {}", entry.path().display(), text(&o));
    }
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
    // Which model reads each parameter.
    assert!(out.lines().any(|l| l.starts_with("solid.length") && l.contains("track3d") && l.contains("6.5")), "{out}");
    assert!(out.lines().any(|l| l.starts_with("pads.stiffness") && l.contains("both")), "{out}");
}

/// The 3D model's settings are checked before anything runs: its parameters in a 2D case, a
/// solid section that is not a whole number of bays, too long for the track, or ending at
/// mid-spans without a node there, seats off the panel, a beam part whose bending stiffness
/// or mass is not the solid section's, and a mesh over the equation limit or
/// the machine's memory (the default 10-bay medium case with its modal basis needs about
/// 1.9 GiB by the estimate), each named with its line and the allowed values.
#[test]
fn track3d_settings_are_checked_before_anything_runs() {
    let msg = bad(&format!("{HEAD}base:\n  solid: {{length: 2 m}}\n"));
    assert!(msg.contains("line 6") && msg.contains("`solid.length`") && msg.contains("model track3d"), "{msg}");
    let head3 = "study: t\nmodel: track3d\nanalyses:\n  track_stiffness: {}\n";
    let msg = bad(&format!(
        "{head3}cases:\n  - {{solid.length: 3 m}}\n  - {{solid.length: 78 m}}\n  - {{solid.length: 3.25 m, mesh.elements_per_bay: 3}}\n  \
         - {{rail.lateral_position: 1.1 m}}\n  - {{mesh.vertical: 60, mesh.lateral: 60}}\n  - {{mesh.lateral: 1}}\n"
    ));
    assert!(msg.contains("6 problem(s)"), "{msg}");
    assert!(
        msg.contains("line 6") && msg.contains("not a whole number of bays") && msg.contains("2.6 m or 3.25 m"),
        "{msg}"
    );
    assert!(msg.contains("line 7") && msg.contains("at most 76.7 m"), "{msg}");
    assert!(msg.contains("line 8") && msg.contains("mesh.elements_per_bay must be even"), "{msg}");
    assert!(msg.contains("line 9") && msg.contains("does not lie inside the half panel"), "{msg}");
    assert!(
        msg.contains("line 10") && msg.contains("`mesh.vertical (case 4)`") && msg.contains("limit of 4000000"),
        "{msg}"
    );
    assert!(msg.contains("line 11") && msg.contains("[2, 64]"), "{msg}");
    // One panel: a beam-part EI or mass given against the solid section's (E b h^3 / 12,
    // rho b h) is refused, with the value that would make them agree; a case that changes the
    // concrete alone has the beam part follow, and one without a solid part keeps its beams'.
    let msg = bad(&format!(
        "{head3}cases:\n  - {{slab.bending_stiffness: 40 MN m^2}}\n  - {{slab.height: 0.25 m}}\n  \
         - {{solid.length: 0 m, slab.mass_per_length: 600 kg/m}}\n  - {{slab.elastic_modulus: 50 GPa, slab.bending_stiffness: 40 MN m^2}}\n  \
         - {{slab.density: 2500 kg/m^3, slab.mass_per_length: 580 kg/m}}\n"
    ));
    assert!(msg.contains("2 problem(s)"), "{msg}");
    assert!(msg.contains("line 6") && msg.contains("set slab.elastic_modulus: 5.000000e10 Pa"), "{msg}");
    assert!(msg.contains("line 10") && msg.contains("set slab.density: 2416.6667 kg/m^3"), "{msg}");
    // Over the memory the machine (here: SLABTRACK_MEMORY_GIB) allows, with the estimate.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("big.yaml"), format!("{head3}  modes: {{}}\n")).unwrap();
    let run = |gib: &str| {
        Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["check", "big.yaml"])
            .env("SLABTRACK_MEMORY_GIB", gib)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let o = run("1");
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(2), "{msg}");
    assert!(
        msg.contains("41847 equations") && msg.contains("GiB with its modal basis") && msg.contains("1.0 GiB"),
        "{msg}"
    );
    assert!(run("64").status.success());
}

/// In a 3D case with a solid section the beam part follows the concrete (thesis section
/// 3.2.2, one panel): with slab.elastic_modulus 30 and 45 GPa the beam part's bending
/// stiffness is E b h^3 / 12 = 24 and 36 MN m^2 (1e-12), and the track is stiffer with the
/// stiffer concrete.
#[test]
fn the_beam_part_follows_the_solid_concrete() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("e.yaml"),
        "study: e\nmodel: track3d\nbase:\n  geometry: {bays: 20}\n  mesh: {elements_per_bay: 2, preset: low}\n  \
         solid: {length: 1.3 m}\nanalyses:\n  track_stiffness: {}\ngrid:\n  slab.elastic_modulus: [30 GPa, 45 GPa]\n",
    )
    .unwrap();
    let o = study(&["run", "e.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let column = |name: &str| -> Vec<f64> { cases.column(name).unwrap().f64().unwrap().into_no_null_iter().collect() };
    let (ei, k) = (column("slab.bending_stiffness"), column("stiffness_mean_n_per_m"));
    for (got, want) in ei.iter().zip([24e6, 36e6]) {
        assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    }
    assert!(k[1] > k[0], "{k:?}");
}

/// 3D cases that fit the machine's memory one by one but not side by side run one at a time:
/// two low-mesh stiffness cases (about 0.14 GiB each by the planner's estimate) on two threads
/// with 0.2 GiB allowed run one after the other, say so, and give the tables of a run with
/// room for both (64 GiB, side by side, no such line).
#[test]
fn cases_too_large_to_run_side_by_side_run_one_at_a_time() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.yaml"),
        "study: m\nmodel: track3d\nbase:\n  mesh: {preset: low}\nanalyses:\n  track_stiffness: {}\n\
         grid:\n  pads.stiffness: [40 MN/m, 60 MN/m]\n",
    )
    .unwrap();
    let run = |gib: &str, out: &str| {
        Command::new(env!("CARGO_BIN_EXE_study"))
            .args(["run", "m.yaml", "--out", out, "-j", "2"])
            .env("SLABTRACK_MEMORY_GIB", gib)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let tight = run("0.2", "tight");
    assert!(tight.status.success(), "{}", text(&tight));
    assert!(text(&tight).contains("2 case(s) run one at a time"), "{}", text(&tight));
    let roomy = run("64", "roomy");
    assert!(roomy.status.success(), "{}", text(&roomy));
    assert!(!text(&roomy).contains("one at a time"), "{}", text(&roomy));
    let table = |run: &str, name: &str| read(&dir.path().join(run).join(format!("{name}.parquet")));
    assert!(table("tight", "track_stiffness").equals_missing(&table("roomy", "track_stiffness")));
    let cases = |run: &str| table(run, "cases").drop("elapsed_s").unwrap();
    assert!(cases("tight").equals_missing(&cases("roomy")));
}

/// One study with a 2D and a 3D case (thesis section 3.2.2 against 3.2.1): both run; `cases`
/// records the model kind, the equation count (the 3D one as the model counts it from its
/// mesh) and the solid section's nodes per bay (518 on the low preset), with the 3D-only
/// parameters null for the 2D case; and the two track stiffnesses over the window agree within
/// 0.5 % (the library's verification tests bound it more tightly on the full track).
#[test]
fn study_with_2d_and_3d_cases_records_each_model() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "both.yaml",
        "study: both\nbase: {geometry: {bays: 20}, mesh: {elements_per_bay: 2}}\nanalyses:\n  track_stiffness: {}\n\
         cases:\n  - {model: track2d}\n  - {model: track3d, solid.length: 2.6 m, mesh.preset: low}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let model: Vec<_> = {
        let m = cases.column("model").unwrap().str().unwrap();
        (0..m.len()).map(|i| m.get(i).unwrap().to_string()).collect()
    };
    assert_eq!(model, ["track2d", "track3d"]);
    let eq = cases.column("model_equations").unwrap().i64().unwrap();
    // 2D: 2 lines x 41 nodes x 2 DOFs less 8 clamped.
    assert_eq!(eq.get(0), Some(2 * 41 * 2 - 8));
    assert!(eq.get(1).unwrap() > 5000, "{:?}", eq.get(1));
    let per_bay = cases.column("solid_nodes_per_bay").unwrap().i64().unwrap();
    assert_eq!((per_bay.get(0), per_bay.get(1)), (None, Some(518)));
    let length = cases.column("solid.length").unwrap().f64().unwrap();
    assert_eq!((length.get(0), length.get(1)), (None, Some(2.6)));
    let mean = cases.column("stiffness_mean_n_per_m").unwrap().f64().unwrap();
    let (k2, k3) = (mean.get(0).unwrap(), mean.get(1).unwrap());
    assert!((k3 / k2 - 1.0).abs() < 5e-3, "2D {k2} N/m, 3D {k3} N/m");
    // The 3D case's drawing, and only its; gone once the study has no 3D case.
    let ids = cases.column("case_id").unwrap().str().unwrap();
    let drawings = |d: &Path| -> Vec<String> {
        std::fs::read_dir(d.join("out/vtk"))
            .map(|r| r.flatten().map(|e| e.file_name().to_string_lossy().to_string()).collect())
            .unwrap_or_default()
    };
    assert_eq!(drawings(dir.path()), [format!("{}.vtu", ids.get(1).unwrap())]);
    let vtu = std::fs::read_to_string(dir.path().join("out/vtk").join(format!("{}.vtu", ids.get(1).unwrap()))).unwrap();
    let points = cases.column("vtk_points").unwrap().i64().unwrap().get(1).unwrap();
    assert!(vtu.starts_with("<?xml") && vtu.contains(&format!("NumberOfPoints=\"{points}\"")), "{}", &vtu[..300]);
    let spec = write_spec(
        dir.path(),
        "both.yaml",
        "study: both\nbase: {geometry: {bays: 20}, mesh: {elements_per_bay: 2}}\nanalyses:\n  track_stiffness: {}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(drawings(dir.path()).is_empty() && !dir.path().join("out/vtk").exists());
}

fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Entries in place in the cache (not the temporary folders of writes under way).
fn cache_entries(out: &Path) -> usize {
    std::fs::read_dir(out.join("cache"))
        .map(|d| {
            d.flatten()
                .filter(|e| !e.file_name().to_string_lossy().starts_with('.') && e.path().join("entry.json").is_file())
                .count()
        })
        .unwrap_or(0)
}

/// A run killed with SIGKILL in the middle leaves no corrupt table; the next run takes the
/// finished cases from the cache (`--explain` says so) and computes only the rest.
#[test]
fn killed_run_resumes_without_recomputing_finished_cases() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "kill.yaml",
        "study: kill\nbase: {geometry: {bays: 60}}\nanalyses:\n  receptance: {seat: 30, f_step: 0.5 Hz}\n\
         grid:\n  pads.stiffness: {from: 20 MN/m, to: 120 MN/m, num: 8}\n",
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["run", spec.to_str().unwrap(), "--out", "out", "-j", "1", "--quiet"])
        .current_dir(dir.path())
        .spawn()
        .unwrap();
    let out = dir.path().join("out");
    let start = std::time::Instant::now();
    while cache_entries(&out) < 2 && start.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = cache_entries(&out);
    assert!((2..8).contains(&finished), "{finished} cases had finished when killed");
    // Whatever is there is either absent or a complete table.
    for table in ["cases", "receptance"] {
        let p = out.join(format!("{table}.parquet"));
        if p.exists() {
            read(&p);
        }
    }
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--explain"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let report = text(&o);
    let cached = report.lines().filter(|l| l.contains(": cached:")).count();
    assert!(cached >= finished, "{report}");
    assert_eq!(report.lines().filter(|l| l.starts_with("case ")).count(), 8, "{report}");
    assert!(report.contains(&format!("8 case(s) ok ({cached} from cache)")), "{report}");
    let cases = read(&out.join("cases.parquet"));
    assert_eq!(cases.height(), 8);
    assert_eq!(read(&out.join("receptance.parquet")).height(), 8 * 4 * 3001);
    let leftovers: Vec<_> =
        walk(&out).into_iter().filter(|p| p.file_name().unwrap().to_string_lossy().contains(".tmp")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        }
        out.push(p);
    }
    out
}

/// A case that cannot be built (a model over the size limit) is recorded as failed with its
/// error; the other cases finish; the exit code is 1 and the summary names the failed case.
#[test]
fn failing_case_is_recorded_and_the_others_finish() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "fail.yaml",
        "study: fail\nbase: {geometry: {bays: 4000}}\nanalyses:\n  track_stiffness: {first_seat: 10, last_seat: 11}\n\
         grid:\n  mesh.elements_per_bay: [1, 256, 2]\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains("1 case(s) failed") && msg.contains("case 1 (") && msg.contains("equations"), "{msg}");
    let cases = read(&dir.path().join("out/cases.parquet"));
    let status = cases.column("status").unwrap().str().unwrap();
    let statuses: Vec<_> = (0..3).map(|i| status.get(i).unwrap().to_string()).collect();
    assert_eq!(statuses, ["ok", "failed", "ok"]);
    let err = cases.column("error").unwrap().str().unwrap();
    assert!(err.get(1).unwrap().contains("more than the limit"));
    assert_eq!(err.get(0), None);
    let ts = read(&dir.path().join("out/track_stiffness.parquet"));
    assert_eq!(ts.height(), 2 + 3, "cases 0 and 2 only");
}

/// The same study gives bit-identical tables with one worker thread and with two.
#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    for (out, j) in [("j1", "1"), ("j2", "2")] {
        let o = study(&["run", spec.to_str().unwrap(), "--out", out, "-j", j, "--quiet"], dir.path());
        assert!(o.status.success(), "{}", text(&o));
    }
    assert_same_tables(&dir.path().join("j1"), &dir.path().join("j2"));
}

/// The tables of two result folders are identical (but for the cases' run times).
/// The smoke study run once into `single` and as one shard (0/1) into `sharded`; its path.
fn smoke_single_and_sharded(dir: &Path) -> String {
    let spec = repo("studies/smoke.yaml").to_str().unwrap().to_string();
    for args in [&["--out", "single"][..], &["--out", "sharded", "--shard", "0/1"]] {
        let o = study(&[&["run", spec.as_str(), "--quiet"][..], args].concat(), dir);
        assert!(o.status.success(), "{}", text(&o));
    }
    spec
}

/// `collect` of the shards run into `sharded` succeeds and gives the tables of the single run
/// into `single`.
fn collect_equals_single_run(dir: &Path, spec: &str) {
    let o = study(&["collect", spec, "--out", "sharded"], dir);
    assert!(o.status.success(), "{}", text(&o));
    assert_same_tables(&dir.join("single"), &dir.join("sharded"));
}

fn assert_same_tables(a: &Path, b: &Path) {
    for table in ["receptance", "track_stiffness", "foundation"] {
        let (ta, tb) = (read(&a.join(format!("{table}.parquet"))), read(&b.join(format!("{table}.parquet"))));
        assert!(ta.equals_missing(&tb), "{table} differs");
    }
    let drop_time = |df: DataFrame| df.drop("elapsed_s").unwrap();
    let (ca, cb) = (drop_time(read(&a.join("cases.parquet"))), drop_time(read(&b.join("cases.parquet"))));
    for c in ca.get_column_names() {
        assert!(ca.column(c).unwrap().equals_missing(cb.column(c).unwrap()), "cases column {c} differs");
    }
    assert!(ca.equals_missing(&cb));
}

#[test]
fn grid_zip_and_case_errors_are_all_reported_at_once() {
    let msg = bad(
        "study: t\nanalyses: {track_stiffness: {}}\ngrid:\n  foundation.stifness: [1, 2]\n  pads.stiffness: [40 MN]\n\
         zip:\n  - {pads.damping: [1, 2], foundation.damping: [1, 2, 3]}\ncases:\n  - {mesh: {elements_per_bay: 2}}\n\
         range_typo: 1\n",
    );
    assert!(msg.contains("4 problem(s)"), "{msg}");
    assert!(msg.contains("`grid.foundation.stifness`") && msg.contains("did you mean `foundation.stiffness`"), "{msg}");
    assert!(msg.contains("`grid.pads.stiffness[0]`") && msg.contains("expected N/m"), "{msg}");
    assert!(msg.contains("zip[0].foundation.damping") && msg.contains("equal lengths"), "{msg}");
    assert!(msg.contains("`range_typo`") && msg.contains("unknown key"), "{msg}");
}

#[test]
fn empty_grid_duplicate_cases_and_bad_ranges_are_rejected() {
    let msg = bad("study: t\nanalyses: {track_stiffness: {}}\ngrid: {}\n");
    assert!(msg.contains("the grid is empty"), "{msg}");
    let msg = bad("study: t\nanalyses: {track_stiffness: {}}\ngrid:\n  pads.stiffness: [40 MN/m, 40000 kN/m]\n");
    assert!(msg.contains("`40000000` is listed twice (first as item 0)"), "{msg}");
    let msg = bad(
        "study: t\nanalyses: {track_stiffness: {}}\ncases:\n  - {pads.stiffness: 40 MN/m}\n  - {pads: {stiffness: 40000 kN/m}}\n",
    );
    assert!(msg.contains("duplicate of case 0"), "{msg}");
    let msg = bad(
        "study: t\nanalyses: {track_stiffness: {}}\ngrid:\n  pads.stiffness: {from: 0, to: 1e8, num: 3, scale: log}\n",
    );
    assert!(msg.contains("log range needs positive ends"), "{msg}");
    let msg = bad("study: t\nanalyses: {track_stiffness: {}}\ngrid:\n  pads.stiffness: {from: 1e7, to: 1e8, num: 1}\n");
    assert!(msg.contains("grid.pads.stiffness.num") && msg.contains("[2, 100000]"), "{msg}");
}

#[test]
fn plan_prints_the_expanded_cases() {
    let o = study(&["plan", repo("studies/smoke.yaml").to_str().unwrap()], Path::new("."));
    assert!(o.status.success());
    let out = text(&o);
    assert!(out.contains("foundation.stiffness") && out.contains("50000000") && out.contains("200000000"), "{out}");
    assert_eq!(out.lines().count(), 3, "{out}");
}

/// Odd documents are errors with a message, never a panic.
#[test]
fn odd_documents_never_panic() {
    for doc in [
        "",
        "42",
        "[1, 2]",
        "study: t\nbase: 3\n",
        "study: [a]\n",
        "a: &x {b: *x}\n",
        "study: t\nbase:\n  pads: {stiffness: .nan}\n",
        "study: t\ngrid:\n  pads.stiffness: 5\n",
        "study: t\nanalyses: {receptance: {excitations: []}}\n",
        "study: t\nbase: {geometry: {bays: 99999999999999999999}}\n",
    ] {
        let msg = bad(doc);
        assert!(msg.contains("error:") && !msg.contains("panicked"), "{doc:?}: {msg}");
    }
}

/// The modal analyses through the binary: `modes` writes the real and complex modes, the modal
/// receptance agrees with the direct one within 0.2 % on rail and slab up to 200 Hz, the
/// summaries report the basis, and the in-phase and out-of-phase resonances (refined with the
/// modal receptance itself from a 10 Hz sweep) agree with the direct ones within 0.2 %; the
/// pinned–pinned summaries, which need the midspan excitation, are `not_computed`.
#[test]
fn modes_table_and_modal_receptance() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "modal.yaml",
        concat!(
            "study: modal\nbase: {geometry: {bays: 30}, modes: {f_max: 1500 Hz}}\nanalyses:\n  modes: {}\n",
            "  receptance: {seat: 15, excitations: [seat], f_max: 200 Hz, f_step: 10 Hz}\n",
            "grid:\n  analyses.receptance.method: [direct, modal]\n",
        ),
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let modes = read(&dir.path().join("out/modes.parquet"));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let count = cases.column("modes_count").unwrap().i64().unwrap().get(0).unwrap() as usize;
    assert!(count > 20, "{count} modes");
    let kind = modes.column("kind").unwrap().str().unwrap();
    let real = (0..modes.height()).filter(|&i| kind.get(i) == Some("real")).count();
    assert_eq!(real, 2 * count, "two cases, each with its real modes");
    let fmax = cases.column("modes_max_hz").unwrap().f64().unwrap().get(0).unwrap();
    assert!(fmax < 1500.0 && fmax > 1000.0, "{fmax}");
    let r = read(&dir.path().join("out/receptance.parquet"));
    let abs = r.column("abs_m_per_n").unwrap().f64().unwrap();
    let n = r.height() / 4;
    for i in 0..2 * n {
        // rows: case 0 (direct) rail, slab; case 1 (modal, corrected by augmentation) rail, slab
        let (d, m) = (abs.get(i).unwrap(), abs.get(2 * n + i).unwrap());
        assert!((d - m).abs() < 0.002 * d, "row {i}: direct {d} vs modal {m}");
    }
    for peak in ["receptance_peak1", "receptance_peak2"] {
        let hz = cases.column(&format!("{peak}_hz")).unwrap().f64().unwrap();
        let (d, m) = (hz.get(0).unwrap(), hz.get(1).unwrap());
        assert!((d - m).abs() < 0.002 * d, "{peak}: direct {d} Hz vs modal {m} Hz");
        let status = cases.column(&format!("{peak}_status")).unwrap().str().unwrap();
        assert_eq!((status.get(0), status.get(1)), (Some("found"), Some("found")));
    }
    let pp = cases.column("pinned_pinned_status").unwrap().str().unwrap();
    assert_eq!(pp.get(0), Some("not_computed"));
    assert!(cases.column("pinned_pinned_hz").unwrap().f64().unwrap().get(0).is_none());
}

/// The bogie's run through the binary: contact-force histories and spectra are written, the
/// mean force over the window is the static wheel load, the rail-seat and element-passing lines
/// of a smooth rail appear (v / 0.65 m and v / l_e, thesis section 4.1.3), and the modal and
/// direct integrators agree.
#[test]
fn contact_force_tables_and_summaries() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "contact.yaml",
        concat!(
            "study: contact\nbase: {vehicle: {speed: 200 km/h}}\n",
            "analyses:\n  contact: {distance: 6 m, dt: 4e-5, output_rate: 5000 Hz, margin: 1 m}\n",
            "grid:\n  analyses.contact.method: [modal, direct]\n",
        ),
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let q = cases.column("contact_static_load_n").unwrap().f64().unwrap().get(0).unwrap();
    assert!((q - 83_385.0).abs() < 1.0);
    for col in ["contact_force_mean_n_w1", "contact_force_mean_n_w2"] {
        let m = cases.column(col).unwrap().f64().unwrap();
        for i in 0..2 {
            assert!((m.get(i).unwrap() - q).abs() < 0.01 * q, "{col} case {i}");
        }
    }
    let max = cases.column("contact_force_max_n_w1").unwrap().f64().unwrap();
    assert!((max.get(0).unwrap() - max.get(1).unwrap()).abs() < 0.02 * q, "modal vs direct maximum");
    let f = read(&dir.path().join("out/contact_force.parquet"));
    // 6 m at 55.6 m/s = 0.108 s at 5 kHz: 541 samples per wheelset and case.
    assert_eq!(f.height(), 2 * 2 * 541);
    let s = read(&dir.path().join("out/contact_spectrum.parquet"));
    let (freq, amp) = (s.column("freq_hz").unwrap().f64().unwrap(), s.column("amplitude_n").unwrap().f64().unwrap());
    let v = 200.0 / 3.6;
    let near = |target: f64| {
        (0..s.height())
            .filter(|&i| (freq.get(i).unwrap() - target).abs() < 15.0)
            .map(|i| amp.get(i).unwrap())
            .fold(0.0, f64::max)
    };
    let floor = (0..s.height())
        .filter(|&i| (freq.get(i).unwrap() - 600.0).abs() < 40.0)
        .map(|i| amp.get(i).unwrap())
        .fold(0.0, f64::max);
    assert!(
        near(v / 0.65) > 3.0 * floor && near(v / 0.1625) > 3.0 * floor,
        "lines {} {} over {floor}",
        near(v / 0.65),
        near(v / 0.1625)
    );
}

/// The low-pass filter of the output force: the cut-off is recorded, the filtered force is a
/// column beside the raw one, and their spectra keep the low band (ratio above 0.9 below 100 Hz)
/// and reduce the high one as the filter's |H|^2 = 1 / (1 + (f / f_0)^2) does (0.15 at 1 kHz:
/// RMS ratio over 1–2.5 kHz below 0.25).
#[test]
fn contact_force_lowpass_filter() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "lp.yaml",
        "study: lp\nanalyses:\n  contact: {distance: 4 m, dt: 4e-5, output_rate: 5000 Hz, margin: 0.5 m, lowpass: 300 Hz}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    assert_eq!(cases.column("contact_lowpass_hz").unwrap().f64().unwrap().get(0), Some(300.0));
    let f = read(&dir.path().join("out/contact_force.parquet"));
    let wheel = f.column("wheelset").unwrap().cast(&DataType::Int64).unwrap();
    let wheel = wheel.i64().unwrap();
    let column = |name: &str| -> Vec<f64> {
        let c = f.column(name).unwrap().f64().unwrap();
        (0..f.height()).filter(|&i| wheel.get(i) == Some(1)).map(|i| c.get(i).unwrap()).collect()
    };
    let (raw, filtered) = (column("force_n"), column("force_filtered_n"));
    let spectrum = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        slabtrack::dynamics::spectrum::dft(&v.iter().map(|x| x - mean).collect::<Vec<_>>())
    };
    let (a, b) = (spectrum(&raw), spectrum(&filtered));
    let n = raw.len();
    let df = 5000.0 / n as f64;
    // RMS ratio of the spectra over a band (single bins leak: the record is not periodic).
    let band = |lo: f64, hi: f64| {
        let ks = (1..n / 2).filter(|&k| (lo..hi).contains(&(k as f64 * df)));
        let (sa, sb) = ks.fold((0.0, 0.0), |(sa, sb), k| (sa + a[k].norm_sqr(), sb + b[k].norm_sqr()));
        (sb / sa).sqrt()
    };
    let (low, high) = (band(0.0, 100.0), band(1000.0, 2500.0));
    assert!(low > 0.9, "below 100 Hz: ratio {low}");
    assert!(high < 0.25, "above 1 kHz: ratio {high}");
}

/// A measured profile read from CSV: sampled every 5 mm from the harmonic irregularity, it
/// reproduces the harmonic case's contact force (linear interpolation of a 0.5 m wave at 5 mm
/// errs by 5e-4 of its amplitude); the case id follows the file's contents.
#[test]
fn csv_profile_reproduces_the_harmonic_irregularity() {
    use slabtrack::dynamics::irregularity::harmonic;
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("profiles")).unwrap();
    let (amplitude, wavelength, length) = (1e-4, 0.5, 78.0);
    let mut csv = String::from("# sampled from the harmonic irregularity\nx_m,z_m\n");
    for i in 0..=(length / 0.005) as usize {
        let x = 0.005 * i as f64;
        csv += &format!("{x},{:e}\n", harmonic(x, amplitude, wavelength, 0.0, length, 1.0));
    }
    std::fs::write(dir.path().join("profiles/wave.csv"), &csv).unwrap();
    let spec = write_spec(
        dir.path(),
        "profile.yaml",
        concat!(
            "study: profile\n",
            "base: {irregularity: {amplitude: 0.1 mm, wavelength: 0.5 m, profile_file: profiles/wave.csv}}\n",
            "analyses:\n  contact: {distance: 4 m, dt: 4e-5, output_rate: 5000 Hz, margin: 0.5 m}\n",
            "grid:\n  irregularity.kind: [harmonic, profile]\n",
        ),
    );
    // Run from another directory: the path is relative to the study file.
    let o = study(&["run", spec.to_str().unwrap(), "--out", dir.path().join("out").to_str().unwrap()], Path::new("/"));
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    for col in ["contact_force_max_n_w1", "contact_force_min_n_w1", "contact_force_std_n_w2"] {
        let v = cases.column(col).unwrap().f64().unwrap();
        let (h, p) = (v.get(0).unwrap(), v.get(1).unwrap());
        assert!((h - p).abs() < 2e-3 * h.abs(), "{col}: harmonic {h}, profile {p}");
    }
    let plan = |dir: &Path| text(&study(&["plan", "profile.yaml"], dir));
    let before = plan(dir.path());
    csv.push_str("78.01,0\n");
    std::fs::write(dir.path().join("profiles/wave.csv"), &csv).unwrap();
    let after = plan(dir.path());
    assert_ne!(before, after, "a changed profile must change the case id");
}

/// Profile errors name the study file and line, the profile file and its bad line, or the
/// stretch the wheels need.
#[test]
fn bad_profiles_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let spec = |file: &str| {
        format!(
            "study: p\nanalyses:\n  contact: {{distance: 4 m}}\nbase:\n  irregularity:\n    kind: profile\n    profile_file: {file}\n"
        )
    };
    let check = |file: &str| {
        write_spec(dir.path(), "p.yaml", &spec(file));
        let o = study(&["check", "p.yaml"], dir.path());
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        text(&o)
    };
    let msg = check("missing.csv");
    assert!(msg.contains("p.yaml:line 7") && msg.contains("missing.csv") && msg.contains("cannot read"), "{msg}");
    std::fs::write(dir.path().join("bad.csv"), "x_m,z_m\n0,0\n1,oops\n").unwrap();
    let msg = check("bad.csv");
    assert!(msg.contains("bad.csv") && msg.contains("line 3") && msg.contains("oops"), "{msg}");
    std::fs::write(dir.path().join("short.csv"), "x_m,z_m\n30,0\n40,0\n").unwrap();
    let msg = check("short.csv");
    assert!(msg.contains("covers x = 30 to 40 m") && msg.contains("35.7 to 42.3"), "{msg}");
    write_spec(dir.path(), "p.yaml", "study: p\nanalyses:\n  contact: {}\nbase:\n  irregularity: {kind: profile}\n");
    let o = study(&["check", "p.yaml"], dir.path());
    assert!(text(&o).contains("needs a CSV file"), "{}", text(&o));
}

#[test]
fn harmonic_stretch_must_not_be_empty() {
    let msg = bad(concat!(
        "study: h\nanalyses:\n  contact: {}\n",
        "base:\n  irregularity: {kind: harmonic, from: 50 m, to: 40 m}\n"
    ));
    assert!(msg.contains("irregularity.from") && msg.contains("no irregular stretch before 40 m"), "{msg}");
}

/// A study run as three shards (as the tasks of a Slurm job array would: the last one through
/// the SLURM_ARRAY_* variables) into one cache, then collected, gives the same tables as one
/// run; shards write no tables, and collecting before every shard has run marks the missing
/// cases `not_run` with exit code 1.
#[test]
fn sharded_run_and_collect_equal_a_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "sharded.yaml",
        concat!(
            "study: sharded\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n",
            "analyses:\n  track_stiffness: {first_seat: 19, last_seat: 23}\n",
            "  receptance: {seat: 21, f_max: 600 Hz, f_step: 20 Hz}\n",
            "grid:\n  foundation.stiffness: [50 MN/m^3, 100 MN/m^3, 200 MN/m^3]\n  pads.stiffness: [40 MN/m, 80 MN/m]\n",
        ),
    );
    let spec = spec.to_str().unwrap();
    let o = study(&["run", spec, "--out", "single", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let o = study(&["run", spec, "--out", "sharded", "--shard", "0/3"], dir.path());
    assert!(o.status.success() && text(&o).contains("study collect"), "{}", text(&o));
    assert!(!dir.path().join("sharded/cases.parquet").exists(), "a shard writes no tables");
    let o = study(&["collect", spec, "--out", "sharded"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let status = read(&dir.path().join("sharded/cases.parquet")).column("status").unwrap().str().unwrap().clone();
    let statuses: Vec<&str> = (0..6).map(|i| status.get(i).unwrap()).collect();
    assert_eq!(statuses, ["ok", "not_run", "not_run", "ok", "not_run", "not_run"]);
    let o = study(&["run", spec, "--out", "sharded", "--shard", "1/3", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["run", spec, "--out", "sharded", "--shard", "slurm", "--quiet"])
        .envs([("SLURM_ARRAY_TASK_ID", "12"), ("SLURM_ARRAY_TASK_MIN", "10"), ("SLURM_ARRAY_TASK_COUNT", "3")])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    collect_equals_single_run(dir.path(), spec);
    let bad = study(&["run", spec, "--shard", "3/3"], dir.path());
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad).contains("0 <= I < N"), "{}", text(&bad));
    let no_env = study(&["run", spec, "--shard", "slurm"], dir.path());
    assert!(text(&no_env).contains("SLURM_ARRAY_TASK_ID is not set"), "{}", text(&no_env));
}

/// `study slurm` prints a job-array script: one task per shard, each running its shard into
/// the shared output folder, and the dependent collect job to submit after it. The script runs
/// (bash, with a stand-in `srun`) as the two tasks, and collecting gives both cases.
#[test]
fn slurm_script_runs_one_shard_per_task() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let o =
        study(&["slurm", spec.to_str().unwrap(), "--shards", "2", "--out", "out", "--time", "00:10:00"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let script = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(script.starts_with("#!/bin/bash"), "{script}");
    for line in
        ["#SBATCH --array=0-1", "#SBATCH --time=00:10:00", "--shard \"slurm/2\"", "collect", "--dependency=afterany"]
    {
        assert!(script.contains(line), "missing `{line}`:\n{script}");
    }
    assert!(dir.path().join("out/slurm").is_dir(), "log folder exists before submission");
    // Run the script as the two array tasks would, with `srun` standing in for Slurm's.
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    std::fs::write(bin.join("srun"), "#!/bin/sh\nexec \"$@\"\n").unwrap();
    std::fs::write(dir.path().join("job.sh"), &script).unwrap();
    Command::new("chmod").arg("+x").arg(bin.join("srun")).status().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    for task in ["0", "1"] {
        let o = Command::new("bash")
            .arg("job.sh")
            .env("PATH", &path)
            .envs([("SLURM_ARRAY_TASK_ID", task), ("SLURM_ARRAY_TASK_MIN", "0"), ("SLURM_ARRAY_TASK_COUNT", "2")])
            .env("SLURM_CPUS_PER_TASK", "1")
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "task {task}: {}", text(&o));
    }
    let o = study(&["collect", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let status = read(&dir.path().join("out/cases.parquet")).column("status").unwrap().str().unwrap().clone();
    assert_eq!((0..2).map(|i| status.get(i).unwrap()).collect::<Vec<_>>(), ["ok", "ok"]);
    let o = study(&["slurm", spec.to_str().unwrap(), "--shards", "3"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("needs 1 to 2"), "{}", text(&o));
}

/// Time-step control by step doubling: from a coarse dt the run halves the step until dt and
/// dt / 2 agree within the tolerance, records the step used and the difference, and that
/// difference bounds the true error of the kept run (against a run at 5 us). A tolerance that
/// four halvings cannot meet fails the case with the figures.
#[test]
fn time_step_control_bounds_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "steps.yaml",
        concat!(
            "study: steps\nbase: {irregularity: {kind: harmonic, amplitude: 0.05 mm, wavelength: 0.1 m}}\n",
            "analyses:\n  contact: {distance: 4 m, output_rate: 5000 Hz, margin: 0.5 m}\n",
            "cases:\n",
            "  - {analyses.contact.dt: 2e-4, analyses.contact.step_tolerance: 0.002}\n",
            "  - {analyses.contact.dt: 5e-6}\n",
            "  - {analyses.contact.dt: 2e-4, analyses.contact.step_tolerance: 1e-9}\n",
        ),
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("time-step control") && text(&o).contains("after 4 halvings"), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let dt = cases.column("contact_dt_s").unwrap().f64().unwrap().get(0).unwrap();
    let estimate = cases.column("contact_step_difference_n").unwrap().f64().unwrap().get(0).unwrap();
    let q = cases.column("contact_static_load_n").unwrap().f64().unwrap().get(0).unwrap();
    assert!(dt < 2e-4 && estimate < 0.002 * q, "dt {dt}, estimate {estimate}");
    let f = read(&dir.path().join("out/contact_force.parquet"));
    let ids = cases.column("case_id").unwrap().str().unwrap().clone();
    let force = |case: usize| -> Vec<(f64, f64)> {
        let id = ids.get(case).unwrap();
        let rows =
            f.clone().lazy().filter(col("case_id").eq(lit(id)).and(col("wheelset").eq(lit(1)))).collect().unwrap();
        let (t, v) = (rows.column("t_s").unwrap().f64().unwrap(), rows.column("force_n").unwrap().f64().unwrap());
        (0..rows.height()).map(|i| (t.get(i).unwrap(), v.get(i).unwrap())).collect()
    };
    let (controlled, reference) = (force(0), force(1));
    assert_eq!(controlled.len(), reference.len());
    let window: Vec<f64> = controlled
        .iter()
        .zip(&reference)
        .filter(|((t, _), _)| *t * 250.0 / 3.6 >= 0.5 && *t * 250.0 / 3.6 <= 3.5)
        .map(|((_, a), (_, b))| (a - b).powi(2))
        .collect();
    let error = (window.iter().sum::<f64>() / window.len() as f64).sqrt();
    println!("dt {dt:e} s: step difference {estimate:.1} N, error against 5 us {error:.1} N");
    assert!(error < estimate, "error {error} N exceeds the estimate {estimate} N");
}

#[test]
fn hht_alpha_needs_the_direct_integrator() {
    let msg = bad("study: h\nanalyses:\n  contact: {hht_alpha: -0.05}\n");
    assert!(msg.contains("analyses.contact.hht_alpha") && msg.contains("method direct only"), "{msg}");
    let msg = bad("study: h\nanalyses:\n  contact: {method: direct, hht_alpha: -0.5}\n");
    assert!(msg.contains("[-0.333"), "{msg}");
}

/// Long steps are accepted by both integrators (the modal one is stable for every step).
#[test]
fn long_steps_are_accepted_by_both_integrators() {
    let ok = tempfile::tempdir().unwrap();
    for method in ["modal", "direct"] {
        std::fs::write(
            ok.path().join("d.yaml"),
            format!("study: s\nanalyses:\n  contact: {{dt: 1e-3, method: {method}, output_rate: 500 Hz}}\n"),
        )
        .unwrap();
        let o = study(&["check", "d.yaml"], ok.path());
        assert!(o.status.success(), "{}", text(&o));
    }
}

/// Slab envelopes through the binary: `slab_moment` and `foundation_force` are written for both
/// integrators at the slab nodes, which agree on the extreme moment and foundation force within
/// 3 %, and the foundation force peaks near the static wheel load spread over the bed (order Q
/// per metre).
#[test]
fn slab_moment_and_foundation_force_envelopes() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "slab.yaml",
        concat!(
            "study: slab\nanalyses:\n  contact: {distance: 4 m, dt: 4e-5, output_rate: 5000 Hz, margin: 0.5 m, slab_response: on}\n",
            "grid:\n  analyses.contact.method: [modal, direct]\n",
        ),
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let pair = |col: &str| {
        let v = cases.column(col).unwrap().f64().unwrap();
        (v.get(0).unwrap(), v.get(1).unwrap())
    };
    for col in ["slab_moment_max_nm", "slab_moment_min_nm", "foundation_force_max_n_per_m"] {
        let (modal, direct) = pair(col);
        assert!((modal - direct).abs() < 0.03 * direct.abs(), "{col}: modal {modal}, direct {direct}");
    }
    let (force, _) = pair("foundation_force_max_n_per_m");
    assert!(force > 2e4 && force < 1e5, "{force} N/m");
    for col in
        ["slab_moment_max_nm", "slab_moment_min_nm", "foundation_force_max_n_per_m", "foundation_pressure_max_pa"]
    {
        let (modal, direct) = pair(col);
        println!("{col}: modal {modal:.1}, direct {direct:.1}");
    }
    // Moments at the slab nodes, as the foundation forces.
    let m = read(&dir.path().join("out/slab_moment.parquet"));
    let f = read(&dir.path().join("out/foundation_force.parquet"));
    assert!(m.height() > 50 && f.height() == m.height(), "{} {}", m.height(), f.height());
}

/// `study compare`: a rerun of the same study is identical (exit 0); the same grid with a stiffer
/// pad in the base matches case by case on the varied foundation stiffness, names the changed
/// parameter, reports the track stiffness rising, and exits 1.
#[test]
fn compare_two_runs_of_a_study() {
    let dir = tempfile::tempdir().unwrap();
    let smoke = std::fs::read_to_string(repo("studies/smoke.yaml")).unwrap();
    let stiffer = smoke
        .replace("  mesh: {elements_per_bay: 2}\n", "  mesh: {elements_per_bay: 2}\n  pads: {stiffness: 80 MN/m}\n");
    assert_ne!(smoke, stiffer);
    for (name, yaml) in [("a.yaml", &smoke), ("b.yaml", &smoke), ("c.yaml", &stiffer)] {
        let spec = write_spec(dir.path(), name, yaml);
        let out = name.trim_end_matches(".yaml");
        let o = study(&["run", spec.to_str().unwrap(), "--out", out, "--quiet"], dir.path());
        assert!(o.status.success(), "{}", text(&o));
    }
    let same = study(&["compare", "a", "b"], dir.path());
    assert!(same.status.success(), "{}", text(&same));
    assert!(text(&same).contains("2 case(s) matched") && text(&same).contains("no summary changed"), "{}", text(&same));
    let changed = study(&["compare", "a", "c"], dir.path());
    let msg = text(&changed);
    assert_eq!(changed.status.code(), Some(1), "{msg}");
    assert!(msg.contains("parameter pads.stiffness: 40000000 -> 80000000"), "{msg}");
    let line = msg.lines().find(|l| l.starts_with("stiffness_mean_n_per_m")).unwrap_or_else(|| panic!("{msg}"));
    let values: Vec<f64> = line.split_whitespace().filter_map(|w| w.parse().ok()).collect();
    assert!(values.len() >= 3 && values[2] > values[1], "stiffer pads raise the track stiffness: {line}");
    // Tolerances: a relative bound of 1000 % hides every summary's change (the changed
    // parameter still counts: exit 1); a per-output bound brings back the stiffness summaries
    // only (machine-readable); a huge absolute bound hides them again.
    let loose = study(&["compare", "a", "c", "--tolerance", "10"], dir.path());
    assert_eq!(loose.status.code(), Some(1), "{}", text(&loose));
    assert!(text(&loose).contains("no summary changed by more than 1e1"), "{}", text(&loose));
    let json = |args: &[&str]| -> serde_json::Value {
        let o = study(&[&["compare", "a", "c", "--json", "-"], args].concat(), dir.path());
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(&o)))
    };
    let per_output = json(&["--tolerance", "10", "--tol", "stiffness_*=1e-9"]);
    let changed: Vec<&str> =
        per_output["changes"].as_array().unwrap().iter().map(|c| c["output"].as_str().unwrap()).collect();
    assert!(changed.contains(&"stiffness_mean_n_per_m"), "{per_output}");
    assert!(changed.iter().all(|c| c.starts_with("stiffness_")), "{per_output}");
    let absolute = json(&["--tolerance", "1e-12", "--absolute", "1e12"]);
    assert_eq!(absolute["changes"].as_array().unwrap().len(), 0, "{absolute}");
    assert_eq!(absolute["parameters"][0]["path"], "pads.stiffness", "{absolute}");
}

/// Analysis defaults follow the track: on a 40-bay track the stiffness window is the middle
/// seat ± 6 (15–27 of 41) and the receptance seat the middle one (21), where the 120-bay
/// defaults 55–67 and 61 would lie off the track.
#[test]
fn analysis_defaults_follow_the_track() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "short.yaml",
        "study: short\nbase:\n  geometry: {bays: 40}\nanalyses:\n  track_stiffness: {}\n  receptance: {f_max: 50 Hz}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let int = |name: &str| cases.column(name).unwrap().cast(&DataType::Int64).unwrap().i64().unwrap().get(0);
    assert_eq!(int("analyses.track_stiffness.first_seat"), Some(15));
    assert_eq!(int("analyses.track_stiffness.last_seat"), Some(27));
    assert_eq!(int("analyses.receptance.seat"), Some(21));
}

/// Every problem at once: a problem of the file (an unknown key) and one the planner finds
/// (a seat off the track) in one report; a problem shared by every case of a grid is reported
/// once, naming its cases.
#[test]
fn file_and_plan_problems_are_reported_together() {
    let msg = bad("study: b\nbase:\n  pads: {stifness: 1}\nanalyses:\n  track_stiffness: {last_seat: 500}\n");
    assert!(msg.contains("stifness") && msg.contains("seat 500 is outside the track"), "{msg}");
    let msg = bad(
        "study: b\nanalyses:\n  track_stiffness: {last_seat: 500}\ngrid:\n  pads.stiffness: [20 MN/m, 40 MN/m, 60 MN/m]\n",
    );
    assert_eq!(msg.matches("seat 500 is outside").count(), 1, "{msg}");
    assert!(msg.contains("(cases 0, 1, 2)"), "{msg}");
}

/// Output rates are compared with the step rate with a tolerance (100 kHz at dt = 10 us is
/// the step rate itself) and must divide it (every k-th step is written).
#[test]
fn output_rate_must_divide_the_step_rate() {
    let dir = tempfile::tempdir().unwrap();
    write_spec(dir.path(), "r.yaml", "study: r\nanalyses:\n  contact: {dt: 1e-5 s, output_rate: 100000 Hz}\n");
    let o = study(&["check", "r.yaml"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let msg = bad("study: r\nanalyses:\n  contact: {dt: 1e-5 s, output_rate: 30000 Hz}\n");
    assert!(msg.contains("does not divide the time-step rate") && msg.contains("25000 Hz"), "{msg}");
}

/// The ids of the cases of a results folder, in case order.
fn case_ids(out: &Path) -> Vec<String> {
    let cases = read(&out.join("cases.parquet"));
    let ids = cases.column("case_id").unwrap().str().unwrap().clone();
    (0..ids.len()).map(|i| ids.get(i).unwrap().to_string()).collect()
}

/// Temporary files and folders anywhere under `dir`.
fn temporaries(dir: &Path) -> Vec<PathBuf> {
    walk(dir)
        .into_iter()
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            name.ends_with(".tmp") || name.starts_with(".tmp-")
        })
        .collect()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// A damaged cache entry (a table truncated, a table deleted, a garbage summary, an entry
/// without its checksums as an older version wrote them) is never trusted: the rerun warns,
/// naming the case and the file, `--explain` says it is recomputed, the case runs again, and
/// the tables equal a clean run's. The repaired entry is then used as usual.
#[test]
fn damaged_cache_entries_are_recomputed_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let spec = spec.to_str().unwrap();
    for out in ["clean", "out"] {
        let o = study(&["run", spec, "--out", out, "--quiet"], dir.path());
        assert!(o.status.success(), "{}", text(&o));
    }
    let out = dir.path().join("out");
    let ids = case_ids(&out);
    let entry = |case: usize| out.join("cache").join(&ids[case]);
    let truncate = |path: PathBuf| {
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 3]).unwrap();
    };
    type Harm = (usize, &'static str, Box<dyn Fn(PathBuf)>);
    let harms: Vec<Harm> = vec![
        (0, "foundation.parquet", Box::new(truncate)),
        (1, "receptance.parquet", Box::new(|p| std::fs::remove_file(p).unwrap())),
        (0, "summary.json", Box::new(|p| std::fs::write(p, "{\"summaries\": [[\"x\", 1e300]], garbage").unwrap())),
        (1, "entry.json", Box::new(|p| std::fs::remove_file(p).unwrap())),
    ];
    for (case, file, harm) in harms {
        harm(entry(case).join(file));
        let o = study(&["run", spec, "--out", "out", "--explain"], dir.path());
        let (msg, err) = (text(&o), stderr(&o));
        assert_eq!(o.status.code(), Some(0), "{msg}");
        let warning = format!("warning: case {case} ({}): the cached result is damaged: {file}", ids[case]);
        assert!(err.contains(&warning), "{file}: {err}");
        let why = format!("case {case:>4} {}: runs: the cached result is damaged ({file}", ids[case]);
        assert!(msg.contains(&why), "{msg}");
        assert!(msg.contains("2 case(s) ok (1 from cache)"), "{msg}");
        assert_same_tables(&dir.path().join("clean"), &out);
        let again = study(&["run", spec, "--out", "out"], dir.path());
        assert!(text(&again).contains("2 case(s) ok (2 from cache)") && !stderr(&again).contains("warning"));
    }
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
}

/// `study collect` verifies the entries too: a damaged one is reported (warning naming the
/// case and the file) and its case is `not_run` (exit 1); the shard run again recomputes it,
/// and the collected tables equal a single run's.
#[test]
fn collect_reports_damaged_entries_as_not_run() {
    let dir = tempfile::tempdir().unwrap();
    let spec = smoke_single_and_sharded(dir.path());
    let spec = spec.as_str();
    let ids = case_ids(&dir.path().join("single"));
    let table = dir.path().join("sharded/cache").join(&ids[1]).join("track_stiffness.parquet");
    let bytes = std::fs::read(&table).unwrap();
    std::fs::write(&table, &bytes[..bytes.len() - 8]).unwrap();
    let o = study(&["collect", spec, "--out", "sharded"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        stderr(&o).contains(&format!("case 1 ({}): the cached result is damaged: track_stiffness.parquet", ids[1]))
    );
    let status = read(&dir.path().join("sharded/cases.parquet")).column("status").unwrap().str().unwrap().clone();
    assert_eq!((status.get(0), status.get(1)), (Some("ok"), Some("not_run")));
    let o = study(&["run", spec, "--out", "sharded", "--shard", "0/1", "--quiet"], dir.path());
    assert!(o.status.success() && stderr(&o).contains("recomputing it"), "{}", text(&o));
    collect_equals_single_run(dir.path(), spec);
}

/// The tables of a rerun replace the last run's: turning `slab_response` off removes
/// `slab_moment` and `foundation_force` (whose case ids are the earlier run's), the tables still
/// produced stay, and files the tool did not write are left alone.
#[test]
fn rerun_removes_the_tables_it_no_longer_writes() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = |slab: &str| {
        format!(
            "study: stale\nbase: {{geometry: {{bays: 30}}}}\nanalyses:\n  contact: {{distance: 2 m, dt: 1e-4, output_rate: 1000 Hz, margin: 0.2 m, method: direct, slab_response: {slab}}}\n"
        )
    };
    let spec = write_spec(dir.path(), "stale.yaml", &yaml("on"));
    let out = dir.path().join("out");
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(out.join("slab_moment.parquet").exists() && out.join("foundation_force.parquet").exists());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(out.join("my_plot.parquet"), "mine").unwrap();
    write_spec(dir.path(), "stale.yaml", &yaml("off"));
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let mut tables: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".parquet"))
        .collect();
    tables.sort();
    assert_eq!(
        tables,
        ["cases.parquet", "contact_force.parquet", "contact_spectrum.parquet", "foundation.parquet", "my_plot.parquet"]
    );
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let mut listed: Vec<&str> = manifest["tables"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    listed.sort();
    assert_eq!(listed, ["cases", "contact_force", "contact_spectrum", "foundation"]);
    assert_eq!(manifest["study"], "stale");
}

/// A results folder belongs to its study: another study is refused (exit 4, both names and the
/// flag in the message, the folder untouched) unless `--overwrite`, which replaces its tables;
/// the same study with a changed spec is an ordinary rerun.
#[test]
fn another_study_is_refused_unless_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let smoke = std::fs::read_to_string(repo("studies/smoke.yaml")).unwrap();
    let spec = write_spec(dir.path(), "smoke.yaml", &smoke);
    let other = write_spec(
        dir.path(),
        "other.yaml",
        &smoke
            .replace("study: smoke", "study: other")
            .replace("  receptance: {seat: 21, f_max: 1200 Hz, f_step: 10 Hz}\n", ""),
    );
    let (spec, other) = (spec.to_str().unwrap(), other.to_str().unwrap());
    let o = study(&["run", spec, "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let out = dir.path().join("out");
    let before = case_ids(&out);
    for command in ["run", "collect"] {
        let o = study(&[command, other, "--out", "out"], dir.path());
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{msg}");
        assert!(msg.contains("study `smoke`") && msg.contains("`other`") && msg.contains("--overwrite"), "{msg}");
        assert_eq!(case_ids(&out), before, "the folder is left alone");
        assert!(out.join("receptance.parquet").exists());
    }
    let o = study(&["run", other, "--out", "out", "--overwrite", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(!out.join("receptance.parquet").exists(), "the other study's tables are replaced");
    assert_ne!(case_ids(&out), before);
    let changed = write_spec(
        dir.path(),
        "other.yaml",
        &std::fs::read_to_string(other).unwrap().replace("mesh: {elements_per_bay: 2}", "mesh: {elements_per_bay: 3}"),
    );
    let o = study(&["run", changed.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "same study, changed spec: {}", text(&o));
}

/// Runs `args` in `count` processes at once.
fn at_once(args: &[&str], dir: &Path, count: usize) -> Vec<Output> {
    let children: Vec<_> = (0..count)
        .map(|_| {
            Command::new(env!("CARGO_BIN_EXE_study"))
                .args(args)
                .current_dir(dir)
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    children.into_iter().map(|c| c.wait_with_output().unwrap()).collect()
}

/// Collects of one folder at the same time: each writes the tables or is refused with the lock
/// message (exit 4), never a crash; the tables are whole and equal a single run's.
#[test]
fn concurrent_collects_are_serialized_by_the_lock() {
    let dir = tempfile::tempdir().unwrap();
    let spec = smoke_single_and_sharded(dir.path());
    let spec = spec.as_str();
    let (mut done, mut refused) = (0, 0);
    for _ in 0..5 {
        for o in at_once(&["collect", spec, "--out", "sharded"], dir.path(), 4) {
            match o.status.code() {
                Some(0) => done += 1,
                Some(4) if stderr(&o).contains("is in use by") => refused += 1,
                _ => panic!("{}", text(&o)),
            }
        }
        assert_same_tables(&dir.path().join("single"), &dir.path().join("sharded"));
    }
    println!("{done} collects wrote the tables, {refused} were refused");
    assert!(done >= 5);
    assert!(temporaries(&dir.path().join("sharded")).is_empty());
}

/// Two shards that run the same cases at once (`--shard 0/1 --force`, twice) both succeed,
/// whichever stores a case first, and leave no temporary file or folder; the cache then
/// collects to a single run's tables.
#[test]
fn concurrent_shards_storing_the_same_cases() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let spec = spec.to_str().unwrap();
    let o = study(&["run", spec, "--out", "single", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    for _ in 0..3 {
        for o in at_once(&["run", spec, "--out", "sharded", "--shard", "0/1", "--force", "--quiet"], dir.path(), 2) {
            assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        }
        let leftovers = temporaries(&dir.path().join("sharded"));
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
    collect_equals_single_run(dir.path(), spec);
}

/// The folder lock: while another process holds it exclusively, `run`, `collect` and shards
/// are refused (exit 4) with its pid and host; while shards hold it shared, another shard runs
/// but `run` and `collect` are refused.
#[test]
fn a_locked_results_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let spec = spec.to_str().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let lock_file = || {
        std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(out.join(".slabtrack.lock"))
    };
    let held = lock_file().unwrap();
    held.try_lock().unwrap();
    std::fs::write(out.join(".slabtrack.lock"), "pid 4242 on host node17 (`study run` of study `smoke`)\n").unwrap();
    for args in [
        vec!["run", spec, "--out", "out"],
        vec!["collect", spec, "--out", "out"],
        vec!["run", spec, "--out", "out", "--shard", "0/2"],
    ] {
        let o = study(&args, dir.path());
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{args:?}: {msg}");
        assert!(msg.contains("results folder out is in use by pid 4242 on host node17"), "{msg}");
    }
    assert!(!out.join("cases.parquet").exists());
    drop(held);
    let shard = lock_file().unwrap();
    shard.try_lock_shared().unwrap();
    let o = study(&["run", spec, "--out", "out", "--shard", "0/2", "--quiet"], dir.path());
    assert!(o.status.success(), "shards share the lock: {}", text(&o));
    for command in ["run", "collect"] {
        let o = study(&[command, spec, "--out", "out"], dir.path());
        let msg = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{msg}");
        assert!(msg.contains("sharded runs") && msg.contains("once they have finished"), "{msg}");
    }
    drop(shard);
    let o = study(&["run", spec, "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let record = std::fs::read_to_string(out.join(".slabtrack.lock")).unwrap();
    assert!(record.is_empty(), "the holder is forgotten when it ends: {record}");
}

/// Every exit code, as documented in README ("Commands").
#[test]
fn exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let spec = spec.to_str().unwrap();
    let code = |args: &[&str]| {
        let o = study(args, dir.path());
        (o.status.code(), text(&o))
    };
    assert_eq!(code(&["check", spec]).0, Some(0));
    // 1: cases not run (nothing in the cache yet).
    let (c, msg) = code(&["collect", spec, "--out", "out"]);
    assert_eq!(c, Some(1), "{msg}");
    // 2: the study file cannot be read or is invalid; a wrong command line.
    write_spec(dir.path(), "bad.yaml", "study: t\nbase: {pads: {stifness: 1}}\n");
    for args in [
        &["run", "bad.yaml"][..],
        &["run", "missing.yaml"],
        &["run", spec, "--shard", "2/2"],
        &["run"],
        &["frobnicate"],
        &["run", spec, "--no-such-flag"],
    ] {
        let (c, msg) = code(args);
        assert_eq!(c, Some(2), "{args:?}: {msg}");
    }
    // 3: the results folder cannot be written or read.
    std::fs::write(dir.path().join("file"), "").unwrap();
    for args in
        [&["run", spec, "--out", "file/out"][..], &["collect", spec, "--out", "file/out"], &["summary", "nowhere"]]
    {
        let (c, msg) = code(args);
        assert_eq!(c, Some(3), "{args:?}: {msg}");
    }
    // 4: the folder belongs to another study, or is locked.
    write_spec(
        dir.path(),
        "other.yaml",
        &std::fs::read_to_string(spec).unwrap().replace("study: smoke", "study: other"),
    );
    let (c, msg) = code(&["collect", "other.yaml", "--out", "out"]);
    assert_eq!(c, Some(4), "{msg}");
    let lock = std::fs::File::options().write(true).open(dir.path().join("out/.slabtrack.lock")).unwrap();
    lock.try_lock().unwrap();
    let (c, msg) = code(&["collect", spec, "--out", "out"]);
    assert_eq!(c, Some(4), "{msg}");
}

/// An OS error is printed once, with what was being done and on which path.
#[test]
fn os_errors_say_what_failed_once() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), "").unwrap();
    let o = study(&["run", repo("studies/smoke.yaml").to_str().unwrap(), "--out", "file/out"], dir.path());
    let msg = stderr(&o);
    assert_eq!(msg.trim(), "error: cannot create results folder file/out: Not a directory (os error 20)");
    let o = study(&["summary", "nowhere"], dir.path());
    let msg = stderr(&o);
    assert_eq!(msg.trim(), "error: nowhere is not a complete results folder: there is no such folder");
    let o = study(&["check", "missing.yaml"], dir.path());
    let msg = stderr(&o);
    assert_eq!(msg.matches("os error").count(), 1, "{msg}");
}

/// `study params | head -1` and the like: a reader that has gone away ends the printing
/// quietly (exit 0, nothing on stderr), for every printing command.
#[test]
fn printing_commands_exit_quietly_on_a_closed_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let spec = spec.to_str().unwrap();
    let o = study(&["collect", spec, "--out", "out"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    for args in [
        &["params"][..],
        &["plan", spec],
        &["check", spec],
        &["summary", "out"],
        &["slurm", spec, "--shards", "2", "--out", "out"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_study"))
            .args(args)
            .current_dir(dir.path())
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        assert_eq!((o.status.code(), stderr(&o)), (Some(0), String::new()), "{args:?}");
    }
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["compare", "out", "out"])
        .current_dir(dir.path())
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    assert_eq!((o.status.code(), stderr(&o)), (Some(0), String::new()));
}

/// A byte that is not UTF-8, even in a comment, is reported at its line and column.
#[test]
fn non_utf8_byte_is_located() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.yaml"), b"study: b\n# caf\xe9\nanalyses: [receptance]\n").unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("line 2, column 6") && text(&o).contains("0xe9"), "{}", text(&o));
}

/// `--explain` names, for a case that is not cached, the nearest cached case and the
/// parameters that differ (with their units); the closest value wins a tie.
#[test]
fn explain_names_the_nearest_cached_case_and_what_differs() {
    let dir = tempfile::tempdir().unwrap();
    let head = "study: near\nbase: {geometry: {bays: 40}}\nanalyses:\n  track_stiffness: {}\ngrid:\n";
    write_spec(dir.path(), "near.yaml", &format!("{head}  pads.stiffness: [20 MN/m, 60 MN/m]\n"));
    assert!(study(&["run", "near.yaml", "--out", "out", "--quiet"], dir.path()).status.success());
    let ids = case_ids(&dir.path().join("out"));
    write_spec(dir.path(), "near.yaml", &format!("{head}  pads.stiffness: [20 MN/m, 60 MN/m, 50 MN/m]\n"));
    let o = study(&["run", "near.yaml", "--out", "out", "--explain", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let report = text(&o);
    let line = report.lines().find(|l| l.starts_with("case    2")).unwrap_or_else(|| panic!("{report}"));
    assert!(line.contains(&format!("nearest cached case {}", ids[1])), "{line} (cached: {ids:?})");
    assert!(line.contains("differs in 1 parameter(s): pads.stiffness = 6e7 N/m there, 5e7 N/m here"), "{line}");
    assert_eq!(report.lines().filter(|l| l.contains(": cached:")).count(), 2, "{report}");
}

/// SIGINT (and SIGTERM, as Slurm sends) ends a run with exit code 130 and a message saying
/// what is cached and how to resume; the rerun takes those cases from the cache.
#[test]
fn interrupted_run_says_what_is_kept_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "int.yaml",
        "study: int\nbase: {geometry: {bays: 60}}\nanalyses:\n  receptance: {seat: 30, f_step: 0.5 Hz}\n\
         grid:\n  pads.stiffness: {from: 20 MN/m, to: 120 MN/m, num: 8}\n",
    );
    for signal in ["INT", "TERM"] {
        let out = format!("out-{signal}");
        // The second run is forced: its hint must resume, not force everything again.
        let mut args = vec!["run", spec.to_str().unwrap(), "--out", &out, "-j", "1"];
        if signal == "TERM" {
            args.push("--force");
        }
        let child = Command::new(env!("CARGO_BIN_EXE_study"))
            .args(&args)
            .current_dir(dir.path())
            .stderr(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let start = std::time::Instant::now();
        while cache_entries(&dir.path().join(&out)) < 1 && start.elapsed().as_secs() < 120 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let kill = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
        assert!(kill.success());
        let o = child.wait_with_output().unwrap();
        let finished = cache_entries(&dir.path().join(&out));
        assert_eq!(o.status.code(), Some(130), "{}", text(&o));
        let msg = stderr(&o);
        assert!(msg.contains("interrupted:") && msg.contains("of 8 case(s) are done and kept"), "{msg}");
        assert!(msg.contains("to resume") && msg.contains(&format!("--out {out}")), "{msg}");
        assert!(!msg.contains("--force"), "the hint resumes instead of recomputing: {msg}");
        assert!(!dir.path().join(&out).join("cases.parquet").exists(), "no tables are written");
        let o = study(&["run", spec.to_str().unwrap(), "--out", &out], dir.path());
        assert!(o.status.success(), "{}", text(&o));
        assert!(text(&o).contains(&format!("({finished} from cache)")), "{}", text(&o));
    }
}

/// `study summary --width W` splits a wide table into blocks of at most W characters, each
/// repeating the case and the varied parameters; `plan` aligns its columns; progress lines
/// in a log (not a terminal) carry a UTC timestamp, the elapsed time and an ETA.
#[test]
fn summary_fits_the_width_and_logs_carry_time() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let log = stderr(&o);
    let last = log.lines().rev().find(|l| l.contains(" study: ")).unwrap_or_else(|| panic!("{log}"));
    let (stamp, rest) = last.split_once(' ').unwrap();
    assert!(stamp.len() == 20 && stamp.ends_with('Z') && stamp.as_bytes()[10] == b'T', "{last}");
    assert!(rest.contains("2/2 done") && rest.contains("elapsed") && rest.contains("ETA"), "{last}");

    let o = study(&["summary", "out", "--width", "80"], dir.path());
    let summary = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{}", text(&o));
    assert!(summary.lines().all(|l| l.chars().count() <= 80), "{summary}");
    let blocks: Vec<&str> = summary.split("\n\n").collect();
    assert!(blocks.len() > 2, "{summary}");
    assert!(blocks.iter().all(|b| b.starts_with("case_id") && b.contains("foundation.stiffness")), "{summary}");
    let wide = study(&["summary", "out", "--width", "0"], dir.path());
    assert_eq!(String::from_utf8_lossy(&wide.stdout).lines().count(), 3, "one block: header and two cases");

    let o = study(&["plan", spec.to_str().unwrap()], dir.path());
    let plan = String::from_utf8_lossy(&o.stdout).to_string();
    let ends: Vec<usize> = plan.lines().map(|l| l.trim_end().len()).collect();
    assert!(ends.windows(2).all(|w| w[0] == w[1]), "right-aligned last column ends in one place:\n{plan}");
}

/// `study compare` reports a resonance that is found in one run and not in the other as such,
/// with the reason the other run gives (its `_status`), and text summaries that differ; not as
/// an infinite relative change. Soft, lightly damped pads (10 MN/m, 5 kN s/m) leave no
/// out-of-phase resonance in its window.
#[test]
fn compare_reports_summaries_that_appear_or_vanish_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let analyses = "analyses:\n  receptance: {seat: 30, f_max: 400 Hz, f_step: 1 Hz}\n";
    let stiff = format!("study: fade\nbase:\n  geometry: {{bays: 60}}\n{analyses}");
    let soft = format!(
        "study: fade\nbase:\n  geometry: {{bays: 60}}\n  pads: {{stiffness: 10 MN/m, damping: 5 kN s/m}}\n{analyses}"
    );
    for (name, yaml) in [("a.yaml", &stiff), ("b.yaml", &soft)] {
        let spec = write_spec(dir.path(), name, yaml);
        let o = study(&["run", spec.to_str().unwrap(), "--out", name.trim_end_matches(".yaml"), "--quiet"], dir.path());
        assert!(o.status.success(), "{}", text(&o));
    }
    let o = study(&["compare", "a", "b"], dir.path());
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(!msg.contains("inf"), "{msg}");
    let line = msg
        .lines()
        .find(|l| l.starts_with("summary receptance_peak2_hz for the case: "))
        .unwrap_or_else(|| panic!("{msg}"));
    assert!(line.ends_with("in the old run, missing in the new (none_in_window)"), "{line}");
    assert!(msg.contains("summary receptance_peak2_status for the case: found -> none_in_window"), "{msg}");
    assert!(msg.lines().any(|l| l.starts_with("receptance_peak1_hz ")), "the peak both runs have is compared: {msg}");
}

/// A Morris study as a user runs it: the design and the indices are written, the indices
/// agree with the elementary effects recomputed here from cases.parquet and design.parquet
/// (1e-12), `study summary` ranks the factors, and a rerun takes every case from the cache.
#[test]
fn morris_study_writes_its_design_and_indices() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.yaml"),
        "study: m\nanalyses:\n  track_stiffness: {first_seat: 55, last_seat: 67}\nsensitivity:\n  method: morris\n\
         \x20 factors:\n    pads.stiffness: {from: 20 MN/m, to: 80 MN/m}\n    foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, scale: log}\n\
         \x20 trajectories: 3\n  levels: 4\n  seed: 5\ncases:\n  - {foundation.formulation: lumped}\n",
    )
    .unwrap();
    let o = study(&["run", "m.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let out = dir.path().join("out");
    let cases = read(&out.join("cases.parquet"));
    let design = read(&out.join("design.parquet"));
    // 3 trajectories of 3 points, and the extra case beside the design.
    assert_eq!(design.height(), 9);
    assert!(cases.height() <= 10 && cases.height() >= 8, "{}", cases.height());
    let s = read(&out.join("sensitivity.parquet"));
    let pick = |df: &DataFrame, c: &str| df.column(c).unwrap().clone();
    let (ids, k) = (pick(&cases, "case_id"), pick(&cases, "stiffness_mean_n_per_m"));
    let y_of = |id: &str| -> f64 {
        let i = (0..ids.len()).find(|&i| ids.str().unwrap().get(i) == Some(id)).unwrap();
        k.f64().unwrap().get(i).unwrap()
    };
    let (did, dstep, dfac, ddelta) =
        (pick(&design, "case_id"), pick(&design, "step"), pick(&design, "factor"), pick(&design, "delta"));
    for factor in ["pads.stiffness", "foundation.stiffness"] {
        let mut effects = Vec::new();
        for i in 1..design.height() {
            if dstep.i64().unwrap().get(i).unwrap() > 0 && dfac.str().unwrap().get(i) == Some(factor) {
                let (a, b) = (did.str().unwrap().get(i - 1).unwrap(), did.str().unwrap().get(i).unwrap());
                effects.push((y_of(b) - y_of(a)) / ddelta.f64().unwrap().get(i).unwrap());
            }
        }
        assert_eq!(effects.len(), 3);
        let mu_star = effects.iter().map(|e| e.abs()).sum::<f64>() / 3.0;
        let row = (0..s.height())
            .find(|&i| {
                s.column("output").unwrap().str().unwrap().get(i) == Some("stiffness_mean_n_per_m")
                    && s.column("factor").unwrap().str().unwrap().get(i) == Some(factor)
            })
            .unwrap();
        let got = s.column("mu_star").unwrap().f64().unwrap().get(row).unwrap();
        assert!((got - mu_star).abs() <= 1e-12 * mu_star, "{factor}: {got} vs {mu_star}");
    }
    let o = study(&["summary", "out", "--width", "0"], dir.path());
    let summary = text(&o);
    assert!(summary.contains("largest effect first") && summary.contains("mu*/range"), "{summary}");
    // The ranked bars: one per factor, named, with no grid figures for a design.
    let o = study(&["plot", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let svg = std::fs::read_to_string(out.join("figures/sensitivity_stiffness_mean_n_per_m.svg")).unwrap();
    let (_, texts) = svg_lines(&out.join("figures/sensitivity_stiffness_mean_n_per_m.svg"), 1);
    assert!(
        texts.contains("pads.stiffness") && texts.contains("foundation.stiffness") && texts.contains("mu*"),
        "{texts}"
    );
    assert_eq!(svg.matches("fill=\"#1F77B4\"").count(), 2, "two bars");
    assert!(
        !out.join("figures").read_dir().unwrap().any(|e| e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with("summary_"))
    );
    let o = study(&["run", "m.yaml", "--out", "out"], dir.path());
    assert!(text(&o).contains(&format!("{} from cache", cases.height())), "{}", text(&o));
}

/// An analysis setting is a factor like a track parameter (a time-step study): OAT levels of
/// the contact run's dt, beside a pad-stiffness step. The summary that echoes dt must have the
/// elasticity d ln dt / d ln dt = 1 and no dependence on the pad (to 1e-12), the force a finite
/// one; the model kind is refused as a factor before anything runs.
#[test]
fn an_analysis_setting_is_a_factor() {
    let dir = tempfile::tempdir().unwrap();
    let head = "study: o\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n  vehicle: {speed: 100 km/h}\n\
                analyses:\n  contact: {distance: 4 m, margin: 0.5 m, dt: 1e-4, method: modal, output_rate: 5000 Hz}\n";
    std::fs::write(
        dir.path().join("o.yaml"),
        format!(
            "{head}sensitivity:\n  method: oat\n  factors:\n    analyses.contact.dt: [5e-5, 1e-4, 2e-4]\n    \
             pads.stiffness: {{step: 10 %}}\n"
        ),
    )
    .unwrap();
    let o = study(&["run", "o.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let s = read(&dir.path().join("out/sensitivity.parquet"));
    let value = |output: &str, factor: &str| {
        let row = (0..s.height())
            .find(|&i| {
                s.column("output").unwrap().str().unwrap().get(i) == Some(output)
                    && s.column("factor").unwrap().str().unwrap().get(i) == Some(factor)
            })
            .unwrap_or_else(|| panic!("no row for {output} / {factor}"));
        s.column("elasticity").unwrap().f64().unwrap().get(row).unwrap()
    };
    assert!((value("contact_dt_s", "analyses.contact.dt") - 1.0).abs() < 1e-12);
    assert!(value("contact_dt_s", "pads.stiffness").abs() < 1e-12);
    assert!(value("contact_force_max_n_w1", "analyses.contact.dt").is_finite());
    let msg = bad(&format!("{head}sensitivity:\n  method: oat\n  factors: {{model: [track2d, track3d]}}\n"));
    assert!(msg.contains("sensitivity.factors.model") && msg.contains("not a factor"), "{msg}");
}

/// The catalogue of numeric summaries (what `sensitivity.outputs` may name) against what cases
/// write: a 2D and a 3D case with every analysis (stiffness, modes, modal receptance, modal
/// contact with step control and slab fields) write no numeric summary the catalogue lacks;
/// and a misspelled output is a located error before anything runs, with the nearest name.
#[test]
fn sensitivity_outputs_are_the_summaries_cases_write() {
    let dir = tempfile::tempdir().unwrap();
    let spec = "study: d\nbase:\n  geometry: {bays: 20}\n  mesh: {elements_per_bay: 2, preset: low}\n  modes: {f_max: 300 Hz}\n  \
                vehicle: {speed: 100 km/h}\nanalyses:\n  track_stiffness: {}\n  modes: {}\n  \
                receptance: {f_max: 200 Hz, f_step: 10 Hz, method: modal}\n  \
                contact: {distance: 2 m, margin: 0.5 m, dt: 1e-4, output_rate: 5000 Hz, method: modal, slab_response: on, step_tolerance: 0.01}\n\
                cases:\n  - {model: track2d}\n  - {model: track3d, solid.length: 1.3 m}\n";
    std::fs::write(dir.path().join("d.yaml"), spec).unwrap();
    let o = study(&["run", "d.yaml", "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let plan = slabtrack::study::load_str(spec, Path::new("d.yaml"), &|_| Err("no profiles".into()), None).unwrap();
    let cases = read(&dir.path().join("out/cases.parquet"));
    let bookkeeping = ["case_index", "elapsed_s", "model_equations", "solid_nodes_per_bay", "vtk_points", "vtk_cells"];
    for (i, case) in plan.cases.iter().enumerate() {
        let known = slabtrack::study::summaries::numeric(&case.config);
        let mut written = 0;
        for c in cases.columns() {
            let name = c.name().as_str();
            if matches!(c.dtype(), DataType::String)
                || bookkeeping.contains(&name)
                || slabtrack::model::schema::all_params().any(|p| p.path == name)
                || c.get(i).map_or(true, |v| v.is_null())
            {
                continue;
            }
            written += 1;
            assert!(known.iter().any(|k| k == name), "case {i} writes `{name}`, which the catalogue lacks");
        }
        assert!(written > 30, "case {i}: {written} summaries");
    }
    let msg =
        bad("study: t\nanalyses: {track_stiffness: {}}\nsensitivity:\n  method: oat\n  factors: [pads.stiffness]\n  \
         outputs: [stiffness_mean_n_per_m, stifness_max_n_per_m]\n");
    assert!(msg.contains("line 6") && msg.contains("sensitivity.outputs[1]"), "{msg}");
    assert!(msg.contains("did you mean `stiffness_max_n_per_m`"), "{msg}");
}

/// Bad sensitivity blocks: each problem located with its path, all reported at once, before
/// anything runs.
#[test]
fn sensitivity_block_errors_are_located() {
    let head = "study: t\nanalyses: {track_stiffness: {}}\n";
    let msg = bad(&format!(
        "{head}sensitivity:\n  method: morris\n  factors:\n    pads.stifness: {{from: 1, to: 2}}\n    \
         pads.damping: {{from: 20 kg, to: 30 kN s/m}}\n    foundation.stiffness: {{from: 400 MN/m^3, to: 100 MN/m^3}}\n    \
         foundation.damping: {{from: 0 kN s/m^3, to: 100 kN s/m^3, scale: log}}\n  trajectories: 1\n  levels: 5\n  samples: 64\n"
    ));
    assert!(msg.contains("did you mean `pads.stiffness`"), "{msg}");
    assert!(msg.contains("sensitivity.factors.pads.damping.from"), "{msg}");
    assert!(msg.contains("sensitivity.factors.foundation.stiffness.to") && msg.contains("must be below"), "{msg}");
    assert!(msg.contains("log scale needs positive ends"), "{msg}");
    assert!(msg.contains("sensitivity.trajectories") && msg.contains("[2, 10000]"), "{msg}");
    assert!(msg.contains("sensitivity.levels") && msg.contains("even"), "{msg}");
    assert!(msg.contains("sensitivity.samples") && msg.contains("applies to method sobol only"), "{msg}");
    let lines: Vec<&str> = msg.lines().filter(|l| l.contains(":line ")).collect();
    assert_eq!(lines.len(), 7, "{msg}");
    assert!(lines[0].contains("line 6") && lines[6].contains("line 12"), "in file order: {msg}");
    let msg = bad(&format!(
        "{head}grid:\n  pads.damping: [1, 2]\nsensitivity:\n  method: oat\n  factors: [pads.stiffness, foundation.formulation]\n"
    ));
    assert!(msg.contains("`grid`") && msg.contains("cannot be combined with `sensitivity:`"), "{msg}");
    assert!(msg.contains("sensitivity.factors.foundation.formulation") && msg.contains("not real-valued"), "{msg}");
    let msg = bad(&format!(
        "{head}sensitivity:\n  method: sobol\n  factors: {{pads.stiffness: {{from: 10 MN/m, to: 100 MN/m}}}}\n"
    ));
    assert!(msg.contains("sensitivity.samples") && msg.contains("missing"), "{msg}");
    // A bare number in a dimensional factor's range (it would be read in SI: 20 N/m), and a
    // factor listed twice.
    let msg = bad(&format!(
        "{head}sensitivity:\n  method: morris\n  factors:\n    pads.stiffness: {{from: 20, to: 80 MN/m}}\n    \
         foundation.random.cov: {{from: 0.1, to: 0.3}}\n"
    ));
    assert!(msg.contains("sensitivity.factors.pads.stiffness.from") && msg.contains("needs its unit"), "{msg}");
    assert!(!msg.contains("random.cov"), "a dimensionless factor takes bare numbers: {msg}");
    let msg =
        bad(&format!("{head}sensitivity:\n  method: oat\n  factors: [pads.stiffness, pads.damping, pads.stiffness]\n"));
    assert!(msg.contains("sensitivity.factors.pads.stiffness") && msg.contains("listed twice"), "{msg}");
    let msg = bad(&format!(
        "{head}sensitivity:\n  method: oat\n  step: 10 %\n  factors: [foundation.random.cov]\nbase: {{foundation.random.cov: 0}}\n"
    ));
    assert!(msg.contains("base value is 0"), "{msg}");
    let msg = bad(&format!("{head}sensitivity:\n  method: oat\n  step: 150 %\n  factors: [pads.stiffness]\n"));
    assert!(msg.contains("sensitivity.step") && msg.contains("(0 %, 100 %)"), "{msg}");
    let msg = bad(&format!("{head}sensitivity:\n  method: oat\n  factors: {{pads.stiffness: [40 MN/m, -1 MN/m]}}\n"));
    assert!(
        msg.contains("sensitivity.factors.pads.stiffness[1]") && msg.contains("outside the allowed range"),
        "{msg}"
    );
}

/// The nightly job as cron runs it: the first night has nothing to compare with, the second
/// (same study) reports no change and exits 0, the third (a stiffer pad in the base) reports
/// the changed parameter and summaries and exits 1; only the last two nights are kept.
#[test]
fn nightly_script_reports_no_change_then_the_change() {
    let dir = tempfile::tempdir().unwrap();
    let spec = |pad: &str| {
        format!(
            "study: tiny_nightly\nbase:\n  geometry: {{bays: 40}}\n  mesh: {{elements_per_bay: 2}}\n  pads: {{stiffness: {pad}}}\n\
             analyses:\n  track_stiffness: {{first_seat: 19, last_seat: 23}}\nsensitivity:\n  method: oat\n  step: 10 %\n\
             \x20 factors: [pads.stiffness, foundation.stiffness]\ncompare: {{relative: 1e-9, outputs: {{stiffness_max_x_m: {{absolute: 0.01}}}}}}\n"
        )
    };
    let night = |name: &str, pad: &str| {
        std::fs::write(dir.path().join("n.yaml"), spec(pad)).unwrap();
        Command::new("bash")
            .args([
                repo("scripts/nightly.sh").to_str().unwrap(),
                "--spec",
                "n.yaml",
                "--root",
                "nights",
                "--keep",
                "2",
                "--night",
                name,
                "--study",
                env!("CARGO_BIN_EXE_study"),
            ])
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    let report = |name: &str| std::fs::read_to_string(dir.path().join("nights").join(name).join("report.md")).unwrap();
    let o = night("2026-01-01", "40 MN/m");
    assert!(o.status.success(), "{}", text(&o));
    assert!(report("2026-01-01").contains("compared with: nothing"), "{}", report("2026-01-01"));
    let o = night("2026-01-02", "40 MN/m");
    assert!(o.status.success(), "{}", text(&o));
    let r = report("2026-01-02");
    assert!(r.contains("compared with 2026-01-01: no change beyond tolerance"), "{r}");
    assert!(r.contains("5 case(s) ok") && r.contains("Sensitivities, largest effect first"), "{r}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("nights/2026-01-02/compare.json")).unwrap())
            .unwrap();
    assert_eq!(json["identical"], true);
    let o = night("2026-01-03", "50 MN/m");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let r = report("2026-01-03");
    assert!(r.contains("changes beyond tolerance") && r.contains("parameter pads.stiffness"), "{r}");
    assert!(r.contains("stiffness_mean_n_per_m"), "{r}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("nights/2026-01-03/compare.json")).unwrap())
            .unwrap();
    assert_eq!(json["identical"], false);
    assert!(json["changes"].as_array().unwrap().iter().any(|c| c["output"] == "stiffness_mean_n_per_m"));
    let kept: Vec<String> = std::fs::read_dir(dir.path().join("nights"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!kept.contains(&"2026-01-01".to_string()) && kept.len() == 2, "{kept:?}");
}

/// A small study with every table a figure is drawn from (stiffness, receptance at both
/// excitations, modes, a modal contact run with the slab envelopes), four cases of a 2 x 2 grid
/// of bed modulus and pad stiffness, and a fifth that fails (a model over the size limit).
fn plotted_study(dir: &Path) -> PathBuf {
    let spec = write_spec(
        dir,
        "plots.yaml",
        "study: plots\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n  vehicle: {speed: 200 km/h}\n\
         analyses:\n  track_stiffness: {first_seat: 19, last_seat: 23}\n  receptance: {seat: 21, f_max: 1200 Hz, f_step: 10 Hz}\n\
         \x20 modes: {}\n  contact: {distance: 4 m, method: modal, slab_response: on}\n\
         cases:\n  - {foundation.stiffness: 50 MN/m^3, pads.stiffness: 40 MN/m}\n  - {foundation.stiffness: 50 MN/m^3, pads.stiffness: 80 MN/m}\n\
         \x20 - {foundation.stiffness: 200 MN/m^3, pads.stiffness: 40 MN/m}\n  - {foundation.stiffness: 200 MN/m^3, pads.stiffness: 80 MN/m}\n\
         \x20 - {geometry.bays: 4000, mesh.elements_per_bay: 256}\n",
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir);
    assert_eq!(o.status.code(), Some(1), "one case fails: {}", text(&o));
    dir.join("out")
}

/// The data lines of an SVG: polylines drawn 2 px wide (as lines are when they have a legend;
/// axes and grid are 1 px) with more than `min_points` points, spanning more than 30 px in x
/// (the legend's samples are 18 px wide); and its text, after checking that it parses as XML.
fn svg_lines(path: &Path, min_points: usize) -> (usize, String) {
    let svg = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = quick_xml::Reader::from_str(&svg);
    let (mut lines, mut texts) = (0, String::new());
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Empty(e) | quick_xml::events::Event::Start(e))
                if e.name().as_ref() == b"polyline" =>
            {
                let points = e
                    .try_get_attribute("points")
                    .unwrap()
                    .map(|a| a.unescape_value().unwrap().to_string())
                    .unwrap_or_default();
                let xs: Vec<f64> =
                    points.split_whitespace().filter_map(|p| p.split(',').next()?.parse().ok()).collect();
                let extent = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - xs.iter().copied().fold(f64::INFINITY, f64::min);
                let wide = e.try_get_attribute("stroke-width").unwrap().is_some_and(|a| a.value.as_ref() == b"2");
                if xs.len() > min_points && extent > 30.0 && wide {
                    lines += 1;
                }
            }
            Ok(quick_xml::events::Event::Text(t)) => {
                texts.push_str(&t.decode().unwrap());
                texts.push('\n');
            }
            Ok(_) => {}
            Err(e) => panic!("{} is not well-formed XML at {}: {e}", path.display(), reader.buffer_position()),
        }
    }
    (lines, texts)
}

/// `study plot` draws every figure kind from a study's tables: each SVG is well-formed XML with
/// one data line per case and panel (a failed case is named in a note instead); PNGs decode to
/// the chart's size; a selection of only the failed case gives figures with notes, not an error;
/// a second plot with fewer cases removes the figures it no longer draws.
#[test]
fn plot_draws_every_figure_kind_from_the_tables() {
    let dir = tempfile::tempdir().unwrap();
    let out = plotted_study(dir.path());
    let o = study(&["plot", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let figures = out.join("figures");
    for name in [
        "receptance_rail_direct",
        "receptance_slab_cross",
        "track_stiffness",
        "contact_force",
        "contact_spectrum",
        "slab_envelopes",
        "modes",
    ] {
        assert!(figures.join(format!("{name}.svg")).exists(), "{name}.svg missing: {}", text(&o));
    }
    // Receptance: 4 cases x 2 excitations, in the magnitude and the phase panel (121 points).
    let (lines, texts) = svg_lines(&figures.join("receptance_rail_direct.svg"), 100);
    assert_eq!(lines, 16, "{texts}");
    assert!(
        texts.contains("case 4 failed") && texts.contains("|H| [m/N]") && texts.contains("frequency [Hz]"),
        "{texts}"
    );
    assert!(texts.contains("pinned-pinned"), "resonances marked: {texts}");
    // Track stiffness: one line per case over seats 19-23 (more than 2 points each).
    let (lines, texts) = svg_lines(&figures.join("track_stiffness.svg"), 4);
    assert_eq!(lines, 4, "{texts}");
    assert!(texts.contains("track stiffness [MN/m]"), "{texts}");
    // Contact force: two wheelsets, four cases.
    let (lines, _) = svg_lines(&figures.join("contact_force.svg"), 20);
    assert_eq!(lines, 8);
    let (_, texts) = svg_lines(&figures.join("contact_spectrum.svg"), 20);
    assert!(texts.contains("v/a = 85 Hz"), "seat passing at 200 km/h over 0.65 m: {texts}");
    // Grid: the track stiffness against the bed modulus, one line per pad stiffness (and one
    // point for the failed case's geometry, which has none).
    let grid = figures.join("summary_stiffness_min_n_per_m_vs_foundation_stiffness.svg");
    let (lines, texts) = svg_lines(&grid, 1);
    assert_eq!(lines, 2, "{texts}");
    assert!(texts.contains("pads.stiffness") || texts.contains("stiffness = 4e7"), "{texts}");

    let o = study(&["plot", "out", "--format", "png", "--out", "png"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let png = image::open(dir.path().join("png/receptance_rail_direct.png")).unwrap();
    assert_eq!((png.width(), png.height()), (1000, 70 + 2 * 330));
    let png = image::open(dir.path().join("png/track_stiffness.png")).unwrap();
    assert_eq!((png.width(), png.height()), (1000, 70 + 330));

    let o = study(&["plot", "out", "--cases", "4"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let (lines, texts) = svg_lines(&figures.join("track_stiffness.svg"), 1);
    assert_eq!(lines, 0);
    assert!(texts.contains("no data") && texts.contains("failed"), "{texts}");

    let o = study(&["plot", "out", "--cases", "9"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--cases 9"), "{}", text(&o));
    let o = study(&["plot", "out", "--format", "pdf"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("allowed are svg and png"), "{}", text(&o));
}

/// `study report` writes one self-contained page: well-formed, with the provenance, the study
/// file, the case table (five rows), the failed case with its error, every figure inline as SVG
/// and nothing loaded from elsewhere; with --compare, the changes against another run.
#[test]
fn report_is_one_self_contained_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = plotted_study(dir.path());
    let o = study(&["report", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let mut reader = quick_xml::Reader::from_str(&html);
    let (mut sections, mut figures, mut svgs, mut case_rows, mut in_cases, mut depth) = (Vec::new(), 0, 0, 0, false, 0);
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e)) => {
                let name = e.name().as_ref().to_vec();
                let id = e.try_get_attribute("id").unwrap().map(|a| a.unescape_value().unwrap().to_string());
                for attr in ["src", "href"] {
                    if let Some(v) = e.try_get_attribute(attr).unwrap() {
                        let v = v.unescape_value().unwrap();
                        assert!(
                            v.starts_with('#') || v.starts_with("data:") || v.starts_with("http://www.w3.org"),
                            "external {attr}={v}"
                        );
                    }
                }
                match name.as_slice() {
                    b"section" => {
                        in_cases = id.as_deref() == Some("cases");
                        sections.push(id.unwrap_or_default());
                    }
                    b"figure" => figures += 1,
                    b"svg" => svgs += 1,
                    b"tbody" if in_cases => depth = 1,
                    b"tr" if in_cases && depth == 1 => case_rows += 1,
                    _ => {}
                }
            }
            Ok(quick_xml::events::Event::End(e)) if e.name().as_ref() == b"tbody" => depth = 0,
            Ok(_) => {}
            Err(e) => panic!("report.html is not well-formed at {}: {e}", reader.buffer_position()),
        }
    }
    assert_eq!(sections, ["provenance", "study-file", "cases", "failed", "figures"]);
    assert_eq!(case_rows, 5);
    assert!(figures >= 8 && svgs == figures, "{figures} figures, {svgs} svg");
    assert!(html.contains("more than the limit") && html.contains("study: plots"), "failed case and study file");
    assert!(!html.contains("<script"), "no scripts");

    // Against a run with softer pads everywhere: the comparison section lists the changes.
    let spec = std::fs::read_to_string(dir.path().join("plots.yaml"))
        .unwrap()
        .replace("pads.stiffness: 80 MN/m}", "pads.stiffness: 81 MN/m}");
    let spec = write_spec(dir.path(), "plots.yaml", &spec);
    let o = study(&["run", spec.to_str().unwrap(), "--out", "new", "--quiet"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    let o = study(&["report", "new", "--compare", "out", "--out", "new.html"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let html = std::fs::read_to_string(dir.path().join("new.html")).unwrap();
    assert!(html.contains("id=\"comparison\"") && html.contains("Cases only in the new run"), "comparison section");
}

/// `study export`: a case named by index and by id writes the Matrix Market files (NIST
/// banner, as many equations as the DOF table), the mesh and the ABAQUS input into the default
/// folder results/<study>/export/<case id>/, with no temporary file left; formats may be
/// comma-separated; an unknown case names the valid range, an unknown format the allowed ones.
#[test]
fn export_writes_the_model_and_rejects_unknown_cases_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke_export.yaml");
    let spec = spec.to_str().unwrap();
    let o = study(&["export", spec, "--case", "1", "--format", "mtx,vtu", "--format", "inp"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let root = dir.path().join("results/smoke_export/export");
    let folders: Vec<_> = std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(folders.len(), 1, "{folders:?}");
    let out = &folders[0];
    let case: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("case.json")).unwrap()).unwrap();
    assert_eq!(case["case_index"], 1);
    let id = case["case_id"].as_str().unwrap().to_string();
    assert_eq!(out.file_name().unwrap().to_string_lossy(), id);
    let n = case["equations"].as_u64().unwrap() as usize;
    let k = std::fs::read_to_string(out.join("K.mtx")).unwrap();
    assert!(k.starts_with("%%MatrixMarket matrix coordinate real symmetric\n"), "{}", &k[..80]);
    let size = k.lines().find(|l| !l.starts_with('%')).unwrap();
    assert!(size.starts_with(&format!("{n} {n} ")), "{size}");
    let dofs = std::fs::read_to_string(out.join("dofs.csv")).unwrap();
    assert_eq!(dofs.lines().count(), n + 1);
    assert!(dofs.starts_with("equation_1based,node_1based,x_m,y_m,z_m,dof\n"));
    let ops = std::fs::read_to_string(out.join("operators.csv")).unwrap();
    assert!(ops.contains("1,rail_seat,rail,seat,") && ops.contains("slab_midspan"), "{ops}");
    let inp = std::fs::read_to_string(out.join("model.inp")).unwrap();
    assert!(inp.starts_with("*HEADING\n") && inp.contains("*ELEMENT, TYPE=B21") && inp.contains("*FREQUENCY"));
    for name in ["M.mtx", "C.mtx", "operators.mtx", "dofs.parquet", "README.txt", "mesh.vtu"] {
        assert!(out.join(name).exists(), "{name}");
    }
    assert!(!std::fs::read_dir(out).unwrap().any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));

    // By id, into --out, one format.
    let o = study(&["export", spec, "--case", &id, "--format", "vtu", "--out", "by_id"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    assert!(dir.path().join("by_id/mesh.vtu").exists() && !dir.path().join("by_id/K.mtx").exists());

    let o = study(&["export", spec, "--case", "7"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no case `7`") && text(&o).contains("0 to 1"), "{}", text(&o));
    let o = study(&["export", spec, "--case", "0", "--format", "stl"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("mtx") && text(&o).contains("vtu") && text(&o).contains("inp"), "{}", text(&o));
}

/// `export: {formats: [...]}` in a study file: a run exports every case into
/// <out>/export/<case id>/; an unknown format is located in the file and the allowed ones named.
#[test]
fn a_study_with_export_writes_every_case() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = std::fs::read_to_string(repo("studies/smoke_export.yaml")).unwrap();
    std::fs::write(dir.path().join("s.yaml"), format!("{yaml}export: {{formats: [mtx]}}\n")).unwrap();
    let o = study(&["run", "s.yaml", "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let ids = cases.column("case_id").unwrap().str().unwrap().clone();
    assert_eq!(ids.len(), 2);
    for id in (0..ids.len()).filter_map(|i| ids.get(i)) {
        let folder = dir.path().join("out/export").join(id);
        assert!(folder.join("K.mtx").exists() && folder.join("case.json").exists(), "{}", folder.display());
        assert!(!folder.join("mesh.vtu").exists());
    }
    std::fs::write(dir.path().join("bad.yaml"), format!("{yaml}export: {{formats: [mtx, stl]}}\n")).unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("unknown format `stl`; choose from mtx, vtu, inp"), "{}", text(&o));
}

/// Two bogies in a row (`vehicle.bogies: 2`, centres 6 m apart: the adjacent bogies of two
/// coupled cars): the contact table holds four wheelsets with their positions 2.6 and 6 m
/// apart, every wheel's mean force stays within 1 % of the static load on a smooth rail, the
/// summaries run to `_w4`, the slab moment under two adjacent bogies exceeds one bogie's, and a
/// spacing that would overlap the bogies is a located error before anything runs.
#[test]
fn two_bogies_in_a_row() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "bogies.yaml",
        concat!(
            "study: bogies\n",
            "base:\n  vehicle: {bogie_spacing: 6 m}\n",
            "analyses:\n  contact: {distance: 4 m, dt: 4e-5, output_rate: 5000 Hz, margin: 0.5 m, slab_response: on}\n",
            "grid:\n  vehicle.bogies: [1, 2]\n",
        ),
    );
    let o = study(&["run", spec.to_str().unwrap(), "--out", "out", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let cases = read(&dir.path().join("out/cases.parquet"));
    let q = 0.5 * 17_000.0 * 9.81;
    for w in 1..=4 {
        let mean = cases.column(&format!("contact_force_mean_n_w{w}")).unwrap().f64().unwrap().get(1).unwrap();
        assert!((mean - q).abs() < 0.01 * q, "wheelset {w}: mean {mean} N");
    }
    assert!(cases.column("contact_force_mean_n_w3").unwrap().f64().unwrap().get(0).is_none(), "one bogie has no w3");
    let moment = cases.column("slab_moment_max_nm").unwrap().f64().unwrap();
    let (one, two) = (moment.get(0).unwrap(), moment.get(1).unwrap());
    println!("largest slab moment: one bogie {one:.1} N m, two bogies 6 m apart {two:.1} N m");
    assert!(two > one, "{two} vs {one}");
    let contact = read(&dir.path().join("out/contact_force.parquet"));
    let ids = contact.column("case_id").unwrap().str().unwrap();
    let two_id = cases.column("case_id").unwrap().str().unwrap().get(1).unwrap().to_string();
    let (wheel, x) =
        (contact.column("wheelset").unwrap().i64().unwrap(), contact.column("x_m").unwrap().f64().unwrap());
    let first_x = |w: i64| {
        (0..contact.height())
            .find(|&i| ids.get(i) == Some(&two_id) && wheel.get(i) == Some(w))
            .map(|i| x.get(i).unwrap())
            .unwrap()
    };
    let (x1, x2, x3, x4) = (first_x(1), first_x(2), first_x(3), first_x(4));
    for (d, expected) in [(x1 - x2, 2.6), (x2 - x3, 3.4), (x3 - x4, 2.6), (x1 - x3, 6.0)] {
        assert!((d - expected).abs() < 1e-9, "{d} vs {expected}");
    }
    // Bogies that would overlap.
    let bad = write_spec(
        dir.path(),
        "overlap.yaml",
        "study: overlap\nbase:\n  vehicle: {bogies: 2, bogie_spacing: 2 m}\nanalyses:\n  contact: {distance: 4 m}\n",
    );
    let o = study(&["check", bad.to_str().unwrap()], dir.path());
    let msg = text(&o);
    assert!(!o.status.success() && msg.contains("line 3") && msg.contains("vehicle.bogie_spacing"), "{msg}");
    assert!(msg.contains("must exceed vehicle.wheelset_spacing"), "{msg}");
    // With one bogie the spacing changes nothing, and a study that varies it is told so.
    let idle = write_spec(
        dir.path(),
        "idle.yaml",
        "study: idle\nanalyses:\n  contact: {distance: 4 m}\ngrid:\n  vehicle.bogie_spacing: [6 m, 17.5 m]\n",
    );
    let o = study(&["check", idle.to_str().unwrap()], dir.path());
    let msg = text(&o);
    assert!(msg.contains("`vehicle.bogie_spacing` is varied, but no requested analysis uses it"), "{msg}");
}
