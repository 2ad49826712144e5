//! Band LDLᵀ of the complex symmetric dynamic stiffness A(ω) = K − ω²M + iωC (thesis eq. 3.3)
//! at [`LANES`] frequencies side by side, without pivoting (Golub & Van Loan, Matrix
//! Computations, 4th ed., section 4.3.6, band LDLᵀ; complex symmetric, not Hermitian, so Lᵀ
//! and not Lᴴ).
//!
//! Without pivoting every frequency runs the same sequence of operations, so the lanes of one
//! SIMD register carry one frequency each, and symmetry halves the work of the banded LU with
//! pivoting of [`super::banded`]: n b(b+1)/2 complex multiply-adds per frequency against
//! n b 2b. Each lane is computed with the same scalar operations whatever the register width,
//! so the results do not depend on the machine's vector instructions.
//!
//! No pivoting is stable only while the factors stay bounded. The computed factors satisfy
//! L D Lᵀ = A + ΔA with |ΔA| ≤ γ(b+1) |L||D||Lᵀ| (Higham, Accuracy and Stability of Numerical
//! Algorithms, 2nd ed., Theorems 9.3–9.4; in a band each entry of |L||D||Lᵀ| sums at most b+1
//! terms |L_ik||d_k||L_jk| ≤ c_k = |d_k| max(1, max_i |L_ik|)²), so a lane is accepted only
//! when the growth (b+1) max_k c_k / max|A| is at most [`MAX_GROWTH`], which bounds the
//! normwise backward error by about 1e-11 in the worst case. A lane that
//! breaks down (a zero or non-finite pivot) or grows beyond it is reported, and the caller
//! solves that frequency with the pivoted LU.

use faer::sparse::SparseColMatRef;

/// Frequencies factored together: eight f64 lanes, one AVX-512 register or two AVX2 ones.
pub const LANES: usize = 8;
type Lanes = [f64; LANES];

/// Largest accepted growth (b+1) max_k |d_k| max(1, max_i |L_ik|)² / max|A| (|z| measured as
/// |re| + |im|). On the default 2D track (thesis Table 3.1) it is about 30 at the median
/// frequency of 0–1500 Hz and above 10^3 at about one frequency in a thousand.
pub const MAX_GROWTH: f64 = 1e3;

/// Largest difference between A(i, j) and A(j, i), relative to the largest |A|, taken as
/// round-off of a symmetric matrix.
pub const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// K, M and C of a symmetric band pattern in lower band storage: entry (k + d, k), d ≤ b, at
/// k (b + 1) + d (zero outside the matrix).
#[derive(Debug, Clone)]
pub struct SymmetricBand {
    n: usize,
    b: usize,
    stiffness: Vec<f64>,
    mass: Vec<f64>,
    damping: Vec<f64>,
}

