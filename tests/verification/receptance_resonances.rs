//! The receptance summaries (module `analysis::resonance`): the in-phase and out-of-phase
//! resonances of the direct rail receptance and the pinned–pinned peak and dip (thesis section
//! 4.1.1, Fig. 4.1: rail and slab in phase at the first resonance, out of phase at the second,
//! the pinned–pinned mode near 950 Hz), over wide grids of pad and bed stiffness and damping and
//! of mesh density, against an independent reference search: a sweep at a quarter of the step,
//! the same definitions (prominence on ln |H| against the ripple of the reflections from the
//! track ends) coded again here, and golden-section search on |H| computed directly by the
//! harmonic solver.
//!
//! Model: the default 2D track (Table 3.1, 120 bays of 0.65 m, 4 elements per bay) with one
//! parameter or the mesh changed at a time, excited at the middle seat (61) or the midspan
//! after it; summaries from a 2 Hz sweep to 1200 Hz unless stated. Tolerances: frequencies
//! within 1e-3 Hz of the reference, a tenth of the bracket the refinement narrows to
//! (`resonance::REFINE_TOLERANCE_HZ`, 0.01 Hz) before its parabolic step; |H| within 1e-6,
//! since |H| is stationary at the extremum. Values the docs quote are pinned to their
//! rounding; physical properties (length, damping, mesh) have their bounds argued at each test.

use super::common::{receptance_summary, rel, timoshenko_ss_frequency};
use faer::c64;
use slabtrack::analysis::TrackModel2d;
use slabtrack::analysis::model2d::Line;
use slabtrack::analysis::receptance::transfer;
use slabtrack::analysis::resonance::{Identified, MIN_PROMINENCE, RIPPLE_FACTOR, ReceptanceSummary, Window, status};
use slabtrack::analysis::track_model::excitation_x;
use slabtrack::model::analyses::{Excitation, ReceptanceSettings};
use slabtrack::model::track::Track;

/// The coarse sweep the summaries are computed from in these tests: twice the default step.
fn coarse() -> ReceptanceSettings {
    ReceptanceSettings { f_max: 1200.0, f_step: 2.0, ..Default::default() }
}

/// Step of the reference sweep [Hz]: a quarter of the coarse step below 400 Hz, half above
/// (the pinned–pinned features are over 5 Hz wide and the ripple crests there 20–25 Hz apart).
fn reference_step(f: f64) -> f64 {
    if f < 400.0 { 0.5 } else { 1.0 }
}

/// Direct rail receptance at x (and the slab's at the same x) at `freqs`, solved directly.
fn direct(model: &TrackModel2d, x: f64, freqs: &[f64]) -> Vec<(c64, c64)> {
    let rail = model.point(Line::Rail, x).unwrap();
    let slab = model.point(Line::Slab, x).unwrap();
    transfer(model, std::slice::from_ref(&rail), &[rail.clone(), slab], freqs)
        .unwrap()
        .into_iter()
        .map(|h| (h[0][0], h[0][1]))
        .collect()
}

/// Golden-section search for the maximum of g on [a, b] to `tol`.
fn golden_max(g: impl Fn(f64) -> f64, (mut a, mut b): (f64, f64), tol: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    while b - a > tol {
        if gc > gd {
            (b, d, gd) = (d, c, gc);
            c = b - r * (b - a);
            gc = g(c);
        } else {
            (a, c, gc) = (c, d, gd);
            d = a + r * (b - a);
            gd = g(d);
        }
    }
    0.5 * (a + b)
}

/// What the reference search finds in a window.
#[derive(Debug, Clone, Copy)]
enum Reference {
    /// Frequency, |H|, prominence, ripple.
    Found(f64, f64, f64, f64),
    /// No local extremum in the window.
    None,
    /// The best extremum's prominence and the ripple.
    Weak(f64, f64),
}

