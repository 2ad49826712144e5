//! Two-node Rayleigh–Timoshenko beam element in the x–z plane (thesis section 2.2.1).
//!
//! DOFs per element: (w1, psi1, w2, psi2), psi the cross-section rotation (psi = dw/dx in the
//! Euler–Bernoulli limit). Interdependent interpolation (thesis eq. 2.9; Friedman & Kosmatka,
//! Comput. Struct. 47 (1993) 473), with xi = x / l and beta = 12 EI / (k'GA l^2):
//!
//! N_w = 1/(1+beta) [ 2xi^3 - 3xi^2 - beta xi + 1 + beta,
//!                    l (xi^3 - (2 + beta/2) xi^2 + (1 + beta/2) xi),
//!                    -2xi^3 + 3xi^2 + beta xi,
//!                    l (xi^3 - (1 - beta/2) xi^2 - beta/2 xi) ]
//! N_psi = 1/(1+beta) [ 6/l (xi^2 - xi), 3xi^2 - (4 + beta) xi + 1 + beta,
//!                      -6/l (xi^2 - xi), 3xi^2 - (2 - beta) xi ]
//!
//! These interpolate the exact static solution of a load-free Timoshenko beam, so the stiffness
//! is exact; the consistent mass integrates rho A N_wᵀ N_w + rho I N_psiᵀ N_psi.

use super::quadrature::GAUSS4;

pub type Mat4 = [[f64; 4]; 4];

/// The shear parameter beta = 12 EI / (k'GA l^2).
pub fn shear_parameter(bending_stiffness: f64, shear_stiffness: f64, length: f64) -> f64 {
    12.0 * bending_stiffness / (shear_stiffness * length * length)
}

/// Interpolation of w and psi at local coordinate x in [0, l].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub w: [f64; 4],
    /// dN_w/dx
    pub dw: [f64; 4],
    /// d^2 N_w / dx^2
    pub ddw: [f64; 4],
    pub psi: [f64; 4],
}

pub fn shape(beta: f64, length: f64, x: f64) -> Shape {
    let l = length;
    let s = x / l;
    let c = 1.0 / (1.0 + beta);
    let h = 0.5 * beta;
    let w = [
        c * (2.0 * s.powi(3) - 3.0 * s * s - beta * s + 1.0 + beta),
        c * l * (s.powi(3) - (2.0 + h) * s * s + (1.0 + h) * s),
        c * (-2.0 * s.powi(3) + 3.0 * s * s + beta * s),
        c * l * (s.powi(3) - (1.0 - h) * s * s - h * s),
    ];
    let dw = [
        c / l * (6.0 * s * s - 6.0 * s - beta),
        c * (3.0 * s * s - 2.0 * (2.0 + h) * s + 1.0 + h),
        c / l * (-6.0 * s * s + 6.0 * s + beta),
        c * (3.0 * s * s - 2.0 * (1.0 - h) * s - h),
    ];
    let ddw = [
        c / (l * l) * (12.0 * s - 6.0),
        c / l * (6.0 * s - 2.0 * (2.0 + h)),
        c / (l * l) * (-12.0 * s + 6.0),
        c / l * (6.0 * s - 2.0 * (1.0 - h)),
    ];
    let psi = [
        c * 6.0 / l * (s * s - s),
        c * (3.0 * s * s - (4.0 + beta) * s + 1.0 + beta),
        -c * 6.0 / l * (s * s - s),
        c * (3.0 * s * s - (2.0 - beta) * s),
    ];
    Shape { w, dw, ddw, psi }
}

/// Exact Timoshenko stiffness matrix (Przemieniecki, Theory of Matrix Structural Analysis, 1968):
/// K = EI / ((1+beta) l^3) [[12, 6l, -12, 6l], [6l, (4+beta) l^2, -6l, (2-beta) l^2], ...].
pub fn stiffness(bending_stiffness: f64, shear_stiffness: f64, length: f64) -> Mat4 {
    let l = length;
    let b = shear_parameter(bending_stiffness, shear_stiffness, l);
    let k = bending_stiffness / ((1.0 + b) * l.powi(3));
    let (a, c, d) = (6.0 * l, (4.0 + b) * l * l, (2.0 - b) * l * l);
    [
        [12.0 * k, a * k, -12.0 * k, a * k],
        [a * k, c * k, -a * k, d * k],
        [-12.0 * k, -a * k, 12.0 * k, -a * k],
        [a * k, d * k, -a * k, c * k],
    ]
}

