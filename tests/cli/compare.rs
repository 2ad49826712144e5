//! `study compare` and the nightly job.

use super::*;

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
