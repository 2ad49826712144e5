//! Implicit time integration of M u'' + C u' + K u = f(t): Newmark's average-acceleration rule
//! and its dissipative generalisation HHT-α (Hilber, Hughes & Taylor, Earthquake Eng. Struct.
//! Dyn. 5 (1977) 283; ABAQUS/Standard's default with α = -0.05):
//!
//! M a_{n+1} + (1+α)(C v_{n+1} + K u_{n+1}) - α (C v_n + K u_n) = (1+α) f_{n+1} - α f_n,
//! γ = 1/2 - α, β = (1 - α)^2 / 4, -1/3 <= α <= 0,
//!
//! with Newmark's updates of u and v. α = 0 is the average-acceleration (trapezoidal) rule, which
//! conserves energy; α < 0 damps the highest frequencies (spectral radius (1+α)/(1-α) as
//! omega dt -> inf) and stays second-order accurate and unconditionally stable.

use super::error::{Error, Result, Symbolic};
use super::statics::StaticSolver;
use faer::Mat;
use faer::sparse::{SparseColMat, SparseColMatRef};

/// Coefficients of the scheme for a step dt (Bathe, Finite Element Procedures, 1996, table 9.3).
#[derive(Debug, Clone, Copy)]
pub struct Newmark {
    pub alpha: f64,
    pub a0: f64,
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub a4: f64,
    pub a5: f64,
    pub a6: f64,
    pub a7: f64,
}

impl Newmark {
    pub fn average_acceleration(dt: f64) -> Self {
        Self::hht(dt, 0.0)
    }

    pub fn hht(dt: f64, alpha: f64) -> Self {
        let (gamma, beta) = (0.5 - alpha, 0.25 * (1.0 - alpha).powi(2));
        Newmark {
            alpha,
            a0: 1.0 / (beta * dt * dt),
            a1: gamma / (beta * dt),
            a2: 1.0 / (beta * dt),
            a3: 1.0 / (2.0 * beta) - 1.0,
            a4: gamma / beta - 1.0,
            a5: dt / 2.0 * (gamma / beta - 2.0),
            a6: dt * (1.0 - gamma),
            a7: gamma * dt,
        }
    }

    /// The effective load terms M (a0 u + a2 v + a3 a) and C (a1 u + a4 v + a5 a): the
    /// vectors to multiply by M and C.
    pub fn history(&self, u: &[f64], v: &[f64], a: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let m = (0..u.len()).map(|i| self.a0 * u[i] + self.a2 * v[i] + self.a3 * a[i]).collect();
        let c = (0..u.len()).map(|i| self.a1 * u[i] + self.a4 * v[i] + self.a5 * a[i]).collect();
        (m, c)
    }

    /// New acceleration and velocity from the new displacement.
    pub fn update(&self, u_new: &[f64], u: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        for i in 0..u.len() {
            let a_new = self.a0 * (u_new[i] - u[i]) - self.a2 * v[i] - self.a3 * a[i];
            v[i] += self.a6 * a[i] + self.a7 * a_new;
            a[i] = a_new;
            u[i] = u_new[i];
        }
    }
}

fn column(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

/// A sparse linear system stepped by HHT-α with one factorization of the effective matrix
/// a0 M + (1+α)(a1 C + K). Each step is linear in the new load, so [`Self::predict`] returns
/// the response to the history alone and to each of some unit loads, and the caller (which
/// may find the load by a nonlinear contact law) completes it with [`Self::commit`].
pub struct LinearStepper<'a> {
    k: &'a SparseColMat<usize, f64>,
    c: &'a SparseColMat<usize, f64>,
    m: &'a SparseColMat<usize, f64>,
    scheme: Newmark,
    effective: StaticSolver,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    load: Vec<f64>,
}

impl<'a> LinearStepper<'a> {
    /// K, C and M must share one sparsity pattern (as assembled).
    pub fn new(
        k: &'a SparseColMat<usize, f64>,
        c: &'a SparseColMat<usize, f64>,
        m: &'a SparseColMat<usize, f64>,
        dt: f64,
        alpha: f64,
    ) -> Result<Self> {
        if !(-1.0 / 3.0..=0.0).contains(&alpha) {
            return Err(Error::InvalidHhtAlpha { alpha });
        }
        let scheme = Newmark::hht(dt, alpha);
        let w = 1.0 + alpha;
        let (kv, cv, mv) = (k.val(), c.val(), m.val());
        let values: Vec<f64> = (0..kv.len()).map(|i| w * (kv[i] + scheme.a1 * cv[i]) + scheme.a0 * mv[i]).collect();
        let symbolic =
            k.symbolic().to_owned().map_err(|source| Error::Symbolic { operation: Symbolic::CopyPattern, source })?;
        let effective = StaticSolver::new(&SparseColMat::new(symbolic, values))?;
        let n = k.nrows();
        Ok(LinearStepper {
            k,
            c,
            m,
            scheme,
            effective,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            load: vec![0.0; n],
        })
    }

