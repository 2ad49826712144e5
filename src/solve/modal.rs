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
//! modes; for known load points, [`ModalBasis::augmented`] adds the static responses to them as
//! Ritz vectors (modal truncation augmentation), so that the first two terms of the expansion
//! (K - omega^2 M)⁻¹ = K⁻¹ + omega^2 K⁻¹ M K⁻¹ + ... are exact and damping couples them to the
//! modes.

use super::error::{DenseProblem, Error, Result};
use super::lanczos::Modes;
use super::statics::StaticSolver;
use faer::sparse::SparseColMat;
use faer::{Mat, Side, c64};
use std::borrow::Cow;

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

/// The rows R where the damping matrix C has a non-zero entry and, per column with entries,
/// its (local row, value) pairs.
type DamperColumns = Vec<(usize, Vec<(usize, f64)>)>;

fn damper_rows(c: &SparseColMat<usize, f64>) -> (Vec<usize>, DamperColumns) {
    let n = c.ncols();
    let c = c.as_ref();
    let mut local = vec![usize::MAX; n];
    let mut rows = Vec::new();
    // The non-zero entries of each column, (local row, value).
    let mut columns: DamperColumns = Vec::new();
    for j in 0..n {
        let entries: Vec<(usize, f64)> = c
            .row_idx_of_col(j)
            .zip(c.val_of_col(j))
            .filter(|&(_, &v)| v != 0.0)
            .map(|(i, &v)| {
                if local[i] == usize::MAX {
                    local[i] = rows.len();
                    rows.push(i);
                }
                (local[i], v)
            })
            .collect();
        if !entries.is_empty() {
            columns.push((j, entries));
        }
    }
    (rows, columns)
}

/// (C x)_R for the damper rows R of [`damper_rows`].
fn damper_product(rows: usize, columns: &[(usize, Vec<(usize, f64)>)], x: &Mat<f64>) -> Mat<f64> {
    let mut cx = Mat::<f64>::zeros(rows, x.ncols());
    for k in 0..x.ncols() {
        for (j, entries) in columns {
            let v = x[(*j, k)];
            if v != 0.0 {
                for &(i, c) in entries {
                    cx[(i, k)] += c * v;
                }
            }
        }
    }
    cx
}

/// C_r = Phiᵀ C Phi, over the rows where C has a non-zero entry only: the dampers (pads, bed)
/// touch few equations, and (C Phi)_i = 0 elsewhere, so C_r = Phi_Rᵀ (C Phi)_R with R those
/// rows (|R| m^2 flops for the product instead of n m^2).
pub fn project(c: &SparseColMat<usize, f64>, phi: &Mat<f64>) -> Mat<f64> {
    project_between(c, phi, phi)
}

/// aᵀ C b over the damper rows, as [`project`].
pub fn project_between(c: &SparseColMat<usize, f64>, a: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    let (rows, columns) = damper_rows(c);
    let cb = damper_product(rows.len(), &columns, b);
    let a_r = Mat::<f64>::from_fn(rows.len(), a.ncols(), |i, k| a[(rows[i], k)]);
    a_r.transpose() * &cb
}

