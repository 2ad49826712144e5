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
