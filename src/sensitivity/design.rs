//! Sensitivity designs: the points at which a study's cases are placed so that the effect of
//! each factor on every summary can be estimated afterwards.
//!
//! - **One at a time** around the base: for each factor a step down and up (central
//!   differences, x0 (1 ± s) or x0 ± h), or given levels; the local derivative dy/dx and the
//!   elasticity (x0 / y0) dy/dx follow.
//! - **Morris** (Morris, Technometrics 33 (1991) 161): `r` trajectories on a grid of `p` levels
//!   of the unit hypercube, each changing one factor at a time by Delta = p / (2 (p - 1)), in a
//!   random order and direction: B* = (J x* + (Delta / 2) [(2B - J) D* + J]) P*, with x* drawn
//!   from {0, 1/(p-1), ..., 1 - Delta}. The elementary effects EE_i = (y(x + Delta e_i) - y(x))
//!   / Delta give mu, mu* (Campolongo, Cariboni & Saltelli, Environ. Model. Softw. 22 (2007)
//!   1509) and sigma.
//! - **Sobol'** indices by Saltelli's scheme (Saltelli et al., Comput. Phys. Commun. 181 (2010)
//!   259): matrices A and B of N points each from a 2k-dimensional Sobol' sequence (Owen
//!   scrambled with the seed: Burley, JCGT 9 (2020) 4), and the k matrices AB_i (A with column
//!   i from B): N (k + 2) points, from which the first-order and total indices are estimated.
//!
//! Unit coordinates u in [0, 1] map to a factor's values linearly, geometrically (log scale),
//! by rounding (integer parameters) or onto a list of given values (equal bins).

use crate::model::schema::Value;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How a factor's unit coordinate becomes a parameter value.
#[derive(Debug, Clone, PartialEq)]
pub enum Mapping {
    /// from + u (to - from).
    Linear { from: f64, to: f64 },
    /// from (to / from)^u.
    Log { from: f64, to: f64 },
    /// round(from + u (to - from)), for an integer parameter.
    Integer { from: i64, to: i64 },
    /// values[floor(u n)] (the last for u = 1): discrete levels in equal bins.
    Values(Vec<Value>),
}

impl Mapping {
    /// The value at unit coordinate `u`.
    pub fn value(&self, u: f64) -> Value {
        match self {
            Mapping::Linear { from, to } => Value::Real(from + u * (to - from)),
            Mapping::Log { from, to } => Value::Real(from * (to / from).powf(u)),
            Mapping::Integer { from, to } => Value::Int((*from as f64 + u * (to - from) as f64).round() as i64),
            Mapping::Values(v) => v[((u * v.len() as f64).floor() as usize).min(v.len() - 1)].clone(),
        }
    }

    /// The step from unit coordinate `a` to `b` actually taken, as a fraction of the range:
    /// b - a for a continuous factor; (round(b) - round(a)) / (to - from) for an integer one
    /// (levels 1, 2, 2, 3 of `{from: 1, to: 3}` on four levels take steps 1/2, 0, 1/2, not the
    /// nominal 1/3 of the grid); the difference of the bins over (n - 1) for n given values.
    /// A Morris elementary effect divides by this step (Morris 1991 defines it on the values
    /// the model sees), and a step of 0 is not an effect.
    pub fn taken(&self, a: f64, b: f64) -> f64 {
        match self {
            Mapping::Linear { .. } | Mapping::Log { .. } => b - a,
            Mapping::Integer { from, to } => match (self.value(a), self.value(b)) {
                (Value::Int(x), Value::Int(y)) => (y - x) as f64 / (to - from) as f64,
                _ => unreachable!("an integer mapping gives integers"),
            },
            Mapping::Values(v) => {
                let n = v.len();
                let bin = |u: f64| ((u * n as f64).floor() as usize).min(n - 1) as f64;
                (bin(b) - bin(a)) / (n - 1) as f64
            }
        }
    }

    /// The distinct values the `levels` grid points i / (levels - 1) of Morris's grid map to,
    /// in grid order (fewer than `levels` when an integer range or a list of values is too
    /// short for the grid: some steps then move nothing).
    pub fn grid_values(&self, levels: usize) -> Vec<Value> {
        let mut out: Vec<Value> = Vec::new();
        for i in 0..levels {
            let v = self.value(i as f64 / (levels as f64 - 1.0));
            if out.last() != Some(&v) {
                out.push(v);
            }
        }
        out
    }

