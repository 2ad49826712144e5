//! Track analyses of the thesis (section 3.3.1): the 2D track model, static track stiffness
//! at rail level, and receptances with their summaries.

pub mod error;
pub mod modal;
pub mod model2d;
pub mod receptance;
pub mod resonance;
pub mod slab;
pub mod stiffness;

pub use error::{Error, Result};
pub use model2d::TrackModel2d;
