//! Mesh of the 2D slab track (thesis section 3.2.1, Figure 3.6): two beam lines, rail above
//! slab, with equal node spacing; rail seats at every `elements_per_bay`-th node; both ends of
//! rail and slab clamped (w = psi = 0).

use super::dofmap::{Dof, DofMap, DofMapBuilder, NodeId, kinds};

/// A two-node beam element on the x axis.
#[derive(Debug, Clone, Copy)]
pub struct BeamElement {
    pub nodes: [NodeId; 2],
    pub x_start: f64,
    pub length: f64,
}

#[derive(Debug, Clone)]
pub struct Track2dMesh {
    pub dofs: DofMap,
    /// x of the i-th node of each line.
    pub x: Vec<f64>,
    pub rail_nodes: Vec<NodeId>,
    pub slab_nodes: Vec<NodeId>,
    pub rail_elements: Vec<BeamElement>,
    pub slab_elements: Vec<BeamElement>,
    /// Line index (into `x`, `rail_nodes`, `slab_nodes`) of each rail seat.
    pub seat_index: Vec<usize>,
    pub element_length: f64,
}

/// Position on a beam line: element index and local coordinate in [0, l].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePoint {
    pub element: usize,
    pub local_x: f64,
}

impl Track2dMesh {
    pub fn new(bays: usize, seat_spacing: f64, elements_per_bay: usize) -> Self {
        let n_el = bays * elements_per_bay;
        let le = seat_spacing / elements_per_bay as f64;
        let mut b = DofMapBuilder::default();
        let mut rail_nodes = Vec::with_capacity(n_el + 1);
        let mut slab_nodes = Vec::with_capacity(n_el + 1);
        // Interleaved numbering keeps rail and slab DOFs at the same x close together.
        for _ in 0..=n_el {
            rail_nodes.push(b.add_node(kinds::BEAM_2D));
            slab_nodes.push(b.add_node(kinds::BEAM_2D));
        }
        for &end in &[0, n_el] {
            for node in [rail_nodes[end], slab_nodes[end]] {
                for dof in [Dof::Uz, Dof::Ry] {
                    b.fix(node, dof).expect("beam nodes carry Uz and Ry");
                }
            }
        }
        let dofs = b.build().expect("no constraints in the 2D track");
        let x: Vec<f64> = (0..=n_el).map(|i| i as f64 * le).collect();
        let line = |nodes: &[NodeId]| -> Vec<BeamElement> {
            (0..n_el).map(|e| BeamElement { nodes: [nodes[e], nodes[e + 1]], x_start: x[e], length: le }).collect()
        };
        Track2dMesh {
            rail_elements: line(&rail_nodes),
            slab_elements: line(&slab_nodes),
            seat_index: (0..=bays).map(|s| s * elements_per_bay).collect(),
            dofs,
            x,
            rail_nodes,
            slab_nodes,
            element_length: le,
        }
    }

    /// The element containing x (the left one at a node) and the local coordinate.
    pub fn locate(&self, x: f64) -> LinePoint {
        locate_on_line(&self.x, self.element_length, x)
    }
}

/// The element of a uniform beam line with nodes at `nodes_x` (spacing `element_length`) that
/// contains x, and the local coordinate in it.
pub fn locate_on_line(nodes_x: &[f64], element_length: f64, x: f64) -> LinePoint {
    let n = nodes_x.len() - 1;
    let s = x / element_length;
    let mut e = (s.floor() as isize).clamp(0, n as isize - 1) as usize;
    // A point on a node within round-off belongs to the element on its right, unless last.
    if (s - (e + 1) as f64).abs() < 1e-9 && e + 1 < n {
        e += 1;
    }
    let local_x = (x - nodes_x[e]).clamp(0.0, element_length);
    LinePoint { element: e, local_x }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_track_counts() {
        let m = Track2dMesh::new(120, 0.65, 4);
        assert_eq!(m.rail_elements.len(), 480);
        assert_eq!(m.seat_index.len(), 121);
        // 2 lines x 481 nodes x 2 DOFs, minus 8 clamped.
        assert_eq!(m.dofs.n_equations(), 2 * 481 * 2 - 8);
        assert!((m.x[m.seat_index[60]] - 39.0).abs() < 1e-12);
        let p = m.locate(39.0);
        assert_eq!(p.element, 240);
        assert!(p.local_x.abs() < 1e-9);
    }
}