    /// The value as a number, for the design table (`None` for a choice or a list of texts).
    pub fn number(&self, u: f64) -> Option<f64> {
        match self.value(u) {
            Value::Real(x) => Some(x),
            Value::Int(i) => Some(i as f64),
            _ => None,
        }
    }
}

/// A factor of a Morris or Sobol' design.
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    /// Parameter path (or a name, for designs evaluated outside a study).
    pub name: String,
    pub mapping: Mapping,
}

/// A factor of a one-at-a-time design: the levels it takes (the base value is the centre).
#[derive(Debug, Clone, PartialEq)]
pub struct OatFactor {
    pub name: String,
    pub levels: Vec<Value>,
}

/// What a design point is for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Role {
    /// The base case (`factor: None`), or a level of factor `factor`: `level` counts from 0
    /// in the order given (for a step: 0 down, 1 up).
    Oat { factor: Option<usize>, level: usize },
    /// Step `step` (0..=k) of trajectory `trajectory`; from step 1 on, `factor` is the one
    /// changed from the previous point by `delta` (unit coordinates), which moved its value by
    /// `taken` of its range ([`Mapping::taken`]: `delta` itself for a continuous factor, the
    /// rounded step for an integer one, 0 where two levels round to one value).
    Morris { trajectory: usize, step: usize, factor: Option<usize>, delta: f64, taken: f64 },
    /// Row `sample` of A, of B, or of AB_i.
    Sobol { matrix: Matrix, sample: usize },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    A,
    B,
    /// A with the column of factor i taken from B.
    Ab(usize),
}

/// One design point: its unit coordinates (empty for one-at-a-time designs) and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub role: Role,
    pub unit: Vec<f64>,
    pub values: Vec<Value>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Oat,
    Morris,
    Sobol,
}

impl Method {
    pub const NAMES: [&'static str; 3] = ["oat", "morris", "sobol"];
    pub const ALL: [Method; 3] = [Method::Oat, Method::Morris, Method::Sobol];

    pub fn name(self) -> &'static str {
        match self {
            Method::Oat => "oat",
            Method::Morris => "morris",
            Method::Sobol => "sobol",
        }
    }

    /// The method a name of [`Self::NAMES`] gives; `None` for any other text.
    pub fn from_name(name: &str) -> Option<Method> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The index factors are ranked by, largest first: the column of `sensitivity.parquet`,
    /// whether its magnitude counts, and a label with its unit. One at a time: |elasticity|;
    /// Morris: mu* over the output's range; Sobol': the total index S_T.
    pub fn ranking(self) -> Ranking {
        match self {
            Method::Oat => {
                Ranking { column: "elasticity", magnitude: true, label: "|elasticity| [-]", short: "|elasticity|" }
            }
            Method::Morris => Ranking {
                column: "mu_star_normalised",
                magnitude: false,
                label: "mu* over the output's range [-]",
                short: "mu*/range",
            },
            Method::Sobol => {
                Ranking { column: "st", magnitude: false, label: "total Sobol' index S_T [-]", short: "ST" }
            }
        }
    }
}

/// How the factors of a sensitivity table are ranked ([`Method::ranking`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ranking {
    pub column: &'static str,
    /// Rank by the absolute value.
    pub magnitude: bool,
    pub label: &'static str,
    /// The column header of the ranking in `study summary`.
    pub short: &'static str,
}

/// A generated design: the factors (by name) and the points, in design order.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub method: Method,
    pub factors: Vec<String>,
    /// Morris: the number of grid levels p.
    pub levels: Option<usize>,
    pub points: Vec<Point>,
}

/// Morris's grid step Delta = p / (2 (p - 1)) for `levels` = p (even).
pub fn morris_delta(levels: usize) -> f64 {
    levels as f64 / (2.0 * (levels as f64 - 1.0))
}

