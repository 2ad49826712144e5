//! Rail irregularities added to the wheel–rail contact (thesis eq. 2.28, sections 3.3.2, 4.1.3).

use super::spectrum::third_octave_edges;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// Where a band of the rail roughness limit comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// ISO 3095:2013 Figure 2 (40 cm to 0.315 cm; the same values as EN 15610:2009 Annex B.9.2).
    Iso3095,
    /// CNOSSOS-EU, Directive (EU) 2015/996, Annex II, Appendix G, Table G-1 as amended by
    /// Commission Delegated Directive (EU) 2021/1226, rail roughness class E "EN ISO 3095:2013":
    /// it agrees with ISO 3095 on every band of the standard and continues the limit flat at
    /// 17.1 dB from 40 cm up to 2 m, and down to 0.08 cm.
    Cnossos,
}

impl Source {
    pub fn name(self) -> &'static str {
        match self {
            Source::Iso3095 => "ISO 3095:2013",
            Source::Cnossos => "CNOSSOS-EU (EU) 2015/996 Table G-1, class E",
        }
    }
}

/// The rail roughness limit of ISO 3095:2013 with its published continuation: (nominal band
/// centre wavelength [m], level [dB re 1 um], source), longest first. Transcribed in
/// shared/reference/iso3095-rail-roughness-limit.csv; every band has a published source.
pub const ISO3095_LIMIT: &[(f64, f64, Source)] = &[
    (2.0, 17.1, Source::Cnossos),
    (1.6, 17.1, Source::Cnossos),
    (1.25, 17.1, Source::Cnossos),
    (1.0, 17.1, Source::Cnossos),
    (0.8, 17.1, Source::Cnossos),
    (0.63, 17.1, Source::Cnossos),
    (0.5, 17.1, Source::Cnossos),
    (0.4, 17.1, Source::Iso3095),
    (0.315, 15.0, Source::Iso3095),
    (0.25, 13.0, Source::Iso3095),
    (0.2, 11.0, Source::Iso3095),
    (0.16, 9.0, Source::Iso3095),
    (0.125, 7.0, Source::Iso3095),
    (0.1, 4.9, Source::Iso3095),
    (0.08, 2.9, Source::Iso3095),
    (0.063, 0.9, Source::Iso3095),
    (0.05, -1.1, Source::Iso3095),
    (0.04, -3.2, Source::Iso3095),
    (0.0315, -5.0, Source::Iso3095),
    (0.025, -5.6, Source::Iso3095),
    (0.02, -6.2, Source::Iso3095),
    (0.016, -6.8, Source::Iso3095),
    (0.0125, -7.4, Source::Iso3095),
    (0.01, -8.0, Source::Iso3095),
    (0.008, -8.6, Source::Iso3095),
    (0.0063, -9.2, Source::Iso3095),
    (0.005, -9.8, Source::Iso3095),
    (0.004, -10.4, Source::Iso3095),
    (0.00315, -11.0, Source::Iso3095),
    (0.0025, -11.6, Source::Cnossos),
    (0.002, -12.2, Source::Cnossos),
    (0.0016, -12.8, Source::Cnossos),
    (0.00125, -13.4, Source::Cnossos),
    (0.001, -14.0, Source::Cnossos),
    (0.0008, -14.0, Source::Cnossos),
];

/// Longest and shortest band centre of [`ISO3095_LIMIT`] [m].
pub const ISO3095_LAMBDA_MAX: f64 = 2.0;
pub const ISO3095_LAMBDA_MIN: f64 = 0.0008;

/// The bands of [`ISO3095_LIMIT`] with centres in [lambda_min, lambda_max], longest first.
pub fn iso3095_bands(lambda_min: f64, lambda_max: f64) -> impl Iterator<Item = &'static (f64, f64, Source)> {
    ISO3095_LIMIT.iter().filter(move |r| r.0 >= lambda_min * (1.0 - 1e-9) && r.0 <= lambda_max * (1.0 + 1e-9))
}

