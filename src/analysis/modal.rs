//! The track's truncated modal basis (thesis section 2.3.2): every real mode below
//! `modes.f_max` by shift-invert Lanczos, then the complex modes of the non-proportionally
//! damped track in that basis.

use super::model2d::TrackModel2d;
use crate::error::Result;
use crate::model::analyses::ModalSettings;
use crate::solve::lanczos::{self, EigenOptions};
use crate::solve::modal::ModalBasis;

pub fn modal_basis(model: &TrackModel2d, settings: &ModalSettings) -> Result<ModalBasis> {
    let s = &model.system;
    let lambda_max = (2.0 * std::f64::consts::PI * settings.f_max).powi(2);
    let real = lanczos::modes_below(&s.stiffness, &s.mass, lambda_max, &EigenOptions::default())?;
    ModalBasis::new(real, &s.damping)
}
