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

/// Zero-phase low-pass filter: a first-order Butterworth section (bilinear transform with
/// prewarping), run forward and then backward over the signal, as `scipy.signal.filtfilt` does.
/// The pair has |H(f)|^2 = 1 / (1 + (f / f_0)^2) and no phase: peaks stay where they are. The
/// corner of the prototype is placed at f_0 = f_c / sqrt(sqrt 2 - 1) = 1.554 f_c so that the
/// forward–backward pair is -3 dB at the cut-off `cutoff` [Hz]; above it the response falls by
/// 12 dB per octave. The order is one on purpose: the pair's impulse response is positive, so a
/// step is not overshot (from order two on, forward–backward Butterworth overshoots a step by
/// 3.4 % and more, which would inflate impact peaks). Edges: the signal is extended at each end
/// by its point reflection (odd extension) over `pad` samples, three time constants of the
/// section, and the section starts in its steady state for the first extended sample (SciPy's
/// `padtype='odd'` with `lfilter_zi`), so no start-up transient enters. `dt`: sampling interval [s].
pub fn lowpass(signal: &[f64], dt: f64, cutoff: f64) -> Vec<f64> {
    let n = signal.len();
    if n < 2 {
        return signal.to_vec();
    }
    let f0 = cutoff / (std::f64::consts::SQRT_2 - 1.0).sqrt();
    let pad = lowpass_padding(dt, cutoff).min(n - 1);
    lowpass_padded(signal, (std::f64::consts::PI * f0 * dt).tan(), pad)
}

/// Samples of odd extension used by [`lowpass`] at each end: three time constants of the
/// section, 3 / (2 pi f_0 dt), at least 3.
pub fn lowpass_padding(dt: f64, cutoff: f64) -> usize {
    let f0 = cutoff / (std::f64::consts::SQRT_2 - 1.0).sqrt();
    ((3.0 / (std::f64::consts::TAU * f0 * dt)).ceil() as usize).max(3)
}