/// Complex modes of the reduced system with real eigenvalues `omega2` and damping `c_r`.
pub fn complex_modes(omega2: &[f64], c_r: &Mat<f64>) -> Result<ComplexModes> {
    let m = omega2.len();
    if let Some(index) = omega2.iter().position(|&l| l.is_nan() || l <= 0.0) {
        return Err(Error::NonPositiveEigenvalue { index, count: m, value: omega2[index] });
    }
    // Balanced first-order form in y = [Omega p; p']: y' = [[0, Omega], [-Omega, -C_r]] y, whose
    // entries are all of the order of the frequencies (the form [[0, I], [-Omega^2, -C_r]] mixes
    // 1 and omega_max^2 and loses digits in the eigenvectors).
    let omega: Vec<f64> = omega2.iter().map(|l| l.sqrt()).collect();
    let s = Mat::<f64>::from_fn(2 * m, 2 * m, |i, j| match (i < m, j < m) {
        (true, false) => {
            if j - m == i {
                omega[i]
            } else {
                0.0
            }
        }
        (false, true) => {
            if j == i - m {
                -omega[j]
            } else {
                0.0
            }
        }
        (false, false) => -c_r[(i - m, j - m)],
        (true, true) => 0.0,
    });
    let evd =
        s.eigen().map_err(|error| Error::DenseEigen { problem: DenseProblem::StateSpace, order: 2 * m, error })?;
    let (u, d) = (evd.U(), evd.S());
    let mut order: Vec<usize> = (0..2 * m).collect();
    order.sort_by(|&x, &y| d[x].im.abs().total_cmp(&d[y].im.abs()).then(d[x].im.total_cmp(&d[y].im)));
    let lambda: Vec<c64> = order.iter().map(|&k| d[k]).collect();
    let p = Mat::<c64>::from_fn(m, 2 * m, |i, k| u[(i, order[k])] / omega[i]);
    // C_r p_n for every n as two real products (C_r real): C_r Re P + i C_r Im P.
    let (pr, pi) =
        (Mat::<f64>::from_fn(m, 2 * m, |i, k| p[(i, k)].re), Mat::<f64>::from_fn(m, 2 * m, |i, k| p[(i, k)].im));
    let (cpr, cpi) = (c_r * &pr, c_r * &pi);
    let a: Vec<c64> = (0..2 * m)
        .map(|k| {
            let mut cpp = c64::new(0.0, 0.0);
            let mut pp = c64::new(0.0, 0.0);
            for i in 0..m {
                pp += p[(i, k)] * p[(i, k)];
                cpp += p[(i, k)] * c64::new(cpr[(i, k)], cpi[(i, k)]);
            }
            cpp + lambda[k] * pp * 2.0
        })
        .collect();
    if let Some(index) = a.iter().position(|x| x.norm() < 1e-300 || !x.re.is_finite()) {
        return Err(Error::DefectiveMode { index, eigenvalue: lambda[index], normalisation: a[index] });
    }
    Ok(ComplexModes { lambda, p, a })
}

/// Ritz vectors that extend an M-orthonormal modal basis `phi` by the span of `vectors`
/// (modal truncation augmentation; Dickens, Nakagawa & Wittbrodt, Comput. Struct. 62 (1997)
/// 985): `vectors` are M-orthogonalised against `phi` (twice) and M-orthonormalised among
/// themselves, dropping directions already spanned (after scaling each to unit M-norm, Gram
/// eigenvalues below 1e-12 of the largest); the projection of K onto them is diagonalised, so that the extended basis stays
/// M-orthonormal and K-diagonal (Phiᵀ K V = Omega^2 Phiᵀ M V = 0). Returns the Rayleigh
/// quotients and the vectors.
pub fn ritz_extension(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    phi: &Mat<f64>,
    mut vectors: Mat<f64>,
) -> Result<(Vec<f64>, Mat<f64>)> {
    let sym = |a: Mat<f64>| Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let eigen = |a: Mat<f64>| {
        let order = a.nrows();
        sym(a).self_adjoint_eigen(Side::Lower).map_err(|error| Error::DenseEigen {
            problem: DenseProblem::Augmentation,
            order,
            error,
        })
    };
    for _ in 0..2 {
        let mv = m * &vectors;
        vectors -= phi * (phi.transpose() * &mv);
    }
    let mut mv = m * &vectors;
    for j in 0..vectors.ncols() {
        let norm = vectors.col(j).transpose() * mv.col(j);
        if norm > 0.0 {
            vectors.col_mut(j).iter_mut().for_each(|x| *x /= norm.sqrt());
            mv.col_mut(j).iter_mut().for_each(|x| *x /= norm.sqrt());
        }
    }
    let gram = eigen(vectors.transpose() * &mv)?;
    let largest = (0..vectors.ncols()).map(|i| gram.S()[i]).fold(0.0, f64::max);
    let kept: Vec<usize> = (0..vectors.ncols()).filter(|&i| gram.S()[i] > 1e-12 * largest).collect();
    let scale = Mat::from_fn(vectors.ncols(), kept.len(), |i, j| gram.U()[(i, kept[j])] / gram.S()[kept[j]].sqrt());
    let orthonormal = &vectors * &scale;
    let stiff = eigen(orthonormal.transpose() * (k * &orthonormal))?;
    let values = (0..kept.len()).map(|i| stiff.S()[i]).collect();
    Ok((values, &orthonormal * stiff.U()))
}

