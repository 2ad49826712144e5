//! The bogie of thesis section 3.3.2 (Figure 2.6, Table 3.2): two wheelsets (vertical
//! displacements z1, z2) under a rigid frame (bounce zf, pitch thf), primary suspension
//! (spring k and dashpot c per wheelset) at x = ±l_b/2 from the frame centre; the car body's
//! share of the load is a constant force on the frame. x is along the track, wheelset 1 leads.

pub use crate::model::vehicle::Bogie;
use faer::Mat;

pub type Mat4 = [[f64; 4]; 4];

/// A vehicle for the coupled integrator ([`super::interaction`]): a linear system
/// M z'' + C z' + K z = f_ext - Σ_i F_i e_i in its own DOFs z (vertical, positive downwards),
/// whose first `wheelsets()` DOFs are the wheelsets, each in contact with the rail through a
/// Hertz spring; F_i are the contact forces. Any number of wheelsets: nothing downstream
/// assumes two.
pub trait Vehicle {
    /// x of each wheelset relative to the vehicle's reference point [m], along the direction
    /// of travel (the leading wheelset first).
    fn wheelset_offsets(&self) -> Vec<f64>;
    /// Mass, stiffness and damping matrices over all DOFs, the wheelsets first.
    fn mass(&self) -> Mat<f64>;
    fn stiffness(&self) -> Mat<f64>;
    fn damping(&self) -> Mat<f64>;
    /// Constant external forces on the DOFs (gravity, car-body loads) [N].
    fn external_forces(&self) -> Vec<f64>;
    /// The static load of each wheel on the rail [N] (their sum balances `external_forces`).
    fn static_wheel_loads(&self) -> Vec<f64>;
    /// Number of wheelsets.
    fn wheelsets(&self) -> usize {
        self.wheelset_offsets().len()
    }
}

fn to_mat(m: &Mat4) -> Mat<f64> {
    Mat::from_fn(4, 4, |i, j| m[i][j])
}

impl Bogie {
    /// Constant car-body force on the frame [N], chosen so that each wheel carries the static
    /// wheel load: 2 Q - g (2 m_w + m_f).
    pub fn body_force(&self) -> f64 {
        2.0 * self.static_wheel_load() - self.gravity * (2.0 * self.wheelset_mass + self.frame_mass)
    }

    /// Mass matrix for (z1, z2, zf, thf).
    pub fn mass4(&self) -> Mat4 {
        let mut m = [[0.0; 4]; 4];
        m[0][0] = self.wheelset_mass;
        m[1][1] = self.wheelset_mass;
        m[2][2] = self.frame_mass;
        m[3][3] = self.frame_pitch_inertia;
        m
    }

    /// Suspension matrix for coefficient `s` (stiffness or damping): the spring of wheelset i
    /// acts on z_i - (zf + a_i thf), a_1 = +l_b/2 (leading), a_2 = -l_b/2.
    fn suspension(&self, s: f64) -> Mat4 {
        let a = 0.5 * self.wheelset_spacing;
        let mut m = [[0.0; 4]; 4];
        for (i, arm) in [(0, a), (1, -a)] {
            let g = {
                let mut g = [0.0; 4];
                g[i] = 1.0;
                g[2] = -1.0;
                g[3] = -arm;
                g
            };
            for r in 0..4 {
                for c in 0..4 {
                    m[r][c] += s * g[r] * g[c];
                }
            }
        }
        m
    }

    pub fn stiffness4(&self) -> Mat4 {
        self.suspension(self.suspension_stiffness)
    }
    pub fn damping4(&self) -> Mat4 {
        self.suspension(self.suspension_damping)
    }

    /// External forces on (z1, z2, zf, thf), z positive downwards: gravity and the body force.
    pub fn external_forces4(&self) -> [f64; 4] {
        let g = self.gravity;
        [self.wheelset_mass * g, self.wheelset_mass * g, self.frame_mass * g + self.body_force(), 0.0]
    }
}

/// The bogie of Table 3.2: DOFs (z1, z2, zf, thf), wheelsets at ±l_b/2 from the frame centre.
impl Vehicle for Bogie {
    fn wheelset_offsets(&self) -> Vec<f64> {
        vec![0.5 * self.wheelset_spacing, -0.5 * self.wheelset_spacing]
    }
    fn mass(&self) -> Mat<f64> {
        to_mat(&self.mass4())
    }
    fn stiffness(&self) -> Mat<f64> {
        to_mat(&self.stiffness4())
    }
    fn damping(&self) -> Mat<f64> {
        to_mat(&self.damping4())
    }
    fn external_forces(&self) -> Vec<f64> {
        self.external_forces4().to_vec()
    }
    fn static_wheel_loads(&self) -> Vec<f64> {
        vec![self.static_wheel_load(); 2]
    }
}

