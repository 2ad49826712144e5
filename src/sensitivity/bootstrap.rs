//! Bootstrap confidence half-widths of the Sobol' indices (as SALib computes them, Herman &
//! Usher, JOSS 2 (2017) 97): 1.96 standard deviations of the indices over 100 resamples (with
//! replacement) of the N samples, each resample shared by every factor and both indices, with
//! Var([A; B]) computed once per resample.

use super::Z95;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Bootstrap resamples for the Sobol' confidence half-widths (SALib's default).
pub const RESAMPLES: usize = 100;

/// The half-widths (S1, ST) of each factor for output `j`: `fa`, `fb` and `fab` hold the
/// centred values of A, B and AB_i over the factors' rows, factor f's in `bounds[f]` (N rows
/// each, in sample order, so that one resample picks the same samples for every factor).
/// NaN when N < 2 or the factors' rows differ in number.
pub fn sobol_half_widths(
    fa: &[f64],
    fb: &[f64],
    fab: &[f64],
    bounds: &[(usize, usize)],
    j: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    let k = bounds.len();
    let Some(&(lo0, hi0)) = bounds.first() else { return Vec::new() };
    let (a, b) = (&fa[lo0..hi0], &fb[lo0..hi0]);
    let n = a.len();
    if n < 2 || bounds.iter().any(|(lo, hi)| hi - lo != n) {
        return vec![(f64::NAN, f64::NAN); k];
    }
    let lo = j * k;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (lo as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    // The AB values sample by sample (row j holds every factor's), so that one pass over
    // the samples serves all factors.
    let by_sample: Vec<f64> = (0..n).flat_map(|j| bounds.iter().map(move |&(flo, _)| fab[flo + j])).collect();
    // A resample of n draws with replacement as the count of each sample in it: the sums
    // over the resample are then one pass over the samples drawn, weighted by the counts.
    let mut counts = vec![0u32; n];
    let mut s1 = vec![Vec::with_capacity(RESAMPLES); k];
    let mut st = vec![Vec::with_capacity(RESAMPLES); k];
    let (mut x, mut y) = (vec![0.0; k], vec![0.0; k]);
    for _ in 0..RESAMPLES {
        counts.iter_mut().for_each(|c| *c = 0);
        for _ in 0..n {
            counts[rng.random_range(0..n)] += 1;
        }
        let (mut sum, mut squares) = (0.0, 0.0);
        x.iter_mut().chain(y.iter_mut()).for_each(|v| *v = 0.0);
        for j in (0..n).filter(|&j| counts[j] > 0) {
            let c = f64::from(counts[j]);
            let (aj, bj) = (a[j], b[j]);
            sum += c * (aj + bj);
            squares += c * (aj * aj + bj * bj);
            for ((xf, yf), &abf) in x.iter_mut().zip(y.iter_mut()).zip(&by_sample[j * k..(j + 1) * k]) {
                let d = abf - aj;
                *xf += c * bj * d;
                *yf += c * d * d;
            }
        }
        let mean = sum / (2 * n) as f64;
        let v = squares / (2 * n) as f64 - mean * mean;
        for f in 0..k {
            s1[f].push(x[f] / n as f64 / v);
            st[f].push(y[f] / n as f64 / (2.0 * v));
        }
    }
    let half = |s: &[f64]| {
        let m = s.iter().sum::<f64>() / s.len() as f64;
        Z95 * (s.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (s.len() - 1) as f64).sqrt()
    };
    (0..k).map(|f| (half(&s1[f]), half(&st[f]))).collect()
}
