//! Dense generalized symmetric eigenproblem K phi = lambda M phi (M positive definite) by
//! Cholesky reduction: M = L Lᵀ, C = L⁻¹ K L⁻ᵀ, C y = lambda y, phi = L⁻ᵀ y. For small models
//! and as the reference that sparse solvers are checked against.

use super::error::{DenseProblem, Error, Result};
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::{Mat, Par, Side};

/// Eigenvalues ascending and M-orthonormal eigenvectors (columns).
pub fn dense_generalized(k: &Mat<f64>, m: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let order = m.nrows();
    let llt = m.llt(Side::Lower).map_err(|source| Error::MassNotPositiveDefinite { order, source })?;
    let l = llt.L();
    let mut c = k.clone();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut ct = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, ct.as_mut(), Par::Seq);
    let sym = Mat::from_fn(ct.nrows(), ct.ncols(), |i, j| 0.5 * (ct[(i, j)] + ct[(j, i)]));
    let evd = sym.self_adjoint_eigen(Side::Lower).map_err(|error| Error::DenseEigen {
        problem: DenseProblem::Generalized,
        order,
        error,
    })?;
    let values: Vec<f64> = (0..sym.nrows()).map(|i| evd.S()[i]).collect();
    let mut vectors = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), vectors.as_mut(), Par::Seq);
    Ok((values, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two masses on springs: K = [[2, -1], [-1, 1]] k, M = diag(m, m); eigenvalues
    /// (3 ∓ √5)/2 k/m (closed form), vectors M-orthonormal.
    #[test]
    fn two_dof_chain() {
        let k = faer::mat![[2.0, -1.0], [-1.0, 1.0]];
        let m = faer::mat![[2.0, 0.0], [0.0, 2.0]];
        let (values, phi) = dense_generalized(&k, &m).unwrap();
        let s5 = 5f64.sqrt();
        assert!((values[0] - (3.0 - s5) / 4.0).abs() < 1e-14);
        assert!((values[1] - (3.0 + s5) / 4.0).abs() < 1e-14);
        let g = phi.transpose() * &m * &phi;
        for i in 0..2 {
            for j in 0..2 {
                assert!((g[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13);
            }
        }
    }
}
