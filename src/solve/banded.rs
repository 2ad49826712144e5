//! Banded LU with partial pivoting for complex matrices (the unblocked algorithm of LAPACK's
//! zgbtf2/zgbtrs, Golub & Van Loan, Matrix Computations, 4th ed., section 4.3.5).
//!
//! faer's sparse LU is general but, for the thin banded dynamic stiffness of a beam track
//! (half-bandwidth about 5), spends most of its time in bookkeeping and allocation; this
//! factors in O(n kl (kl + ku)) into a reusable workspace.

use faer::c64;
use faer::sparse::SparseColMatRef;

/// Lower and upper bandwidths of a sparse pattern.
pub fn bandwidths(pattern: faer::sparse::SymbolicSparseColMatRef<'_, usize>) -> (usize, usize) {
    let (mut kl, mut ku) = (0, 0);
    for j in 0..pattern.ncols() {
        for i in pattern.row_idx_of_col(j) {
            if i > j {
                kl = kl.max(i - j);
            } else {
                ku = ku.max(j - i);
            }
        }
    }
    (kl, ku)
}

/// A factorization P A = L U of a band matrix, with its storage kept for refactoring.
#[derive(Debug, Clone)]
pub struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row i holds columns i - kl ..= i + kl + ku (U gains kl super-diagonals by pivoting).
    rows: Vec<c64>,
    /// Multipliers of step k in `lower[k * kl ..][..kl]`.
    lower: Vec<c64>,
    pivot: Vec<usize>,
    /// Last column of row i of U that can be non-zero: i + ku, grown only where pivoting
    /// brings in fill, so a factorization that needs no row swaps costs O(n kl ku).
    row_end: Vec<usize>,
    /// 1 / U(i, i)
    inv_diag: Vec<c64>,
}

/// A zero pivot: the matrix is singular.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular {
    pub column: usize,
}

impl BandLu {
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let w = 2 * kl + ku + 1;
        BandLu {
            n,
            kl,
            ku,
            rows: vec![c64::ZERO; n * w],
            lower: vec![c64::ZERO; n * kl],
            pivot: vec![0; n],
            row_end: vec![0; n],
            inv_diag: vec![c64::ZERO; n],
        }
    }

    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.width() + (j + self.kl - i)
    }

    /// Factors the matrix with entries `values[k]` on `pattern` (CSC), reusing the storage.
    pub fn factor(&mut self, a: SparseColMatRef<'_, usize, c64>) -> Result<(), Singular> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        self.rows.fill(c64::ZERO);
        for j in 0..n {
            for (i, &v) in a.row_idx_of_col(j).zip(a.val_of_col(j)) {
                let idx = self.at(i, j);
                self.rows[idx] += v;
            }
        }
        for (i, end) in self.row_end.iter_mut().enumerate() {
            *end = (i + ku).min(n - 1);
        }
        // |re| + |im| selects the pivot, as LAPACK's cabs1: same choice up to a factor sqrt 2.
        let cabs1 = |z: c64| z.re.abs() + z.im.abs();
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let mut p = k;
            let mut best = cabs1(self.rows[self.at(k, k)]);
            for r in k + 1..=last_row {
                let m = cabs1(self.rows[self.at(r, k)]);
                if m > best {
                    best = m;
                    p = r;
                }
            }
            if best == 0.0 {
                return Err(Singular { column: k });
            }
            self.pivot[k] = p;
            if p != k {
                let last = self.row_end[k].max(self.row_end[p]);
                for j in k..=last {
                    let (a, b) = (self.at(k, j), self.at(p, j));
                    self.rows.swap(a, b);
                }
                self.row_end.swap(k, p);
            }
            let last_col = self.row_end[k];
            let inv = c64::ONE / self.rows[self.at(k, k)];
            self.inv_diag[k] = inv;
            for r in k + 1..=last_row {
                let m = self.rows[self.at(r, k)] * inv;
                self.lower[k * kl + (r - k - 1)] = m;
                if m != c64::ZERO {
                    let (rk, rr) = (self.at(k, k), self.at(r, k));
                    for d in 1..=last_col - k {
                        let u = self.rows[rk + d];
                        self.rows[rr + d] -= m * u;
                    }
                    self.row_end[r] = self.row_end[r].max(last_col);
                }
            }
        }
        Ok(())
    }

    /// Overwrites `b` (length n) with A⁻¹ b.
    pub fn solve_in_place(&self, b: &mut [c64]) {
        let (n, kl) = (self.n, self.kl);
        for k in 0..n {
            b.swap(k, self.pivot[k]);
            let bk = b[k];
            for r in k + 1..=(k + kl).min(n - 1) {
                b[r] -= self.lower[k * kl + (r - k - 1)] * bk;
            }
        }
        for i in (0..n).rev() {
            let row = self.at(i, i);
            let mut s = b[i];
            for j in i + 1..=self.row_end[i] {
                s -= self.rows[row + (j - i)] * b[j];
            }
            b[i] = s * self.inv_diag[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;
    use faer::sparse::{SparseColMat, Triplet};

    /// A band matrix with zero diagonal entries (so pivoting is required): the banded solution
    /// matches faer's sparse LU to round-off.
    #[test]
    fn matches_sparse_lu_with_pivoting() {
        let (n, kl, ku): (usize, usize, usize) = (60, 3, 2);
        let mut t = Vec::new();
        let mut s = 1u64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 33) as f64 / (1u64 << 31) as f64) - 0.5
        };
        for j in 0..n {
            for i in j.saturating_sub(ku)..=(j + kl).min(n - 1) {
                let v = if i == j && j % 7 == 3 { c64::ZERO } else { c64::new(rnd(), rnd()) };
                t.push(Triplet::new(i, j, v));
            }
        }
        let a = SparseColMat::<usize, c64>::try_new_from_triplets(n, n, &t).unwrap();
        assert_eq!(bandwidths(a.symbolic()), (kl, ku));
        let b: Vec<c64> = (0..n).map(|i| c64::new(i as f64, 1.0)).collect();
        let reference = a.sp_lu().unwrap().solve(faer::Mat::from_fn(n, 1, |i, _| b[i]));
        let mut lu = BandLu::new(n, kl, ku);
        lu.factor(a.as_ref()).unwrap();
        let mut x = b.clone();
        lu.solve_in_place(&mut x);
        for i in 0..n {
            assert!((x[i] - reference[(i, 0)]).norm() < 1e-9 * reference[(i, 0)].norm().max(1.0), "row {i}");
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let t = [Triplet::new(0, 0, c64::new(1.0, 0.0)), Triplet::new(1, 0, c64::new(2.0, 0.0))];
        let a = SparseColMat::<usize, c64>::try_new_from_triplets(2, 2, &t).unwrap();
        let mut lu = BandLu::new(2, 1, 0);
        assert_eq!(lu.factor(a.as_ref()), Err(Singular { column: 1 }));
    }
}