/// The Ritz extension ([`ritz_extension`]) of `phi` by the first two terms of the
/// low-frequency expansion of the static response to each column f of `loads`, K⁻¹ f and
/// K⁻¹ M K⁻¹ f.
fn static_extension(
    stiffness: &SparseColMat<usize, f64>,
    mass: &SparseColMat<usize, f64>,
    phi: &Mat<f64>,
    loads: &Mat<f64>,
) -> Result<(Vec<f64>, Mat<f64>)> {
    let solver = StaticSolver::new(stiffness)?;
    let u0 = solver.solve(loads);
    let u2 = solver.solve(&(mass * &u0));
    let q = loads.ncols();
    let krylov = Mat::from_fn(loads.nrows(), 2 * q, |i, j| if j < q { u0[(i, j)] } else { u2[(i, j - q)] });
    ritz_extension(stiffness, mass, phi, krylov)
}

/// A truncated modal model: real modes, their complex modes, and (optionally) the residual
/// flexibility used by the static correction.
#[derive(Debug, Clone)]
pub struct ModalBasis {
    pub real: Modes,
    pub complex: ComplexModes,
    /// C_r = Phiᵀ C Phi
    pub damping: Mat<f64>,
    /// The last `ritz_vectors` columns of `real.vectors` are augmentation vectors
    /// ([`ModalBasis::augmented`]), not eigenvectors; their values are Rayleigh quotients.
    pub ritz_vectors: usize,
}

impl ModalBasis {
    pub fn new(real: Modes, damping: &SparseColMat<usize, f64>) -> Result<Self> {
        let c_r = project(damping, &real.vectors);
        let complex = complex_modes(&real.values, &c_r)?;
        Ok(ModalBasis { real, complex, damping: c_r, ritz_vectors: 0 })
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

    /// The basis extended by the first two terms of the low-frequency (Krylov) expansion of the
    /// static response to each column of `loads`, K⁻¹ f and K⁻¹ M K⁻¹ f ([`ritz_extension`]), and
    /// its complex modes with C projected onto the whole extended basis. The reduced model then
    /// reproduces the full model's response to these loads exactly at 0 Hz and to second order
    /// in omega, and, unlike an additive residual flexibility, it carries the damping coupling
    /// between the kept modes and the local static deformation under the load (for the slab
    /// track, the pad dashpots loaded by the rail's local bending).
    pub fn augmented(
        &self,
        stiffness: &SparseColMat<usize, f64>,
        mass: &SparseColMat<usize, f64>,
        damping: &SparseColMat<usize, f64>,
        loads: &Mat<f64>,
    ) -> Result<ModalBasis> {
        Self::with_augmentation(self.eigenpairs_only()?.real.clone(), stiffness, mass, damping, loads)
    }

    /// The eigenpairs of this basis alone, with their complex modes: what an extension starts
    /// from. A vector M-orthogonal to eigenvectors is K-orthogonal to them too (K phi =
    /// lambda M phi), which [`ritz_extension`] and [`BorderedBasis`] rely on: the reduced
    /// stiffness stays block diagonal. To augmentation (Ritz) vectors it is not, and an
    /// extension of a basis that holds them would drop its stiffness coupling to them; their
    /// place is taken by the extension's own static responses at its points.
    pub fn eigenpairs_only(&self) -> Result<Cow<'_, ModalBasis>> {
        if self.ritz_vectors == 0 {
            return Ok(Cow::Borrowed(self));
        }
        let m = self.eigenpairs();
        let r = &self.real;
        let real = Modes {
            values: r.values[..m].to_vec(),
            vectors: r.vectors.subcols(0, m).to_owned(),
            factorizations: r.factorizations,
            lanczos_steps: r.lanczos_steps,
            slices: r.slices,
            max_residual: r.max_residual,
            max_orthogonality_error: r.max_orthogonality_error,
        };
        let damping = self.damping.submatrix(0, 0, m, m).to_owned();
        let complex = complex_modes(&real.values, &damping)?;
        Ok(Cow::Owned(ModalBasis { real, complex, damping, ritz_vectors: 0 }))
    }

    /// The basis of the modes `real` extended as by [`Self::augmented`].
    pub fn with_augmentation(
        mut real: Modes,
        stiffness: &SparseColMat<usize, f64>,
        mass: &SparseColMat<usize, f64>,
        damping: &SparseColMat<usize, f64>,
        loads: &Mat<f64>,
    ) -> Result<ModalBasis> {
        let (values, vectors) = static_extension(stiffness, mass, &real.vectors, loads)?;
        let m0 = real.vectors.ncols();
        real.vectors.resize_with(loads.nrows(), m0 + values.len(), |i, j| vectors[(i, j - m0)]);
        real.values.extend(&values);
        let mut basis = ModalBasis::new(real, damping)?;
        basis.ritz_vectors = values.len();
        Ok(basis)
    }

