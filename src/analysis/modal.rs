//! The track's truncated modal basis (thesis section 2.3.2): every real mode below
//! `modes.f_max` by shift-invert Lanczos, then the complex modes of the non-proportionally
//! damped track in that basis.

use super::error::Result;
use super::track_model::TrackModel;
use crate::assembly::unit_loads;
use crate::model::analyses::ModalSettings;
use crate::solve::lanczos::{self, EigenOptions};
use crate::solve::modal::ModalBasis;

pub fn modal_basis(model: &dyn TrackModel, settings: &ModalSettings) -> Result<ModalBasis> {
    basis(model, settings).map_err(|e| model.at_dof(e))
}

fn basis(model: &dyn TrackModel, settings: &ModalSettings) -> crate::solve::Result<ModalBasis> {
    let s = model.system();
    let lambda_max = (2.0 * std::f64::consts::PI * settings.f_max).powi(2);
    let real = lanczos::modes_below(&s.stiffness, &s.mass, lambda_max, &EigenOptions::default())?;
    if !settings.augment_seats {
        return ModalBasis::new(real, &s.damping);
    }
    // Static responses to a vertical rail force at every seat (K⁻¹ f, K⁻¹ M K⁻¹ f): the local
    // deformation of rail and pads that the moving wheel excites, damped by the pad dashpots.
    let seats = model.seat_loads();
    ModalBasis::with_augmentation(real, &s.stiffness, &s.mass, &s.damping, &unit_loads(s.n(), &seats))
}