/// Which source each band in [lambda_min, lambda_max] comes from, as text: for each source in
/// order of wavelength, its longest and shortest band, e.g.
/// `CNOSSOS-EU ...: 100-50 cm; ISO 3095:2013: 40-2 cm`.
pub fn iso3095_sources(lambda_min: f64, lambda_max: f64) -> String {
    let mut runs: Vec<(Source, f64, f64)> = Vec::new();
    for &(centre, _, source) in iso3095_bands(lambda_min, lambda_max) {
        match runs.last_mut() {
            Some(last) if last.0 == source => last.2 = centre,
            _ => runs.push((source, centre, centre)),
        }
    }
    let cm = |m: f64| format!("{}", (m * 1e5).round() / 1e3);
    runs.iter().map(|(s, a, b)| format!("{}: {}-{} cm", s.name(), cm(*a), cm(*b))).collect::<Vec<_>>().join("; ")
}

/// A profile z(x) [m] sampled at x = i dx from 0, periodic over its length.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub dx: f64,
    pub z: Vec<f64>,
}

impl Profile {
    pub fn length(&self) -> f64 {
        self.dx * self.z.len() as f64
    }

    /// z(x) by linear interpolation, periodic.
    pub fn at(&self, x: f64) -> f64 {
        let s = (x / self.dx).rem_euclid(self.z.len() as f64);
        let i = s.floor() as usize % self.z.len();
        let t = s - s.floor();
        self.z[i] * (1.0 - t) + self.z[(i + 1) % self.z.len()] * t
    }
}

/// A broadband random roughness whose one-third-octave band levels equal the ISO 3095 limit
/// for bands with centres in [lambda_min, lambda_max]: in each band, one sinusoid on every
/// Fourier bin k / L of the record inside the band, of amplitude r_b sqrt(2 / N_b) (r_b the
/// band RMS 1 um x 10^(L_b / 20), N_b the bins in the band) and a random phase from `seed`;
/// synthesised by an inverse FFT, so the record is exactly periodic. `length / dx` samples.
pub fn iso3095(length: f64, dx: f64, lambda_min: f64, lambda_max: f64, seed: u64) -> Profile {
    let n = (length / dx).round() as usize;
    let record = n as f64 * dx;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut spectrum = vec![Complex64::new(0.0, 0.0); n];
    let bands: Vec<_> = iso3095_bands(lambda_min, lambda_max).collect();
    for &&(centre, level, _) in bands.iter().rev() {
        let (short, long) = third_octave_edges(centre);
        let bins: Vec<usize> = (1..n.div_ceil(2))
            .filter(|&k| {
                let f = k as f64 / record;
                f > 1.0 / long && f <= 1.0 / short
            })
            .collect();
        let rms = 1e-6 * 10f64.powf(level / 20.0);
        let amplitude = rms * (2.0 / bins.len().max(1) as f64).sqrt();
        for k in bins {
            let phase = rng.random::<f64>() * std::f64::consts::TAU;
            // z_j = Σ a cos(2 pi k j / n + phi) from the inverse DFT of (a/2) e^{i phi} at k, n - k.
            let c = Complex64::from_polar(0.5 * amplitude, phase);
            spectrum[k] = c;
            spectrum[n - k] = c.conj();
        }
    }
    FftPlanner::new().plan_fft_inverse(n).process(&mut spectrum);
    Profile { dx, z: spectrum.iter().map(|c| c.re).collect() }
}

/// A harmonic irregularity z = A sin(2 pi (x - x0) / lambda) on [x0, x1], faded in and out over
/// `ramp` metres with raised-cosine tapers.
pub fn harmonic(x: f64, amplitude: f64, wavelength: f64, x0: f64, x1: f64, ramp: f64) -> f64 {
    if x < x0 || x > x1 {
        return 0.0;
    }
    let taper =
        |d: f64| if ramp > 0.0 && d < ramp { 0.5 * (1.0 - (std::f64::consts::PI * d / ramp).cos()) } else { 1.0 };
    amplitude * (std::f64::consts::TAU * (x - x0) / wavelength).sin() * taper(x - x0) * taper(x1 - x)
}

