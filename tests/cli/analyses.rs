//! `study run` and the tables of each analysis: what a case writes, read back with polars.

use super::*;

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