impl Reference {
    /// Margin of the decision: how far the prominence is from the nearer threshold, relative.
    fn margin(&self) -> f64 {
        match *self {
            Reference::Found(_, _, p, r) | Reference::Weak(p, r) => {
                let threshold = MIN_PROMINENCE.max(RIPPLE_FACTOR * r);
                (p - threshold).abs() / threshold
            }
            Reference::None => f64::INFINITY,
        }
    }
}

/// The reference search: sweep the window at [`reference_step`], local maxima of
/// sign * ln |H|, prominence with bases inside the window, the most prominent one located by
/// golden section on sign * |H| between its neighbours, its prominence taken there, against
/// 1 dB and 1.5 x the others.
fn reference(model: &TrackModel2d, x: f64, w: Window, sign: f64) -> Reference {
    let step = reference_step(w.from_hz);
    let n = ((w.to_hz - w.from_hz) / step).floor() as usize;
    let f: Vec<f64> = (0..=n).map(|i| w.from_hz + step * i as f64).collect();
    let y: Vec<f64> = direct(model, x, &f).iter().map(|h| sign * h.0.norm().ln()).collect();
    let mut found: Vec<(usize, f64)> = Vec::new();
    for i in 1..y.len() - 1 {
        if y[i] > y[i - 1] && y[i] >= y[i + 1] {
            let left = y[..=i].iter().rev().take_while(|&&v| v <= y[i]).fold(y[i], |m, &v| m.min(v));
            let right = y[i..].iter().take_while(|&&v| v <= y[i]).fold(y[i], |m, &v| m.min(v));
            found.push((i, y[i] - left.max(right)));
        }
    }
    found.sort_by(|a, b| b.1.total_cmp(&a.1));
    let Some(&(i, p)) = found.first() else { return Reference::None };
    let ripple = found.get(1).map_or(0.0, |r| r.1);
    let g = |freq: f64| sign * direct(model, x, &[freq])[0].0.norm();
    // To 1e-6 Hz, a thousandth of the 1e-3 Hz the summaries are checked to.
    let best = golden_max(g, (f[i - 1], f[i + 1]), 1e-6);
    let h = direct(model, x, &[best])[0].0.norm();
    let p = p + sign * h.ln() - y[i];
    if p < MIN_PROMINENCE || p < RIPPLE_FACTOR * ripple {
        return Reference::Weak(p, ripple);
    }
    Reference::Found(best, h, p, ripple)
}

/// One summary against its reference: the same decision (found or missing), unless the
/// reference's prominence is within 10 % of a threshold (the two sweeps sample the bases and
/// the ripple differently, which moves a prominence near a threshold to either side), and where
/// found the same frequency within `tolerance_hz` and |H| within 1e-6 (a frequency error δ at
/// the extremum changes |H| by order (δ / half-width)^2: below 1e-6 for δ = 1e-3 Hz and
/// features over a hertz wide). Returns a line for the printout and whether the decisions
/// differed within that margin.
fn check(name: &str, what: &str, got: &Identified, expected: Reference, tolerance_hz: f64) -> (String, bool) {
    let line = format!("{name:>22} {what:>9}: {:<15} {got:?} | reference {expected:?}", status(got));
    match (got, expected) {
        (Ok(p), Reference::Found(f, h, _, _)) => {
            assert!((p.frequency - f).abs() < tolerance_hz, "{line}: {} Hz off", p.frequency - f);
            assert!(rel(p.magnitude, h) < 1e-6, "{line}: |H| {} vs {h}", p.magnitude);
            (line, false)
        }
        (Err(_), Reference::None | Reference::Weak(..)) => (line, false),
        _ if expected.margin() < 0.1 => (format!("{line} (decisions differ within 10 % of a threshold)"), true),
        _ => panic!("{line}: found/missing disagree"),
    }
}

