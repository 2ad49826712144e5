//! The assembled 3D half track (thesis section 3.2.2) behind the [`TrackModel`] seam: the rail
//! as 3D beams, the panel's central solid section as ten-node tetrahedra with elevated seats,
//! tied to the panel's beam part on the symmetry plane by rigid links (MPC BEAM). Without a
//! solid section its vertical responses are the 2D model's (a verification test compares them
//! to round-off).
//!
//! With z upwards, the vertical deflection the analyses use (positive downwards) is -u_z and
//! the bending angle theta_y, so a point operator is the 2D interpolation (thesis eq. 2.9) with
//! the sign of its u_z terms flipped.

use super::error::{Error, Result};
use super::slab::SlabProbe;
use super::track_model::{Line, TrackModel};
use crate::assembly::{self, PointOperator, System};
use crate::fem::timoshenko2d;
use crate::mesh::Dof;
use crate::mesh::track3d::Track3dMesh;
use crate::model::track2d::Track2d;
use crate::model::track3d::Track3d;
use crate::solve;

pub struct TrackModel3d {
    pub params: Track3d,
    pub mesh: Track3dMesh,
    pub system: System,
}

/// The size of a 3D model, known from its mesh before anything is assembled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Size {
    /// Free equations (DOFs left after the supports, symmetry and rigid ties).
    pub equations: usize,
    /// Nodes of one module of the solid section (0 without one).
    pub solid_nodes_per_bay: usize,
    /// Nodes of the solid section.
    pub solid_nodes: usize,
}

/// Meshes the 3D track (no elements are computed) and counts it.
pub fn size(params: &Track3d) -> Size {
    let mesh = mesh_of(params);
    let per_bay = if params.solid.bays > 0 {
        params.panel_shape().mesh(&params.solid.density, 0.0, 1, true).nodes.len()
    } else {
        0
    };
    Size {
        equations: mesh.dofs.n_equations(),
        solid_nodes_per_bay: per_bay,
        solid_nodes: mesh.solid.as_ref().map_or(0, |s| s.mesh.nodes.len()),
    }
}

fn mesh_of(params: &Track3d) -> Track3dMesh {
    let t = &params.track;
    let solid = &params.solid;
    let solid = (solid.bays > 0).then(|| (params.panel_shape(), solid.density, solid.bays));
    Track3dMesh::new(t.geometry.bays, t.geometry.seat_spacing, t.mesh.elements_per_bay, solid)
}

impl TrackModel3d {
    pub fn new(params: &Track3d) -> Result<Self> {
        let t = &params.track;
        let equations = 2 * 6 * (t.geometry.bays * t.mesh.elements_per_bay + 1);
        if equations > super::model2d::MAX_EQUATIONS {
            return Err(Error::TooLarge { equations, limit: super::model2d::MAX_EQUATIONS });
        }
        let mesh = mesh_of(params);
        let blocks = assembly::track3d::blocks(params, &mesh);
        let system = assembly::assemble(&mesh.dofs, &blocks)?;
        Ok(TrackModel3d { params: params.clone(), mesh, system })
    }

    /// The operators of (w, psi) of node `node` (w positive downwards).
    fn node_operators(&self, node: usize) -> [PointOperator; 2] {
        let dofs = &self.mesh.dofs;
        let w = dofs.terms(node, Dof::Uz).iter().map(|&(eq, c)| (eq, -c)).collect();
        [w, dofs.terms(node, Dof::Ry).to_vec()]
    }

    fn interpolation(&self, line: Line, x: f64, derivative: bool) -> Result<PointOperator> {
        let t = &self.params.track;
        let length = t.length();
        if !(0.0..=length).contains(&x) {
            return Err(Error::OutsideTrack { line: line.name(), x_m: x, length_m: length });
        }
        let p = self.mesh.locate(x);
        let (e, m) = (p.element, &self.mesh);
        let (ends, section) = match line {
            Line::Rail => ((Some(m.rail_nodes[e]), Some(m.rail_nodes[e + 1])), t.rail.clone()),
            Line::Slab => ((m.panel_nodes[e], m.panel_nodes[e + 1]), t.slab.section()),
        };
        let (Some(a), Some(b)) = ends else {
            return self.solid_top(x, derivative);
        };
        let le = self.mesh.element_length;
        let beta = timoshenko2d::shear_parameter(section.bending_stiffness, section.shear_stiffness, le);
        let shape = timoshenko2d::shape(beta, le, p.local_x);
        let n = if derivative { shape.dw } else { shape.w };
        let mut op = PointOperator::new();
        for (k, node) in [a, b].into_iter().enumerate() {
            let [w, psi] = self.node_operators(node);
            for (terms, coefficient) in [(w, n[2 * k]), (psi, n[2 * k + 1])] {
                if coefficient != 0.0 {
                    op.extend(terms.iter().map(|&(eq, c)| (eq, c * coefficient)));
                }
            }
        }
        Ok(op)
    }
}