/// The vehicle of a case: the bogie alone, or `train.bogies` of them in a row.
pub fn of_train(bogie: &Bogie, train: &crate::model::vehicle::Train) -> Box<dyn Vehicle> {
    if train.bogies <= 1 {
        return Box::new(bogie.clone());
    }
    Box::new(Bogies { bogies: vec![bogie.clone(); train.bogies], centres: train.centres() })
}

/// Several bogies in a row that share no spring, each carrying its own car-body load: the two
/// bogies of a car, or the adjacent bogies of two coupled cars, with the car bodies' share as
/// constant forces. `centres` are the bogie centres relative to the vehicle's reference point
/// (leading first). DOFs: the wheelsets of all bogies in order, then each bogie's (zf, thf).
#[derive(Debug, Clone, PartialEq)]
pub struct Bogies {
    pub bogies: Vec<Bogie>,
    pub centres: Vec<f64>,
}

impl Bogies {
    /// The index in the whole vehicle of DOF `k` of bogie `b` (k as in [`Bogie::mass4`]).
    fn dof(&self, b: usize, k: usize) -> usize {
        if k < 2 { 2 * b + k } else { 2 * self.bogies.len() + 2 * b + (k - 2) }
    }

    fn assemble(&self, part: impl Fn(&Bogie) -> Mat4) -> Mat<f64> {
        let n = 4 * self.bogies.len();
        let mut m = Mat::zeros(n, n);
        for (b, bogie) in self.bogies.iter().enumerate() {
            let p = part(bogie);
            for i in 0..4 {
                for j in 0..4 {
                    m[(self.dof(b, i), self.dof(b, j))] += p[i][j];
                }
            }
        }
        m
    }
}

impl Vehicle for Bogies {
    fn wheelset_offsets(&self) -> Vec<f64> {
        assert_eq!(self.bogies.len(), self.centres.len(), "one centre per bogie");
        let centres = self.bogies.iter().zip(&self.centres);
        centres.flat_map(|(b, &c)| b.wheelset_offsets().into_iter().map(move |o| c + o)).collect()
    }
    fn mass(&self) -> Mat<f64> {
        self.assemble(Bogie::mass4)
    }
    fn stiffness(&self) -> Mat<f64> {
        self.assemble(Bogie::stiffness4)
    }
    fn damping(&self) -> Mat<f64> {
        self.assemble(Bogie::damping4)
    }
    fn external_forces(&self) -> Vec<f64> {
        let mut f = vec![0.0; 4 * self.bogies.len()];
        for (b, bogie) in self.bogies.iter().enumerate() {
            for (k, v) in bogie.external_forces4().into_iter().enumerate() {
                f[self.dof(b, k)] += v;
            }
        }
        f
    }
    fn static_wheel_loads(&self) -> Vec<f64> {
        self.bogies.iter().flat_map(|b| b.static_wheel_loads()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Static equilibrium of the bogie on rigid supports (wheelsets held, z1 = z2 = 0): the
    /// suspension carries frame weight plus body force equally, no pitch; then each wheel
    /// carries Q = axle load g / 2 = 83.39 kN (thesis Table 3.2).
    #[test]
    fn static_loads_and_equilibrium() {
        let b = Bogie::default();
        assert!((b.static_wheel_load() - 83_385.0).abs() < 1.0);
        let k = b.stiffness4();
        let f = b.external_forces4();
        // Frame DOFs free (2x2 system), wheelsets fixed at 0.
        let (a11, a12, a22) = (k[2][2], k[2][3], k[3][3]);
        let det = a11 * a22 - a12 * a12;
        let zf = (a22 * f[2] - a12 * f[3]) / det;
        let thf = (a11 * f[3] - a12 * f[2]) / det;
        assert!(thf.abs() < 1e-15);
        // Wheel reaction = wheelset weight + suspension force on it.
        for i in 0..2 {
            let suspension = -(k[i][2] * zf + k[i][3] * thf);
            let reaction = f[i] + suspension;
            assert!((reaction - b.static_wheel_load()).abs() < 1e-6 * reaction, "wheel {i}: {reaction}");
        }
        // Symmetric, and rigid bounce of the whole bogie stretches no spring.
        let ones = [1.0, 1.0, 1.0, 0.0];
        for r in 0..4 {
            assert!((0..4).map(|c| k[r][c] * ones[c]).sum::<f64>().abs() < 1e-6);
            for c in 0..4 {
                assert_eq!(k[r][c], k[c][r]);
            }
        }
    }
}