/// The cases of the grids: name and track.
fn grid() -> Vec<(String, Track)> {
    let mut cases = Vec::new();
    let with = |f: &dyn Fn(&mut Track)| {
        let mut t = Track::default();
        f(&mut t);
        t
    };
    for kp in [10e6, 20e6, 40e6, 80e6, 160e6, 400e6, 1000e6] {
        cases.push((format!("kp {} MN/m", kp / 1e6), with(&|t| t.pads.stiffness = kp)));
    }
    for kw in [10e6, 25e6, 50e6, 200e6, 400e6, 1000e6] {
        cases.push((format!("kw {} MN/m3", kw / 1e6), with(&|t| t.foundation.stiffness = kw)));
    }
    for (kp, kw) in [(20e6, 400e6), (10e6, 400e6), (20e6, 200e6), (1000e6, 25e6), (160e6, 1000e6)] {
        cases.push((
            format!("kp {} kw {}", kp / 1e6, kw / 1e6),
            with(&|t| {
                t.pads.stiffness = kp;
                t.foundation.stiffness = kw;
            }),
        ));
    }
    for cp in [1e3, 2e3, 5e3, 20e3, 50e3, 100e3] {
        cases.push((format!("cp {} kNs/m", cp / 1e3), with(&|t| t.pads.damping = cp)));
    }
    for cw in [10e3, 41e3, 164e3, 400e3, 1000e3] {
        cases.push((format!("cw {} kNs/m3", cw / 1e3), with(&|t| t.foundation.damping = cw)));
    }
    for n in [2, 8, 16] {
        cases.push((format!("{n} elements/bay"), with(&|t| t.mesh.elements_per_bay = n)));
    }
    cases
}

fn phase_gap(h: (c64, c64)) -> f64 {
    (h.1 / h.0).arg().abs()
}

/// Over the grids of `grid()` (pad stiffness 10 MN/m to 1 GN/m, bed modulus 10 to 1000 MN/m^3,
/// combinations of soft pads on stiff beds and the reverse, pad damping 1 to 100 kN s/m, bed
/// damping 10 to 1000 kN s/m^3, 2, 8 and 16 elements per bay), every summary computed from a
/// 2 Hz sweep and refined agrees with the reference search (0.5 Hz sweep + golden section):
/// found where the reference finds a resonance, within 1e-3 Hz and 1e-6 of |H| (module
/// header); missing where the reference finds no extremum or none that stands out. Decisions
/// within 10 % of a threshold may differ (see `check`). The counts of found and missing
/// summaries are pinned exactly (the docs quote them). The in-phase peak has rail and slab
/// in phase (phase of H_slab / H_rail below pi / 2; rail and slab move in phase at the first
/// resonance, thesis section 4.1.1), the out-of-phase peak out of phase (above pi / 2). With
/// 1 GN/m pads the over-seat dip is at 1072 Hz, the value `analysis::resonance` documents, to
/// its rounding (1 Hz).
#[test]
fn resonances_against_reference_search_over_parameter_grids() {
    use rayon::prelude::*;
    // One case: report lines, decisions differing near a threshold, found, missing, and the
    // over-seat dip frequency.
    let one = |(name, track): &(String, Track)| {
        let model = TrackModel2d::new(track).unwrap();
        let (_, s) = receptance_summary(&model, &coarse());
        let seat = excitation_x(&model, 61, Excitation::Seat);
        let mid = excitation_x(&model, 61, Excitation::Midspan);
        let e = s.estimates;
        let (mut lines, mut marginal, mut found, mut missing) = (Vec::new(), 0, 0, 0);
        for (what, got, x, window, sign) in [
            ("in-phase", &s.in_phase, seat, e.in_phase_window(), 1.0),
            ("out-phase", &s.out_of_phase, seat, e.out_of_phase_window(), 1.0),
            ("pp peak", &s.pinned_pinned_peak, mid, e.pinned_pinned_window(), 1.0),
            ("pp dip", &s.pinned_pinned_dip, seat, e.pinned_pinned_dip_window(), -1.0),
        ] {
            // 1e-3 Hz: a tenth of the refinement's bracket (module header).
            let (line, differ) = check(name, what, got, reference(&model, x, window, sign), 1e-3);
            marginal += usize::from(differ);
            lines.push(line);
            if got.is_ok() { found += 1 } else { missing += 1 }
        }
        if let Ok(p) = s.in_phase {
            let gap = phase_gap(direct(&model, seat, &[p.frequency])[0]);
            assert!(gap < std::f64::consts::FRAC_PI_2, "{name}: in-phase peak at {} Hz, phase gap {gap}", p.frequency);
        }
        if let Ok(p) = s.out_of_phase {
            let gap = phase_gap(direct(&model, seat, &[p.frequency])[0]);
            assert!(gap > std::f64::consts::FRAC_PI_2, "{name}: out-of-phase peak at {} Hz, gap {gap}", p.frequency);
        }
        (lines, marginal, found, missing, s.pinned_pinned_dip.ok().map(|p| p.frequency))
    };
    let cases = grid();
    let results: Vec<_> = cases.par_iter().map(one).collect();
    let marginal: usize = results.iter().map(|r| r.1).sum();
    let found: usize = results.iter().map(|r| r.2).sum();
    let missing: usize = results.iter().map(|r| r.3).sum();
    let report: Vec<String> = results.iter().flat_map(|r| r.0.clone()).collect();
    println!(
        "{}\nfound {found}, missing {missing}, decisions differing near a threshold {marginal}",
        report.join("\n")
    );
    // Exact: the counts quoted in the docs.
    assert_eq!((found, missing), (116, 12), "counts quoted in the docs");
    let dip_1gn = cases.iter().zip(&results).find(|(c, _)| c.0 == "kp 1000 MN/m").and_then(|(_, r)| r.4);
    assert!(dip_1gn.is_some_and(|f| (f - 1072.0).abs() < 1.0), "over-seat dip with 1 GN/m pads: {dip_1gn:?}");
}