    /// Number of eigenpairs (the leading columns; the rest are Ritz vectors).
    pub fn eigenpairs(&self) -> usize {
        self.real.values.len() - self.ritz_vectors
    }
}

/// A modal basis extended by Ritz vectors V (as [`ModalBasis::augmented`]) whose complex modes
/// are never computed: the harmonic response of the extended reduced system is solved at each
/// frequency by block elimination on the complex modes of the base.
///
/// In the extended coordinates [p; r] (x = Phi p + V r) the reduced dynamic stiffness is
///
/// D(omega) = [[D11, i omega C12], [i omega C21, D22]],
/// D11 = Omega^2 - omega^2 I + i omega C11, D22 = diag(nu) - omega^2 I + i omega C22,
///
/// C12 = Phiᵀ C V, C22 = Vᵀ C V, nu the Rayleigh quotients of V (Vᵀ M Phi = 0, Vᵀ K Phi = 0,
/// Vᵀ M V = I, Vᵀ K V = diag(nu): the same reduced model as [`ModalBasis::augmented`], whose
/// dense state-space eigenproblem of order 2(m + q) is what this avoids). The base's complex
/// modes give D11⁻¹ = Σ_n p_n p_nᵀ g_n, g_n = 1 / (a_n (i omega - lambda_n)) (eq. 2.23), so with
/// the Schur complement S = D22 - D21 D11⁻¹ D12 = D22 + omega^2 C21 D11⁻¹ C12 (q x q)
///
/// r = S⁻¹ (f2 - i omega C21 D11⁻¹ f1), o1ᵀ p = o1ᵀ D11⁻¹ f1 - i omega o1ᵀ D11⁻¹ C12 r,
///
/// for a load with reduced parts f1 = Phiᵀ f, f2 = Vᵀ f and an observation o likewise: every
/// term is a sum over the 2m complex modes of products of precomputed participations
/// (2m (n_out + q)(n_in + q) operations per frequency, against O(m^3) for the eigenproblem).
#[derive(Debug, Clone)]
pub struct BorderedBasis<'a> {
    /// The eigenpairs of the basis given ([`ModalBasis::eigenpairs_only`]).
    pub base: Cow<'a, ModalBasis>,
    /// V (n x q).
    pub vectors: Mat<f64>,
    /// nu, the Rayleigh quotients of V.
    pub values: Vec<f64>,
    /// p_nᵀ C12 for every complex mode n (2m x q).
    coupling: Mat<c64>,
    /// C22 = Vᵀ C V.
    c22: Mat<f64>,
}

/// The reduced parts of a load or observation vector f on a [`BorderedBasis`]: the complex
/// participations p_nᵀ Phiᵀ f of the base and Vᵀ f.
#[derive(Debug, Clone)]
pub struct Reduced {
    pub modal: Vec<c64>,
    pub extension: Vec<f64>,
}

impl<'a> BorderedBasis<'a> {
    /// `base` extended by K⁻¹ f and K⁻¹ M K⁻¹ f of each column f of `loads`, as
    /// [`ModalBasis::augmented`].
    pub fn new(
        base: &'a ModalBasis,
        stiffness: &SparseColMat<usize, f64>,
        mass: &SparseColMat<usize, f64>,
        damping: &SparseColMat<usize, f64>,
        loads: &Mat<f64>,
    ) -> Result<Self> {
        let base = base.eigenpairs_only()?;
        let (values, vectors) = static_extension(stiffness, mass, &base.real.vectors, loads)?;
        let c12 = project_between(damping, &base.real.vectors, &vectors);
        let c22 = project(damping, &vectors);
        let p = &base.complex.p;
        let (pr, pi) = (
            Mat::<f64>::from_fn(p.nrows(), p.ncols(), |i, k| p[(i, k)].re),
            Mat::<f64>::from_fn(p.nrows(), p.ncols(), |i, k| p[(i, k)].im),
        );
        let (cr, ci) = (pr.transpose() * &c12, pi.transpose() * &c12);
        let coupling = Mat::<c64>::from_fn(cr.nrows(), cr.ncols(), |n, j| c64::new(cr[(n, j)], ci[(n, j)]));
        Ok(BorderedBasis { base, vectors, values, coupling, c22 })
    }

