//! Bounded nonlinear least squares: minimise the cost ½ Σ r_i(p)² over a box of parameters by
//! Levenberg–Marquardt (Marquardt's diagonal scaling, Nielsen's damping update; Madsen,
//! Nielsen & Tingleff, *Methods for Non-Linear Least Squares Problems*, DTU 2004, section 3.2)
//! with the bounds as an active set, from several starts of a space-filling design, and the
//! covariance of the estimate from the Jacobian at the optimum (Bates & Watts, *Nonlinear
//! Regression Analysis*, 1988, section 2.3): C = s² (JᵀJ)⁻¹, s² = Σ r² / (m - n).
//!
//! Written here, not taken from a crate: the well-kept Rust LM (`levenberg-marquardt`, a port
//! of MINPACK on nalgebra) takes no bounds and asks for the residuals and the Jacobian one
//! point at a time. A calibration evaluates its models as batches of cases (the Jacobian's
//! 2n points run side by side, through the study runner, cached and resumable), and its
//! bounds must be honoured, not mapped through a transform that distorts the intervals near
//! them.
//!
//! Positive parameters (those marked `log`) are fitted in u = ln p, the others in u = p; the
//! box is the bounds in u. The Jacobian is by differences in u with step h_j = 1e-5 (b_j - a_j):
//! forward ones while a step still gains more than 10 % of the cost, central ones after (and
//! for the covariance), one-sided where a point would leave the box. A start that comes within
//! 1e-4 of the box of an earlier start's optimum stops there (the same optimum).

use super::error::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// A parameter to fit: its name (a parameter path), bounds in SI, whether it is fitted in
/// log space, and its initial value (the first start; the box's centre in u if none).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    pub log: bool,
    pub initial: Option<f64>,
}

impl Parameter {
    fn to_u(&self, p: f64) -> f64 {
        if self.log { p.ln() } else { p }
    }
    /// The parameter at u; the given initial value exactly at its own u (exp(ln x) may differ
    /// from x in the last digit, and the first start is then the study's base case itself).
    fn to_p(&self, u: f64) -> f64 {
        match self.initial {
            Some(x) if self.to_u(x) == u => x,
            _ if self.log => u.exp(),
            _ => u,
        }
    }
    fn u_bounds(&self) -> (f64, f64) {
        (self.to_u(self.lower), self.to_u(self.upper))
    }
}

/// The stopping rules and the design of starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Starts: the initial point, then points of a scrambled Sobol' sequence over the box.
    pub starts: usize,
    pub max_iterations: usize,
    /// Stop when an accepted step reduces the cost by less than `ftol` times the cost.
    pub ftol: f64,
    /// Stop when a step is shorter than `xtol` (|u| + xtol) in u.
    pub xtol: f64,
    /// Stop when every free column j has |J_jᵀ r| <= gtol |J_j| |r| (the residual is orthogonal
    /// to the columns within gtol).
    pub gtol: f64,
    /// Seed of the scrambled Sobol' starts.
    pub seed: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { starts: 4, max_iterations: 100, ftol: 1e-12, xtol: 1e-12, gtol: 1e-12, seed: 0 }
    }
}

/// The residuals of a model at points (physical parameter values, in parameter order), all of a
/// batch at once; a point the model cannot evaluate gives its reason.
pub trait Evaluate {
    fn residuals(&self, points: &[Vec<f64>]) -> Vec<std::result::Result<Vec<f64>, String>>;
}

impl<F> Evaluate for F
where
    F: Fn(&[f64]) -> std::result::Result<Vec<f64>, String> + Sync,
{
    fn residuals(&self, points: &[Vec<f64>]) -> Vec<std::result::Result<Vec<f64>, String>> {
        use rayon::prelude::*;
        points.par_iter().map(|p| self(p)).collect()
    }
}

/// Why a start stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// An accepted step reduced the cost by less than `ftol` of it.
    CostReduction,
    /// A step shorter than `xtol`.
    StepSize,
    /// The residual orthogonal to the free columns of the Jacobian within `gtol`.
    Gradient,
    /// No step reduces the cost (the damping grew past 1e16): at a minimum within the
    /// accuracy of the differences.
    Stalled,
    /// Came within 1e-4 of the box of an earlier start's optimum (in every parameter): the
    /// same optimum, not computed twice.
    Joined,
    /// `max_iterations` reached: not converged.
    Iterations,
    /// The model failed at the start or in the Jacobian.
    Failed,
}