/// Table 3.1's track (4 elements per bay) with the default 1 Hz sweep to 1500 Hz
/// (`studies/default2d.yaml`): the summaries quoted in the docs, 63, 167, 953 and 961 Hz
/// (each within 0.5 Hz, their rounding to the hertz), and the estimates they are searched
/// around, 68, 171 (the two-degree-of-freedom chain per metre,
/// `resonance::two_degree_of_freedom`) and 943 Hz (the simply supported span, equal to the
/// closed form of `common` within 1e-9: a second implementation of the same formula, so
/// round-off). A 5 Hz sweep gives the same summaries within 1e-3 Hz: the refinement, not the
/// step, sets them (module header). |H| at the two low peaks: 2.00e-8 and 2.23e-8 m/N, the
/// three figures of docs/analyses.md (within 0.5 %, twice their rounding).
#[test]
fn default_track_summaries_quoted_in_the_docs() {
    let model = TrackModel2d::new(&Track::default()).unwrap();
    let (_, s) = receptance_summary(&model, &ReceptanceSettings::default());
    let e = s.estimates;
    let r = &model.track.rail;
    let span =
        timoshenko_ss_frequency(r.bending_stiffness, r.shear_stiffness, r.mass_per_length, r.rotary_inertia, 0.65, 1);
    assert!(rel(e.pinned_pinned_hz, span) < 1e-9, "{} vs {span}", e.pinned_pinned_hz);
    let rounded = [e.in_phase_hz, e.out_of_phase_hz, e.pinned_pinned_hz].map(f64::round);
    assert_eq!(rounded, [68.0, 171.0, 943.0], "{e:?}");
    let summaries = [s.in_phase, s.out_of_phase, s.pinned_pinned_peak, s.pinned_pinned_dip];
    let quoted = [63.0, 167.0, 953.0, 961.0];
    let (p1, p2) = (s.in_phase.unwrap(), s.out_of_phase.unwrap());
    assert!(rel(p1.magnitude, 2.00e-8) < 0.005 && rel(p2.magnitude, 2.23e-8) < 0.005, "{p1:?} {p2:?}");
    let (_, coarse) = receptance_summary(&model, &ReceptanceSettings { f_step: 5.0, ..Default::default() });
    let coarse = [coarse.in_phase, coarse.out_of_phase, coarse.pinned_pinned_peak, coarse.pinned_pinned_dip];
    for ((got, q), c) in summaries.iter().zip(quoted).zip(coarse) {
        let (p, c) = (got.unwrap(), c.unwrap());
        println!(
            "{:.3} Hz, {:.4e} m/N, prominence {:.2} dB (quoted {q} Hz; 5 Hz sweep {:.5} Hz)",
            p.frequency,
            p.magnitude,
            p.prominence * 20.0 / std::f64::consts::LN_10,
            c.frequency
        );
        assert!((p.frequency - q).abs() < 0.5, "{p:?} vs {q} Hz");
        assert!((p.frequency - c.frequency).abs() < 1e-3, "1 Hz sweep {p:?}, 5 Hz sweep {c:?}");
    }
}