/// ∫_0^l [ q_w(x) N_wᵀ N_w + q_psi N_psiᵀ N_psi ] dx with q_w given at the four Gauss points of
/// [`GAUSS4`]: the consistent mass (q_w = rho A, q_psi = rho I) and the consistent Winkler
/// stiffness or damping (q_w = k_w b, q_psi = 0). Exact for constant q_w.
pub fn weighted_nn(beta: f64, length: f64, q_w: [f64; 4], q_psi: f64) -> Mat4 {
    let (points, weights) = GAUSS4;
    let mut m = [[0.0; 4]; 4];
    for g in 0..4 {
        let n = shape(beta, length, points[g] * length);
        let jw = weights[g] * length;
        for i in 0..4 {
            for j in 0..4 {
                m[i][j] += jw * (q_w[g] * n.w[i] * n.w[j] + q_psi * n.psi[i] * n.psi[j]);
            }
        }
    }
    m
}

/// Consistent Rayleigh–Timoshenko mass matrix (translational and rotary inertia).
pub fn mass(
    bending_stiffness: f64,
    shear_stiffness: f64,
    length: f64,
    mass_per_length: f64,
    rotary_inertia: f64,
) -> Mat4 {
    let beta = shear_parameter(bending_stiffness, shear_stiffness, length);
    weighted_nn(beta, length, [mass_per_length; 4], rotary_inertia)
}

/// Lowest natural frequency [Hz] of a simply supported Rayleigh–Timoshenko beam of length l
/// (Timoshenko 1921; Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935): with k = pi / l, the
/// lower root omega^2 of
///
/// (k'GA k^2 - rho A omega^2)(EI k^2 + k'GA - rho I omega^2) = (k'GA k)^2,
///
/// i.e. rho A rho I omega^4 - (rho A (EI k^2 + k'GA) + rho I k'GA k^2) omega^2 + EI k'GA k^4 = 0,
/// taken as 2c / (b + sqrt(b^2 - 4ac)) (no cancellation; rho I = 0 gives the Euler–Bernoulli
/// beam with shear, EI k^4 / (rho A (1 + EI k^2 / k'GA))). The rail between two seats is this
/// span in the pinned–pinned mode (thesis section 4.1.1).
pub fn simply_supported_frequency(
    bending_stiffness: f64,
    shear_stiffness: f64,
    mass_per_length: f64,
    rotary_inertia: f64,
    length: f64,
) -> f64 {
    let k2 = (std::f64::consts::PI / length).powi(2);
    let (ei, kga) = (bending_stiffness, shear_stiffness);
    let a = mass_per_length * rotary_inertia;
    let b = mass_per_length * (ei * k2 + kga) + rotary_inertia * kga * k2;
    let c = ei * kga * k2 * k2;
    let omega2 = 2.0 * c / (b + (b * b - 4.0 * a * c).max(0.0).sqrt());
    omega2.sqrt() / (2.0 * std::f64::consts::PI)
}

/// Deflection at distance `a` from the left end of a clamped–clamped Timoshenko element of
/// length `l` under a unit load there: the part of the deflection under a load inside an
/// element that the nodal interpolation leaves out. Computed exactly by splitting the element
/// at the load into two exact Timoshenko elements and condensing the internal node (w, psi).
/// Euler–Bernoulli limit: a^3 b^3 / (3 EI l^3), b = l - a.
pub fn local_compliance(bending_stiffness: f64, shear_stiffness: f64, length: f64, a: f64) -> f64 {
    let b = length - a;
    if a <= 1e-12 * length || b <= 1e-12 * length {
        return 0.0;
    }
    let (ka, kb) = (stiffness(bending_stiffness, shear_stiffness, a), stiffness(bending_stiffness, shear_stiffness, b));
    // Internal node: end 2 of element a, end 1 of element b.
    let k11 = ka[2][2] + kb[0][0];
    let k12 = ka[2][3] + kb[0][1];
    let k22 = ka[3][3] + kb[1][1];
    k22 / (k11 * k22 - k12 * k12)
}

#[cfg(test)]
mod tests {
    use super::*;

    const EI: f64 = 6.4e6;
    const KGA: f64 = 250e6;

    fn mul(k: &Mat4, u: &[f64; 4]) -> [f64; 4] {
        let mut f = [0.0; 4];
        for i in 0..4 {
            for j in 0..4 {
                f[i] += k[i][j] * u[j];
            }
        }
        f
    }

    /// Cantilever (Timoshenko 1921): tip deflection P L^3 / (3 EI) + P L / (k'GA), exact with
    /// one element because the interpolation contains the exact static solution.
    #[test]
    fn cantilever_tip_deflection_one_element() {
        let (l, p) = (0.8, 1000.0);
        let k = stiffness(EI, KGA, l);
        // Free DOFs w2, psi2: solve the 2x2 system.
        let (a, b, c) = (k[2][2], k[2][3], k[3][3]);
        let det = a * c - b * b;
        let w = c * p / det;
        let exact = p * l.powi(3) / (3.0 * EI) + p * l / KGA;
        assert!((w - exact).abs() / exact < 1e-12, "{w} vs {exact}");
    }

