//! The 3D half track with its solid section (thesis section 3.2.2) against the 2D model and
//! against itself: the slab's design fields under a static rail force (equilibrium and the 2D
//! beam's moment), the rigid beam-to-solid joint (thesis Fig. 3.12), modal against direct
//! receptance, and the bogie's contact force on a smooth rail (thesis section 4.2.3).

use super::common::rel;
use slabtrack::analysis::slab::SlabProbe;
use slabtrack::analysis::{Line, TrackModel, TrackModel2d, TrackModel3d};
use slabtrack::mesh::track3d::PanelDensity;
use slabtrack::model::track2d::Track2d;
use slabtrack::model::track3d::{SolidSection, Track3d};
use slabtrack::solve::statics::StaticSolver;

/// The static displacement under a unit downward rail force over seat `seat` (1-based).
fn static_under_seat(model: &dyn TrackModel, seat: usize) -> Vec<f64> {
    let s = model.system();
    let mut f = faer::Mat::<f64>::zeros(s.n(), 1);
    for &(eq, c) in &model.seat_loads()[seat - 1] {
        f[(eq, 0)] += c;
    }
    let u = StaticSolver::new(&s.stiffness).unwrap().solve(&f);
    (0..s.n()).map(|i| u[(i, 0)]).collect()
}

/// (moments, forces per length, pressures) of a probe for the static state u.
fn static_fields(p: &SlabProbe, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let vals: Vec<f64> = p.operators().iter().map(|op| op.iter().map(|&(eq, c)| c * u[eq]).sum()).collect();
    p.fields(&vals, &vec![0.0; vals.len()])
}

/// ∫ f dx by the trapezoidal rule over the stations x.
fn trapezoid(x: &[f64], f: &[f64]) -> f64 {
    x.windows(2).zip(f.windows(2)).map(|(x, f)| 0.5 * (x[1] - x[0]) * (f[0] + f[1])).sum()
}

fn solid_track(density: PanelDensity) -> Track3d {
    Track3d { solid: SolidSection { bays: 10, density }, ..Default::default() }
}

/// Static slab fields with the solid section under a unit rail force over the middle seat
/// (low mesh), against statics and the 2D model: the foundation forces per length integrate to
/// the applied 1 N (1e-3: the trapezoidal rule over stations 0.08 to 0.16 m apart; the clamped
/// ends 39 m away carry nothing), as the 2D model's do; every section moment, in the beams
/// (-EI dpsi/dx) and in the solid (the section's nodal forces), equals the moment of the
/// external forces on the free body beyond it, M(s) = ∫_s^L q (x - s) dx - Σ_i P_i (x_i - s)
/// over the pads beyond s, P_i = k (w_rail - w_panel) (within 2 % of the peak moment, the
/// trapezoidal rule's error on the bed's moment: measured 1.50 % in 2D, 1.64 % in 3D); the
/// solid's moments at the mid-spans beside the load agree with the 2D slab's within 12 %
/// (measured 9.3 %: the load enters through a rigid 0.3 m seat, not at a point) and its
/// foundation force under the load within 5 % (measured 3.4 %).
#[test]
fn track3d_slab_fields_with_solid_section_against_statics_and_2d() {
    let track = Track2d::default();
    let m2 = TrackModel2d::new(&track).unwrap();
    let m3 = TrackModel3d::new(&solid_track(PanelDensity::LOW)).unwrap();
    let mid = track.seat_x(61);
    let (from, to) = (mid - 12.0, mid + 12.0);
    let p2 = m2.slab_probe(from, to).unwrap();
    let p3 = m3.slab_probe(from, to).unwrap();
    let (u2, u3) = (static_under_seat(&m2, 61), static_under_seat(&m3, 61));
    let (mo2, q2, _) = static_fields(&p2, &u2);
    let (mo3, q3, pr3) = static_fields(&p3, &u3);
    // The pads' forces on the panel, k (w_rail - w_panel) at each seat, and where they act.
    let pads = |m: &dyn TrackModel, u: &[f64]| -> Vec<(f64, f64)> {
        let w = |op: slabtrack::assembly::PointOperator| op.iter().map(|&(eq, c)| c * u[eq]).sum::<f64>();
        (1..=track.seats())
            .map(|seat| {
                let x = track.seat_x(seat);
                (x, track.pads.stiffness * (w(m.point(Line::Rail, x).unwrap()) - w(m.point(Line::Slab, x).unwrap())))
            })
            .collect()
    };
    let (pads2, pads3) = (pads(&m2, &u2), pads(&m3, &u3));
    let total2 = trapezoid(&p2.node_x, &q2);
    let total3 = trapezoid(&p3.node_x, &q3);
    println!("bed reaction over 24 m: 2D {total2:.6} N, 3D {total3:.6} N");
    assert!((total2 - 1.0).abs() < 1e-3 && (total3 - 1.0).abs() < 1e-3, "{total2} {total3}");
    for (name, p, mo, q, pads) in [("2D", &p2, &mo2, &q2, &pads2), ("3D", &p3, &mo3, &q3, &pads3)] {
        let peak = mo.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
        let mut worst = 0.0f64;
        for (&s, &m) in p.element_x.iter().zip(mo.iter()) {
            // The free body beyond s: bed forces (up, q > 0 pressing the ground) and the load.
            let arm: Vec<f64> =
                p.node_x.iter().zip(q.iter()).map(|(&x, &f)| if x >= s { f * (x - s) } else { 0.0 }).collect();
            let mut x: Vec<f64> = vec![s];
            let mut f: Vec<f64> = vec![0.0];
            for (i, &xi) in p.node_x.iter().enumerate() {
                if xi > s {
                    x.push(xi);
                    f.push(arm[i]);
                }
            }
            let bed = trapezoid(&x, &f);
            let load: f64 = pads.iter().filter(|(x, _)| *x > s).map(|(x, f)| f * (x - s)).sum();
            let statics = bed - load;
            worst = worst.max((m - statics).abs() / peak);
        }
        println!("{name}: section moments against statics within {:.3} % of the peak {peak:.4e} N m", 100.0 * worst);
        assert!(worst < 0.02, "{name}: {worst}");
    }
    let at = |x: &[f64], v: &[f64], xq: f64| {
        let i = x.iter().position(|&xi| xi >= xq - 1e-9).unwrap().max(1);
        v[i - 1] + (v[i] - v[i - 1]) * (xq - x[i - 1]) / (x[i] - x[i - 1])
    };
    for d in [-0.325, 0.325] {
        let (a, b) = (at(&p2.element_x, &mo2, mid + d), at(&p3.element_x, &mo3, mid + d));
        println!("mid-span at {d:+} m: moment 2D {a:.5e}, 3D {b:.5e} N m");
        assert!(rel(b, a) < 0.12, "{b} vs {a}");
    }
    let (q2_mid, q3_mid) = (at(&p2.node_x, &q2, mid), at(&p3.node_x, &q3, mid));
    println!("under the load: force 2D {q2_mid:.5e}, 3D {q3_mid:.5e} N/m");
    assert!(rel(q3_mid, q2_mid) < 0.05, "force {q3_mid} vs {q2_mid}");
    let pressure_mid = at(&p3.node_x, &pr3, mid);
    assert!(pressure_mid >= q3_mid / track.slab.width * 0.999, "peak pressure {pressure_mid} below the mean");
}