/// `pub fn $name(&self, args) -> R` calling `self.$kernel(args)` compiled for the widest vector
/// instructions the CPU has (AVX-512, AVX2, or the baseline), chosen at run time. The kernel is
/// `#[inline(always)]`, so each variant is its own copy of it.
macro_rules! widest_simd {
    ($(#[$doc:meta])* pub fn $name:ident(&self, $($arg:ident: $ty:ty),*) -> $ret:ty = $kernel:ident) => {
        $(#[$doc])*
        pub fn $name(&self, $($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn avx512(band: &SymmetricBand, $($arg: $ty),*) -> $ret {
                    band.$kernel($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                fn avx2(band: &SymmetricBand, $($arg: $ty),*) -> $ret {
                    band.$kernel($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU supports the enabled feature (checked just above).
                    return unsafe { avx512(self, $($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: as above.
                    return unsafe { avx2(self, $($arg),*) };
                }
            }
            self.$kernel($($arg),*)
        }
    };
}

/// One complex number per lane, real and imaginary parts apart (one register each).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
pub struct Z {
    pub re: Lanes,
    pub im: Lanes,
}

impl Z {
    #[inline(always)]
    fn splat(re: f64, im: f64) -> Z {
        Z { re: [re; LANES], im: [im; LANES] }
    }

    #[inline(always)]
    fn mul(&self, o: &Z) -> Z {
        let mut z = Z::default();
        for l in 0..LANES {
            z.re[l] = self.re[l] * o.re[l] - self.im[l] * o.im[l];
        }
        for l in 0..LANES {
            z.im[l] = self.re[l] * o.im[l] + self.im[l] * o.re[l];
        }
        z
    }

    /// self -= a b
    #[inline(always)]
    fn sub_mul(&mut self, a: &Z, b: &Z) {
        for l in 0..LANES {
            self.re[l] -= a.re[l] * b.re[l] - a.im[l] * b.im[l];
        }
        for l in 0..LANES {
            self.im[l] -= a.re[l] * b.im[l] + a.im[l] * b.re[l];
        }
    }

    /// |re| + |im| per lane.
    #[inline(always)]
    fn abs1(&self) -> Lanes {
        std::array::from_fn(|l| self.re[l].abs() + self.im[l].abs())
    }
}

#[inline(always)]
fn max(a: &mut Lanes, b: &Lanes) {
    for l in 0..LANES {
        a[l] = if b[l] > a[l] { b[l] } else { a[l] };
    }
}

/// Per-thread storage of one batch: the factors and the solution of its lanes.
#[derive(Debug, Clone)]
pub struct Batch {
    /// L below the diagonal and D on it, in the band layout of [`SymmetricBand`].
    factor: Vec<Z>,
    inverse_diagonal: Vec<Z>,
    column: Vec<Z>,
    /// The solution of the last [`SymmetricBand::solve`], lane by lane.
    pub x: Vec<Z>,
}

impl SymmetricBand {
    /// The band of K, M and C (one CSC pattern), or None when the pattern is not symmetric
    /// or a value differs from its transpose's by more than [`SYMMETRY_TOLERANCE`] (then
    /// LDLᵀ does not apply).
    pub fn new(
        stiffness: SparseColMatRef<'_, usize, f64>,
        mass: SparseColMatRef<'_, usize, f64>,
        damping: SparseColMatRef<'_, usize, f64>,
        b: usize,
    ) -> Option<Self> {
        let n = stiffness.nrows();
        let w = b + 1;
        let mut lower = [vec![0.0; n * w], vec![0.0; n * w], vec![0.0; n * w]];
        let mut upper = lower.clone();
        let symbolic = stiffness.symbolic();
        for j in 0..n {
            let range = symbolic.col_range(j);
            for (pos, i) in range.clone().zip(symbolic.row_idx_of_col(j)) {
                if i.abs_diff(j) > b {
                    return None;
                }
                // The diagonal belongs to both triangles.
                let local = pos - range.start;
                for (store, at, take) in
                    [(&mut lower, j * w + (i - j.min(i)), i >= j), (&mut upper, i * w + (j - i.min(j)), i <= j)]
                {
                    if take {
                        for (s, a) in store.iter_mut().zip([stiffness, mass, damping]) {
                            s[at] += a.val_of_col(j)[local];
                        }
                    }
                }
            }
        }
        // The assembly's matrices are exactly symmetric (the mean below changes nothing); a
        // matrix from elsewhere may differ between its triangles by round-off, which the
        // factor averages, and is refused beyond that.
        for (lo, up) in lower.iter_mut().zip(&upper) {
            let scale = lo.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            for (a, &b) in lo.iter_mut().zip(up) {
                if (*a - b).abs() > SYMMETRY_TOLERANCE * scale {
                    return None;
                }
                *a = 0.5 * (*a + b);
            }
        }
        let [stiffness, mass, damping] = lower;
        Some(SymmetricBand { n, b, stiffness, mass, damping })
    }

    pub fn batch(&self) -> Batch {
        let zeros = |k: usize| vec![Z::default(); k];
        Batch {
            factor: zeros(self.n * (self.b + 1)),
            inverse_diagonal: zeros(self.n),
            column: zeros(self.b + 1),
            x: zeros(self.n),
        }
    }

    widest_simd! {
        /// Factors A(ω) = L D Lᵀ at the angular frequencies `omega` [rad/s], one per lane; true
        /// for each lane whose factors are accepted (see the module's bound).
        pub fn factor(&self, batch: &mut Batch, omega: &Lanes) -> [bool; LANES] = factor_kernel
    }

    #[inline(always)]
    fn factor_kernel(&self, batch: &mut Batch, omega: &Lanes) -> [bool; LANES] {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        let omega2: Lanes = std::array::from_fn(|l| omega[l] * omega[l]);
        let mut a_max = [0.0; LANES];
        let Batch { factor, inverse_diagonal, column, .. } = batch;
        for (e, a) in factor.iter_mut().enumerate() {
            let (k, m, c) = (self.stiffness[e], self.mass[e], self.damping[e]);
            for l in 0..LANES {
                a.re[l] = k - omega2[l] * m;
            }
            for l in 0..LANES {
                a.im[l] = omega[l] * c;
            }
            max(&mut a_max, &a.abs1());
        }
        let mut column_max = [0.0; LANES];
        let mut finite = [true; LANES];
        for k in 0..n {
            let d = factor[k * w];
            let mut inv = Z::default();
            for l in 0..LANES {
                let den = d.re[l] * d.re[l] + d.im[l] * d.im[l];
                inv.re[l] = d.re[l] / den;
                inv.im[l] = -d.im[l] / den;
            }
            for l in 0..LANES {
                finite[l] &= inv.re[l].is_finite() && inv.im[l].is_finite();
            }
            inverse_diagonal[k] = inv;
            let m = b.min(n - 1 - k);
            // t_i = A(k+i, k) before scaling; L(k+i, k) = t_i / d_k replaces it.
            let mut l_max = [1.0; LANES];
            for i in 1..=m {
                let t = factor[k * w + i];
                column[i] = t;
                let l = t.mul(&inv);
                max(&mut l_max, &l.abs1());
                factor[k * w + i] = l;
            }
            let d1 = d.abs1();
            let c: Lanes = std::array::from_fn(|l| l_max[l] * l_max[l] * d1[l]);
            max(&mut column_max, &c);
            // A(k+i, k+j) -= L(k+i, k) t_j for j <= i <= m.
            let (head, tail) = factor.split_at_mut((k + 1) * w);
            let multipliers = &head[k * w + 1..k * w + 1 + m];
            for j in 1..=m {
                let t = column[j];
                let target = &mut tail[(j - 1) * w..(j - 1) * w + (m - j + 1)];
                for (a, l) in target.iter_mut().zip(&multipliers[j - 1..]) {
                    a.sub_mul(l, &t);
                }
            }
        }
        std::array::from_fn(|l| {
            let growth = (b + 1) as f64 * column_max[l];
            finite[l] && a_max[l] > 0.0 && growth <= MAX_GROWTH * a_max[l]
        })
    }

    widest_simd! {
        /// Solves L D Lᵀ X = F for the right-hand sides F (each the same at every lane), written
        /// into `batch.x`: column j of row k at `x[k * columns + j]`. The columns run together,
        /// so that the recurrences of the substitutions overlap.
        pub fn solve(&self, batch: &mut Batch, rhs: &[(Vec<f64>, Vec<f64>)]) -> () = solve_kernel
    }

    #[inline(always)]
    fn solve_kernel(&self, batch: &mut Batch, rhs: &[(Vec<f64>, Vec<f64>)]) {
        let (n, b, w, r) = (self.n, self.b, self.b + 1, rhs.len());
        let Batch { factor, inverse_diagonal, x, .. } = batch;
        x.clear();
        for k in 0..n {
            x.extend(rhs.iter().map(|(re, im)| Z::splat(re[k], im[k])));
        }
        // L y = f
        for k in 0..n {
            let m = b.min(n - 1 - k);
            let (done, rest) = x.split_at_mut((k + 1) * r);
            let y = &done[k * r..];
            for (i, l) in factor[k * w + 1..k * w + 1 + m].iter().enumerate() {
                for (xi, yj) in rest[i * r..(i + 1) * r].iter_mut().zip(y) {
                    xi.sub_mul(l, yj);
                }
            }
        }
        // z = D⁻¹ y
        for (row, inv) in x.chunks_exact_mut(r).zip(inverse_diagonal.iter()) {
            for xk in row {
                *xk = xk.mul(inv);
            }
        }
        // Lᵀ x = z
        for k in (0..n).rev() {
            let m = b.min(n - 1 - k);
            let (head, rest) = x.split_at_mut((k + 1) * r);
            let s = &mut head[k * r..];
            for (i, l) in factor[k * w + 1..k * w + 1 + m].iter().enumerate() {
                for (sj, xi) in s.iter_mut().zip(&rest[i * r..(i + 1) * r]) {
                    sj.sub_mul(l, xi);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::banded::BandLu;
    use faer::c64;
    use faer::sparse::{SparseColMat, Triplet};

    /// A symmetric band pattern: a chain of masses and springs to ground with a dashpot on
    /// every third one, half-bandwidth 2.
    fn chain(n: usize) -> [SparseColMat<usize, f64>; 3] {
        let mut k = Vec::new();
        let mut m = Vec::new();
        let mut c = Vec::new();
        for i in 0..n {
            k.push(Triplet::new(i, i, 4.0e6 + 1.0e4 * i as f64));
            m.push(Triplet::new(i, i, 10.0 + (i % 3) as f64));
            c.push(Triplet::new(i, i, if i % 3 == 0 { 300.0 } else { 0.0 }));
            for d in 1..=2 {
                if i + d < n {
                    let v = -1.0e6 / d as f64;
                    for (r, s) in [(i + d, i), (i, i + d)] {
                        k.push(Triplet::new(r, s, v));
                        m.push(Triplet::new(r, s, 0.5 / d as f64));
                        c.push(Triplet::new(r, s, 0.0));
                    }
                }
            }
        }
        let mk = |t: &[Triplet<usize, usize, f64>]| SparseColMat::try_new_from_triplets(n, n, t).unwrap();
        [mk(&k), mk(&m), mk(&c)]
    }

    /// The LDLᵀ solution at eight frequencies through the resonances of the chain matches the
    /// pivoted banded LU of the same matrices to 1e-10 of the solution's size.
    #[test]
    fn matches_the_pivoted_band_lu() {
        let n = 40;
        let [k, m, c] = chain(n);
        let band = SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 2).unwrap();
        let mut batch = band.batch();
        let omega: Lanes = std::array::from_fn(|l| 20.0 + 90.0 * l as f64);
        let ok = band.factor(&mut batch, &omega);
        let f_re: Vec<f64> = (0..n).map(|i| if i == 7 { 1.0 } else { 0.0 }).collect();
        let f_im: Vec<f64> = (0..n).map(|i| if i == 20 { 0.5 } else { 0.0 }).collect();
        band.solve(&mut batch, &[(f_re.clone(), f_im.clone())]);
        let mut lu = BandLu::new(n, 2, 2);
        for l in 0..LANES {
            assert!(ok[l], "lane {l} rejected");
            let w = omega[l];
            let values: Vec<c64> =
                (0..k.val().len()).map(|e| c64::new(k.val()[e] - w * w * m.val()[e], w * c.val()[e])).collect();
            lu.factor(SparseColMatRef::new(k.symbolic(), &values)).unwrap();
            let mut x: Vec<c64> = (0..n).map(|i| c64::new(f_re[i], f_im[i])).collect();
            lu.solve_in_place(&mut x);
            let scale = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for i in 0..n {
                let d = (c64::new(batch.x[i].re[l], batch.x[i].im[l]) - x[i]).norm();
                assert!(d < 1e-10 * scale, "lane {l}, row {i}: {d:e} of {scale:e}");
            }
        }
    }

    /// An undamped first DOF driven at the frequency that zeroes its pivot, k00 - ω² m00 = 0
    /// (to round-off), is rejected in that lane only; the other lanes are accepted.
    #[test]
    fn a_vanishing_pivot_is_rejected_in_its_lane() {
        let [k, m, mut c] = chain(6);
        for v in c.val_mut() {
            *v = 0.0;
        }
        let band = SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 2).unwrap();
        let mut batch = band.batch();
        let mut omega = [100.0; LANES];
        omega[3] = (k.val()[0] / m.val()[0]).sqrt();
        let ok = band.factor(&mut batch, &omega);
        for (l, &accepted) in ok.iter().enumerate() {
            assert_eq!(accepted, l != 3, "lane {l}");
        }
    }

    /// A pattern whose values are not symmetric is refused.
    #[test]
    fn unsymmetric_values_are_refused() {
        let [k, m, c] = chain(5);
        let mut k2 = k.clone();
        k2.val_mut()[1] += 1.0;
        assert!(SymmetricBand::new(k2.as_ref(), m.as_ref(), c.as_ref(), 2).is_none());
        assert!(SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 1).is_none());
    }
}
