//! `study plot` and `study report`.

use super::*;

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