/// The summary `name` of a case output: its frequency and status.
fn summary_of(out: &slabtrack::exec::CaseOutput, name: &str) -> (Option<f64>, String) {
    use slabtrack::output::Scalar;
    let get = |n: &str| out.summaries.iter().find(|(k, _)| k == n).map(|(_, v)| v.clone()).unwrap();
    let hz = match get(&format!("{name}_hz")) {
        Scalar::F64(v) => Some(v),
        _ => None,
    };
    let Scalar::Str(status) = get(&format!("{name}_status")) else { panic!("{name}_status is a string") };
    (hz, status)
}

/// Cases of the bundled studies where a summary by simpler rules (the two lowest local maxima;
/// the largest maximum above 400 Hz) would take a ripple crest of the reflections for a
/// resonance, run as `study run` runs them (cases.parquet columns): `foundation` case 12 (pads
/// 20 MN/m, bed 400 MN/m^3: soft pads on a stiff bed give one low peak) has no out-of-phase
/// resonance (a ripple crest lies near 700 Hz), and its in-phase peak is between 100 and
/// 110 Hz (around the two-degree-of-freedom estimate, 107 Hz for these pads and bed); nor has
/// `pads` case 0 (10 MN/m, 5 kN s/m) an out-of-phase resonance; the track with 5 kN s/m pads
/// has its pinned–pinned peak at the midspan maximum near the 943 Hz span frequency, pinned to
/// 945.63 Hz within 0.01 Hz (the refinement's bracket, `resonance::REFINE_TOLERANCE_HZ`),
/// where the largest maximum above 400 Hz would be a crest far below.
#[test]
fn bundled_study_cases_with_ripple_crests() {
    use slabtrack::exec::{SharedWork, run_case};
    let case = |study: &str, index: usize| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(study);
        let text = std::fs::read_to_string(&path).unwrap();
        let plan = slabtrack::study::load_str(&text, &path, &slabtrack::output::measured::Disk, None).unwrap();
        run_case(&plan.cases[index].config, &SharedWork::default()).unwrap()
    };
    let foundation12 = case("foundation.yaml", 12);
    assert_eq!(summary_of(&foundation12, "receptance_peak2"), (None, "none_in_window".to_string()));
    let (f1, s1) = summary_of(&foundation12, "receptance_peak1");
    assert!(s1 == "found" && (100.0..110.0).contains(&f1.unwrap()), "{f1:?} {s1}");
    let pads0 = case("pads.yaml", 0);
    assert_eq!(summary_of(&pads0, "receptance_peak2"), (None, "none_in_window".to_string()));
    // The light pad damping of the former one-at-a-time nightly study (5 kN s/m).
    let text = "study: light_pads\nbase: {pads: {damping: 5 kN s/m}}\n\
                analyses:\n  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}\n";
    let path = std::path::Path::new("light_pads.yaml");
    let plan = slabtrack::study::load_str(text, path, &slabtrack::output::measured::Disk, None).unwrap();
    let light_pads = run_case(&plan.cases[0].config, &SharedWork::default()).unwrap();
    let (pp, status) = summary_of(&light_pads, "pinned_pinned");
    assert!(status == "found" && (pp.unwrap() - 945.63).abs() < 0.01, "{pp:?} {status}");
    println!("foundation 12: peak1 {f1:?}; pads 5 kN s/m: pinned-pinned {pp:?}");
}