impl Stop {
    pub fn converged(self) -> bool {
        matches!(self, Stop::CostReduction | Stop::StepSize | Stop::Gradient | Stop::Stalled | Stop::Joined)
    }
    pub fn describe(self) -> &'static str {
        match self {
            Stop::CostReduction => "cost reduction below ftol",
            Stop::StepSize => "step below xtol",
            Stop::Gradient => "gradient below gtol",
            Stop::Stalled => "no step reduces the cost",
            Stop::Joined => "joined an earlier start's optimum",
            Stop::Iterations => "iteration limit reached (not converged)",
            Stop::Failed => "the model failed",
        }
    }
}

/// One accepted iterate of one start (iteration 0: the start itself).
#[derive(Debug, Clone, PartialEq)]
pub struct Iterate {
    pub start: usize,
    pub iteration: usize,
    pub cost: f64,
    pub params: Vec<f64>,
}

/// How one start ended.
#[derive(Debug, Clone, PartialEq)]
pub struct StartOutcome {
    pub start: usize,
    pub initial: Vec<f64>,
    pub value: Vec<f64>,
    pub cost: f64,
    pub stop: Stop,
    pub iterations: usize,
    /// The model's reason, for a start that failed.
    pub failure: Option<String>,
}

/// A parameter's estimate with its uncertainty and what limits it.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub name: String,
    pub initial: f64,
    pub value: f64,
    /// The delta-method standard error in SI (p sigma_u for a log parameter); infinite for a
    /// parameter the data do not determine.
    pub std_error: f64,
    /// The 95 % interval: u ± 1.96 sigma_u mapped back (asymmetric for a log parameter); the
    /// bounds for a parameter the data do not determine.
    pub ci95_low: f64,
    pub ci95_high: f64,
    pub at_bound: bool,
    /// Why the estimate is not a confident fit, if it is not (empty: it is).
    pub notes: Vec<String>,
}

impl Estimate {
    pub fn identified(&self) -> bool {
        self.notes.is_empty()
    }
}

/// The fit: every start, the best one's estimates, their correlation, the residuals there.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub starts: Vec<StartOutcome>,
    pub best: usize,
    pub iterations: Vec<Iterate>,
    pub estimates: Vec<Estimate>,
    /// Correlation of the estimates (in u), row-major n x n.
    pub correlation: Vec<Vec<f64>>,
    pub residuals: Vec<f64>,
    /// s² = Σ r² / (m - n).
    pub residual_variance: f64,
    /// sqrt(lambda_min / lambda_max) of the column-scaled JᵀJ: the scaled Jacobian's smallest
    /// singular value over its largest.
    pub singular_ratio: f64,
}

impl Fit {
    pub fn converged(&self) -> bool {
        self.starts[self.best].stop.converged()
    }
}

/// The 97.5 % quantile of the standard normal distribution.
pub const Z95: f64 = 1.959963984540054;
/// Above this |correlation| two estimates are not told apart by the data.
pub const CORRELATION_LIMIT: f64 = 0.95;
/// Below this ratio of singular values the scaled Jacobian is taken as rank deficient.
pub const SINGULAR_LIMIT: f64 = 1e-6;

/// The box of the problem in u, checked.
fn boxes(params: &[Parameter]) -> Result<Vec<(f64, f64)>> {
    params
        .iter()
        .map(|p| {
            if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
                return Err(Error::Bounds { parameter: p.name.clone(), lower: p.lower, upper: p.upper });
            }
            if p.log && p.lower <= 0.0 {
                return Err(Error::LogBound { parameter: p.name.clone(), lower: p.lower });
            }
            if let Some(x) = p.initial
                && !(p.lower..=p.upper).contains(&x)
            {
                return Err(Error::Initial { parameter: p.name.clone(), initial: x, lower: p.lower, upper: p.upper });
            }
            Ok(p.u_bounds())
        })
        .collect()
}

