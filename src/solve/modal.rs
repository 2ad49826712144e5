//! Complex modes of a non-proportionally damped system (thesis section 2.3.2, eqs. 2.19–2.25),
//! in the reduced space of the real modes, and the modal harmonic response.
//!
//! With x = Phi p (Phi the M-orthonormal real modes, Omega^2 their eigenvalues) the reduced
//! system is p'' + C_r p' + Omega^2 p = Phiᵀ F, C_r = Phiᵀ C Phi. Its state-space form
//! A z' + B z = [Phiᵀ F; 0], A = [[C_r, I], [I, 0]], B = [[Omega^2, 0], [0, -I]], has
//! eigenvectors psi_n = [p_n; lambda_n p_n] with psi_mᵀ A psi_n = a_n delta_mn (Foss) and
//! b_n = -lambda_n a_n, so each complex modal coordinate obeys a_n q_n' + b_n q_n = psi_nᵀ [F; 0]
//! (eq. 2.23) and the harmonic response is
//!
//! x(omega) = Σ_n Phi p_n (p_nᵀ Phiᵀ F) / (a_n (i omega - lambda_n)).
//!
//! The 2m reduced modes converge to the lowest complex modes of the full system as the real
//! basis grows (tested). A truncated basis misses the static flexibility of the discarded
//! modes; the residual correction adds what the discarded modes contribute to the first three
//! undamped terms of the low-frequency expansion (K - omega^2 M)⁻¹ = K⁻¹ + omega^2 K⁻¹ M K⁻¹ + ...
//! (residual flexibility and residual inertia): exact at 0 Hz.

use super::lanczos::Modes;
use crate::error::{Error, Result};
use faer::sparse::SparseColMat;
use faer::{Mat, c64};

#[derive(Debug, Clone)]
pub struct ComplexModes {
    /// Eigenvalues lambda_n (conjugate pairs), ordered by |Im| then Im.
    pub lambda: Vec<c64>,
    /// Reduced displacement parts p_n (m x 2m).
    pub p: Mat<c64>,
    /// Foss normalisation a_n = psi_nᵀ A psi_n (eq. 2.24).
    pub a: Vec<c64>,
}

impl ComplexModes {
    /// Undamped natural frequency |lambda| / 2 pi [Hz] and damping ratio -Re(lambda)/|lambda|.
    pub fn frequency_and_damping(&self, n: usize) -> (f64, f64) {
        let l = self.lambda[n];
        (l.norm() / (2.0 * std::f64::consts::PI), -l.re / l.norm())
    }
}

/// C_r = Phiᵀ C Phi.
pub fn project(c: &SparseColMat<usize, f64>, phi: &Mat<f64>) -> Mat<f64> {
    let n = phi.nrows();
    let mut cphi = Mat::<f64>::zeros(n, phi.ncols());
    for k in 0..phi.ncols() {
        for j in 0..n {
            let x = phi[(j, k)];
            if x != 0.0 {
                for (i, &v) in c.as_ref().row_idx_of_col(j).zip(c.as_ref().val_of_col(j)) {
                    cphi[(i, k)] += v * x;
                }
            }
        }
    }
    phi.transpose() * &cphi
}

/// Complex modes of the reduced system with real eigenvalues `omega2` and damping `c_r`.
pub fn complex_modes(omega2: &[f64], c_r: &Mat<f64>) -> Result<ComplexModes> {
    let m = omega2.len();
    let s = Mat::<f64>::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
        (true, false) => f64::from(u8::from(j - m == i)),
        (false, true) => -if j == i - m { omega2[j] } else { 0.0 },
        (false, false) => -c_r[(i - m, j - m)],
        (true, true) => 0.0,
    });
    let evd = s.eigen().map_err(|e| Error::Eigen(format!("state-space eigenproblem: {e:?}")))?;
    let (u, d) = (evd.U(), evd.S());
    let mut order: Vec<usize> = (0..2 * m).collect();
    order.sort_by(|&x, &y| d[x].im.abs().total_cmp(&d[y].im.abs()).then(d[x].im.total_cmp(&d[y].im)));
    let lambda: Vec<c64> = order.iter().map(|&k| d[k]).collect();
    let p = Mat::<c64>::from_fn(m, 2 * m, |i, k| u[(i, order[k])]);
    let a: Vec<c64> = (0..2 * m)
        .map(|k| {
            let mut cpp = c64::new(0.0, 0.0);
            let mut pp = c64::new(0.0, 0.0);
            for i in 0..m {
                pp += p[(i, k)] * p[(i, k)];
                for j in 0..m {
                    cpp += p[(i, k)] * c64::new(c_r[(i, j)], 0.0) * p[(j, k)];
                }
            }
            cpp + lambda[k] * pp * 2.0
        })
        .collect();
    if a.iter().any(|x| x.norm() < 1e-300 || !x.re.is_finite()) {
        return Err(Error::Eigen("a complex mode has zero Foss normalisation (defective system)".into()));
    }
    Ok(ComplexModes { lambda, p, a })
}