    /// Number of extension vectors q.
    pub fn ritz_vectors(&self) -> usize {
        self.values.len()
    }

    /// The reduced parts of a sparse load or observation vector.
    pub fn reduce(&self, op: &[(usize, f64)]) -> Reduced {
        let v = &self.vectors;
        Reduced {
            modal: self.base.participation(&self.base.reduce(op)),
            extension: (0..v.ncols()).map(|j| op.iter().map(|&(i, c)| c * v[(i, j)]).sum()).collect(),
        }
    }

    /// h[input][output] = oᵀ x for the unit loads `inputs` and observations `outputs` at omega
    /// (see the type's documentation); an error when the Schur complement is singular or the
    /// result not finite.
    pub fn receptance(&self, inputs: &[Reduced], outputs: &[Reduced], omega: f64) -> Result<Vec<Vec<c64>>> {
        let cm = &self.base.complex;
        let (q, ni, no) = (self.values.len(), inputs.len(), outputs.len());
        let i_omega = c64::new(0.0, omega);
        // Columns: the inputs' participations, then C12's; scaled by g_n.
        let right = Mat::<c64>::from_fn(cm.lambda.len(), ni + q, |n, j| {
            let g = c64::new(1.0, 0.0) / (cm.a[n] * (i_omega - cm.lambda[n]));
            g * if j < ni { inputs[j].modal[n] } else { self.coupling[(n, j - ni)] }
        });
        let left = Mat::<c64>::from_fn(cm.lambda.len(), no + q, |n, j| {
            if j < no { outputs[j].modal[n] } else { self.coupling[(n, j - no)] }
        });
        // g[(o, f)]: o1ᵀ D11⁻¹ f1 (alpha), o1ᵀ D11⁻¹ C12 (beta), C21 D11⁻¹ f1 (gamma),
        // C21 D11⁻¹ C12 (Gamma).
        let g = left.transpose() * &right;
        let h = if q == 0 {
            Mat::<c64>::from_fn(no, ni, |o, f| g[(o, f)])
        } else {
            let s = Mat::<c64>::from_fn(q, q, |i, j| {
                let diagonal = if i == j { c64::new(self.values[i] - omega * omega, 0.0) } else { c64::new(0.0, 0.0) };
                diagonal + i_omega * self.c22[(i, j)] + g[(no + i, ni + j)] * (omega * omega)
            });
            let rhs =
                Mat::<c64>::from_fn(q, ni, |i, f| c64::new(inputs[f].extension[i], 0.0) - i_omega * g[(no + i, f)]);
            let r = faer::linalg::solvers::Solve::solve(&s.partial_piv_lu(), &rhs);
            Mat::<c64>::from_fn(no, ni, |o, f| {
                let mut h = g[(o, f)];
                for j in 0..q {
                    h += (c64::new(outputs[o].extension[j], 0.0) - i_omega * g[(o, ni + j)]) * r[(j, f)];
                }
                h
            })
        };
        if h.col_iter().any(|c| c.iter().any(|z| !z.re.is_finite() || !z.im.is_finite())) {
            return Err(Error::HarmonicSolve {
                frequency_hz: omega / (2.0 * std::f64::consts::PI),
                cause: super::error::HarmonicCause::NonFinite,
            });
        }
        Ok((0..ni).map(|f| (0..no).map(|o| h[(o, f)]).collect()).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A non-positive eigenvalue is reported with its index and value.
    #[test]
    fn non_positive_eigenvalue_is_named() {
        let e = complex_modes(&[4.0, -1.0], &Mat::zeros(2, 2)).unwrap_err();
        assert!(matches!(e, Error::NonPositiveEigenvalue { index: 1, count: 2, value } if value == -1.0), "{e:?}");
        assert!(e.to_string().contains("got -1e0 (eigenvalue 1 of 2)"), "{e}");
    }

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
        let basis = ModalBasis { real, complex: cm, damping: Mat::from_fn(1, 1, |_, _| 0.4), ritz_vectors: 0 };
        let p = basis.participation(&[1.0]);
        for omega in [0.0, 1.0, 2.0, 7.5] {
            let h = basis.receptance(&p, &p, omega);
            let exact = c64::new(1.0, 0.0) / c64::new(4.0 - omega * omega, 0.4 * omega);
            assert!((h - exact).norm() < 1e-12 * exact.norm(), "{omega}: {h:?} vs {exact:?}");
        }
    }
}
