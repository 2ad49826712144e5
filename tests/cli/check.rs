//! `study check`, `plan` and `params`: study files and their errors, located, before anything runs.

use super::*;

/// Every bundled study (and the one that made the bundled synthetic data) is valid.
#[test]
fn bundled_studies_check() {
    let mut checked = 0;
    for folder in ["studies", "studies/data"] {
        for entry in std::fs::read_dir(repo(folder)).unwrap().flatten() {
            if entry.path().extension().is_none_or(|e| e != "yaml") {
                continue;
            }
            let o = study(&["check", entry.path().to_str().unwrap()], Path::new("."));
            // A calibration to another study's results needs them first, and says so.
            let needs_results =
                text(&o).contains(".from_study`") && text(&o).contains("run the study whose results are");
            assert!(o.status.success() || needs_results, "{}: {}", entry.path().display(), text(&o));
            checked += 1;
        }
    }
    assert!(checked >= 17, "{checked} studies checked");
}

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
            && l.contains(" MN/m ")
            && l.contains(" 40 ")
            && l.contains("(0, inf)")),
        "{out}"
    );
    // No float noise: 250 km/h, not 69.44444444444444 m/s; rho I_p as written.
    assert!(
        out.lines().any(|l| l.starts_with("vehicle.speed") && l.contains(" km/h ") && l.contains(" 250 ")),
        "{out}"
    );
    assert!(out.lines().any(|l| l.starts_with("rail.polar_inertia") && l.contains(" 0.2787221 ")), "{out}");
    let si = text(&study(&["params", "--si"], Path::new(".")));
    assert!(
        si.lines().any(|l| l.starts_with("pads.stiffness") && l.contains(" N/m ") && l.contains(" 40000000 ")),
        "{si}"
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

/// The plan in engineering units, each varied parameter headed by its unit; `--si` in SI.
#[test]
fn plan_prints_the_expanded_cases() {
    let o = study(&["plan", repo("studies/smoke.yaml").to_str().unwrap()], Path::new("."));
    assert!(o.status.success());
    let out = text(&o);
    assert!(out.contains("foundation.stiffness [MN/m^3]"), "{out}");
    let values: Vec<&str> = out.lines().skip(1).filter_map(|l| l.split_whitespace().nth(2)).collect();
    assert_eq!(values, ["50", "200"], "{out}");
    let si = text(&study(&["plan", repo("studies/smoke.yaml").to_str().unwrap(), "--si"], Path::new(".")));
    assert!(si.contains("foundation.stiffness [N/m^3]") && si.contains("50000000") && si.contains("200000000"), "{si}");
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

#[test]
fn hht_alpha_needs_the_direct_integrator() {
    let msg = bad("study: h\nanalyses:\n  contact: {hht_alpha: -0.05}\n");
    assert!(msg.contains("analyses.contact.hht_alpha") && msg.contains("method direct only"), "{msg}");
    let msg = bad("study: h\nanalyses:\n  contact: {method: direct, hht_alpha: -0.5}\n");
    assert!(msg.contains("[-0.333"), "{msg}");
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

/// A byte that is not UTF-8, even in a comment, is reported at its line and column.
#[test]
fn non_utf8_byte_is_located() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.yaml"), b"study: b\n# caf\xe9\nanalyses: [receptance]\n").unwrap();
    let o = study(&["check", "bad.yaml"], dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("line 2, column 6") && text(&o).contains("0xe9"), "{}", text(&o));
}
