//! The bogie of thesis section 3.3.2 (Figure 2.6, Table 3.2): two wheelsets (vertical
//! displacements z1, z2) under a rigid frame (bounce zf, pitch thf), primary suspension
//! (spring k and dashpot c per wheelset) at x = ±l_b/2 from the frame centre; the car body's
//! share of the load is a constant force on the frame. x is along the track, wheelset 1 leads.

pub use crate::model::vehicle::Bogie;

pub type Mat4 = [[f64; 4]; 4];

impl Bogie {
    /// Constant car-body force on the frame [N], chosen so that each wheel carries the static
    /// wheel load: 2 Q - g (2 m_w + m_f).
    pub fn body_force(&self) -> f64 {
        2.0 * self.static_wheel_load() - self.gravity * (2.0 * self.wheelset_mass + self.frame_mass)
    }

    /// Mass matrix for (z1, z2, zf, thf).
    pub fn mass(&self) -> Mat4 {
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

    pub fn stiffness(&self) -> Mat4 {
        self.suspension(self.suspension_stiffness)
    }
    pub fn damping(&self) -> Mat4 {
        self.suspension(self.suspension_damping)
    }

    /// External forces on (z1, z2, zf, thf), z positive downwards: gravity and the body force.
    pub fn external_forces(&self) -> [f64; 4] {
        let g = self.gravity;
        [self.wheelset_mass * g, self.wheelset_mass * g, self.frame_mass * g + self.body_force(), 0.0]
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
        let k = b.stiffness();
        let f = b.external_forces();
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