/// Resonances are properties of the track's section and supports, not of its length; the
/// ripple of the reflections from the track ends is not: its crests are c_g / 2L apart (about
/// 25 Hz near 950 Hz on 120 bays, 17 Hz on 180) and move by a fair part of that. On a track of
/// 180 bays instead of 120 (both 4 elements per bay, excited at their middle seats) every
/// summary keeps its decision and moves by less than 0.5 %, for the default track, light pad
/// damping (5 kN s/m), light bed damping (10 kN s/m^3) and stiff pads (1 GN/m). Tolerances:
/// the in-phase peak lies below the cut-on frequencies, where the track's waves decay long
/// before the ends, so both lengths give the same curve there and the same refined frequency
/// (1e-6); above cut-on the ripple pulls a refined extremum by a fraction of a crest spacing,
/// and 0.5 % (under 1 Hz at the out-of-phase peak, under 5 Hz at the pinned–pinned ones)
/// bounds that over these variants. The pinned–pinned mode has nodes at the seats, barely works
/// the pad dashpots, and the whole track rings in it, so its peak |H| grows by about half on
/// the longer track: the default track's two values are pinned (the docs quote them
/// rounded) within 1 %, which tells that growth from round-off and the refinement. The ripple
/// crest near 700 Hz of `foundation` case 12 (found within 1 Hz on a 0.5 Hz sweep on 120 bays)
/// has moved away on 180 bays (none within 2 Hz).
#[test]
fn resonances_do_not_depend_on_track_length() {
    type Change = fn(&mut Track);
    let variants: [(&str, Change); 4] = [
        ("default", |_| {}),
        ("pads 5 kN s/m", |t| t.pads.damping = 5e3),
        ("bed 10 kN s/m3", |t| t.foundation.damping = 10e3),
        ("pads 1 GN/m", |t| t.pads.stiffness = 1e9),
    ];
    for (name, change) in variants {
        let mut short = Track::default();
        change(&mut short);
        let mut long = short.clone();
        long.geometry.bays = 180;
        let summarize = |t: &Track, seat: usize| {
            let m = TrackModel2d::new(t).unwrap();
            let (_, s) = receptance_summary(&m, &ReceptanceSettings { seat, ..coarse() });
            [s.in_phase, s.out_of_phase, s.pinned_pinned_peak, s.pinned_pinned_dip]
        };
        let (a, b) = (summarize(&short, 61), summarize(&long, 91));
        for (what, (x, y)) in ["in-phase", "out-of-phase", "pp peak", "pp dip"].iter().zip(a.iter().zip(&b)) {
            println!("{name:>16} {what:>12}: 120 bays {x:?}\n{:>31} 180 bays {y:?}", "");
            match (x, y) {
                (Ok(x), Ok(y)) => {
                    let tolerance = if *what == "in-phase" { 1e-6 } else { 0.005 };
                    assert!(rel(y.frequency, x.frequency) < tolerance, "{name} {what}: {x:?} vs {y:?}");
                }
                (Err(x), Err(y)) => assert_eq!(x, y, "{name} {what}"),
                _ => panic!("{name} {what}: {x:?} vs {y:?}"),
            }
        }
        if name == "default" {
            let (x, y) = (a[2].unwrap().magnitude, b[2].unwrap().magnitude);
            assert!(
                rel(x, 3.77e-9) < 0.01 && rel(y, 5.77e-9) < 0.01,
                "pinned-pinned |H| {x:e} on 120 bays, {y:e} on 180"
            );
        }
    }
    // The ripple crest near 700 Hz of foundation case 12 (pads 20 MN/m, bed 400 MN/m^3).
    let crest = |bays: usize| {
        let mut t = Track::default();
        (t.pads.stiffness, t.foundation.stiffness, t.geometry.bays) = (20e6, 400e6, bays);
        let m = TrackModel2d::new(&t).unwrap();
        let x = excitation_x(&m, bays / 2 + 1, Excitation::Seat);
        let f: Vec<f64> = (0..=80).map(|i| 680.0 + 0.5 * i as f64).collect();
        let h: Vec<f64> = direct(&m, x, &f).iter().map(|h| h.0.norm()).collect();
        (1..h.len() - 1).filter(|&i| h[i] > h[i - 1] && h[i] >= h[i + 1]).map(|i| f[i]).collect::<Vec<f64>>()
    };
    let (a, b) = (crest(120), crest(180));
    println!("crests 680-720 Hz: 120 bays {a:?}, 180 bays {b:?}");
    assert!(a.iter().any(|&x| (x - 700.0).abs() < 1.0), "{a:?}");
    assert!(b.iter().all(|&y| (y - 700.0).abs() > 2.0), "{b:?}");
}

