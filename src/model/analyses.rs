//! Settings of the track analyses (thesis section 3.3.1).

/// Static track stiffness at rail level over a window of rail seats (1-based, inclusive).
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessWindow {
    pub first_seat: usize,
    pub last_seat: usize,
}

impl Default for StiffnessWindow {
    fn default() -> Self {
        StiffnessWindow { first_seat: 55, last_seat: 67 }
    }
}

/// Where the harmonic force acts on the rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Excitation {
    /// Over rail seat `seat`.
    Seat,
    /// Midway between seat `seat` and seat `seat + 1`.
    Midspan,
}

impl Excitation {
    pub const NAMES: &'static [&'static str] = &["seat", "midspan"];
    pub fn name(self) -> &'static str {
        match self {
            Excitation::Seat => "seat",
            Excitation::Midspan => "midspan",
        }
    }
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "seat" => Some(Excitation::Seat),
            "midspan" => Some(Excitation::Midspan),
            _ => None,
        }
    }
}

/// Receptance H(f) = u / F by direct solution (thesis eq. 3.3).
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptanceSettings {
    pub seat: usize,
    pub excitations: Vec<Excitation>,
    pub f_min: f64,
    pub f_max: f64,
    pub f_step: f64,
    pub method: ReceptanceMethod,
}

impl Default for ReceptanceSettings {
    fn default() -> Self {
        ReceptanceSettings {
            seat: 61,
            excitations: vec![Excitation::Seat, Excitation::Midspan],
            f_min: 0.0,
            f_max: 1500.0,
            f_step: 1.0,
            method: ReceptanceMethod::Direct,
        }
    }
}

impl ReceptanceSettings {
    pub fn frequencies(&self) -> Vec<f64> {
        let n = ((self.f_max - self.f_min) / self.f_step + 1e-9).floor() as usize + 1;
        (0..n).map(|i| self.f_min + i as f64 * self.f_step).collect()
    }
}

/// How the receptance is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReceptanceMethod {
    /// Direct solution of the dynamic stiffness at every frequency.
    Direct,
    /// Superposition of the complex modes below `modes.f_max` (with the static correction if on).
    Modal,
}

/// The truncated modal basis of the track (thesis section 2.3.2).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSettings {
    /// Every real mode below this frequency is kept [Hz].
    pub f_max: f64,
    /// Static correction of the truncated basis (augmentation for receptance, residual
    /// flexibility for the contact integrator).
    pub static_correction: bool,
    /// Extend the basis by the static responses to a force on the rail at every seat.
    pub augment_seats: bool,
}

impl Default for ModalSettings {
    fn default() -> Self {
        ModalSettings { f_max: 1500.0, static_correction: true, augment_seats: false }
    }
}

/// The analyses a case runs; `None` means not requested.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Analyses {
    pub track_stiffness: Option<StiffnessWindow>,
    pub receptance: Option<ReceptanceSettings>,
    /// Real and complex modes (the `modes` table).
    pub modes: bool,
    /// Vehicle–track interaction in the time domain.
    pub contact: Option<ContactSettings>,
}

/// Which integrator runs the vehicle–track interaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactMethod {
    /// Complex modal superposition of the track (DIFF), basis below `modes.f_max`.
    Modal,
    /// Newmark on the full FE model in physical coordinates.
    Direct,
}

/// The bogie's run over the track (thesis sections 3.3.2, 4.1.3).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSettings {
    /// Distance run by the bogie [m], centred on the track.
    pub distance: f64,
    /// Time step [s].
    pub dt: f64,
    pub method: ContactMethod,
    /// Samples per second written to `contact_force` [Hz].
    pub output_rate: f64,
    /// Metres left out of the evaluation window at each end of the run.
    pub margin: f64,
    /// Add the exact local deflection of the loaded rail element (mesh-independent force).
    pub local_deflection: bool,
    /// Cut-off of the zero-phase low-pass filter of the output force [Hz]; 0: no filter.
    pub lowpass: f64,
    /// Time-step control: halve dt until the RMS change of the contact force over the
    /// evaluation window between dt and dt / 2 is below this fraction of the static wheel
    /// load; 0: off (one run at dt).
    pub step_tolerance: f64,
    /// HHT-α of the direct integrator, in [-1/3, 0]; 0: average acceleration (no numerical
    /// damping).
    pub hht_alpha: f64,
    /// Envelopes of the slab bending moment and the foundation force along the run.
    pub slab_response: bool,
    /// Samples per second of those envelopes [Hz].
    pub slab_rate: f64,
}

impl Default for ContactSettings {
    fn default() -> Self {
        ContactSettings {
            distance: 40.0,
            dt: 2e-5,
            method: ContactMethod::Modal,
            output_rate: 10_000.0,
            margin: 1.0,
            local_deflection: false,
            lowpass: 0.0,
            step_tolerance: 0.0,
            hht_alpha: 0.0,
            slab_response: false,
            slab_rate: 2000.0,
        }
    }
}