/// A truncated modal model: real modes, their complex modes, and (optionally) the residual
/// flexibility used by the static correction.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    pub real: Modes,
    pub complex: ComplexModes,
    /// C_r = Phiᵀ C Phi
    pub damping: Mat<f64>,
}

impl ModalBasis {
    pub fn new(real: Modes, damping: &SparseColMat<usize, f64>) -> Result<Self> {
        let c_r = project(damping, &real.vectors);
        let complex = complex_modes(&real.values, &c_r)?;
        Ok(ModalBasis { real, complex, damping: c_r })
    }

    /// Modal participation Phiᵀ f of a sparse load or observation vector.
    pub fn reduce(&self, op: &[(usize, f64)]) -> Vec<f64> {
        let phi = &self.real.vectors;
        (0..phi.ncols()).map(|k| op.iter().map(|&(i, c)| c * phi[(i, k)]).sum()).collect()
    }

    /// Complex participations p_nᵀ r of a reduced vector r, for every complex mode n.
    pub fn participation(&self, r: &[f64]) -> Vec<c64> {
        let cm = &self.complex;
        (0..cm.lambda.len()).map(|k| r.iter().enumerate().map(|(i, &x)| cm.p[(i, k)] * x).sum()).collect()
    }

    /// Receptance at omega from the participations of input and output ([`Self::participation`]).
    pub fn receptance(&self, input: &[c64], output: &[c64], omega: f64) -> c64 {
        let cm = &self.complex;
        (0..cm.lambda.len()).map(|k| output[k] * input[k] / (cm.a[k] * (c64::new(0.0, omega) - cm.lambda[k]))).sum()
    }

    /// The first terms of the reduced model's low-frequency expansion, o_rᵀ Omega^-2 f_r and
    /// o_rᵀ Omega^-4 f_r, whose full-model counterparts are oᵀ K⁻¹ f and oᵀ K⁻¹ M K⁻¹ f: their
    /// differences are the residual flexibility and residual inertia of the discarded modes.
    /// (A first-order damping term K⁻¹ C K⁻¹ was tried and made the 2D track worse above
    /// 300 Hz: the series of the heavily damped discarded modes converges poorly.)
    pub fn expansion(&self, f_r: &[f64], o_r: &[f64]) -> [f64; 2] {
        let terms = f_r.iter().zip(o_r).zip(&self.real.values);
        terms.fold([0.0, 0.0], |[a, b], ((f, o), l)| [a + f * o / l, b + f * o / (l * l)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One damped oscillator (omega^2 = 4, c = 0.4): lambda = -0.2 ± i sqrt(3.96), and the modal
    /// receptance equals 1 / (omega_0^2 - omega^2 + i c omega) exactly.
    #[test]
    fn single_oscillator_closed_form() {
        let cm = complex_modes(&[4.0], &Mat::from_fn(1, 1, |_, _| 0.4)).unwrap();
        let w = 3.96f64.sqrt();
        assert!((cm.lambda[0] - c64::new(-0.2, -w)).norm() < 1e-12, "{:?}", cm.lambda);
        assert!((cm.lambda[1] - c64::new(-0.2, w)).norm() < 1e-12);
        let real = Modes {
            values: vec![4.0],
            vectors: Mat::from_fn(1, 1, |_, _| 1.0),
            factorizations: 0,
            lanczos_steps: 0,
            slices: 0,
            max_residual: 0.0,
            max_orthogonality_error: 0.0,
        };
        let basis = ModalBasis { real, complex: cm, damping: Mat::from_fn(1, 1, |_, _| 0.4) };
        let p = basis.participation(&[1.0]);
        for omega in [0.0, 1.0, 2.0, 7.5] {
            let h = basis.receptance(&p, &p, omega);
            let exact = c64::new(1.0, 0.0) / c64::new(4.0 - omega * omega, 0.4 * omega);
            assert!((h - exact).norm() < 1e-12 * exact.norm(), "{omega}: {h:?} vs {exact:?}");
        }
    }
}