    /// Starts at rest in the static state u under `load`.
    pub fn start_static(&mut self, u: Vec<f64>, load: Vec<f64>) {
        self.u = u;
        self.load = load;
        self.v.fill(0.0);
        self.a.fill(0.0);
    }

    /// Column 0: u_{n+1} with no new load; column 1 + j: the response to unit load column j of
    /// `unit_loads` (n x q).
    pub fn predict(&self, unit_loads: &Mat<f64>) -> Mat<f64> {
        let s = &self.scheme;
        let w = 1.0 + s.alpha;
        let (hm, hc) = s.history(&self.u, &self.v, &self.a);
        let mut r = self.m * column(&hm) + self.c * column(&hc) * w;
        if s.alpha != 0.0 {
            r += (self.c * column(&self.v) + self.k * column(&self.u) - column(&self.load)) * s.alpha;
        }
        let n = self.u.len();
        let q = unit_loads.ncols();
        let rhs = Mat::<f64>::from_fn(n, q + 1, |i, j| if j == 0 { r[(i, 0)] } else { w * unit_loads[(i, j - 1)] });
        self.effective.solve(&rhs)
    }

    /// Completes the step with the new displacement and the load that produced it.
    pub fn commit(&mut self, u_new: &[f64], load: Vec<f64>) {
        self.scheme.update(u_new, &mut self.u, &mut self.v, &mut self.a);
        self.load = load;
    }

    /// Energy of the state, (vᵀ M v + uᵀ K u) / 2.
    pub fn energy(&self) -> f64 {
        let quad = |a: SparseColMatRef<'_, usize, f64>, x: &[f64]| (column(x).transpose() * (a * column(x)))[(0, 0)];
        0.5 * (quad(self.m.as_ref(), &self.v) + quad(self.k.as_ref(), &self.u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    fn diagonal(values: &[f64]) -> SparseColMat<usize, f64> {
        let t: Vec<Triplet<usize, usize, f64>> =
            values.iter().enumerate().map(|(i, &v)| Triplet::new(i, i, v)).collect();
        SparseColMat::try_new_from_triplets(values.len(), values.len(), &t).unwrap()
    }

    /// Two undamped oscillators, omega = 1 and omega = 1000, in free vibration with dt = 0.05.
    /// Average acceleration keeps the energy exactly; HHT with α = -0.1 damps the stiff one by
    /// at the spectral radius of the scheme, 0.819 per step at omega dt = 50 (0.818 = (1+α)/(1-α)
    /// as omega dt -> inf), while the slow one
    /// (omega dt = 0.05) stays within 0.1 % of cos t after one period, second-order accurate.
    #[test]
    fn hht_damps_high_frequencies_and_keeps_low_ones() {
        let (k, m, c) = (diagonal(&[1.0, 1e6]), diagonal(&[1.0, 1.0]), diagonal(&[0.0, 0.0]));
        let dt = 0.05;
        let steps = (std::f64::consts::TAU / dt).round() as usize;
        let none = Mat::<f64>::zeros(2, 0);
        let run = |alpha: f64| {
            let mut s = LinearStepper::new(&k, &c, &m, dt, alpha).unwrap();
            s.start_static(vec![1.0, 1.0], vec![0.0, 0.0]);
            s.a = vec![-1.0, -1e6];
            let e0 = s.energy();
            let mut stiff = Vec::new();
            for _ in 0..steps {
                let p = s.predict(&none);
                let u: Vec<f64> = (0..2).map(|i| p[(i, 0)]).collect();
                s.commit(&u, vec![0.0, 0.0]);
                stiff.push(s.u[1].abs());
            }
            (s.u[0], s.energy() / e0, stiff)
        };
        let (slow, energy, _) = run(0.0);
        assert!((energy - 1.0).abs() < 1e-10, "energy ratio {energy}");
        assert!((slow - (steps as f64 * dt).cos()).abs() < 1e-3, "{slow}");
        let (slow, energy, stiff) = run(-0.1);
        assert!((slow - (steps as f64 * dt).cos()).abs() < 1e-3, "{slow}");
        assert!(energy < 1e-6, "the stiff mode is damped out: energy ratio {energy}");
        // |u| of the decaying complex pair beats (its angle is pi - 0.09 per step): compare
        // envelopes, maxima over windows of 40 steps.
        let envelope = |from: usize| stiff[from..from + 40].iter().cloned().fold(0.0, f64::max);
        let rho = (envelope(steps - 40) / envelope(20)).powf(1.0 / (steps - 60) as f64);
        assert!((rho - 0.9 / 1.1).abs() < 0.01, "spectral radius {rho}");
    }

    #[test]
    fn alpha_outside_the_range_is_rejected() {
        let k = diagonal(&[1.0]);
        assert!(
            matches!(LinearStepper::new(&k, &k, &k, 0.1, -0.5), Err(Error::InvalidHhtAlpha { alpha }) if alpha == -0.5)
        );
        assert!(LinearStepper::new(&k, &k, &k, 0.1, 0.1).is_err());
    }
}