impl TrackModel3d {
    /// The panel's vertical deflection (downwards) under the rail in the solid section: on the
    /// top of the panel, or of the seat where one is, by the tetrahedron's shape functions.
    fn solid_top(&self, x: f64, derivative: bool) -> Result<PointOperator> {
        let solid = self.mesh.solid.as_ref().expect("panel beam nodes are missing only in the solid section");
        if derivative {
            return Err(Error::NotAvailable { what: "the slope of the panel in the solid section" });
        }
        let s = &solid.shape;
        let on_seat = self.mesh.seat_index.iter().any(|&i| (x - self.mesh.x[i]).abs() <= 0.5 * s.seat_length + 1e-9);
        let z = if on_seat { s.height + s.seat_height } else { s.height };
        let (e, xi) =
            solid.mesh.locate([x, s.rail_y, z]).ok_or(Error::NotAvailable { what: "a point off the solid mesh" })?;
        let n = crate::fem::tet10::shape_values(xi);
        let mut op = PointOperator::new();
        for (k, &node) in solid.mesh.elements[e].iter().enumerate() {
            if n[k] != 0.0 {
                op.extend(self.mesh.dofs.terms(solid.ids[node], Dof::Uz).iter().map(|&(eq, c)| (eq, -c * n[k])));
            }
        }
        Ok(op)
    }
}

impl TrackModel for TrackModel3d {
    fn kind(&self) -> &'static str {
        "track3d"
    }
    fn track(&self) -> &Track2d {
        &self.params.track
    }
    fn system(&self) -> &System {
        &self.system
    }
    fn point(&self, line: Line, x: f64) -> Result<PointOperator> {
        self.interpolation(line, x, false)
    }
    fn slope(&self, line: Line, x: f64) -> Result<PointOperator> {
        self.interpolation(line, x, true)
    }
    fn rail_nodes_between_seats(&self, first: usize, last: usize) -> Vec<f64> {
        let m = &self.mesh;
        m.x[m.seat_index[first - 1]..=m.seat_index[last - 1]].to_vec()
    }
    fn seat_loads(&self) -> Vec<PointOperator> {
        let m = &self.mesh;
        m.seat_index.iter().map(|&i| self.node_operators(m.rail_nodes[i])[0].clone()).collect()
    }
    fn contact_equations(&self) -> Vec<usize> {
        let mut eqs: Vec<usize> = Vec::new();
        for &node in &self.mesh.rail_nodes {
            for dof in [Dof::Uz, Dof::Ry] {
                eqs.extend(self.mesh.dofs.terms(node, dof).iter().map(|&(eq, _)| eq));
            }
        }
        eqs.sort_unstable();
        eqs.dedup();
        eqs
    }
    fn rail_local_compliance(&self, x: f64) -> f64 {
        let p = self.mesh.locate(x);
        let r = &self.params.track.rail;
        timoshenko2d::local_compliance(r.bending_stiffness, r.shear_stiffness, self.mesh.element_length, p.local_x)
    }
    fn foundation(&self) -> (Vec<f64>, Vec<f64>) {
        let t = &self.params.track;
        let field = crate::model::foundation::FactorField::new(&t.foundation, t.length());
        (self.mesh.x.clone(), self.mesh.x.iter().map(|&x| t.foundation.stiffness * field.at(x)).collect())
    }
    fn slab_probe(&self, from: f64, to: f64) -> Result<SlabProbe> {
        if self.mesh.solid.is_some() {
            return Err(Error::NotAvailable { what: "slab moments and foundation forces with a solid section" });
        }
        let (x, bed) = self.foundation();
        Ok(SlabProbe::on_line(&self.params.track, &x, &bed, self.mesh.element_length, from, to, |i| {
            self.node_operators(self.mesh.panel_nodes[i].expect("every panel node without a solid section"))
        }))
    }
    fn at_dof(&self, e: solve::Error) -> Error {
        super::track_model::locate_error(&self.mesh.dofs, e)
    }
    fn solid_nodes_per_bay(&self) -> Option<usize> {
        self.mesh.solid.as_ref().map(|s| s.shape.mesh(&self.params.solid.density, 0.0, 1, true).nodes.len())
    }
}