    /// Rigid translation and rotation give no elastic force; the mass of a translation is rho A l.
    #[test]
    fn rigid_body_modes_and_mass_sum() {
        let l = 0.1625;
        let k = stiffness(EI, KGA, l);
        for u in [[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, l, 1.0]] {
            let f = mul(&k, &u);
            assert!(f.iter().all(|v| v.abs() < 1e-6 * k[0][0]), "{f:?}");
        }
        let m = mass(EI, KGA, l, 60.0, 0.2377);
        let t = [1.0, 0.0, 1.0, 0.0];
        let total: f64 = t.iter().zip(mul(&m, &t)).map(|(a, b)| a * b).sum();
        assert!((total - 60.0 * l).abs() < 1e-12 * 60.0 * l);
        // Rigid rotation about the centre: kinetic energy ∫ rho A (x - l/2)^2 + rho I = rho A l^3/12 + rho I l.
        let r = [-l / 2.0, 1.0, l / 2.0, 1.0];
        let e: f64 = r.iter().zip(mul(&m, &r)).map(|(a, b)| a * b).sum();
        let exact = 60.0 * l.powi(3) / 12.0 + 0.2377 * l;
        assert!((e - exact).abs() < 1e-12 * exact, "{e} vs {exact}");
    }

    /// The closed-form stiffness equals ∫ EI N_psi'^2 + k'GA (N_w' - N_psi)^2 dx of the shape
    /// functions (energy of the interpolation, integrated independently by finite differences
    /// of N_psi and Gauss quadrature).
    #[test]
    fn stiffness_matches_energy_of_shape_functions() {
        let l = 0.65;
        let beta = shear_parameter(EI, KGA, l);
        let k = stiffness(EI, KGA, l);
        let (points, weights) = GAUSS4;
        let mut q = [[0.0; 4]; 4];
        let h = 1e-6 * l;
        for g in 0..4 {
            let x = points[g] * l;
            let n = shape(beta, l, x);
            let (np, nm) = (shape(beta, l, x + h), shape(beta, l, x - h));
            let dpsi: Vec<f64> = (0..4).map(|i| (np.psi[i] - nm.psi[i]) / (2.0 * h)).collect();
            let gamma: Vec<f64> = (0..4).map(|i| n.dw[i] - n.psi[i]).collect();
            for i in 0..4 {
                for j in 0..4 {
                    q[i][j] += weights[g] * l * (EI * dpsi[i] * dpsi[j] + KGA * gamma[i] * gamma[j]);
                }
            }
        }
        for i in 0..4 {
            for j in 0..4 {
                assert!((q[i][j] - k[i][j]).abs() < 1e-6 * k[0][0] * l * l, "({i},{j}) {} vs {}", q[i][j], k[i][j]);
            }
        }
    }

    /// The local compliance reaches the Euler–Bernoulli closed form a^3 b^3 / (3 EI l^3) when
    /// shear is stiff, vanishes at the nodes, and shear adds to it.
    #[test]
    fn local_compliance_of_clamped_element() {
        let (l, a): (f64, f64) = (0.65, 0.2);
        let eb = a.powi(3) * (l - a).powi(3) / (3.0 * EI * l.powi(3));
        let stiff_shear = local_compliance(EI, 1e16, l, a);
        assert!((stiff_shear - eb).abs() < 1e-6 * eb, "{stiff_shear} vs {eb}");
        assert!(local_compliance(EI, KGA, l, a) > eb);
        assert_eq!(local_compliance(EI, KGA, l, 0.0), 0.0);
        assert_eq!(local_compliance(EI, KGA, l, l), 0.0);
    }

    /// Shape functions interpolate nodal values: N(0) = e1, N(l) = e3, psi likewise.
    #[test]
    fn shape_functions_are_nodal() {
        let (l, beta) = (0.3, 0.4);
        let (a, b) = (shape(beta, l, 0.0), shape(beta, l, l));
        let close = |x: [f64; 4], y: [f64; 4]| x.iter().zip(y).all(|(p, q)| (p - q).abs() < 1e-14);
        assert!(close(a.w, [1.0, 0.0, 0.0, 0.0]) && close(b.w, [0.0, 0.0, 1.0, 0.0]));
        assert!(close(a.psi, [0.0, 1.0, 0.0, 0.0]) && close(b.psi, [0.0, 0.0, 0.0, 1.0]));
    }
}