/// z(x) of samples (x strictly increasing) by linear interpolation; constant beyond the ends.
pub fn interpolate(xs: &[f64], zs: &[f64], x: f64) -> f64 {
    let i = xs.partition_point(|&xi| xi <= x);
    match i {
        0 => zs[0],
        i if i == xs.len() => zs[i - 1],
        i => {
            let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            zs[i - 1] * (1.0 - t) + zs[i] * t
        }
    }
}

/// Wheel-flat depth profile, the standard rounded flat (Nielsen & Igeland 1995): the wheel
/// centre drops by d/2 (1 - cos(2 pi s / l)) over the flat length l each revolution, s the
/// rolled distance since the flat's start (modulo the circumference).
pub fn wheel_flat(rolled: f64, circumference: f64, length: f64, depth: f64) -> f64 {
    let s = rolled.rem_euclid(circumference);
    if s < length { 0.5 * depth * (1.0 - (std::f64::consts::TAU * s / length).cos()) } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::spectrum::{one_sided_power, third_octave_level};

    /// The generated roughness, re-analysed into one-third-octave bands by an FFT of the whole
    /// record, meets the ISO 3095 limit within 1 dB in every band from 2 cm to 1 m, has no
    /// energy outside that range, and is reproduced from its seed.
    #[test]
    fn iso3095_profile_reanalysed_in_third_octaves() {
        let (length, dx) = (78.0, 0.002);
        let p = iso3095(length, dx, 0.02, 1.0, 42);
        for &(centre, level, _) in ISO3095_LIMIT.iter().filter(|r| r.0 >= 0.02 && r.0 <= 1.0) {
            let measured = third_octave_level(&p.z, dx, centre);
            assert!((measured - level).abs() < 1.0, "{} cm: {measured:.2} dB vs {level} dB", centre * 100.0);
        }
        let (short, _) = third_octave_edges(0.02);
        let (_, long) = third_octave_edges(1.0);
        let outside: f64 = one_sided_power(&p.z, dx)
            .iter()
            .filter(|(f, _)| *f <= 1.0 / long || *f > 1.0 / short)
            .map(|(_, pw)| pw)
            .sum();
        let total: f64 = p.z.iter().map(|z| z * z).sum::<f64>() / p.z.len() as f64;
        assert!(outside < 1e-12 * total, "{outside} of {total}");
        assert_eq!(p, iso3095(length, dx, 0.02, 1.0, 42));
        assert_ne!(p.z, iso3095(length, dx, 0.02, 1.0, 43).z);
    }

    #[test]
    fn interpolation_of_samples() {
        let (x, z) = ([0.0, 1.0, 3.0], [0.0, 2.0, -2.0]);
        assert_eq!(interpolate(&x, &z, -1.0), 0.0);
        assert_eq!(interpolate(&x, &z, 0.5), 1.0);
        assert_eq!(interpolate(&x, &z, 1.0), 2.0);
        assert_eq!(interpolate(&x, &z, 2.5), -1.0);
        assert_eq!(interpolate(&x, &z, 9.0), -2.0);
    }

    #[test]
    fn harmonic_and_wheel_flat_shapes() {
        assert_eq!(harmonic(0.5, 1e-4, 1.0, 1.0, 5.0, 0.5), 0.0);
        assert!((harmonic(3.25, 1e-4, 1.0, 1.0, 5.0, 0.5) - 1e-4).abs() < 1e-15);
        assert!(harmonic(1.1, 1e-4, 1.0, 1.0, 5.0, 0.5).abs() < 1e-4 * (std::f64::consts::TAU * 0.1).sin());
        assert!((wheel_flat(0.025, 2.88, 0.05, 1e-4) - 1e-4).abs() < 1e-15);
        assert_eq!(wheel_flat(1.0, 2.88, 0.05, 1e-4), 0.0);
        assert!((wheel_flat(2.88 + 0.025, 2.88, 0.05, 1e-4) - 1e-4).abs() < 1e-12);
    }
}
