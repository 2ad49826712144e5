//! Band LDLᵀ of the complex symmetric dynamic stiffness A(ω) = K − ω²M + iωC (thesis eq. 3.3)
//! at [`LANES`] frequencies side by side, without pivoting (Golub & Van Loan, Matrix
//! Computations, 4th ed., section 4.3.6, band LDLᵀ; complex symmetric, not Hermitian, so Lᵀ
//! and not Lᴴ), solved only on a window of rows.
//!
//! Without pivoting every frequency runs the same sequence of operations, so the lanes of one
//! SIMD register carry one frequency each, and symmetry halves the work of the banded LU with
//! pivoting of [`super::banded`]: n b(b+1)/2 complex multiply-adds per frequency against
//! n b 2b. Each lane is computed with the same scalar operations (fused multiply-adds,
//! correctly rounded in hardware or in software) whatever the register width, so the results
//! do not depend on the machine's vector instructions.
//!
//! A receptance reads the response at a few equations to loads at a few equations, all in one
//! short window of rows W. The factorization is twisted towards it (Parlett & Dhillon, Linear
//! Algebra Appl. 267 (1997) 247, for tridiagonals; here in a band): the rows above W are
//! eliminated from the top and those below from the bottom, which leaves the Schur complement
//! S = A_WW − A_WT A_TT⁻¹ A_TW − A_WB A_BB⁻¹ A_BW on W; then S = L D Lᵀ and S x_W = f_W. The
//! loads vanish outside W, so the sweeps need no substitution and keep only their b + 1 active
//! columns (in cache), not the factor: the work is still n b(b+1)/2 multiply-adds, but the
//! substitutions over all n rows and the factor's storage are gone.
//!
//! No pivoting is stable only while the factors stay bounded. The twisted factorization is the
//! LDLᵀ of a symmetric permutation of A with the same band fill, and its computed factors
//! satisfy L D Lᵀ = P A Pᵀ + ΔA with |ΔA| ≤ γ(b+1) |L||D||Lᵀ| (Higham, Accuracy and Stability
//! of Numerical Algorithms, 2nd ed., Theorems 9.3–9.4; each column of L has at most b entries,
//! so each entry of |L||D||Lᵀ| sums at most b+1 terms |L_ik||d_k||L_jk| ≤ c_k =
//! |d_k| max(1, max_i |L_ik|)²), so a lane is accepted only when the growth
//! (b+1) max_k c_k / max|A| is at most [`MAX_GROWTH`], which bounds the normwise backward
//! error by about 1e-11 in the worst case. A lane that breaks down (a zero or non-finite
//! pivot) or grows beyond it is reported, and the caller solves that frequency with the
//! pivoted LU.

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
                #[target_feature(enable = "avx2,fma")]
                fn avx2(band: &SymmetricBand, $($arg: $ty),*) -> $ret {
                    band.$kernel($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU supports the enabled feature (checked just above).
                    return unsafe { avx512(self, $($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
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

    /// self o, each part by fused multiply-adds.
    #[inline(always)]
    fn mul(&self, o: &Z) -> Z {
        let mut z = Z::default();
        for l in 0..LANES {
            z.re[l] = self.re[l].mul_add(o.re[l], -(self.im[l] * o.im[l]));
        }
        for l in 0..LANES {
            z.im[l] = self.re[l].mul_add(o.im[l], self.im[l] * o.re[l]);
        }
        z
    }

    /// self -= a b, as two fused multiply-adds per part: re - a.re b.re + a.im b.im and
    /// im - a.re b.im - a.im b.re.
    #[inline(always)]
    fn sub_mul(&mut self, a: &Z, b: &Z) {
        for l in 0..LANES {
            self.re[l] = a.im[l].mul_add(b.im[l], (-a.re[l]).mul_add(b.re[l], self.re[l]));
        }
        for l in 0..LANES {
            self.im[l] = (-a.im[l]).mul_add(b.re[l], (-a.re[l]).mul_add(b.im[l], self.im[l]));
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

/// Growth and breakdown of the pivots eliminated so far, lane by lane (the module's bound).
#[derive(Debug, Clone, Copy)]
struct Pivots {
    /// max |A| over the entries formed.
    a_max: Lanes,
    /// max_k |d_k| max(1, max_i |L_ik|)².
    column_max: Lanes,
    finite: [bool; LANES],
}

impl Pivots {
    fn new() -> Self {
        Pivots { a_max: [0.0; LANES], column_max: [0.0; LANES], finite: [true; LANES] }
    }

    /// 1 / d, noting whether it is finite.
    #[inline(always)]
    fn inverse(&mut self, d: &Z) -> Z {
        let mut inv = Z::default();
        for l in 0..LANES {
            let r = 1.0 / (d.re[l] * d.re[l] + d.im[l] * d.im[l]);
            inv.re[l] = d.re[l] * r;
            inv.im[l] = -d.im[l] * r;
        }
        for l in 0..LANES {
            self.finite[l] &= inv.re[l].is_finite() && inv.im[l].is_finite();
        }
        inv
    }

    /// Column k's pivot d_k is rescaled, L(k+i, k) = t_i / d_k for i = 1..=m, from `t[1..=m]`
    /// into `l[1..=m]`, noting the column's growth.
    #[inline(always)]
    fn multipliers(&mut self, d: &Z, inv: &Z, t: &[Z], l: &mut [Z], m: usize) {
        let mut l_max = [1.0; LANES];
        for i in 1..=m {
            l[i] = t[i].mul(inv);
            max(&mut l_max, &l[i].abs1());
        }
        let d1 = d.abs1();
        let c: Lanes = std::array::from_fn(|l| l_max[l] * l_max[l] * d1[l]);
        max(&mut self.column_max, &c);
    }

    fn accepted(&self, b: usize) -> [bool; LANES] {
        std::array::from_fn(|l| {
            let growth = (b + 1) as f64 * self.column_max[l];
            self.finite[l] && self.a_max[l] > 0.0 && growth <= MAX_GROWTH * self.a_max[l]
        })
    }
}

/// Per-thread storage of one batch: the eliminations' working columns, the window's factors
/// and the solution of its lanes.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The b + 1 active columns of the elimination from the top, column k in slot k mod (b + 1).
    top: Vec<Z>,
    /// The same for the elimination from the bottom (rows of A, as columns of the reversed matrix).
    bottom: Vec<Z>,
    /// The window's Schur complement, then its L (below the diagonal) and D, in band layout.
    window: Vec<Z>,
    inverse_diagonal: Vec<Z>,
    t: Vec<Z>,
    l: Vec<Z>,
    /// The solution of the last [`SymmetricBand::solve_window`] on the window's rows, lane by
    /// lane: column j of window row k at `x[k * columns + j]`.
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
        let w = self.b + 1;
        let zeros = |k: usize| vec![Z::default(); k];
        Batch {
            top: zeros(w * w),
            bottom: zeros(w * w),
            window: Vec::new(),
            inverse_diagonal: Vec::new(),
            t: zeros(w),
            l: zeros(w),
            x: Vec::new(),
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    /// Half-bandwidth b.
    pub fn half_bandwidth(&self) -> usize {
        self.b
    }

    /// A(ω) at storage index e (entry (k + d, k) at e = k (b + 1) + d), one frequency per lane.
    #[inline(always)]
    fn entry(&self, e: usize, omega: &Lanes, omega2: &Lanes) -> Z {
        let (k, m, c) = (self.stiffness[e], self.mass[e], self.damping[e]);
        let mut a = Z::default();
        for l in 0..LANES {
            a.re[l] = k - omega2[l] * m;
        }
        for l in 0..LANES {
            a.im[l] = omega[l] * c;
        }
        a
    }

    /// Column `q` of the band in elimination order into `out` (b + 1 entries, the diagonal
    /// first): from the top, column q of A, entries A(q + d, q); from the bottom, row
    /// i = n - 1 - q of A, entries A(i, i - d) (column q of the reversed matrix).
    #[inline(always)]
    fn load(&self, q: usize, from_bottom: bool, omega: &Lanes, omega2: &Lanes, out: &mut [Z], piv: &mut Pivots) {
        let w = self.b + 1;
        if from_bottom {
            let i = self.n - 1 - q;
            for (d, o) in out[..w].iter_mut().enumerate() {
                *o = if d <= i { self.entry((i - d) * w + d, omega, omega2) } else { Z::default() };
                max(&mut piv.a_max, &o.abs1());
            }
        } else {
            for (d, o) in out[..w].iter_mut().enumerate() {
                *o = self.entry(q * w + d, omega, omega2);
                max(&mut piv.a_max, &o.abs1());
            }
        }
    }

    /// Eliminates the first `count` columns of A (from the top) or of the reversed matrix
    /// (from the bottom) with b + 1 columns in `ring`; afterwards slot (count + t) mod (b + 1)
    /// holds column count + t with the Schur complement's values. L is not kept: the
    /// right-hand sides vanish on these rows, so their forward substitution is zero.
    #[inline(always)]
    fn sweep_kernel(
        &self,
        ring: &mut [Z],
        l: &mut [Z],
        count: usize,
        from_bottom: bool,
        (omega, omega2): (&Lanes, &Lanes),
        piv: &mut Pivots,
    ) {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        for q in 0..w.min(n) {
            self.load(q, from_bottom, omega, omega2, &mut ring[q * w..(q + 1) * w], piv);
        }
        // Column k sits in slot s = k mod (b + 1), kept without a division.
        let mut s = 0;
        for k in 0..count {
            let m = b.min(n - 1 - k);
            // Column k (t_i = A(k+i, k)) is read in place; the other slots are updated.
            let (before, rest) = ring.split_at_mut(s * w);
            let (t, after) = rest.split_at_mut(w);
            let d = t[0];
            let inv = piv.inverse(&d);
            piv.multipliers(&d, &inv, t, l, m);
            // A(k+i, k+j) -= L(k+i, k) t_j for j <= i <= m.
            for j in 1..=m {
                let target = if s + j < w { &mut after[(j - 1) * w..] } else { &mut before[(s + j - w) * w..] };
                let tj = t[j];
                for (a, li) in target[..m - j + 1].iter_mut().zip(&l[j..=m]) {
                    a.sub_mul(li, &tj);
                }
            }
            if k + w < n {
                self.load(k + w, from_bottom, omega, omega2, &mut ring[s * w..(s + 1) * w], piv);
            }
            s = if s + 1 < w { s + 1 } else { 0 };
        }
    }

    /// [`Self::sweep_kernel`] for a half-bandwidth known at compile time (W = b + 1), so that
    /// the loops over the band unroll; the same operations in the same order, so the same
    /// bits. Every column it eliminates has b entries below the diagonal: the window leaves at
    /// least b + 1 rows after the last one.
    #[inline(always)]
    fn sweep_fixed<const W: usize>(
        &self,
        out: &mut [Z],
        count: usize,
        from_bottom: bool,
        (omega, omega2): (&Lanes, &Lanes),
        piv: &mut Pivots,
    ) {
        let n = self.n;
        let mut ring = [[Z::default(); W]; W];
        for (q, column) in ring.iter_mut().enumerate().take(n) {
            self.load(q, from_bottom, omega, omega2, column, piv);
        }
        let mut l = [Z::default(); W];
        // W columns per pass, so that each slot index is a constant of the unrolled steps.
        let mut k = 0;
        while k + W <= count {
            for s in 0..W {
                self.fixed_step::<W>(&mut ring, &mut l, (k + s, s), from_bottom, (omega, omega2), piv);
            }
            k += W;
        }
        for k in k..count {
            self.fixed_step::<W>(&mut ring, &mut l, (k, k % W), from_bottom, (omega, omega2), piv);
        }
        for (q, column) in ring.iter().enumerate() {
            out[q * W..(q + 1) * W].copy_from_slice(column);
        }
    }

    /// One column k (in slot s) of [`Self::sweep_fixed`].
    #[inline(always)]
    fn fixed_step<const W: usize>(
        &self,
        ring: &mut [[Z; W]; W],
        l: &mut [Z; W],
        (k, s): (usize, usize),
        from_bottom: bool,
        (omega, omega2): (&Lanes, &Lanes),
        piv: &mut Pivots,
    ) {
        let t = ring[s];
        let inv = piv.inverse(&t[0]);
        piv.multipliers(&t[0], &inv, &t, l, W - 1);
        for j in 1..W {
            let target = &mut ring[if s + j < W { s + j } else { s + j - W }];
            for i in j..W {
                target[i - j].sub_mul(&l[i], &t[j]);
            }
        }
        if k + W < self.n {
            self.load(k + W, from_bottom, omega, omega2, &mut ring[s], piv);
        }
    }

    widest_simd! {
        /// Solves A(ω) x = f at the angular frequencies `omega` [rad/s], one per lane, for the
        /// right-hand sides `rhs` given on the rows of the window `first..=last` (zero
        /// elsewhere), and writes x on those rows into `batch.x`; true for each lane whose
        /// factors are accepted (see the module's bound). The window must span at least b + 1
        /// rows (or the whole matrix).
        ///
        /// A twisted factorization (eliminating from both ends towards the window): the rows
        /// above the window are eliminated from the top, those below from the bottom, each
        /// leaving its Schur complement update on the window's first or last b rows, S =
        /// A_WW - A_WT A_TT⁻¹ A_TW - A_WB A_BB⁻¹ A_BW; then S = L D Lᵀ and S x_W = f_W. This is
        /// the LDLᵀ of a symmetric permutation of A with the same band fill, so the module's
        /// bound holds; it needs b + 1 columns of the sweeps in memory, not the whole factor,
        /// and no substitution outside the window.
        pub fn solve_window(&self, batch: &mut Batch, omega: &Lanes, window: (usize, usize), rhs: &[(Vec<f64>, Vec<f64>)]) -> [bool; LANES] = window_kernel
    }

    #[inline(always)]
    fn window_kernel(
        &self,
        batch: &mut Batch,
        omega: &Lanes,
        (first, last): (usize, usize),
        rhs: &[(Vec<f64>, Vec<f64>)],
    ) -> [bool; LANES] {
        let (n, b, w) = (self.n, self.b, self.b + 1);
        let size = last + 1 - first;
        assert!(last < n && (size >= w || size == n), "a window of {size} rows in a band of half-width {b}");
        let omega2: Lanes = std::array::from_fn(|l| omega[l] * omega[l]);
        let mut piv = Pivots::new();
        let Batch { top, bottom, window, inverse_diagonal, t, l, x } = batch;
        let below = n - 1 - last;
        macro_rules! sweeps {
            ($($w:literal)*) => {
                match w {
                    $($w => {
                        self.sweep_fixed::<$w>(top, first, false, (omega, &omega2), &mut piv);
                        self.sweep_fixed::<$w>(bottom, below, true, (omega, &omega2), &mut piv);
                    })*
                    _ => {
                        self.sweep_kernel(top, l, first, false, (omega, &omega2), &mut piv);
                        self.sweep_kernel(bottom, l, below, true, (omega, &omega2), &mut piv);
                    }
                }
            };
        }
        sweeps!(2 3 4 5 6 7 8 9 10 11 12 13);
        // S = A_WW + (top's update) + (bottom's update).
        window.clear();
        window.resize(size * w, Z::default());
        for j in 0..size {
            for d in 0..w.min(size - j) {
                window[j * w + d] = self.entry((first + j) * w + d, omega, &omega2);
            }
        }
        if first > 0 {
            for c in 0..w.min(size) {
                let s = (first + c) % w;
                for d in 0..w.min(size - c) {
                    window[c * w + d] = top[s * w + d];
                }
            }
        }
        if below > 0 {
            for c in 0..w.min(size) {
                // Row i = last - c of A: its entry (i, i - d) is the reversed column's d.
                let (s, i) = ((below + c) % w, last - c);
                for d in 0..w.min(i + 1 - first) {
                    let original = self.entry((i - d) * w + d, omega, &omega2);
                    let z = &mut window[(i - d - first) * w + d];
                    for lane in 0..LANES {
                        z.re[lane] += bottom[s * w + d].re[lane] - original.re[lane];
                        z.im[lane] += bottom[s * w + d].im[lane] - original.im[lane];
                    }
                }
            }
        }
        // S = L D Lᵀ in place.
        inverse_diagonal.clear();
        inverse_diagonal.resize(size, Z::default());
        for k in 0..size {
            let d = window[k * w];
            let inv = piv.inverse(&d);
            inverse_diagonal[k] = inv;
            let m = b.min(size - 1 - k);
            t[1..=m].copy_from_slice(&window[k * w + 1..k * w + 1 + m]);
            piv.multipliers(&d, &inv, t, l, m);
            window[k * w + 1..k * w + 1 + m].copy_from_slice(&l[1..=m]);
            let tail = &mut window[(k + 1) * w..];
            for j in 1..=m {
                let tj = t[j];
                for (a, li) in tail[(j - 1) * w..(j - 1) * w + (m - j + 1)].iter_mut().zip(&l[j..=m]) {
                    a.sub_mul(li, &tj);
                }
            }
        }
        // L y = f, z = D⁻¹ y, Lᵀ x = z on the window, the columns together so that the
        // recurrences of the substitutions overlap.
        let r = rhs.len();
        x.clear();
        for k in first..=last {
            x.extend(rhs.iter().map(|(re, im)| Z::splat(re[k - first], im[k - first])));
        }
        for k in 0..size {
            let m = b.min(size - 1 - k);
            let (done, rest) = x.split_at_mut((k + 1) * r);
            let y = &done[k * r..];
            for (i, l) in window[k * w + 1..k * w + 1 + m].iter().enumerate() {
                for (xi, yj) in rest[i * r..(i + 1) * r].iter_mut().zip(y) {
                    xi.sub_mul(l, yj);
                }
            }
        }
        for (row, inv) in x.chunks_exact_mut(r).zip(inverse_diagonal.iter()) {
            for xk in row {
                *xk = xk.mul(inv);
            }
        }
        for k in (0..size).rev() {
            let m = b.min(size - 1 - k);
            let (head, rest) = x.split_at_mut((k + 1) * r);
            let s = &mut head[k * r..];
            for (i, l) in window[k * w + 1..k * w + 1 + m].iter().enumerate() {
                for (sj, xi) in s.iter_mut().zip(&rest[i * r..(i + 1) * r]) {
                    sj.sub_mul(l, xi);
                }
            }
        }
        piv.accepted(b)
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

    /// The twisted LDLᵀ solution on a window, at eight frequencies through the resonances of
    /// the chain, matches the pivoted banded LU of the whole matrix to 1e-10 of the solution's
    /// size: for the whole matrix, windows at either end, in the middle, and of the narrowest
    /// width b + 1.
    #[test]
    fn matches_the_pivoted_band_lu() {
        let n = 40;
        let [k, m, c] = chain(n);
        let band = SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 2).unwrap();
        let mut batch = band.batch();
        let omega: Lanes = std::array::from_fn(|l| 20.0 + 90.0 * l as f64);
        let mut lu = BandLu::new(n, 2, 2);
        for (first, last) in [(0, n - 1), (0, 7), (n - 9, n - 1), (14, 25), (17, 19)] {
            let size = last + 1 - first;
            let f_re: Vec<f64> = (0..size).map(|i| if i == 1 { 1.0 } else { 0.0 }).collect();
            let f_im: Vec<f64> = (0..size).map(|i| if i == size - 1 { 0.5 } else { 0.0 }).collect();
            let ok = band.solve_window(&mut batch, &omega, (first, last), &[(f_re.clone(), f_im.clone())]);
            for l in 0..LANES {
                assert!(ok[l], "window {first}..={last}: lane {l} rejected");
                let w = omega[l];
                let values: Vec<c64> =
                    (0..k.val().len()).map(|e| c64::new(k.val()[e] - w * w * m.val()[e], w * c.val()[e])).collect();
                lu.factor(SparseColMatRef::new(k.symbolic(), &values)).unwrap();
                let mut x = vec![c64::new(0.0, 0.0); n];
                for i in 0..size {
                    x[first + i] = c64::new(f_re[i], f_im[i]);
                }
                lu.solve_in_place(&mut x);
                let scale = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for i in 0..size {
                    let d = (c64::new(batch.x[i].re[l], batch.x[i].im[l]) - x[first + i]).norm();
                    assert!(
                        d < 1e-10 * scale,
                        "window {first}..={last}, lane {l}, row {}: {d:e} of {scale:e}",
                        first + i
                    );
                }
            }
        }
    }

    /// An undamped first DOF driven at the frequency that zeroes its pivot, k00 - ω² m00 = 0
    /// (to round-off), is rejected in that lane only, the other lanes accepted, whether the
    /// pivot falls in the window's factorization or in the sweep from the top; and so is the
    /// last DOF's in the sweep from the bottom.
    #[test]
    fn a_vanishing_pivot_is_rejected_in_its_lane() {
        let n = 12;
        let [k, m, mut c] = chain(n);
        for v in c.val_mut() {
            *v = 0.0;
        }
        let band = SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 2).unwrap();
        let mut batch = band.batch();
        let rhs = [(vec![1.0; 3], vec![0.0; 3])];
        // The first DOF's pivot is its own entry; the last one's, eliminated first from the
        // bottom, is its own entry too.
        let last = k.val()[k.val().len() - 1] / m.val()[m.val().len() - 1];
        for (window, lambda) in [((0, 2), k.val()[0] / m.val()[0]), ((5, 7), k.val()[0] / m.val()[0]), ((5, 7), last)] {
            let mut omega = [100.0; LANES];
            omega[3] = lambda.sqrt();
            let ok = band.solve_window(&mut batch, &omega, window, &rhs);
            for (l, &accepted) in ok.iter().enumerate() {
                assert_eq!(accepted, l != 3, "window {window:?}, lane {l}");
            }
        }
    }

    /// The sweep unrolled for a fixed half-bandwidth and the general one leave the same
    /// Schur complement columns and the same growth, bit for bit, from the top and from the
    /// bottom.
    #[test]
    fn fixed_and_general_sweeps_agree_bit_for_bit() {
        let n = 30;
        let [k, m, c] = chain(n);
        let band = SymmetricBand::new(k.as_ref(), m.as_ref(), c.as_ref(), 2).unwrap();
        let omega: Lanes = std::array::from_fn(|l| 15.0 + 70.0 * l as f64);
        let omega2: Lanes = std::array::from_fn(|l| omega[l] * omega[l]);
        for from_bottom in [false, true] {
            let (mut general, mut fixed) = (vec![Z::default(); 9], vec![Z::default(); 9]);
            let (mut p_general, mut p_fixed) = (Pivots::new(), Pivots::new());
            let mut l = vec![Z::default(); 3];
            band.sweep_kernel(&mut general, &mut l, 17, from_bottom, (&omega, &omega2), &mut p_general);
            band.sweep_fixed::<3>(&mut fixed, 17, from_bottom, (&omega, &omega2), &mut p_fixed);
            let bits =
                |z: &[Z]| z.iter().flat_map(|z| z.re.iter().chain(&z.im).map(|v| v.to_bits())).collect::<Vec<_>>();
            assert_eq!(bits(&general), bits(&fixed), "from the bottom: {from_bottom}");
            assert_eq!(p_general.column_max.map(f64::to_bits), p_fixed.column_max.map(f64::to_bits));
            assert_eq!(p_general.a_max.map(f64::to_bits), p_fixed.a_max.map(f64::to_bits));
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
