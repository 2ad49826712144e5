//! Spectral analysis of sampled signals: the one-sided amplitude spectrum, and one-third-octave
//! band levels of a spatial profile (as ISO 3095 specifies roughness).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// Complex DFT Z_n = Σ z_j e^{-2 pi i n j / N} of a real signal.
pub fn dft(z: &[f64]) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = z.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(buf.len()).process(&mut buf);
    buf
}

/// Zero-phase ideal low-pass filter: the DFT bins above `cutoff` [Hz] are removed (the signal
/// is treated as one period; sampled every `dt` seconds).
pub fn lowpass(signal: &[f64], dt: f64, cutoff: f64) -> Vec<f64> {
    let n = signal.len();
    let mut z = dft(signal);
    for (k, zk) in z.iter_mut().enumerate() {
        let f = k.min(n - k) as f64 / (n as f64 * dt);
        if f > cutoff {
            *zk = Complex64::new(0.0, 0.0);
        }
    }
    FftPlanner::new().plan_fft_inverse(n).process(&mut z);
    z.iter().map(|c| c.re / n as f64).collect()
}

/// Mean-square contribution of each one-sided bin n = 1 .. N/2 - 1 (2 |Z_n|^2 / N^2) and its
/// spatial frequency n / (N dx) [1/m].
pub fn one_sided_power(z: &[f64], dx: f64) -> Vec<(f64, f64)> {
    let n = z.len();
    let spectrum = dft(z);
    let scale = 2.0 / (n as f64 * n as f64);
    (1..n.div_ceil(2)).map(|k| (k as f64 / (n as f64 * dx), scale * spectrum[k].norm_sqr())).collect()
}

/// Edges [m] of the one-third-octave band of nominal centre wavelength `centre` [m]: the exact
/// base-10 centre 10^(n/10) cm nearest the nominal one, times 10^(±1/20).
pub fn third_octave_edges(centre: f64) -> (f64, f64) {
    let n = (10.0 * (centre * 100.0).log10()).round();
    let exact = 10f64.powf(n / 10.0) / 100.0;
    (exact * 10f64.powf(-0.05), exact * 10f64.powf(0.05))
}

/// Band level [dB re 1 um] of a profile (samples `z` [m], spacing `dx` [m]) in the band of
/// nominal centre wavelength `centre`.
pub fn third_octave_level(z: &[f64], dx: f64, centre: f64) -> f64 {
    let (short, long) = third_octave_edges(centre);
    let ms: f64 =
        one_sided_power(z, dx).iter().filter(|(f, _)| *f > 1.0 / long && *f <= 1.0 / short).map(|(_, p)| p).sum();
    10.0 * (ms / 1e-12).log10()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 50 Hz plus an 800 Hz sine, low-passed at 300 Hz, leaves the 50 Hz sine unchanged.
    #[test]
    fn lowpass_removes_the_high_line_only() {
        let (dt, n) = (1e-4, 2000);
        let tau = std::f64::consts::TAU;
        let low: Vec<f64> = (0..n).map(|i| (tau * 50.0 * i as f64 * dt).sin()).collect();
        let both: Vec<f64> =
            low.iter().enumerate().map(|(i, x)| x + 0.5 * (tau * 800.0 * i as f64 * dt).cos()).collect();
        let filtered = lowpass(&both, dt, 300.0);
        assert!(filtered.iter().zip(&low).all(|(a, b)| (a - b).abs() < 1e-12));
    }
}
