//! Sensitivity studies: designs, indices and their outputs.

use super::*;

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
    let plan = slabtrack::study::load_str(spec, Path::new("d.yaml"), &slabtrack::output::measured::Disk, None).unwrap();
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
