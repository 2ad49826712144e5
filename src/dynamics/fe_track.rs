//! The 2D FE track as a [`TrackStep`] for the direct Newmark integrator: the effective matrix
//! K + a0 M + a1 C is factored once; each step solves for the force-free prediction and the
//! responses to unit forces at the two contact points (beam shape functions, thesis eq. 2.9).

use super::interaction::{Newmark, TrackStep};
use crate::analysis::TrackModel2d;
use crate::analysis::model2d::{Line, PointOperator, apply};
use crate::error::Result;
use crate::solve::statics::StaticSolver;
use faer::Mat;
use faer::sparse::SparseColMat;

pub struct FeTrack<'a> {
    model: &'a TrackModel2d,
    newmark: Newmark,
    effective: StaticSolver,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// Of the current step: force-free prediction, unit-force responses, contact operators.
    prediction: Mat<f64>,
    ops: [PointOperator; 2],
}

impl<'a> FeTrack<'a> {
    pub fn new(model: &'a TrackModel2d, dt: f64) -> Result<Self> {
        let s = &model.system;
        let newmark = Newmark::average_acceleration(dt);
        let (k, c, m) = (s.stiffness.val(), s.damping.val(), s.mass.val());
        let values: Vec<f64> = (0..k.len()).map(|i| k[i] + newmark.a0 * m[i] + newmark.a1 * c[i]).collect();
        let symbolic =
            s.stiffness.symbolic().to_owned().map_err(|e| crate::error::Error::Assembly(format!("{e:?}")))?;
        let effective = StaticSolver::new(&SparseColMat::new(symbolic, values))?;
        let n = s.n();
        Ok(FeTrack {
            model,
            newmark,
            effective,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            prediction: Mat::zeros(n, 3),
            ops: [Vec::new(), Vec::new()],
        })
    }

    fn operators(&self, x: &[f64; 2]) -> Result<[PointOperator; 2]> {
        Ok([self.model.point(Line::Rail, x[0])?, self.model.point(Line::Rail, x[1])?])
    }
}

impl TrackStep for FeTrack<'_> {
    fn equilibrium(&mut self, x: &[f64; 2], loads: &[f64; 2]) -> Result<[f64; 2]> {
        let ops = self.operators(x)?;
        let n = self.u.len();
        let mut rhs = Mat::<f64>::zeros(n, 1);
        for (op, load) in ops.iter().zip(loads) {
            for &(eq, c) in op {
                rhs[(eq, 0)] += c * load;
            }
        }
        let u = StaticSolver::new(&self.model.system.stiffness)?.solve(&rhs);
        self.u = (0..n).map(|i| u[(i, 0)]).collect();
        self.v.fill(0.0);
        self.a.fill(0.0);
        let w = [apply(&ops[0], |eq| self.u[eq]), apply(&ops[1], |eq| self.u[eq])];
        self.ops = ops;
        Ok(w)
    }

    fn predict(&mut self, x: &[f64; 2]) -> Result<([f64; 2], [[f64; 2]; 2])> {
        let s = &self.model.system;
        let (hm, hc) = self.newmark.history(&self.u, &self.v, &self.a);
        let n = self.u.len();
        let to_mat = |v: &[f64]| Mat::<f64>::from_fn(n, 1, |i, _| v[i]);
        let r = &s.mass * to_mat(&hm) + &s.damping * to_mat(&hc);
        self.ops = self.operators(x)?;
        let mut rhs = Mat::<f64>::zeros(n, 3);
        for i in 0..n {
            rhs[(i, 0)] = r[(i, 0)];
        }
        for (j, op) in self.ops.iter().enumerate() {
            for &(eq, c) in op {
                rhs[(eq, j + 1)] += c;
            }
        }
        self.prediction = self.effective.solve(&rhs);
        let p = &self.prediction;
        let w0 = [apply(&self.ops[0], |eq| p[(eq, 0)]), apply(&self.ops[1], |eq| p[(eq, 0)])];
        let g = std::array::from_fn(|i| std::array::from_fn(|j| apply(&self.ops[i], |eq| p[(eq, j + 1)])));
        Ok((w0, g))
    }

    fn commit(&mut self, f: &[f64; 2]) -> [f64; 2] {
        let p = &self.prediction;
        let u_new: Vec<f64> = (0..self.u.len()).map(|i| p[(i, 0)] + f[0] * p[(i, 1)] + f[1] * p[(i, 2)]).collect();
        self.newmark.update(&u_new, &mut self.u, &mut self.v, &mut self.a);
        [apply(&self.ops[0], |eq| self.u[eq]), apply(&self.ops[1], |eq| self.u[eq])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::interaction::{RunSettings, run};
    use crate::dynamics::vehicle::Bogie;
    use crate::model::track2d::Track2d;

    /// At walking speed on a smooth rail the contact forces stay at the static wheel load and the
    /// rail deflection under each wheel equals the static deflection under both wheel loads at
    /// that position, from the static analysis of the first issue (Cholesky of K, independent
    /// of the integrator).
    #[test]
    fn low_speed_limit_is_the_static_solution() {
        let model = TrackModel2d::new(&Track2d::default()).unwrap();
        let bogie = Bogie::default();
        let (dt, speed) = (2e-3, 0.5);
        let s = RunSettings { speed, start: 39.0, distance: 0.65, dt, hertz_constant: 93e9 };
        let mut track = FeTrack::new(&model, dt).unwrap();
        let h = run(&mut track, &bogie, &s, &|_| 0.0).unwrap();
        let q = bogie.static_wheel_load();
        for i in 0..2 {
            for f in &h.force[i] {
                assert!((f - q).abs() < 2e-3 * q, "wheel {i}: {f} vs {q}");
            }
        }
        let last = h.t.len() - 1;
        let x = [h.x[0][last], h.x[1][last]];
        let ops = [model.point(Line::Rail, x[0]).unwrap(), model.point(Line::Rail, x[1]).unwrap()];
        let mut rhs = Mat::<f64>::zeros(model.system.n(), 1);
        for op in &ops {
            for &(eq, c) in op {
                rhs[(eq, 0)] += c * q;
            }
        }
        let u = StaticSolver::new(&model.system.stiffness).unwrap().solve(&rhs);
        for i in 0..2 {
            let w = apply(&ops[i], |eq| u[(eq, 0)]);
            assert!((h.rail[i][last] - w).abs() < 2e-3 * w, "wheel {i}: {} vs static {w}", h.rail[i][last]);
        }
    }
}
