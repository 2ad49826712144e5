//! Hetényi, Beams on Elastic Foundation (1946): an infinite Euler–Bernoulli beam on a Winkler
//! bed of modulus k (per unit length) under a point load P deflects w(0) = P beta / (2k),
//! beta = (k / (4 EI))^(1/4). Checked on the slab line of the 78 m track (pads made negligible,
//! shear stiffness made very large) for both foundation formulations, within 1 %.

use super::common::rel;
use slabtrack::analysis::TrackModel2d;
use slabtrack::analysis::model2d::{Line, apply};
use slabtrack::model::track2d::{FoundationFormulation, Track2d};
use slabtrack::solve::statics::StaticSolver;

fn slab_deflection(formulation: FoundationFormulation, elements_per_bay: usize) -> (f64, f64) {
    let mut t = Track2d::default();
    t.pads.stiffness = 1e-3;
    t.slab.shear_stiffness = 1e15;
    t.foundation.formulation = formulation;
    t.mesh.elements_per_bay = elements_per_bay;
    let model = TrackModel2d::new(&t).unwrap();
    let x = t.length() / 2.0;
    let op = model.point(Line::Slab, x).unwrap();
    let mut f = faer::Mat::<f64>::zeros(model.system.n(), 1);
    for &(eq, c) in &op {
        f[(eq, 0)] += c;
    }
    let u = StaticSolver::new(&model.system.stiffness).unwrap().solve(&f);
    let k = t.foundation.stiffness * t.slab.width;
    let beta = (k / (4.0 * t.slab.bending_stiffness)).powf(0.25);
    (apply(&op, |eq| u[(eq, 0)]), beta / (2.0 * k))
}

#[test]
fn hetenyi_beam_on_winkler_consistent_and_lumped() {
    for formulation in [FoundationFormulation::Consistent, FoundationFormulation::Lumped] {
        let (w, exact) = slab_deflection(formulation, 4);
        assert!(rel(w, exact) < 0.01, "{formulation:?}: w = {w:e}, Hetényi {exact:e}");
    }
}

/// The consistent bed is exact for constant k already on a coarse mesh; the lumped one
/// converges to it as the mesh is refined.
#[test]
fn hetenyi_lumped_converges_to_consistent() {
    let (_, exact) = slab_deflection(FoundationFormulation::Consistent, 1);
    let e = |n| rel(slab_deflection(FoundationFormulation::Lumped, n).0, exact);
    let (e1, e4) = (e(1), e(4));
    assert!(e4 < e1, "lumped error {e1} (1 el/bay) -> {e4} (4 el/bay)");
    assert!(rel(slab_deflection(FoundationFormulation::Consistent, 1).0, exact) < 0.002);
}
