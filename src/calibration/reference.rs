//! A reference problem to verify the fit on, against closed forms and against SciPy: the
//! rail–slab chain per metre of track (two masses, the pads and the bed as springs and dashpots;
//! the two-degree-of-freedom model of the track's in-phase and out-of-phase resonances, thesis
//! section 4.1.1) with thesis Table 3.1 per metre, its direct receptance from 20 to 1200 Hz
//! every 2 Hz, and the bounds a hammer-test calibration gives its four parameters.

use super::fit::Parameter;
use faer::c64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The rail's receptance of the chain: with Z_p = k_p + i w c_p, Z_f = k_f + i w c_f (per
/// metre),
///   H = (Z_p + Z_f - w² m_s) / ((Z_p - w² m_r)(Z_p + Z_f - w² m_s) - Z_p²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLayerTrack {
    /// Rail mass per metre [kg/m].
    pub rail_mass: f64,
    /// Slab mass per metre [kg/m].
    pub slab_mass: f64,
}

/// Table 3.1's rail (60 kg/m) and slab (580 kg/m).
pub const TABLE_3_1: TwoLayerTrack = TwoLayerTrack { rail_mass: 60.0, slab_mass: 580.0 };

/// Table 3.1 per metre, `[k_p, c_p, k_f, c_f]`: pads 40 MN/m and 10 kN s/m per 0.65 m seat, bed
/// 100 MN/m^3 and 82 kN s/m^3 under the 1.2 m slab.
pub const TABLE_3_1_PARAMETERS: [f64; 4] = [40e6 / 0.65, 10e3 / 0.65, 100e6 * 1.2, 82e3 * 1.2];

impl TwoLayerTrack {
    /// H(f) for pad stiffness and damping and bed stiffness and damping per metre:
    /// `[k_p, c_p, k_f, c_f]` [N/m², N s/m², N/m², N s/m²].
    pub fn receptance(&self, params: &[f64; 4], frequencies: &[f64]) -> Vec<c64> {
        let [kp, cp, kf, cf] = *params;
        frequencies
            .iter()
            .map(|&f| {
                let w = std::f64::consts::TAU * f;
                let zp = c64::new(kp, w * cp);
                let zf = c64::new(kf, w * cf);
                let rail = zp - c64::new(w * w * self.rail_mass, 0.0);
                let slab = zp + zf - c64::new(w * w * self.slab_mass, 0.0);
                slab / (rail * slab - zp * zp)
            })
            .collect()
    }
}

/// The sweep: 591 frequencies from 20 to 1200 Hz every 2 Hz.
pub fn frequencies() -> Vec<f64> {
    (0..591).map(|i| 20.0 + 2.0 * i as f64).collect()
}

/// The four parameters per metre, in log space, within the bounds of a hammer-test calibration
/// (pads 10–200 MN/m and 1–100 kN s/m per seat, bed 20–800 MN/m^3 and 10–1000 kN s/m^3),
/// each starting at the geometric mean of its bounds.
pub fn parameters() -> Vec<Parameter> {
    let p = |name: &str, lower: f64, upper: f64| Parameter {
        name: name.into(),
        lower,
        upper,
        log: true,
        initial: Some((lower * upper).sqrt()),
    };
    vec![
        p("pads.stiffness", 10e6 / 0.65, 200e6 / 0.65),
        p("pads.damping", 1e3 / 0.65, 100e3 / 0.65),
        p("foundation.stiffness", 20e6 * 1.2, 800e6 * 1.2),
        p("foundation.damping", 10e3 * 1.2, 1000e3 * 1.2),
    ]
}

/// Table 3.1's receptance as measured: multiplicative noise `magnitude` (a standard deviation)
/// on |H| and additive noise `phase` [rad] on its phase, seeded.
pub fn measured(seed: u64, magnitude: f64, phase: f64) -> Vec<c64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
    TABLE_3_1
        .receptance(&TABLE_3_1_PARAMETERS, &frequencies())
        .into_iter()
        .map(|h| {
            let scale = 1.0 + magnitude * normal();
            let shift = phase * normal();
            c64::from_polar(h.norm() * scale, h.arg() + shift)
        })
        .collect()
}
