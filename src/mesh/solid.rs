//! Structured meshes of ten-node tetrahedra: a grid of boxes given by its coordinate lines,
//! each kept cell split into six tetrahedra around its main diagonal (Kuhn's subdivision).
//! Every cell is split the same way, so faces shared by neighbouring cells are triangulated
//! alike and the mesh is conforming; mid-edge nodes are shared between the elements of an
//! edge. A cell filter cuts out shapes made of cells (the elevated rail seats of the 3D panel).

use crate::fem::tet10::{EDGES, Point};
use std::collections::HashMap;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolidMesh {
    pub nodes: Vec<Point>,
    /// Node indices in the element's order ([`crate::fem::tet10`]).
    pub elements: Vec<[usize; 10]>,
}

/// Corner offsets (bits x, y, z) of the six tetrahedra of a cell: the monotone paths from
/// (0, 0, 0) to (1, 1, 1), one per order of the axes.
const KUHN: [[usize; 4]; 6] = [
    [0b000, 0b001, 0b011, 0b111],
    [0b000, 0b001, 0b101, 0b111],
    [0b000, 0b010, 0b011, 0b111],
    [0b000, 0b010, 0b110, 0b111],
    [0b000, 0b100, 0b101, 0b111],
    [0b000, 0b100, 0b110, 0b111],
];

impl SolidMesh {
    /// The grid xs x ys x zs (each strictly increasing), keeping cell (i, j, k) between
    /// xs[i]..xs[i+1] etc. where `keep(i, j, k)`.
    pub fn grid(xs: &[f64], ys: &[f64], zs: &[f64], keep: impl Fn(usize, usize, usize) -> bool) -> SolidMesh {
        let mut mesh = SolidMesh::default();
        let mut vertex: HashMap<[usize; 3], usize> = HashMap::new();
        let mut midpoint: HashMap<(usize, usize), usize> = HashMap::new();
        for i in 0..xs.len() - 1 {
            for j in 0..ys.len() - 1 {
                for k in 0..zs.len() - 1 {
                    if !keep(i, j, k) {
                        continue;
                    }
                    for tet in KUHN {
                        let mut corners = tet.map(|bits| {
                            let g = [i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1)];
                            *vertex.entry(g).or_insert_with(|| {
                                mesh.nodes.push([xs[g[0]], ys[g[1]], zs[g[2]]]);
                                mesh.nodes.len() - 1
                            })
                        });
                        if signed_volume(&mesh.nodes, corners) < 0.0 {
                            corners.swap(1, 2);
                        }
                        let mut element = [0; 10];
                        element[..4].copy_from_slice(&corners);
                        for (e, &(a, b)) in EDGES.iter().enumerate() {
                            let (p, q) = (corners[a].min(corners[b]), corners[a].max(corners[b]));
                            element[4 + e] = *midpoint.entry((p, q)).or_insert_with(|| {
                                let (u, v) = (mesh.nodes[p], mesh.nodes[q]);
                                mesh.nodes.push(std::array::from_fn(|d| 0.5 * (u[d] + v[d])));
                                mesh.nodes.len() - 1
                            });
                        }
                        mesh.elements.push(element);
                    }
                }
            }
        }
        mesh
    }

    /// An element containing `p` and the natural coordinates (ξ, η, ζ) of `p` in it (straight
    /// edges: the affine map of the corners), if any.
    pub fn locate(&self, p: Point) -> Option<(usize, [f64; 3])> {
        const TOLERANCE: f64 = 1e-9;
        self.elements.iter().enumerate().find_map(|(e, nodes)| {
            let c = [0, 1, 2, 3].map(|i| self.nodes[nodes[i]]);
            let a: [[f64; 3]; 3] = std::array::from_fn(|r| std::array::from_fn(|k| c[k + 1][r] - c[0][r]));
            let b: [f64; 3] = std::array::from_fn(|r| p[r] - c[0][r]);
            let det = |m: &[[f64; 3]; 3]| {
                m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
            };
            let d = det(&a);
            // Cramer's rule: column k replaced by b.
            let xi: [f64; 3] = std::array::from_fn(|k| {
                let mut m = a;
                for r in 0..3 {
                    m[r][k] = b[r];
                }
                det(&m) / d
            });
            let inside = xi.iter().all(|&v| v >= -TOLERANCE) && xi.iter().sum::<f64>() <= 1.0 + TOLERANCE;
            inside.then_some((e, xi))
        })
    }

    /// Coordinates of an element's nodes.
    pub fn element_nodes(&self, e: usize) -> [Point; 10] {
        self.elements[e].map(|n| self.nodes[n])
    }
}

fn signed_volume(nodes: &[Point], c: [usize; 4]) -> f64 {
    let e = |i: usize| -> [f64; 3] { std::array::from_fn(|d| nodes[c[i]][d] - nodes[c[0]][d]) };
    let (a, b, w) = (e(1), e(2), e(3));
    (a[0] * (b[1] * w[2] - b[2] * w[1]) - a[1] * (b[0] * w[2] - b[2] * w[0]) + a[2] * (b[0] * w[1] - b[1] * w[0])) / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::tet10;

    /// Volumes add up to the box, every element is positively oriented, nodes are shared and
    /// the mesh is conforming (node count), and a filter removes cells.
    #[test]
    fn grid_volumes_orientation_and_node_count() {
        let (xs, ys, zs) = ([0.0, 0.5, 1.5], [0.0, 0.2, 0.3, 0.6], [0.0, 0.1, 0.2, 0.3, 0.5]);
        let mesh = SolidMesh::grid(&xs, &ys, &zs, |_, _, _| true);
        assert_eq!(mesh.elements.len(), 6 * 2 * 3 * 4);
        let total: f64 = (0..mesh.elements.len()).map(|e| tet10::volume(&mesh.element_nodes(e))).sum();
        assert!((total - 1.5 * 0.6 * 0.5).abs() < 1e-12);
        for e in &mesh.elements {
            assert!(signed_volume(&mesh.nodes, [e[0], e[1], e[2], e[3]]) > 0.0);
        }
        // Vertices, axis-edge midpoints, face-diagonal and cell-diagonal midpoints are exactly
        // the grid at half spacing: one diagonal per face, so neighbours triangulate it alike.
        assert_eq!(mesh.nodes.len(), 5 * 7 * 9);
        let cut = SolidMesh::grid(&xs, &ys, &zs, |i, _, k| i == 0 || k == 0);
        assert_eq!(cut.elements.len(), 6 * (3 * 4 + 3));
    }
}
