//! Vehicle–track interaction (thesis sections 2.3, 3.3.2, Table 3.2): the bogie, the Hertz
//! wheel–rail contact, the rail irregularities and spectra, and the coupled time integration
//! ([`interaction`]) with two track models behind one trait: direct Newmark on the FE model
//! ([`fe_track`]) and complex modal superposition as in DIFF ([`modal_track`]); the contact
//! analysis of a case with its step control and summaries ([`analysis`]).

pub mod analysis;
pub mod contact;
pub mod error;
pub mod fe_track;
pub mod interaction;
pub mod irregularity;
pub mod modal_track;
pub mod spectrum;
pub mod vehicle;

pub use error::{Error, Result};
