//! Vehicle, contact and irregularity parameters (thesis Table 3.2, sections 2.3.1, 4.1.3).

/// The bogie of Table 3.2 and the wheel–rail contact constant, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Bogie {
    pub wheelset_mass: f64,
    pub frame_mass: f64,
    pub frame_pitch_inertia: f64,
    pub wheelset_spacing: f64,
    pub suspension_stiffness: f64,
    pub suspension_damping: f64,
    /// [kg]
    pub axle_load: f64,
    pub gravity: f64,
    /// [m/s]
    pub speed: f64,
    /// C_H [N/m^1.5]
    pub hertz_constant: f64,
    /// Nominal wheel radius [m] (wheel flats repeat every 2 pi R).
    pub wheel_radius: f64,
}

impl Default for Bogie {
    fn default() -> Self {
        Bogie {
            wheelset_mass: 1800.0,
            frame_mass: 2600.0,
            frame_pitch_inertia: 1476.0,
            wheelset_spacing: 2.6,
            suspension_stiffness: 1.2e6,
            suspension_damping: 4e3,
            axle_load: 17_000.0,
            gravity: 9.81,
            speed: 250.0 / 3.6,
            hertz_constant: 93e9,
            wheel_radius: 0.46,
        }
    }
}

impl Bogie {
    /// Static wheel load on the one rail of the 2D model: axle load x g / 2 [N].
    pub fn static_wheel_load(&self) -> f64 {
        0.5 * self.axle_load * self.gravity
    }
}

/// How many bogies run in a row, each the bogie of Table 3.2 with its share of the car body
/// as a constant force: one (the thesis's runs), the two of a car, or the adjacent bogies of
/// two coupled cars. Bogie centres `bogie_spacing` apart; the first leads.
#[derive(Debug, Clone, PartialEq)]
pub struct Train {
    pub bogies: usize,
    /// Distance between successive bogie centres [m] (17.5 m: the two bogies of a 25 m car).
    pub bogie_spacing: f64,
}

impl Default for Train {
    fn default() -> Self {
        Train { bogies: 1, bogie_spacing: 17.5 }
    }
}

impl Train {
    pub fn wheelsets(&self) -> usize {
        2 * self.bogies
    }
    /// From the leading wheelset to the last [m].
    pub fn extent(&self, bogie: &Bogie) -> f64 {
        (self.bogies.max(1) - 1) as f64 * self.bogie_spacing + bogie.wheelset_spacing
    }
    /// The bogie centres relative to the middle of the train [m], the leading one first.
    pub fn centres(&self) -> Vec<f64> {
        let middle = 0.5 * (self.bogies.max(1) - 1) as f64;
        (0..self.bogies.max(1)).map(|k| (middle - k as f64) * self.bogie_spacing).collect()
    }
}

/// Linearised Hertz stiffness dF/ddelta = (3/2) C_H^(2/3) F^(1/3) [N/m] at the load F.
pub fn hertz_linear_stiffness(hertz_constant: f64, load: f64) -> f64 {
    1.5 * hertz_constant.powf(2.0 / 3.0) * load.max(0.0).powf(1.0 / 3.0)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IrregularityKind {
    None,
    /// amplitude A, wavelength L over the whole run (with 1 m ramps)
    Harmonic,
    /// ISO 3095 limit spectrum over [lambda_min, lambda_max], seeded
    Iso3095,
    /// a rounded flat of `flat_length` and `flat_depth` on the leading wheelset
    WheelFlat,
    /// a measured profile read from `profile_file`
    Profile,
}

/// A rail profile z(x) from a CSV file (columns x_m, z_m; x along the track from its start,
/// strictly increasing), with the SHA-256 of the file so that a changed file changes the case.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub sha256: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Irregularity {
    pub kind: IrregularityKind,
    pub amplitude: f64,
    pub wavelength: f64,
    pub lambda_min: f64,
    pub lambda_max: f64,
    pub seed: u64,
    pub flat_length: f64,
    pub flat_depth: f64,
    /// harmonic: the stretch [from, to] along the track that carries it (clipped to the track)
    /// and the length of the cosine ramps at its ends [m]
    pub from: f64,
    pub to: f64,
    pub ramp: f64,
    /// profile: the CSV file as written in the study (relative to the study file)
    pub profile_file: String,
    /// profile: its contents, attached by the planner
    pub profile: Option<std::sync::Arc<MeasuredProfile>>,
}

impl Default for Irregularity {
    /// The default flat, 50 mm long, has the depth l^2 / (16 R) = 0.34 mm of a fresh flat.
    fn default() -> Self {
        Irregularity {
            kind: IrregularityKind::None,
            amplitude: 1e-4,
            wavelength: 1.0,
            lambda_min: 0.02,
            lambda_max: 1.0,
            seed: 1,
            flat_length: 0.05,
            flat_depth: 0.34e-3,
            from: 0.0,
            to: f64::INFINITY,
            ramp: 1.0,
            profile_file: String::new(),
            profile: None,
        }
    }
}
