//! What is simulated: parameters with their defaults, units and allowed ranges.

pub mod analyses;
pub mod foundation;
pub mod schema;
pub mod track2d;
pub mod track3d;
pub mod units;
pub mod vehicle;

pub use analyses::Analyses;
pub use track2d::Track2d;

/// Everything one case needs: the track and the analyses to run on it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CaseConfig {
    pub track: Track2d,
    pub modes: analyses::ModalSettings,
    pub vehicle: vehicle::Bogie,
    pub irregularity: vehicle::Irregularity,
    pub analyses: Analyses,
}
