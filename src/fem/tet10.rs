//! Ten-node (quadratic) tetrahedron for linear isotropic elasticity, the element of the 3D
//! panel (thesis section 3.2.2, ABAQUS C3D10; Zienkiewicz & Taylor, The Finite Element Method,
//! vol. 1, section 8.8).
//!
//! Node order as C3D10: corners 0–3, then the mid-edge nodes of edges 01, 12, 20, 03, 13, 23.
//! With volume coordinates L0 = 1 - ξ - η - ζ, L1 = ξ, L2 = η, L3 = ζ the shape functions are
//! N_i = L_i (2 L_i - 1) at the corners and N_ij = 4 L_i L_j at the mid-edge nodes. DOFs per
//! element: (u_x, u_y, u_z) of each node in node order (30).
//!
//! K = ∫ Bᵀ D B dV by the four-point rule of C3D10 (exact for straight-edged elements, whose B
//! is linear); M = ∫ rho Nᵀ N dV by a collapsed 4 x 4 x 4 Gauss rule, exact for the degree-4
//! integrand.

use super::quadrature::GAUSS4;

pub type Point = [f64; 3];
pub type Mat30 = [[f64; 30]; 30];

/// The corner pairs of the mid-edge nodes 4–9.
pub const EDGES: [(usize, usize); 6] = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)];

/// The shape functions at natural coordinates (ξ, η, ζ).
pub fn shape_values(xi: [f64; 3]) -> [f64; 10] {
    shape(xi).0
}

