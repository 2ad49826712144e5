//! Measurements a calibration fits the model to (the thesis's Further Work, chapter 6:
//! "measured data ... so that the developed model can be tuned"): a receptance measured with
//! an impact hammer, as read from its CSV file by `output::measured`.

/// A measured direct or cross receptance: H(f) = u / F at increasing frequencies, with the
/// weights of its points, if the file gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredReceptance {
    pub freq_hz: Vec<f64>,
    pub re_m_per_n: Vec<f64>,
    pub im_m_per_n: Vec<f64>,
    pub weights: Weights,
    /// SHA-256 of the file's bytes, for the provenance of a fit.
    pub sha256: String,
}

/// What the file says of each point's reliability.
#[derive(Debug, Clone, PartialEq)]
pub enum Weights {
    /// Every point alike.
    Equal,
    /// The ordinary coherence gamma² of the hammer test, in (0, 1].
    Coherence(Vec<f64>),
    /// The standard deviation of ln|H| (and of the phase, in rad), > 0.
    Sigma(Vec<f64>),
}

/// A measured track stiffness (thesis section 3.2.2: the static load over the rail's
/// deflection under it) at increasing positions along the track, with the standard deviation
/// of ln k of each point, if the file gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredStiffness {
    pub x_m: Vec<f64>,
    pub stiffness_n_per_m: Vec<f64>,
    /// The standard deviation of ln k (relative), > 0; `None`: every point alike.
    pub sigma: Option<Vec<f64>>,
    /// SHA-256 of the file's bytes (or the id of the case that computed it).
    pub sha256: String,
}

/// A measured vertical wheel–rail force (an instrumented wheelset, thesis Further Work), sampled
/// uniformly against the wheel's position or against time.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredForce {
    /// What the samples are taken against.
    pub axis: ForceAxis,
    /// The sampling interval: [m] against position, [s] against time.
    pub step: f64,
    /// Where the first sample is: x [m] (against position), t [s] (against time).
    pub start: f64,
    pub force_n: Vec<f64>,
    /// SHA-256 of the file's bytes (or the id of the case that computed it).
    pub sha256: String,
}

/// Measured natural frequencies (increasing) and, optionally, their modal damping ratios, as an
/// experimental modal analysis gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredModes {
    pub freq_hz: Vec<f64>,
    pub damping_ratio: Option<Vec<f64>>,
    /// SHA-256 of the file's bytes (or the id of the case that computed them).
    pub sha256: String,
}

/// The abscissa of a measured force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceAxis {
    /// The wheel's position x along the track [m] (`x_m`).
    Position,
    /// Time [s] (`t_s`).
    Time,
}

/// What a data set of a calibration holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeasuredKind {
    Receptance,
    TrackStiffness,
    ContactForce,
    Modes,
}

impl MeasuredKind {
    pub const NAMES: &'static [&'static str] = &["receptance", "track_stiffness", "contact_force", "modes"];
    pub fn name(self) -> &'static str {
        match self {
            MeasuredKind::Receptance => "receptance",
            MeasuredKind::TrackStiffness => "track_stiffness",
            MeasuredKind::ContactForce => "contact_force",
            MeasuredKind::Modes => "modes",
        }
    }
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "receptance" => Some(MeasuredKind::Receptance),
            "track_stiffness" => Some(MeasuredKind::TrackStiffness),
            "contact_force" => Some(MeasuredKind::ContactForce),
            "modes" => Some(MeasuredKind::Modes),
            _ => None,
        }
    }
    /// The analysis that computes it.
    pub fn analysis(self) -> &'static str {
        match self {
            MeasuredKind::ContactForce => "contact",
            other => other.name(),
        }
    }
}

/// Which rows of another study's table a data set takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Select {
    /// A receptance's response and excitation.
    Receptance { response: &'static str, excitation: &'static str },
    /// A contact force's wheelset (from 1).
    Wheelset(usize),
    /// Every row of the case.
    All,
}

/// A measurement as read.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    Receptance(MeasuredReceptance),
    TrackStiffness(MeasuredStiffness),
    ContactForce(MeasuredForce),
    Modes(MeasuredModes),
}