/// [`lowpass`] for the prewarped corner k = tan(pi f_0 dt) and `pad` samples of extension
/// (pad < signal length).
fn lowpass_padded(signal: &[f64], k: f64, pad: usize) -> Vec<f64> {
    let n = signal.len();
    // y_j = b (x_j + x_{j-1}) - a y_{j-1}, transposed direct form II with state z.
    let (b, a) = (k / (1.0 + k), (k - 1.0) / (k + 1.0));
    let (first, last) = (signal[0], signal[n - 1]);
    let mut x: Vec<f64> = Vec::with_capacity(n + 2 * pad);
    x.extend((1..=pad).rev().map(|i| 2.0 * first - signal[i]));
    x.extend_from_slice(signal);
    x.extend((1..=pad).map(|i| 2.0 * last - signal[n - 1 - i]));
    let run = |x: &mut [f64]| {
        // Steady state of the section for a constant input x_0: z = (b - a) x_0.
        let mut z = (b - a) * x[0];
        for v in x.iter_mut() {
            let y = b * *v + z;
            z = b * *v - a * y;
            *v = y;
        }
    };
    run(&mut x);
    x.reverse();
    run(&mut x);
    x.reverse();
    x[pad..pad + n].to_vec()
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

    /// A 50 Hz plus an 800 Hz sine, low-passed at 300 Hz: the 50 Hz line keeps its amplitude
    /// within the pair's gain 1 / (1 + (50 / f_0)^2) and its phase (zero-phase filter), and the
    /// 800 Hz line is reduced to 1 / (1 + (800 / f_0)^2) = 0.124 of its amplitude; the closed
    /// forms within 1e-3 away from the ends.
    #[test]
    fn lowpass_gain_and_phase_match_the_closed_form() {
        let (dt, n) = (1e-4, 20000);
        let tau = std::f64::consts::TAU;
        let f0 = 300.0 / (std::f64::consts::SQRT_2 - 1.0).sqrt();
        let gain = |f: f64| {
            // The bilinear transform warps frequency: |H| of the section at f is that of the
            // analogue prototype at tan(pi f dt) / tan(pi f_0 dt) times f_0.
            let r = (std::f64::consts::PI * f * dt).tan() / (std::f64::consts::PI * f0 * dt).tan();
            1.0 / (1.0 + r * r)
        };
        let both: Vec<f64> =
            (0..n).map(|i| (tau * 50.0 * i as f64 * dt).sin() + 0.5 * (tau * 800.0 * i as f64 * dt).cos()).collect();
        let expected: Vec<f64> = (0..n)
            .map(|i| {
                gain(50.0) * (tau * 50.0 * i as f64 * dt).sin()
                    + 0.5 * gain(800.0) * (tau * 800.0 * i as f64 * dt).cos()
            })
            .collect();
        let filtered = lowpass(&both, dt, 300.0);
        let worst = (2000..n - 2000).map(|i| (filtered[i] - expected[i]).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-3, "{worst}");
        assert!((gain(300.0) - 0.5_f64.sqrt()).abs() < 0.01, "-3 dB at the cut-off: {}", gain(300.0));
    }

    /// A step (and a step down at the end, so the record is not one-sided) is not overshot by
    /// more than 1 % (measured: none, the pair's impulse response is positive); a symmetric
    /// triangular impact pulse keeps its peak at the same sample.
    #[test]
    fn lowpass_neither_overshoots_a_step_nor_shifts_a_peak() {
        let dt = 1e-4;
        let step: Vec<f64> = (0..4000).map(|i| if (1000..3000).contains(&i) { 1.0 } else { 0.0 }).collect();
        let y = lowpass(&step, dt, 200.0);
        let (max, min) = (y.iter().cloned().fold(f64::MIN, f64::max), y.iter().cloned().fold(f64::MAX, f64::min));
        assert!(max <= 1.01 && min >= -0.01, "overshoot: max {max}, min {min}");
        assert!((y[2000] - 1.0).abs() < 1e-6, "settles: {}", y[2000]);
        let pulse: Vec<f64> =
            (0..3000).map(|i| (1.0 - (i as f64 - 1700.0).abs() / 40.0).max(0.0) * 1e5 + 8e4).collect();
        let y = lowpass(&pulse, dt, 500.0);
        let argmax = |v: &[f64]| (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
        assert_eq!(argmax(&y), argmax(&pulse));
        // The ends stay at the signal's level (odd extension, steady-state start).
        assert!((y[0] - 8e4).abs() < 1.0 && (y[2999] - 8e4).abs() < 1.0, "{} {}", y[0], y[2999]);
    }

    /// Against SciPy: `scipy.signal.filtfilt(b, a, x, padtype='odd', padlen=pad)` with
    /// `b, a = butter(1, f_0 / (fs / 2))` on a fixed random-walk signal, from
    /// tests/data/filtfilt_scipy.csv (written by scripts/filtfilt_reference.py, which CI reruns
    /// to check the file); agreement within 1e-9 of the signal's range.
    #[test]
    fn lowpass_matches_scipy_filtfilt() {
        let text = include_str!("../../tests/data/filtfilt_scipy.csv");
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<f64> = lines.next().unwrap().split(',').map(|v| v.trim().parse().unwrap()).collect();
        let (dt, cutoff) = (header[0], header[1]);
        let (x, expected): (Vec<f64>, Vec<f64>) = lines
            .map(|l| {
                let mut v = l.split(',').map(|v| v.trim().parse::<f64>().unwrap());
                (v.next().unwrap(), v.next().unwrap())
            })
            .unzip();
        assert_eq!(header[2] as usize, lowpass_padding(dt, cutoff), "the script's padding");
        let y = lowpass(&x, dt, cutoff);
        let range = x.iter().cloned().fold(f64::MIN, f64::max) - x.iter().cloned().fold(f64::MAX, f64::min);
        let worst = y.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-9 * range, "{worst}");
    }
}