/// Shape functions and their derivatives with respect to (ξ, η, ζ) at a point.
fn shape(xi: [f64; 3]) -> ([f64; 10], [[f64; 3]; 10]) {
    let l = [1.0 - xi[0] - xi[1] - xi[2], xi[0], xi[1], xi[2]];
    // dL_i / d(ξ, η, ζ)
    let dl = [[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut n = [0.0; 10];
    let mut dn = [[0.0; 3]; 10];
    for i in 0..4 {
        n[i] = l[i] * (2.0 * l[i] - 1.0);
        for d in 0..3 {
            dn[i][d] = (4.0 * l[i] - 1.0) * dl[i][d];
        }
    }
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        n[4 + k] = 4.0 * l[i] * l[j];
        for d in 0..3 {
            dn[4 + k][d] = 4.0 * (dl[i][d] * l[j] + l[i] * dl[j][d]);
        }
    }
    (n, dn)
}

/// Shape functions, their global derivatives dN/d(x, y, z) and det J at a reference point.
fn geometry(nodes: &[Point; 10], xi: [f64; 3]) -> ([f64; 10], [[f64; 3]; 10], f64) {
    let (n, dn) = shape(xi);
    // J[a][b] = d x_b / d ξ_a
    let mut j = [[0.0; 3]; 3];
    for (node, d) in nodes.iter().zip(&dn) {
        for a in 0..3 {
            for b in 0..3 {
                j[a][b] += d[a] * node[b];
            }
        }
    }
    let det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1]) - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    let inv = [
        [
            (j[1][1] * j[2][2] - j[1][2] * j[2][1]) / det,
            (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det,
            (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det,
        ],
        [
            (j[1][2] * j[2][0] - j[1][0] * j[2][2]) / det,
            (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det,
            (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det,
        ],
        [
            (j[1][0] * j[2][1] - j[1][1] * j[2][0]) / det,
            (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det,
            (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det,
        ],
    ];
    // dN/dx_b = Σ_a (J⁻¹)[b][a] dN/dξ_a
    let mut dx = [[0.0; 3]; 10];
    for (g, d) in dx.iter_mut().zip(&dn) {
        for b in 0..3 {
            g[b] = (0..3).map(|a| inv[b][a] * d[a]).sum();
        }
    }
    (n, dx, det)
}

/// Isotropic elasticity D (Voigt order xx, yy, zz, yz, xz, xy; engineering shear strains).
pub fn elasticity(young: f64, poisson: f64) -> [[f64; 6]; 6] {
    let lambda = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    let mu = young / (2.0 * (1.0 + poisson));
    let mut d = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            d[i][j] = lambda + if i == j { 2.0 * mu } else { 0.0 };
        }
        d[i + 3][i + 3] = mu;
    }
    d
}

/// The axial stress sigma_xx = D_0 B u at natural coordinates `xi`, as coefficients of the 30
/// element DOFs (node a's u_x, u_y, u_z at 3a, 3a + 1, 3a + 2): (lambda + 2 mu) du_x/dx +
/// lambda (du_y/dy + du_z/dz) for isotropic elasticity.
pub fn axial_stress_row(nodes: &[Point; 10], xi: [f64; 3], young: f64, poisson: f64) -> [f64; 30] {
    let d = elasticity(young, poisson);
    let (_, g, _) = geometry(nodes, xi);
    let mut row = [0.0; 30];
    for (a, ga) in g.iter().enumerate() {
        for c in 0..3 {
            row[3 * a + c] = d[0][c] * ga[c];
        }
    }
    row
}

/// The four-point rule on the reference tetrahedron (degree 2; weights sum to its volume 1/6).
const TET4: ([[f64; 3]; 4], f64) = {
    const A: f64 = 0.585_410_196_624_968_5;
    const B: f64 = 0.138_196_601_125_010_5;
    ([[B, B, B], [A, B, B], [B, A, B], [B, B, A]], 1.0 / 24.0)
};

/// Stiffness K = ∫ Bᵀ D B dV.
pub fn stiffness(nodes: &[Point; 10], young: f64, poisson: f64) -> Box<Mat30> {
    let d = elasticity(young, poisson);
    let mut k = Box::new([[0.0; 30]; 30]);
    let (points, weight) = TET4;
    for xi in points {
        let (_, g, det) = geometry(nodes, xi);
        // B (6 x 30) column by column: strains of a unit displacement of DOF 3a + c.
        let mut b = [[0.0; 30]; 6];
        for (a, ga) in g.iter().enumerate() {
            let (x, y, z) = (3 * a, 3 * a + 1, 3 * a + 2);
            b[0][x] = ga[0];
            b[1][y] = ga[1];
            b[2][z] = ga[2];
            b[3][y] = ga[2];
            b[3][z] = ga[1];
            b[4][x] = ga[2];
            b[4][z] = ga[0];
            b[5][x] = ga[1];
            b[5][y] = ga[0];
        }
        let w = weight * det.abs();
        let mut db = [[0.0; 30]; 6];
        for r in 0..6 {
            for c in 0..30 {
                db[r][c] = (0..6).map(|s| d[r][s] * b[s][c]).sum();
            }
        }
        for i in 0..30 {
            for j in 0..30 {
                k[i][j] += w * (0..6).map(|r| b[r][i] * db[r][j]).sum::<f64>();
            }
        }
    }
    k
}

/// Consistent mass M = ∫ rho Nᵀ N dV (each translation alike), by the collapsed Gauss rule
/// ξ = u, η = v (1 - u), ζ = w (1 - u)(1 - v), dξ dη dζ = (1 - u)^2 (1 - v) du dv dw.
pub fn mass(nodes: &[Point; 10], density: f64) -> Box<Mat30> {
    let (p, w) = GAUSS4;
    let mut scalar = [[0.0; 10]; 10];
    for (&u, &wu) in p.iter().zip(&w) {
        for (&v, &wv) in p.iter().zip(&w) {
            for (&s, &ws) in p.iter().zip(&w) {
                let xi = [u, v * (1.0 - u), s * (1.0 - u) * (1.0 - v)];
                let (n, _, det) = geometry(nodes, xi);
                let weight = wu * wv * ws * (1.0 - u).powi(2) * (1.0 - v) * det.abs() * density;
                for i in 0..10 {
                    for j in 0..10 {
                        scalar[i][j] += weight * n[i] * n[j];
                    }
                }
            }
        }
    }
    let mut m = Box::new([[0.0; 30]; 30]);
    for i in 0..10 {
        for j in 0..10 {
            for c in 0..3 {
                m[3 * i + c][3 * j + c] = scalar[i][j];
            }
        }
    }
    m
}

/// Volume of the element (|det J| integrated).
pub fn volume(nodes: &[Point; 10]) -> f64 {
    let (points, weight) = TET4;
    points.iter().map(|&xi| weight * geometry(nodes, xi).2.abs()).sum()
}

/// Nodes of a straight-edged element from its corners (mid-edge nodes at the midpoints).
pub fn from_corners(c: [Point; 4]) -> [Point; 10] {
    let mut nodes = [[0.0; 3]; 10];
    nodes[..4].copy_from_slice(&c);
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        nodes[4 + k] = std::array::from_fn(|d| 0.5 * (c[i][d] + c[j][d]));
    }
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn skewed() -> [Point; 10] {
        from_corners([[0.1, 0.0, 0.2], [1.3, 0.2, 0.1], [0.3, 0.9, 0.0], [0.4, 0.3, 1.1]])
    }

    /// Shape functions are a partition of unity and interpolate: N_i(node j) = delta_ij.
    #[test]
    fn shape_functions_interpolate_the_nodes() {
        let reference = from_corners([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        for (j, xi) in reference.iter().enumerate() {
            let (n, dn) = shape(*xi);
            for (i, ni) in n.iter().enumerate() {
                assert!((ni - f64::from(u8::from(i == j))).abs() < 1e-15, "N_{i} at node {j}: {ni}");
            }
            for d in 0..3 {
                assert!(dn.iter().map(|g| g[d]).sum::<f64>().abs() < 1e-14);
            }
        }
    }

    /// Rigid-body motions (three translations, three small rotations about the origin) produce
    /// no nodal forces, and K has exactly six zero eigenvalues: no spurious mechanisms.
    #[test]
    fn rigid_body_modes_and_rank() {
        let nodes = skewed();
        let k = stiffness(&nodes, 30e9, 0.2);
        let scale = k.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        for mode in 0..6 {
            let u: Vec<f64> = (0..30)
                .map(|dof| {
                    let (p, c) = (nodes[dof / 3], dof % 3);
                    match mode {
                        0..=2 => f64::from(u8::from(c == mode)),
                        _ => {
                            let axis = mode - 3;
                            let omega: [f64; 3] = std::array::from_fn(|i| f64::from(u8::from(i == axis)));
                            let cross = [
                                omega[1] * p[2] - omega[2] * p[1],
                                omega[2] * p[0] - omega[0] * p[2],
                                omega[0] * p[1] - omega[1] * p[0],
                            ];
                            cross[c]
                        }
                    }
                })
                .collect();
            for row in k.iter() {
                let f: f64 = row.iter().zip(&u).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-12 * scale, "mode {mode}: force {f}");
            }
        }
        let dense = faer::Mat::<f64>::from_fn(30, 30, |i, j| k[i][j] / scale);
        let eig = dense.self_adjoint_eigen(faer::Side::Lower).unwrap();
        let zeros = (0..30).filter(|&i| eig.S()[i].abs() < 1e-10).count();
        assert_eq!(zeros, 6);
    }

    /// The mass of every translation is rho V, V the volume of the tetrahedron (a sixth of the
    /// triple product of its edges), and M is symmetric positive definite.
    #[test]
    fn mass_sums_to_rho_v() {
        let nodes = skewed();
        let e = |i: usize| -> [f64; 3] { std::array::from_fn(|d| nodes[i][d] - nodes[0][d]) };
        let (a, b, c) = (e(1), e(2), e(3));
        let v = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))
            .abs()
            / 6.0;
        assert!((volume(&nodes) - v).abs() < 1e-14);
        let m = mass(&nodes, 2400.0);
        for c in 0..3 {
            let total: f64 =
                (0..10).flat_map(|i| (0..10).map(move |j| (i, j))).map(|(i, j)| m[3 * i + c][3 * j + c]).sum();
            assert!((total - 2400.0 * v).abs() < 1e-12 * total, "direction {c}: {total} vs {}", 2400.0 * v);
        }
        let dense = faer::Mat::<f64>::from_fn(30, 30, |i, j| m[i][j]);
        assert!(dense.llt(faer::Side::Lower).is_ok());
        // Closed forms from ∫ L_i^a L_j^b dV = 6 V a! b! / (a + b + 3)!: corner diagonal
        // rho V / 70, mid-edge diagonal 32 rho V / 420.
        assert!((m[0][0] - 6.0 * 2400.0 * v / 420.0).abs() < 1e-12 * m[0][0]);
        assert!((m[12][12] - 32.0 * 2400.0 * v / 420.0).abs() < 1e-12 * m[12][12]);
    }
}
