//! Six-node (quadratic) triangle on a flat face: the Winkler bed under the solid panel of the
//! 3D model (thesis section 3.2.2), on the bottom faces of its ten-node tetrahedra.
//!
//! Node order: corners 0–2, then the mid-edge nodes of edges 01, 12, 20 (the order of a
//! tetrahedron's face 012 in [`super::tet10`]). With area coordinates L0 = 1 - ξ - η, L1 = ξ,
//! L2 = η: N_i = L_i (2 L_i - 1) at the corners, N_ij = 4 L_i L_j at the mid-edge nodes.
//!
//! The bed matrix ∫ k N_i N_j dA is integrated by a collapsed 4 x 4 Gauss rule (ξ = u,
//! η = v (1 - u)), exact for a bed modulus up to cubic over the face. For uniform k it is
//! k A / 180 [[6, -1, -1, 0, -4, 0], ..., [0, -4, 0, 16, 16, 32]] (Zienkiewicz & Taylor, vol. 1,
//! section 8.8): a uniform pressure loads the corners with nothing and each mid-edge node with
//! a third. The lumped bed is its HRZ diagonal (Hinton, Rock & Zienkiewicz 1976), scaled to the
//! total ∫ k dA: A / 19 at the corners and 16 A / 57 at the mid-edge nodes for uniform k.

use super::quadrature::GAUSS4;
use super::tet10::Point;

pub type Mat6 = [[f64; 6]; 6];

/// The mid-edge corner pairs of nodes 3–5.
pub const EDGES: [(usize, usize); 3] = [(0, 1), (1, 2), (2, 0)];

/// Shape functions at (ξ, η).
pub fn shape(xi: f64, eta: f64) -> [f64; 6] {
    let l = [1.0 - xi - eta, xi, eta];
    let mut n = [0.0; 6];
    for i in 0..3 {
        n[i] = l[i] * (2.0 * l[i] - 1.0);
    }
    for (k, &(i, j)) in EDGES.iter().enumerate() {
        n[3 + k] = 4.0 * l[i] * l[j];
    }
    n
}

fn area(c: &[Point; 3]) -> f64 {
    let (a, b): (Point, Point) =
        (std::array::from_fn(|d| c[1][d] - c[0][d]), std::array::from_fn(|d| c[2][d] - c[0][d]));
    let n = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

/// ∫ k(p) N_i N_j dA over the flat triangle with corners `c`, k the bed modulus at a point.
pub fn winkler(c: &[Point; 3], k: impl Fn(Point) -> f64) -> Mat6 {
    let (points, weights) = GAUSS4;
    let jacobian = 2.0 * area(c);
    let mut m = [[0.0; 6]; 6];
    for (&u, &wu) in points.iter().zip(&weights) {
        for (&v, &wv) in points.iter().zip(&weights) {
            let (xi, eta) = (u, v * (1.0 - u));
            let p: Point = std::array::from_fn(|d| c[0][d] + xi * (c[1][d] - c[0][d]) + eta * (c[2][d] - c[0][d]));
            let n = shape(xi, eta);
            let w = wu * wv * (1.0 - u) * jacobian * k(p);
            for i in 0..6 {
                for j in 0..6 {
                    m[i][j] += w * n[i] * n[j];
                }
            }
        }
    }
    m
}

/// The HRZ lumped diagonal of a consistent bed matrix: its diagonal scaled so that the total
/// is the matrix's (∫ k dA).
pub fn lumped(m: &Mat6) -> [f64; 6] {
    let total: f64 = m.iter().flatten().sum();
    let diagonal: f64 = (0..6).map(|i| m[i][i]).sum();
    std::array::from_fn(|i| m[i][i] * total / diagonal)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: [Point; 3] = [[0.1, 0.2, 0.0], [0.7, 0.3, 0.0], [0.3, 0.9, 0.0]];

    /// Uniform bed: the closed-form matrix k A / 180 [...] to round-off, and its HRZ diagonal.
    #[test]
    fn uniform_bed_is_the_closed_form() {
        let k = 2.5e7;
        let m = winkler(&TRIANGLE, |_| k);
        let a = area(&TRIANGLE);
        let exact: [[f64; 6]; 6] = [
            [6.0, -1.0, -1.0, 0.0, -4.0, 0.0],
            [-1.0, 6.0, -1.0, 0.0, 0.0, -4.0],
            [-1.0, -1.0, 6.0, -4.0, 0.0, 0.0],
            [0.0, 0.0, -4.0, 32.0, 16.0, 16.0],
            [-4.0, 0.0, 0.0, 16.0, 32.0, 16.0],
            [0.0, -4.0, 0.0, 16.0, 16.0, 32.0],
        ];
        for i in 0..6 {
            for j in 0..6 {
                assert!((m[i][j] - k * a * exact[i][j] / 180.0).abs() < 1e-12 * k * a, "({i}, {j})");
            }
        }
        let d = lumped(&m);
        for i in 0..3 {
            assert!((d[i] - k * a / 19.0).abs() < 1e-12 * k * a);
            assert!((d[3 + i] - 16.0 * k * a / 57.0).abs() < 1e-12 * k * a);
        }
    }

    /// A bed modulus linear in x: the total ∫ k dA is k at the centroid times the area, and the
    /// matrix is symmetric.
    #[test]
    fn linear_bed_integrates_exactly() {
        let k = |p: Point| 1e7 * (1.0 + 2.0 * p[0]);
        let m = winkler(&TRIANGLE, k);
        let centroid: Point = std::array::from_fn(|d| (TRIANGLE[0][d] + TRIANGLE[1][d] + TRIANGLE[2][d]) / 3.0);
        let total: f64 = m.iter().flatten().sum();
        assert!((total - k(centroid) * area(&TRIANGLE)).abs() < 1e-9 * total);
        for i in 0..6 {
            for j in 0..6 {
                assert!((m[i][j] - m[j][i]).abs() < 1e-9 * total.abs());
            }
        }
    }
}
