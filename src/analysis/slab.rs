//! Slab bending moments and foundation forces along the 2D track, the post-processing the
//! thesis proposes as further work (section 5) for design criteria of the panel and the
//! foundation.
//!
//! Sign convention: displacements positive downwards. The bending moment at an element's
//! midpoint is M = -EI dpsi/dx, with dpsi/dx = (psi_2 - psi_1) / l exact there for the
//! interdependent interpolation (thesis eq. 2.9), so sagging (tension at the bottom of the
//! slab) is positive. The foundation force per length at a slab node is
//! q = k_w f(x) b w + c_w b w' (positive pressing the ground), k_w f(x) the bed modulus used.

use crate::assembly::PointOperator;
use crate::assembly::track2d::bed_modulus_at_nodes;
use crate::mesh::Dof;
use crate::mesh::Track2dMesh;
use crate::model::track2d::Track2d;

/// Where the slab fields are evaluated and how, for the slab nodes in a stretch of track.
#[derive(Debug, Clone)]
pub struct SlabProbe {
    /// x of the nodes (foundation force) and of the element midpoints (moment) [m].
    pub node_x: Vec<f64>,
    pub element_x: Vec<f64>,
    /// Operators of (w, psi) of each node, interleaved.
    operators: Vec<PointOperator>,
    bending_stiffness: f64,
    element_length: f64,
    bed_stiffness_per_length: Vec<f64>,
    bed_damping_per_length: f64,
}

impl SlabProbe {
    /// The slab nodes with from <= x <= to.
    pub fn new(t: &Track2d, mesh: &Track2dMesh, from: f64, to: f64) -> Self {
        let bed = bed_modulus_at_nodes(t, mesh);
        Self::on_line(t, &mesh.x, &bed, mesh.element_length, from, to, |i| {
            [Dof::Uz, Dof::Ry].map(|d| mesh.dofs.terms(mesh.slab_nodes[i], d).to_vec())
        })
    }

    /// The nodes with from <= x <= to of a slab beam line with nodes at `x`, bed modulus `bed`
    /// at them, and `operators(i)` = the operators of (w, psi) of node i.
    pub fn on_line(
        t: &Track2d,
        x: &[f64],
        bed: &[f64],
        element_length: f64,
        from: f64,
        to: f64,
        operators: impl Fn(usize) -> [PointOperator; 2],
    ) -> Self {
        let nodes: Vec<usize> = (0..x.len()).filter(|&i| x[i] >= from && x[i] <= to).collect();
        let node_x: Vec<f64> = nodes.iter().map(|&i| x[i]).collect();
        SlabProbe {
            element_x: node_x.windows(2).map(|p| 0.5 * (p[0] + p[1])).collect(),
            node_x,
            operators: nodes.iter().flat_map(|&i| operators(i)).collect(),
            bending_stiffness: t.slab.bending_stiffness,
            element_length,
            bed_stiffness_per_length: nodes.iter().map(|&i| bed[i] * t.slab.width).collect(),
            bed_damping_per_length: t.foundation.damping * t.slab.width,
        }
    }

    /// The operators whose displacement and velocity [`Self::fields`] needs.
    pub fn operators(&self) -> &[PointOperator] {
        &self.operators
    }

    /// Moments at the element midpoints [N m] and foundation forces at the nodes [N/m], from
    /// the displacements `u` and velocities `v` of [`Self::operators`].
    pub fn fields(&self, u: &[f64], v: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let nodes = self.node_x.len();
        let moment = (0..nodes.saturating_sub(1))
            .map(|e| -self.bending_stiffness * (u[2 * e + 3] - u[2 * e + 1]) / self.element_length)
            .collect();
        let force = (0..nodes)
            .map(|i| self.bed_stiffness_per_length[i] * u[2 * i] + self.bed_damping_per_length * v[2 * i])
            .collect();
        (moment, force)
    }
}

/// Running maxima and minima of a field.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    pub max: Vec<f64>,
    pub min: Vec<f64>,
}

impl Envelope {
    pub fn add(&mut self, values: &[f64]) {
        if self.max.is_empty() {
            self.max = values.to_vec();
            self.min = values.to_vec();
            return;
        }
        for (i, &v) in values.iter().enumerate() {
            self.max[i] = self.max[i].max(v);
            self.min[i] = self.min[i].min(v);
        }
    }
}
