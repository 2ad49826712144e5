//! Blocks of the 3D elements: ten-node tetrahedra of a solid mesh and 3D beams.

use super::Block;
use crate::fem::beam3d::{self, Section3d, Vec3};
use crate::fem::tet10;
use crate::mesh::dofmap::kinds;
use crate::mesh::solid::SolidMesh;
use crate::mesh::{Dof, NodeId};
use std::borrow::Cow;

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

/// The ten-node tetrahedra of a solid mesh as [`super::Elements`]: their matrices are formed
/// when assembled; `ids[i]` is the DOF-map node of mesh node i (a SOLID node).
#[derive(Debug, Clone, Copy)]
pub struct Tet10Elements<'a> {
    pub mesh: &'a SolidMesh,
    pub ids: &'a [NodeId],
    pub material: Elastic,
}

impl super::Elements for Tet10Elements<'_> {
    fn count(&self) -> usize {
        self.mesh.elements.len()
    }
    fn dofs(&self, e: usize) -> Cow<'_, [(NodeId, Dof)]> {
        let ids = self.ids;
        Cow::Owned(self.mesh.elements[e].iter().flat_map(|&n| kinds::SOLID.iter().map(move |&d| (ids[n], d))).collect())
    }
    fn block(&self, e: usize) -> Cow<'_, Block> {
        let nodes = self.mesh.element_nodes(e);
        let m = &self.material;
        Cow::Owned(
            Block::new(self.dofs(e).into_owned())
                .with_stiffness(&tet10::stiffness(&nodes, m.young, m.poisson))
                .with_mass(&tet10::mass(&nodes, m.density)),
        )
    }
}

/// One block per tetrahedron, all at once (for tests that change blocks before assembling).
pub fn tet10_blocks(mesh: &SolidMesh, ids: &[NodeId], material: &Elastic) -> Vec<Block> {
    use super::Elements;
    let set = Tet10Elements { mesh, ids, material: *material };
    (0..set.count()).map(|e| set.block(e).into_owned()).collect()
}

/// The block of a 3D beam between 6-DOF nodes `a` and `b` at `xa`, `xb` (local z towards `up`).
pub fn beam3d_block(section: &Section3d, (a, xa): (NodeId, Vec3), (b, xb): (NodeId, Vec3), up: Vec3) -> Block {
    let (k, m) = beam3d::matrices(section, xa, xb, up);
    let dofs: Vec<(NodeId, Dof)> = [a, b].iter().flat_map(|&n| kinds::BEAM_3D.iter().map(move |&d| (n, d))).collect();
    Block::new(dofs).with_stiffness(&k).with_mass(&m)
}