/// The starts in u: the initial point (given values, else the box's centre), then points of a
/// scrambled Sobol' sequence over the box.
fn starts(params: &[Parameter], bounds: &[(f64, f64)], settings: &Settings) -> Vec<Vec<f64>> {
    let first = params.iter().zip(bounds).map(|(p, &(a, b))| p.initial.map_or(0.5 * (a + b), |x| p.to_u(x))).collect();
    let mut out = vec![first];
    for s in 1..settings.starts.max(1) {
        out.push(
            bounds
                .iter()
                .enumerate()
                .map(|(j, &(a, b))| a + (b - a) * f64::from(sobol_burley::sample(s as u32, j as u32, settings.seed)))
                .collect(),
        );
    }
    out
}

/// Fits `params` to the residuals of `model` from `settings.starts` starts; the best start's
/// estimate carries the intervals. Fails only when the problem is not one or every start
/// failed; a start that did not converge is reported in its outcome.
pub fn fit(model: &dyn Evaluate, params: &[Parameter], settings: &Settings) -> Result<Fit> {
    let bounds = boxes(params)?;
    let problem = Problem { model, params, bounds: &bounds };
    let mut outcomes = Vec::new();
    let mut iterations = Vec::new();
    for (start, u0) in starts(params, &bounds, settings).into_iter().enumerate() {
        let optima: Vec<Vec<f64>> = outcomes
            .iter()
            .filter(|o: &&StartOutcome| o.stop.converged())
            .map(|o| params.iter().zip(&o.value).map(|(p, &x)| p.to_u(x)).collect())
            .collect();
        let (outcome, history) = problem.levenberg_marquardt(start, u0, &optima, settings)?;
        outcomes.push(outcome);
        iterations.extend(history);
    }
    let best = outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| o.failure.is_none())
        .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
        .map(|(i, _)| i)
        .ok_or_else(|| Error::AllStartsFailed { start: 0, reason: outcomes[0].failure.clone().unwrap_or_default() })?;
    let u: Vec<f64> = params.iter().zip(&outcomes[best].value).map(|(p, &x)| p.to_u(x)).collect();
    let (estimates, correlation, residuals, residual_variance, singular_ratio) =
        problem.uncertainty(&u, &outcomes[best].initial)?;
    Ok(Fit { starts: outcomes, best, iterations, estimates, correlation, residuals, residual_variance, singular_ratio })
}

struct Problem<'a> {
    model: &'a dyn Evaluate,
    params: &'a [Parameter],
    bounds: &'a [(f64, f64)],
}

/// ½ Σ r².
fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

