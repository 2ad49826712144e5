//! Static solution K u = f by sparse Cholesky (K symmetric positive definite after the
//! prescribed DOFs are removed), one factorization for many right-hand sides.

use super::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::solvers::Llt;
use faer::{Mat, Side};

pub struct StaticSolver {
    llt: Llt<usize, f64>,
}

impl StaticSolver {
    pub fn new(stiffness: &SparseColMat<usize, f64>) -> Result<Self> {
        let llt = stiffness.sp_cholesky(Side::Lower).map_err(|e| match e {
            faer::sparse::linalg::LltError::Numeric(faer::linalg::solvers::LltError::NonPositivePivot { index }) => {
                Error::NotPositiveDefinite { equation: super::ldlt::cholesky_pivot_equation(stiffness.as_ref(), index) }
            }
            other => Error::Cholesky { source: other },
        })?;
        Ok(StaticSolver { llt })
    }

    /// Solves for every column of `rhs` at once.
    pub fn solve(&self, rhs: &Mat<f64>) -> Mat<f64> {
        self.llt.solve(rhs)
    }
}

/// Where an equation sits for a [`PartialInverse`]: in the set R, or in its complement O.
#[derive(Debug, Clone, Copy)]
enum Place {
    Set(usize),
    Other(usize),
}

/// K⁻¹ on a set R of equations: the block (K⁻¹)_RR and, on demand, the row (K⁻¹)_aR of any
/// equation a, by block elimination on the complement O instead of a solve for every column
/// of R. With B the equations of O that K couples to R (K_OR = E_B K_BR, E_B the unit
/// columns of B), the block inverse of K = [[K_OO, K_OR], [K_RO, K_RR]] gives
///
/// (K⁻¹)_RR = S⁻¹,  S = K_RR - K_RB (K_OO⁻¹)_BB K_BR  (the Schur complement of K_OO),
/// (K⁻¹)_OR = -K_OO⁻¹ E_B K_BR S⁻¹,
///
/// so one factorization of K_OO and |B| right-hand sides replace |R| right-hand sides (a rail
/// coupled to the rest of a track only through its pads: |B| is the number of seats).
#[derive(Debug, Clone)]
pub struct PartialInverse {
    place: Vec<Place>,
    /// S⁻¹ = (K⁻¹)_RR.
    set_block: Mat<f64>,
    /// K_OO⁻¹ E_B (|O| x |B|).
    responses: Mat<f64>,
    /// K_BR S⁻¹ (|B| x |R|).
    coupling: Mat<f64>,
}

impl PartialInverse {
    /// `set`: the equations R, each once. K holds both triangles.
    pub fn new(stiffness: &SparseColMat<usize, f64>, set: &[usize]) -> Result<Self> {
        let n = stiffness.nrows();
        let mut place = vec![Place::Other(usize::MAX); n];
        for (i, &eq) in set.iter().enumerate() {
            place[eq] = Place::Set(i);
        }
        let others: Vec<usize> = (0..n).filter(|&eq| matches!(place[eq], Place::Other(_))).collect();
        for (i, &eq) in others.iter().enumerate() {
            place[eq] = Place::Other(i);
        }
        let k = stiffness.as_ref();
        let (nr, no) = (set.len(), others.len());
        let mut triplets = Vec::new();
        let mut set_set = Mat::<f64>::zeros(nr, nr);
        // Rows of O coupled to R: their local index in B, and the entries of K_BR.
        let mut boundary_index = vec![usize::MAX; no];
        let mut boundary = Vec::new();
        let mut boundary_set = Vec::new();
        for j in 0..n {
            for (i, &v) in k.row_idx_of_col(j).zip(k.val_of_col(j)) {
                match (place[i], place[j]) {
                    (Place::Other(a), Place::Other(b)) => triplets.push(faer::sparse::Triplet::new(a, b, v)),
                    (Place::Set(a), Place::Set(b)) => set_set[(a, b)] = v,
                    (Place::Other(a), Place::Set(b)) if v != 0.0 => {
                        if boundary_index[a] == usize::MAX {
                            boundary_index[a] = boundary.len();
                            boundary.push(a);
                        }
                        boundary_set.push((boundary_index[a], b, v));
                    }
                    _ => {}
                }
            }
        }
        let k_oo =
            SparseColMat::<usize, f64>::try_new_from_triplets(no, no, &triplets).map_err(|e| Error::Symbolic {
                operation: super::error::Symbolic::Submatrix,
                source: match e {
                    faer::sparse::CreationError::Generic(e) => e,
                    faer::sparse::CreationError::OutOfBounds { .. } => faer::sparse::FaerError::IndexOverflow,
                },
            })?;
        let solver = StaticSolver::new(&k_oo).map_err(|e| match e {
            Error::NotPositiveDefinite { equation } => Error::NotPositiveDefinite { equation: others[equation] },
            other => other,
        })?;
        let nb = boundary.len();
        let mut unit = Mat::<f64>::zeros(no, nb);
        for (c, &a) in boundary.iter().enumerate() {
            unit[(a, c)] = 1.0;
        }
        let responses = solver.solve(&unit);
        let mut k_br = Mat::<f64>::zeros(nb, nr);
        for &(b, r, v) in &boundary_set {
            k_br[(b, r)] = v;
        }
        let y_bb = Mat::<f64>::from_fn(nb, nb, |a, b| responses[(boundary[a], b)]);
        let schur = &set_set - k_br.transpose() * (&y_bb * &k_br);
        let schur = Mat::<f64>::from_fn(nr, nr, |i, j| 0.5 * (schur[(i, j)] + schur[(j, i)]));
        let llt = schur.llt(Side::Lower).map_err(|_| Error::NotPositiveDefinite { equation: set[0] })?;
        let set_block = faer::linalg::solvers::DenseSolveCore::inverse(&llt);
        let coupling = &k_br * &set_block;
        Ok(PartialInverse { place, set_block, responses, coupling })
    }