/// `trajectories` Morris trajectories of k + 1 points on a `levels`-level grid (Morris 1991,
/// the randomized B* of the module documentation), seeded.
pub fn morris(factors: &[Factor], trajectories: usize, levels: usize, seed: u64) -> Design {
    let k = factors.len();
    let delta = morris_delta(levels);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // x* from {0, 1/(p-1), ..., 1 - Delta}: p/2 grid values for even p.
    let starts = levels / 2;
    let mut points = Vec::with_capacity(trajectories * (k + 1));
    for trajectory in 0..trajectories {
        let base: Vec<f64> = (0..k).map(|_| rng.random_range(0..starts) as f64 / (levels as f64 - 1.0)).collect();
        let up: Vec<bool> = (0..k).map(|_| rng.random_bool(0.5)).collect();
        let mut order: Vec<usize> = (0..k).collect();
        order.shuffle(&mut rng);
        // Row 0: x* where the factor moves up, x* + Delta where it moves down.
        let mut x: Vec<f64> = (0..k).map(|i| if up[i] { base[i] } else { base[i] + delta }).collect();
        let point = |x: &[f64], step, factor, delta, taken| Point {
            role: Role::Morris { trajectory, step, factor, delta, taken },
            unit: x.to_vec(),
            values: factors.iter().zip(x).map(|(f, &u)| f.mapping.value(u)).collect(),
        };
        points.push(point(&x, 0, None, 0.0, 0.0));
        for (step, &i) in order.iter().enumerate() {
            let d = if up[i] { delta } else { -delta };
            let before = x[i];
            x[i] = if up[i] { base[i] + delta } else { base[i] };
            let taken = factors[i].mapping.taken(before, x[i]);
            points.push(point(&x, step + 1, Some(i), d, taken));
        }
    }
    Design {
        method: Method::Morris,
        factors: factors.iter().map(|f| f.name.clone()).collect(),
        levels: Some(levels),
        points,
    }
}

/// Saltelli's design of N (k + 2) points: A, B and every AB_i, from a 2k-dimensional
/// Owen-scrambled Sobol' sequence seeded by `seed` (dimensions 0..k make A, k..2k make B).
pub fn sobol(factors: &[Factor], samples: usize, seed: u64) -> Design {
    let k = factors.len();
    let seed = (seed ^ (seed >> 32)) as u32;
    let draw = |j: usize, d: usize| f64::from(sobol_burley::sample(j as u32, d as u32, seed));
    let mut points = Vec::with_capacity(samples * (k + 2));
    let values = |u: &[f64]| factors.iter().zip(u).map(|(f, &u)| f.mapping.value(u)).collect();
    for sample in 0..samples {
        let a: Vec<f64> = (0..k).map(|d| draw(sample, d)).collect();
        let b: Vec<f64> = (0..k).map(|d| draw(sample, k + d)).collect();
        points.push(Point { role: Role::Sobol { matrix: Matrix::A, sample }, values: values(&a), unit: a.clone() });
        for i in 0..k {
            let mut ab = a.clone();
            ab[i] = b[i];
            points.push(Point { role: Role::Sobol { matrix: Matrix::Ab(i), sample }, values: values(&ab), unit: ab });
        }
        points.push(Point { role: Role::Sobol { matrix: Matrix::B, sample }, values: values(&b), unit: b });
    }
    Design { method: Method::Sobol, factors: factors.iter().map(|f| f.name.clone()).collect(), levels: None, points }
}