/// Continuity: the bed damping stepped by +22 % from 55 to 330 kN s/m^3 (through 82 → 100, the
/// default and the next step), for the default track and `foundation` case 9 (pads 20 MN/m,
/// bed 200 MN/m^3, where a summary taking the largest local maximum would jump from the
/// out-of-phase bump to a ripple crest near 700 Hz in that step). At each step every summary
/// moves by less than 5 % or is missing; a resonance that goes missing as the damping rises
/// stays missing (no other peak takes its place). 5 %: a resonance drifts with the damping
/// (the heavily damped in-phase peak most, by a few per cent per step), while a jump to
/// another peak moves a summary by tens of per cent or more. From 82 to 100 kN s/m^3 the
/// in-phase peak is pinned to the values the docs quote, within 0.01 Hz (the refinement's
/// bracket), and the out-of-phase peak, set by the pads rather than the bed, moves by less
/// than 0.3 %; at 182 kN s/m^3 the in-phase peak is below 1 dB (`NotProminent`).
#[test]
fn summaries_continuous_in_bed_damping() {
    for (name, kp, kw) in [("default", 40e6, 100e6), ("foundation case 9", 20e6, 200e6)] {
        let mut previous: Option<ReceptanceSummary> = None;
        let mut cw = 82e3 / (1.22f64 * 1.22);
        for _ in 0..10 {
            let mut t = Track::default();
            (t.pads.stiffness, t.foundation.stiffness, t.foundation.damping) = (kp, kw, cw);
            let (_, s) = receptance_summary(&TrackModel2d::new(&t).unwrap(), &coarse());
            let now = [s.in_phase, s.out_of_phase, s.pinned_pinned_peak, s.pinned_pinned_dip];
            println!(
                "{name}, bed damping {:.1} kN s/m^3: {}",
                cw / 1e3,
                now.iter()
                    .map(|r| r.map_or(status(r).to_string(), |p| format!("{:.2} Hz", p.frequency)))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if let Some(p) = &previous {
                let before = [p.in_phase, p.out_of_phase, p.pinned_pinned_peak, p.pinned_pinned_dip];
                for (k, (a, b)) in before.iter().zip(&now).enumerate() {
                    match (a, b) {
                        (Ok(a), Ok(b)) => {
                            assert!(rel(b.frequency, a.frequency) < 0.05, "{name}, summary {k}: {a:?} -> {b:?}")
                        }
                        (Err(_), Ok(b)) => panic!("{name}, summary {k}: missing at lower damping, then {b:?}"),
                        _ => {}
                    }
                }
            }
            // The step 82 → 100.04 kN s/m^3 (82 x 1.22), matched to 10 N s/m^3 of round-off.
            if name == "default" && (cw - 100.04e3).abs() < 10.0 {
                let p = previous.as_ref().unwrap();
                let (a, b) = (p.in_phase.unwrap().frequency, s.in_phase.unwrap().frequency);
                assert!((a - 63.17).abs() < 0.01 && (b - 61.73).abs() < 0.01, "in-phase {a} -> {b} Hz");
                let (a, b) = (p.out_of_phase.unwrap().frequency, s.out_of_phase.unwrap().frequency);
                assert!(rel(b, a) < 0.003, "out-of-phase {a} -> {b} Hz");
            }
            // The step to 181.7 kN s/m^3 (82 x 1.22^4), matched to 100 N s/m^3.
            if name == "default" && (cw - 181.7e3).abs() < 100.0 {
                assert_eq!(
                    s.in_phase,
                    Err(slabtrack::analysis::resonance::Missing::NotProminent),
                    "below 1 dB near 180"
                );
            }
            previous = Some(s);
            cw *= 1.22;
        }
    }
}

/// Mesh convergence of the summaries (2, 4, 8 elements per bay against 16; the rail between
/// seats is resolved by the elements of one bay). In-phase and out-of-phase within 0.2 % from
/// 2 elements per bay: they are set by waves several metres long (2 pi / beta, about 5 to 6 m for
/// rail and slab), well resolved by elements of 0.325 m. Pinned–pinned peak and dip (the rail
/// bending between seats, half a wavelength per bay) within 4 % at 2, 1 % at 4 and 0.2 % at 8,
/// and their error must fall more than threefold per halving: the Timoshenko element's
/// frequencies converge at second order (`timoshenko_simply_supported`), which, with the
/// 16-element result as the reference, predicts ratios of 4.2 (2 → 4) and 5 (4 → 8); the
/// bounds follow that sequence. Regression values: with 16 elements per bay the peak is at
/// 944.7 Hz, 0.15 % above the simply supported span (943.2 Hz), and the dip at 952.9 Hz, within
/// 0.05 Hz (five refinement brackets); with 2, 979 and 988 Hz, to the hertz (0.5 Hz).
#[test]
fn summaries_converge_with_elements_per_bay() {
    let run = |n: usize| {
        let mut t = Track::default();
        t.mesh.elements_per_bay = n;
        let (_, s) = receptance_summary(&TrackModel2d::new(&t).unwrap(), &coarse());
        [s.in_phase, s.out_of_phase, s.pinned_pinned_peak, s.pinned_pinned_dip].map(|r| r.unwrap().frequency)
    };
    let fine = run(16);
    let mut last = [f64::INFINITY; 4];
    for (n, low, pp) in [(2, 2e-3, 0.04), (4, 2e-3, 0.01), (8, 2e-3, 0.002)] {
        let f = run(n);
        println!("{n} elements/bay: {f:?} (16: {fine:?})");
        for k in 0..4 {
            let e = rel(f[k], fine[k]);
            assert!(e < if k < 2 { low } else { pp }, "{n} elements/bay, summary {k}: {} vs {}", f[k], fine[k]);
            if k >= 2 {
                assert!(e < last[k] / 3.0, "{n} elements/bay, summary {k}: error {e} after {}", last[k]);
            }
            last[k] = e;
        }
    }
    assert!((fine[2] - 944.7).abs() < 0.05 && (fine[3] - 952.9).abs() < 0.05, "{fine:?}");
    let coarse2 = run(2);
    assert!((coarse2[2] - 979.0).abs() < 0.5 && (coarse2[3] - 988.0).abs() < 0.5, "{coarse2:?}");
}