    /// (K⁻¹)_RR, rows and columns in the order of the set.
    pub fn set_block(&self) -> &Mat<f64> {
        &self.set_block
    }

    /// (K⁻¹)_aR: the responses at the set's equations to a unit load on equation `a` (by
    /// symmetry, row a of K⁻¹ over R).
    pub fn row(&self, a: usize) -> Vec<f64> {
        match self.place[a] {
            Place::Set(i) => self.set_block.row(i).iter().copied().collect(),
            Place::Other(i) => {
                let y = self.responses.row(i);
                (0..self.coupling.ncols())
                    .map(|r| -(0..self.coupling.nrows()).map(|b| y[b] * self.coupling[(b, r)]).sum::<f64>())
                    .collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block elimination of [`PartialInverse`] against the dense inverse of a sparse SPD
    /// matrix (a 12 x 10 five-point grid plus a diagonal, set R every third equation and a
    /// corner, so that R couples to many equations of O and to none): (K⁻¹)_RR and the rows
    /// of equations in R and in O agree to 1e-12 of the largest entry.
    #[test]
    fn partial_inverse_matches_dense_inverse() {
        let (nx, ny) = (12, 10);
        let n = nx * ny;
        let mut triplets = Vec::new();
        for x in 0..nx {
            for y in 0..ny {
                let i = x * ny + y;
                triplets.push(faer::sparse::Triplet::new(i, i, 4.1 + 0.01 * i as f64));
                for (dx, dy) in [(1, 0), (0, 1)] {
                    if x + dx < nx && y + dy < ny {
                        let j = (x + dx) * ny + y + dy;
                        triplets.push(faer::sparse::Triplet::new(i, j, -1.0));
                        triplets.push(faer::sparse::Triplet::new(j, i, -1.0));
                    }
                }
            }
        }
        let k = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets).unwrap();
        let dense = k.to_dense();
        let inverse = faer::linalg::solvers::DenseSolveCore::inverse(&dense.llt(Side::Lower).unwrap());
        let set: Vec<usize> = (0..n).filter(|i| i % 3 == 0).chain([n - 1]).collect();
        let p = PartialInverse::new(&k, &set).unwrap();
        let scale = (0..n).map(|i| inverse[(i, i)]).fold(0.0, f64::max);
        for (a, &ea) in set.iter().enumerate() {
            for (b, &eb) in set.iter().enumerate() {
                assert!((p.set_block()[(a, b)] - inverse[(ea, eb)]).abs() < 1e-12 * scale);
            }
        }
        for a in [0, 1, 2, 50, n - 2, n - 1] {
            let row = p.row(a);
            for (b, &eb) in set.iter().enumerate() {
                assert!((row[b] - inverse[(a, eb)]).abs() < 1e-12 * scale, "row {a}, column {eb}");
            }
        }
    }
}
