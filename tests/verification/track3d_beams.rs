//! The 3D half track without a solid section (thesis section 3.2.2, `solid.length = 0`):
//! the rail and the panel as 3D beams, the panel on the symmetry plane. Checked against the 2D
//! model (section 3.2.1), which it must reproduce in every vertical response: track stiffness
//! along the window, direct and cross receptances at the middle seat and at midspan over
//! 0–1500 Hz, the slab's static fields, and every 2D eigenfrequency below 600 Hz among the 3D
//! ones — to 1e-9 relative (round-off of the different assembly order). The horizontal and
//! torsional pad springs do not change any of them (uncoupled by symmetry): doubling them
//! leaves the receptance unchanged to the same tolerance. The bogie's contact forces over a
//! harmonic irregularity, by the direct (Newmark) and the modal integrator, agree with the 2D
//! runs to 1e-7 of the static load (the integrators amplify round-off slightly).

use super::common::rel;
use slabtrack::analysis::modal::modal_basis;
use slabtrack::analysis::receptance::{Response, receptance};
use slabtrack::analysis::stiffness::track_stiffness;
use slabtrack::analysis::{TrackModel, TrackModel2d, TrackModel3d};
use slabtrack::dynamics::fe_track::FeTrack;
use slabtrack::dynamics::interaction::{RunSettings, TrackStep, run};
use slabtrack::dynamics::modal_track::ModalTrack;
use slabtrack::dynamics::vehicle::Bogie;
use slabtrack::model::analyses::ModalSettings;
use slabtrack::model::analyses::{Excitation, ReceptanceSettings, StiffnessWindow};
use slabtrack::model::track2d::{FoundationFormulation, Track2d};
use slabtrack::model::track3d::Track3d;
use slabtrack::solve::lanczos::{EigenOptions, modes_below};

const TOLERANCE: f64 = 1e-9;

fn settings() -> ReceptanceSettings {
    ReceptanceSettings {
        f_max: 1500.0,
        f_step: 25.0,
        excitations: vec![Excitation::Seat, Excitation::Midspan],
        ..Default::default()
    }
}

fn models(track: &Track2d) -> (TrackModel2d, TrackModel3d) {
    let t3 = Track3d { track: track.clone(), ..Default::default() };
    (TrackModel2d::new(track).unwrap(), TrackModel3d::new(&t3).unwrap())
}

#[test]
fn track3d_without_solid_section_reproduces_the_2d_stiffness_and_receptances() {
    for formulation in [FoundationFormulation::Consistent, FoundationFormulation::Lumped] {
        let mut track = Track2d::default();
        track.foundation.formulation = formulation;
        let (m2, m3) = models(&track);
        assert_eq!(m3.kind(), "track3d");
        let (s2, s3) = (
            track_stiffness(&m2, &StiffnessWindow::default()).unwrap(),
            track_stiffness(&m3, &StiffnessWindow::default()).unwrap(),
        );
        assert_eq!(s2.x, s3.x);
        for (a, b) in s2.stiffness.iter().zip(&s3.stiffness) {
            assert!(rel(*a, *b) < TOLERANCE, "{formulation:?}: stiffness {a} vs {b}");
        }
        let (r2, r3) = (receptance(&m2, &settings(), None).unwrap(), receptance(&m3, &settings(), None).unwrap());
        assert_eq!(r2.len(), 4);
        for (a, b) in r2.iter().zip(&r3) {
            assert_eq!((a.response, a.excitation), (b.response, b.excitation));
            for (f, (x, y)) in a.frequency.iter().zip(a.value.iter().zip(&b.value)) {
                assert!(
                    (x - y).norm() < TOLERANCE * x.norm(),
                    "{formulation:?} {:?} at {f} Hz: {x} vs {y}",
                    a.response
                );
            }
        }
        assert!(r3.iter().any(|c| c.response == Response::SlabCross));
    }
}

#[test]
fn track3d_without_solid_section_has_every_2d_eigenfrequency() {
    let (m2, m3) = models(&Track2d::default());
    let lambda_max = (2.0 * std::f64::consts::PI * 600.0f64).powi(2);
    let options = EigenOptions::default();
    let e2 = modes_below(&m2.system.stiffness, &m2.system.mass, lambda_max, &options).unwrap();
    let e3 = modes_below(&m3.system.stiffness, &m3.system.mass, lambda_max, &options).unwrap();
    assert!(e3.values.len() > e2.values.len(), "the 3D track has lateral, torsional and axial modes too");
    for l in &e2.values {
        let nearest = e3.values.iter().map(|m| rel(*l, *m)).fold(f64::INFINITY, f64::min);
        assert!(nearest < TOLERANCE, "2D eigenvalue {l} has no 3D match ({nearest:e})");
    }
}

#[test]
fn horizontal_pad_springs_do_not_change_vertical_responses() {
    let track = Track2d::default();
    let base = Track3d { track: track.clone(), ..Default::default() };
    let mut stiff = base.clone();
    stiff.pads.longitudinal *= 2.0;
    stiff.pads.lateral *= 2.0;
    stiff.pads.torsional *= 2.0;
    let (a, b) = (TrackModel3d::new(&base).unwrap(), TrackModel3d::new(&stiff).unwrap());
    let (ra, rb) = (receptance(&a, &settings(), None).unwrap(), receptance(&b, &settings(), None).unwrap());
    for (ca, cb) in ra.iter().zip(&rb) {
        for (x, y) in ca.value.iter().zip(&cb.value) {
            assert!((x - y).norm() < TOLERANCE * x.norm(), "{x} vs {y}");
        }
    }
}

#[test]
fn track3d_without_solid_section_gives_the_2d_contact_forces() {
    let (m2, m3) = models(&Track2d::default());
    let bogie = Bogie::default();
    let (dt, q) = (1e-4, bogie.static_wheel_load());
    let s = RunSettings { speed: 50.0, start: 30.0, distance: 3.0, dt, hertz_constant: bogie.hertz_constant };
    let irregularity = |x: f64| 20e-6 * (std::f64::consts::TAU * x / 0.5).sin();
    let modal = ModalSettings { f_max: 800.0, ..Default::default() };
    let (b2, b3) = (modal_basis(&m2, &modal).unwrap(), modal_basis(&m3, &modal).unwrap());
    let runs = |m: &dyn TrackModel, b| {
        let mut direct = FeTrack::new(m, dt, 0.0).unwrap();
        let mut modal = ModalTrack::new(m, b, dt, true).unwrap();
        let tracks: [&mut dyn TrackStep; 2] = [&mut direct, &mut modal];
        tracks.map(|t| run(t, &bogie, &s, &irregularity).unwrap())
    };
    let (h2, h3) = (runs(&m2, &b2), runs(&m3, &b3));
    for (method, (a, b)) in ["direct", "modal"].iter().zip(h2.iter().zip(&h3)) {
        for w in 0..2 {
            let worst = a.force[w].iter().zip(&b.force[w]).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-7 * q, "{method}, wheelset {w}: forces differ by {worst} N");
            let spread = a.force[w].iter().fold(0.0f64, |m, f| m.max((f - q).abs()));
            assert!(spread > 1e-3 * q, "{method}: the irregularity excites the track ({spread} N)");
        }
    }
}