/// The base point and every level of every factor, the others at their base values.
pub fn one_at_a_time(factors: &[OatFactor], base: &[Value]) -> Design {
    let mut points =
        vec![Point { role: Role::Oat { factor: None, level: 0 }, unit: Vec::new(), values: base.to_vec() }];
    for (i, f) in factors.iter().enumerate() {
        for (level, v) in f.levels.iter().enumerate() {
            let mut values = base.to_vec();
            values[i] = v.clone();
            points.push(Point { role: Role::Oat { factor: Some(i), level }, unit: Vec::new(), values });
        }
    }
    Design { method: Method::Oat, factors: factors.iter().map(|f| f.name.clone()).collect(), levels: None, points }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_factors(k: usize) -> Vec<Factor> {
        (0..k).map(|i| Factor { name: format!("x{i}"), mapping: Mapping::Linear { from: 0.0, to: 1.0 } }).collect()
    }

    /// Morris (1991): each trajectory has k + 1 points on the p-level grid, consecutive points
    /// differ in exactly one factor by ±Delta, and every factor changes once per trajectory.
    #[test]
    fn morris_trajectories_change_one_factor_by_delta() {
        let (k, r, p) = (5, 20, 4);
        let d = morris(&unit_factors(k), r, p, 7);
        assert_eq!(d.points.len(), r * (k + 1));
        let delta = morris_delta(p);
        for t in d.points.chunks(k + 1) {
            let mut changed = vec![0; k];
            for pair in t.windows(2) {
                let diff: Vec<usize> = (0..k).filter(|&i| pair[0].unit[i] != pair[1].unit[i]).collect();
                assert_eq!(diff.len(), 1);
                let i = diff[0];
                changed[i] += 1;
                let Role::Morris { factor, delta: step, .. } = pair[1].role else { panic!() };
                assert_eq!(factor, Some(i));
                assert!((pair[1].unit[i] - pair[0].unit[i] - step).abs() < 1e-15);
                assert!((step.abs() - delta).abs() < 1e-15);
            }
            assert_eq!(changed, vec![1; k]);
            for x in t.iter().flat_map(|p| &p.unit) {
                let level = x * (p as f64 - 1.0);
                assert!((level - level.round()).abs() < 1e-12 && (0.0..=1.0).contains(x), "{x}");
            }
        }
        assert_eq!(d, morris(&unit_factors(k), r, p, 7), "seeded");
        assert_ne!(d, morris(&unit_factors(k), r, p, 8));
    }

    /// Saltelli (2010): AB_i equals A but in column i, which is B's; the points fill the cube
    /// (each coordinate's mean over 256 points within 0.01 of 1/2, a Sobol' net's uniformity).
    #[test]
    fn saltelli_design_takes_one_column_from_b() {
        let (k, n) = (3, 256);
        let d = sobol(&unit_factors(k), n, 1);
        assert_eq!(d.points.len(), n * (k + 2));
        for chunk in d.points.chunks(k + 2) {
            let (a, b) = (&chunk[0].unit, &chunk[k + 1].unit);
            for i in 0..k {
                let ab = &chunk[1 + i].unit;
                assert_eq!(
                    chunk[1 + i].role,
                    Role::Sobol {
                        matrix: Matrix::Ab(i),
                        sample: match chunk[0].role {
                            Role::Sobol { sample, .. } => sample,
                            _ => unreachable!(),
                        }
                    }
                );
                for j in 0..k {
                    assert_eq!(ab[j], if j == i { b[j] } else { a[j] });
                }
            }
        }
        for d_ in 0..k {
            let mean: f64 = d.points.iter().step_by(k + 2).map(|p| p.unit[d_]).sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() < 0.01, "{mean}");
        }
    }

    /// The step taken (Morris 1991: the effect is the change of the output over the change of
    /// the factor's value): continuous factors take the grid's step; the integer range 1..3 on
    /// four levels takes 1, 2, 2, 3, so steps of 1/2, 0 and 1/2 of the range, not 1/3.
    #[test]
    fn integer_levels_take_their_rounded_step() {
        let lin = Mapping::Linear { from: 0.0, to: 10.0 };
        assert_eq!(lin.taken(0.0, 2.0 / 3.0), 2.0 / 3.0);
        let int = Mapping::Integer { from: 1, to: 3 };
        let grid: Vec<f64> = (0..4).map(|i| i as f64 / 3.0).collect();
        assert_eq!(int.taken(grid[0], grid[1]), 0.5);
        assert_eq!(int.taken(grid[1], grid[2]), 0.0);
        assert_eq!(int.taken(grid[2], grid[3]), 0.5);
        assert_eq!(int.taken(grid[3], grid[1]), -0.5);
        assert_eq!(int.grid_values(4), vec![Value::Int(1), Value::Int(2), Value::Int(3)]);
        assert_eq!(Mapping::Integer { from: 1, to: 4 }.grid_values(4).len(), 4);
        let v = Mapping::Values(vec![Value::Text("a".into()), Value::Text("b".into()), Value::Text("c".into())]);
        assert_eq!(v.taken(0.0, 1.0), 1.0);
        assert_eq!(v.taken(0.0, 0.5), 0.5);
        // Every step of a design over integer levels records its rounded step.
        let f = [Factor { name: "n".into(), mapping: int }];
        for p in &morris(&f, 20, 4, 3).points {
            if let Role::Morris { factor: Some(_), delta, taken, .. } = p.role {
                assert!(taken.abs() <= delta.abs() && (taken == 0.0 || taken.abs() == 0.5), "{delta} {taken}");
            }
        }
    }

    /// The mappings: linear and log ends, rounding of integers, equal bins of given values.
    #[test]
    fn unit_coordinates_map_to_values() {
        assert_eq!(Mapping::Linear { from: 2.0, to: 4.0 }.value(0.25), Value::Real(2.5));
        let Value::Real(g) = (Mapping::Log { from: 1.0, to: 100.0 }).value(0.5) else { panic!() };
        assert!((g - 10.0).abs() < 1e-12);
        assert_eq!(Mapping::Integer { from: 2, to: 8 }.value(0.5), Value::Int(5));
        let v = Mapping::Values(vec![Value::Text("low".into()), Value::Text("high".into())]);
        assert_eq!(v.value(0.49), Value::Text("low".into()));
        assert_eq!(v.value(1.0), Value::Text("high".into()));
    }
}
