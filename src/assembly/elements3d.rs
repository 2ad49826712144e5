//! Blocks of the 3D elements: ten-node tetrahedra of a solid mesh and 3D beams.

use super::Block;
use crate::fem::beam3d::{self, Section3d, Vec3};
use crate::fem::tet10;
use crate::mesh::dofmap::kinds;
use crate::mesh::solid::SolidMesh;
use crate::mesh::{Dof, NodeId};

/// Isotropic elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastic {
    /// E [Pa]
    pub young: f64,
    /// nu [-]
    pub poisson: f64,
    /// rho [kg/m^3]
    pub density: f64,
}

/// One block per tetrahedron; `ids[i]` is the DOF-map node of mesh node i (a SOLID node).
/// Elements side by side on the rayon pool (the blocks in element order).
pub fn tet10_blocks(mesh: &SolidMesh, ids: &[NodeId], material: &Elastic) -> Vec<Block> {
    use rayon::prelude::*;
    (0..mesh.elements.len())
        .into_par_iter()
        .map(|e| {
            let nodes = mesh.element_nodes(e);
            let dofs = mesh.elements[e].iter().flat_map(|&n| kinds::SOLID.iter().map(move |&d| (ids[n], d))).collect();
            Block::new(dofs)
                .with_stiffness(&tet10::stiffness(&nodes, material.young, material.poisson))
                .with_mass(&tet10::mass(&nodes, material.density))
        })
        .collect()
}

/// The block of a 3D beam between 6-DOF nodes `a` and `b` at `xa`, `xb` (local z towards `up`).
pub fn beam3d_block(section: &Section3d, (a, xa): (NodeId, Vec3), (b, xb): (NodeId, Vec3), up: Vec3) -> Block {
    let (k, m) = beam3d::matrices(section, xa, xb, up);
    let dofs: Vec<(NodeId, Dof)> = [a, b].iter().flat_map(|&n| kinds::BEAM_3D.iter().map(move |&d| (n, d))).collect();
    Block::new(dofs).with_stiffness(&k).with_mass(&m)
}