impl Problem<'_> {
    fn physical(&self, u: &[f64]) -> Vec<f64> {
        self.params.iter().zip(u).map(|(p, &u)| p.to_p(u)).collect()
    }

    /// Residuals at points in u, checked for one length and finite values.
    fn evaluate(&self, points: &[Vec<f64>]) -> Result<Vec<std::result::Result<Vec<f64>, String>>> {
        let physical: Vec<Vec<f64>> = points.iter().map(|u| self.physical(u)).collect();
        let mut out = self.model.residuals(&physical);
        let expected = out.iter().find_map(|r| r.as_ref().ok().map(Vec::len));
        for r in &mut out {
            if let (Ok(v), Some(n)) = (r.as_ref(), expected) {
                if v.len() != n {
                    return Err(Error::ResidualCount { expected: n, got: v.len() });
                }
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    *r = Err(format!("residual {i} is not finite ({})", v[i]));
                }
            }
        }
        if let Some(n) = expected
            && n <= self.params.len()
        {
            return Err(Error::TooFewResiduals { residuals: n, parameters: self.params.len() });
        }
        Ok(out)
    }

    /// The finite-difference steps of the Jacobian at u: (point below, point above, their
    /// distance) per parameter, central unless a point would leave the box.
    fn stencil(&self, u: &[f64]) -> Vec<(Vec<f64>, Vec<f64>, f64)> {
        (0..u.len())
            .map(|j| {
                let (a, b) = self.bounds[j];
                let h = 1e-5 * (b - a);
                let (lo, hi) = if u[j] - h < a {
                    (u[j], u[j] + h)
                } else if u[j] + h > b {
                    (u[j] - h, u[j])
                } else {
                    (u[j] - h, u[j] + h)
                };
                let (mut below, mut above) = (u.to_vec(), u.to_vec());
                below[j] = lo;
                above[j] = hi;
                (below, above, hi - lo)
            })
            .collect()
    }

    /// The Jacobian dr/du at u (m x n), from one batch of 2n points.
    fn jacobian(&self, u: &[f64], r: &[f64]) -> Result<std::result::Result<Mat<f64>, String>> {
        let stencil = self.stencil(u);
        let points: Vec<Vec<f64>> = stencil.iter().flat_map(|(lo, hi, _)| [lo.clone(), hi.clone()]).collect();
        let values = self.evaluate(&points)?;
        let mut jac = Mat::<f64>::zeros(r.len(), u.len());
        for (j, (_, _, d)) in stencil.iter().enumerate() {
            let (lo, hi) = match (&values[2 * j], &values[2 * j + 1]) {
                (Ok(lo), Ok(hi)) => (lo, hi),
                (Err(e), _) | (_, Err(e)) => {
                    return Ok(Err(format!("the Jacobian's column of `{}`: {e}", self.params[j].name)));
                }
            };
            for i in 0..r.len() {
                jac[(i, j)] = (hi[i] - lo[i]) / d;
            }
        }
        Ok(Ok(jac))
    }

    /// The Jacobian dr/du at u by forward differences (one batch of n points; backward for a
    /// variable whose forward point would leave the box), for the steps far from the optimum.
    fn forward_jacobian(&self, u: &[f64], r: &[f64]) -> Result<std::result::Result<Mat<f64>, String>> {
        let steps: Vec<f64> = (0..u.len())
            .map(|j| {
                let (a, b) = self.bounds[j];
                let h = 1e-5 * (b - a);
                if u[j] + h > b { -h } else { h }
            })
            .collect();
        let points: Vec<Vec<f64>> = steps
            .iter()
            .enumerate()
            .map(|(j, &h)| {
                let mut p = u.to_vec();
                p[j] += h;
                p
            })
            .collect();
        let values = self.evaluate(&points)?;
        let mut jac = Mat::<f64>::zeros(r.len(), u.len());
        for (j, (value, &h)) in values.iter().zip(&steps).enumerate() {
            let v = match value {
                Ok(v) => v,
                Err(e) => return Ok(Err(format!("the Jacobian's column of `{}`: {e}", self.params[j].name))),
            };
            for i in 0..r.len() {
                jac[(i, j)] = (v[i] - r[i]) / h;
            }
        }
        Ok(Ok(jac))
    }

    /// One start of Levenberg–Marquardt in the box. Each iteration: the gradient g = Jᵀ r and
    /// A = JᵀJ; the variables at a bound whose descent direction leaves the box are held; the
    /// step solves (A_ff + lambda diag(A_ff)) delta = -g_f and is projected onto the box; it is
    /// accepted when the cost falls, and lambda follows the gain ratio rho (Nielsen:
    /// lambda max(1/3, 1 - (2 rho - 1)³) on success, lambda nu, nu 2 nu on failure).
    fn levenberg_marquardt(
        &self,
        start: usize,
        u0: Vec<f64>,
        optima: &[Vec<f64>],
        s: &Settings,
    ) -> Result<(StartOutcome, Vec<Iterate>)> {
        let n = u0.len();
        let initial = self.physical(&u0);
        let failed = |reason: String, u: &[f64], c: f64, it: usize| StartOutcome {
            start,
            initial: initial.clone(),
            value: self.physical(u),
            cost: c,
            stop: Stop::Failed,
            iterations: it,
            failure: Some(reason),
        };
        let mut u = u0.clone();
        let mut r = match self.evaluate(std::slice::from_ref(&u))?.remove(0) {
            Ok(r) => r,
            Err(e) => return Ok((failed(format!("at the start: {e}"), &u, f64::NAN, 0), Vec::new())),
        };
        let mut c = cost(&r);
        let mut history = vec![Iterate { start, iteration: 0, cost: c, params: self.physical(&u) }];
        let (mut lambda, mut nu) = (None::<f64>, 2.0);
        let mut coarse = true;
        let mut stop = Stop::Iterations;
        let mut iteration = 0;
        'outer: while iteration < s.max_iterations {
            // Forward differences while the steps still gain much (n points), central ones
            // (2n) once a step gained less than 10 %: the optimum is set by the central ones.
            let jac = match if coarse { self.forward_jacobian(&u, &r)? } else { self.jacobian(&u, &r)? } {
                Ok(j) => j,
                Err(e) => return Ok((failed(e, &u, c, iteration), history)),
            };
            let a = jac.transpose() * &jac;
            let g: Vec<f64> = (0..n).map(|j| (0..r.len()).map(|i| jac[(i, j)] * r[i]).sum()).collect();
            let free: Vec<usize> = (0..n)
                .filter(|&j| {
                    let (lo, hi) = self.bounds[j];
                    let at_lower = u[j] <= lo && g[j] > 0.0;
                    let at_upper = u[j] >= hi && g[j] < 0.0;
                    !(at_lower || at_upper)
                })
                .collect();
            let r_norm = (2.0 * c).sqrt();
            let orthogonal = free.iter().all(|&j| g[j].abs() <= s.gtol * a[(j, j)].sqrt() * r_norm);
            if c == 0.0 || orthogonal {
                stop = Stop::Gradient;
                break;
            }
            let diag_max = free.iter().map(|&j| a[(j, j)]).fold(0.0, f64::max);
            let mut damping = lambda.unwrap_or(1e-3 * diag_max);
            loop {
                let nf = free.len();
                let m = Mat::<f64>::from_fn(nf, nf, |p, q| {
                    let (i, j) = (free[p], free[q]);
                    a[(i, j)] + if p == q { damping * a[(i, i)].max(1e-30 * diag_max) } else { 0.0 }
                });
                let rhs = Mat::<f64>::from_fn(nf, 1, |p, _| -g[free[p]]);
                let delta = match m.llt(Side::Lower) {
                    Ok(llt) => llt.solve(&rhs),
                    Err(_) => {
                        damping *= nu;
                        nu *= 2.0;
                        if damping > 1e16 * diag_max.max(1e-300) {
                            stop = Stop::Stalled;
                            break 'outer;
                        }
                        continue;
                    }
                };
                let mut trial = u.clone();
                for (p, &j) in free.iter().enumerate() {
                    let (lo, hi) = self.bounds[j];
                    trial[j] = (u[j] + delta[(p, 0)]).clamp(lo, hi);
                }
                let step: Vec<f64> = (0..n).map(|j| trial[j] - u[j]).collect();
                let step_norm = step.iter().map(|x| x * x).sum::<f64>().sqrt();
                let u_norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
                if step_norm <= s.xtol * (u_norm + s.xtol) {
                    stop = Stop::StepSize;
                    break 'outer;
                }
                let new = self.evaluate(std::slice::from_ref(&trial))?.remove(0);
                let (r_new, c_new) = match new {
                    Ok(v) => {
                        let c = cost(&v);
                        (Some(v), c)
                    }
                    Err(_) => (None, f64::INFINITY),
                };
                // Predicted reduction of the linear model along the projected step.
                let a_step: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * step[j]).sum()).collect();
                let predicted = -(0..n).map(|j| g[j] * step[j]).sum::<f64>()
                    - 0.5 * (0..n).map(|j| step[j] * a_step[j]).sum::<f64>();
                if c_new < c
                    && let Some(r_new) = r_new
                {
                    let rho = if predicted > 0.0 { (c - c_new) / predicted } else { 1.0 };
                    damping *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                    nu = 2.0;
                    let reduction = c - c_new;
                    u = trial;
                    r = r_new;
                    c = c_new;
                    iteration += 1;
                    history.push(Iterate { start, iteration, cost: c, params: self.physical(&u) });
                    lambda = Some(damping);
                    if reduction <= s.ftol * (c + reduction) {
                        stop = Stop::CostReduction;
                        break 'outer;
                    }
                    coarse = coarse && reduction > 0.1 * (c + reduction);
                    let joined = optima
                        .iter()
                        .any(|o| (0..n).all(|j| (u[j] - o[j]).abs() <= 1e-4 * (self.bounds[j].1 - self.bounds[j].0)));
                    if joined {
                        stop = Stop::Joined;
                        break 'outer;
                    }
                    break;
                }
                damping *= nu;
                nu *= 2.0;
                if damping > 1e16 * diag_max.max(1e-300) {
                    stop = Stop::Stalled;
                    break 'outer;
                }
            }
        }
        let outcome = StartOutcome {
            start,
            initial,
            value: self.physical(&u),
            cost: c,
            stop,
            iterations: iteration,
            failure: None,
        };
        Ok((outcome, history))
    }

    /// The estimates at the optimum u with their covariance C_u = s² (JᵀJ)⁺ (J at u, the
    /// pseudo-inverse through the eigenvectors of the column-scaled JᵀJ), the correlation, the
    /// residuals, s² and the singular-value ratio; each estimate notes what makes it
    /// unidentified: a correlation above [`CORRELATION_LIMIT`] with another, an interval wider
    /// than its bounds, a near-zero singular value of the scaled Jacobian in its direction,
    /// or its being at a bound.
    #[allow(clippy::type_complexity)]
    fn uncertainty(&self, u: &[f64], initial: &[f64]) -> Result<(Vec<Estimate>, Vec<Vec<f64>>, Vec<f64>, f64, f64)> {
        let n = u.len();
        let r = self
            .evaluate(&[u.to_vec()])?
            .remove(0)
            .map_err(|e| Error::Covariance(format!("the model failed at the optimum: {e}")))?;
        let jac = self.jacobian(u, &r)?.map_err(Error::Covariance)?;
        let m = r.len();
        let dof = (m - n) as f64;
        let s2 = r.iter().map(|x| x * x).sum::<f64>() / dof;
        let norms: Vec<f64> = (0..n).map(|j| (0..m).map(|i| jac[(i, j)].powi(2)).sum::<f64>().sqrt()).collect();
        let scaled = Mat::<f64>::from_fn(m, n, |i, j| if norms[j] > 0.0 { jac[(i, j)] / norms[j] } else { 0.0 });
        let a = scaled.transpose() * &scaled;
        let eig = a.self_adjoint_eigen(Side::Lower).map_err(|e| Error::Covariance(format!("{e:?}")))?;
        let values: Vec<f64> = (0..n).map(|k| eig.S()[k]).collect();
        let vectors = eig.U();
        let largest = values.iter().copied().fold(0.0, f64::max);
        let singular_ratio = (values.iter().copied().fold(f64::INFINITY, f64::min).max(0.0) / largest).sqrt();
        // C_u = s² D (A_s)⁺ D with D = diag(1 / |J_j|).
        let mut cov = vec![vec![0.0; n]; n];
        let mut weak = vec![false; n];
        for k in 0..n {
            let ratio = (values[k].max(0.0) / largest).sqrt();
            if ratio < SINGULAR_LIMIT {
                for j in 0..n {
                    if vectors[(j, k)].abs() > 0.3 {
                        weak[j] = true;
                    }
                }
                continue;
            }
            for i in 0..n {
                for j in 0..n {
                    cov[i][j] += vectors[(i, k)] * vectors[(j, k)] / values[k];
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                cov[i][j] *= s2 / (norms[i] * norms[j]);
            }
        }
        let sigma: Vec<f64> = (0..n).map(|j| cov[j][j].max(0.0).sqrt()).collect();
        let correlation: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if i == j { 1.0 } else { cov[i][j] / (sigma[i] * sigma[j]).max(f64::MIN_POSITIVE) })
                    .collect()
            })
            .collect();
        let estimates = (0..n)
            .map(|j| {
                let p = &self.params[j];
                let (lo, hi) = self.bounds[j];
                let value = p.to_p(u[j]);
                let mut notes = Vec::new();
                if weak[j] || norms[j] == 0.0 {
                    notes.push(format!(
                        "not identified: the scaled Jacobian has a singular value below {SINGULAR_LIMIT:e} of its largest in this parameter's direction (the data do not determine it)"
                    ));
                }
                for (i, other) in self.params.iter().enumerate() {
                    if i != j && correlation[j][i].abs() > CORRELATION_LIMIT {
                        notes.push(format!(
                            "not identified apart from `{}`: correlation {:.3} (above {CORRELATION_LIMIT})",
                            other.name, correlation[j][i]
                        ));
                    }
                }
                if 2.0 * Z95 * sigma[j] > hi - lo {
                    notes.push("not identified: its 95 % interval is wider than its bounds".to_string());
                }
                let at_bound = (u[j] - lo).abs() <= 1e-9 * (hi - lo) || (hi - u[j]).abs() <= 1e-9 * (hi - lo);
                if at_bound {
                    notes.push("at its bound: the fit wants a value beyond it; the interval assumes an interior optimum".to_string());
                }
                // A direction the data do not determine has no finite error: its interval is
                // the bounds.
                let (ci_lo, ci_hi, std_error) = if weak[j] || norms[j] == 0.0 {
                    (p.lower, p.upper, f64::INFINITY)
                } else {
                    let std_error = if p.log { value * sigma[j] } else { sigma[j] };
                    (p.to_p(u[j] - Z95 * sigma[j]), p.to_p(u[j] + Z95 * sigma[j]), std_error)
                };
                Estimate {
                    name: p.name.clone(),
                    initial: initial[j],
                    value,
                    std_error,
                    ci95_low: ci_lo,
                    ci95_high: ci_hi,
                    at_bound,
                    notes,
                }
            })
            .collect();
        Ok((estimates, correlation, r, s2, singular_ratio))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(p: &[f64]) -> std::result::Result<Vec<f64>, String> {
        Ok((0..5).map(|i| p[0] * i as f64 - 2.0 * i as f64).collect())
    }

    fn parameter(lower: f64, upper: f64, log: bool, initial: Option<f64>) -> Parameter {
        Parameter { name: "a".into(), lower, upper, log, initial }
    }

    /// Bounds that are not a range, a log parameter without a positive lower bound, an
    /// initial value outside its bounds, and fewer residuals than parameters are refused with
    /// the values that make them so.
    #[test]
    fn problems_that_are_not_one_are_refused() {
        let s = Settings::default();
        let e = |p: Parameter| fit(&line, &[p], &s).unwrap_err();
        assert!(matches!(e(parameter(2.0, 1.0, false, None)), Error::Bounds { lower: 2.0, upper: 1.0, .. }));
        assert!(matches!(e(parameter(0.0, 1.0, true, None)), Error::LogBound { lower: 0.0, .. }));
        assert!(matches!(e(parameter(0.0, 1.0, false, Some(3.0))), Error::Initial { initial: 3.0, .. }));
        let one = |p: &[f64]| -> std::result::Result<Vec<f64>, String> { Ok(vec![p[0]]) };
        let e = fit(&one, &[parameter(0.0, 1.0, false, None)], &s).unwrap_err();
        assert_eq!(e, Error::TooFewResiduals { residuals: 1, parameters: 1 });
    }

    /// A linear model is fitted exactly (a = 2, within the stopping rules), and a model that
    /// fails everywhere fails every start with its reason.
    #[test]
    fn linear_model_and_failing_model() {
        let s = Settings::default();
        let f = fit(&line, &[parameter(-10.0, 10.0, false, Some(0.0))], &s).unwrap();
        assert!(f.converged() && (f.estimates[0].value - 2.0).abs() < 1e-9, "{:?}", f.estimates);
        let broken = |_: &[f64]| -> std::result::Result<Vec<f64>, String> { Err("diverged".into()) };
        let e = fit(&broken, &[parameter(0.0, 1.0, false, None)], &s).unwrap_err();
        assert!(matches!(e, Error::AllStartsFailed { ref reason, .. } if reason.contains("diverged")), "{e:?}");
    }

    #[test]
    fn phases_wrap_into_minus_pi_to_pi() {
        use super::super::objective::wrap;
        use std::f64::consts::PI;
        for (x, w) in [(0.1, 0.1), (2.0 * PI + 0.1, 0.1), (-PI, PI), (PI, PI), (3.0 * PI, PI), (-0.5, -0.5)] {
            assert!((wrap(x) - w).abs() < 1e-12, "wrap({x}) = {}", wrap(x));
        }
    }
}
