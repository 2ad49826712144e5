//! What a track model hands to other codes (the thesis's ABAQUS -> MATLAB workflow, section
//! 3.3, Figure 3.15, run the other way): its nodes with their positions, its cells (beams,
//! pads, ten-node tetrahedra), the node and DOF of every equation of K, C and M after the
//! constraints, and the load and observation operators of the receptance points.
//!
//! Positions: x along the track, y from the track centre line, z up, [m]. The 2D model's
//! lines are drawn in the x–z plane: the slab's axis at mid-height of the slab (its bottom at
//! z = 0) and the rail's centroid 81 mm above the slab's top (60E1 on its foot), as the 3D
//! model's drawing places them.

use super::error::Result;
use super::receptance::excitation_x;
use super::track_model::{Line, TrackModel};
use super::visual::{CellKind, Part};
use crate::assembly::PointOperator;
use crate::mesh::{Dof, NodeId};
use crate::model::analyses::{Excitation, ReceptanceSettings};

/// Height of the rail's centroid above its foot (60E1) [m].
pub const RAIL_CENTROID_HEIGHT: f64 = 0.081;

/// A model's nodes (indexed by DOF-map node) and cells over them.
#[derive(Debug, Clone, Default)]
pub struct ModelMesh {
    pub nodes: Vec<[f64; 3]>,
    pub cells: Vec<(CellKind, Vec<NodeId>, Part)>,
}

/// One row of the DOF table: the node and DOF of an equation, with the node's position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofRow {
    pub node: NodeId,
    pub position: [f64; 3],
    pub dof: Dof,
}

/// The node, position (from the model's `mesh`) and DOF of every equation, in equation order.
pub fn dof_table(model: &dyn TrackModel, mesh: &ModelMesh) -> Vec<DofRow> {
    model.dofs().owners().iter().map(|&(node, dof)| DofRow { node, position: mesh.nodes[node], dof }).collect()
}

/// A named point operator of the receptance: the vertical displacement (positive downwards) on
/// a line at x; its transpose is a unit downward force there.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedOperator {
    /// `<line>_<excitation>`: `rail_seat`, `rail_midspan`, `slab_seat`, `slab_midspan`.
    pub name: String,
    pub line: Line,
    pub excitation: &'static str,
    pub x: f64,
    pub operator: PointOperator,
}

/// The receptance's points (thesis eqs. 3.2–3.3): the rail (load and direct response) at the
/// seat and at each other excitation of `settings`, then the slab under them (cross response).
/// The rail over the seat comes first whatever the settings (the static compliance there is
/// the track stiffness).
pub fn receptance_operators(model: &dyn TrackModel, settings: &ReceptanceSettings) -> Result<Vec<NamedOperator>> {
    let mut excitations = vec![Excitation::Seat];
    excitations.extend(settings.excitations.iter().filter(|&&e| e != Excitation::Seat));
    let mut out = Vec::new();
    for line in [Line::Rail, Line::Slab] {
        for &e in &excitations {
            let x = excitation_x(model, settings.seat, e);
            out.push(NamedOperator {
                name: format!("{}_{}", line.name(), e.name()),
                line,
                excitation: e.name(),
                x,
                operator: model.point(line, x)?,
            });
        }
    }
    Ok(out)
}

/// A line of beam elements with its section (the stiffness products the model uses) and the
/// Young's modulus the section's areas are referred to.
#[derive(Debug, Clone)]
pub struct BeamSet {
    pub name: &'static str,
    pub elements: Vec<[NodeId; 2]>,
    pub section: crate::fem::beam3d::Section3d,
    pub young: f64,
}

/// Ten-node tetrahedra of one isotropic material.
#[derive(Debug, Clone)]
pub struct SolidSet {
    pub name: &'static str,
    pub elements: Vec<Vec<NodeId>>,
    pub material: crate::assembly::elements3d::Elastic,
}

/// A spring and dashpot on one DOF: between two nodes, or from a node to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// `pad` or `bed`.
    pub part: &'static str,
    pub node: NodeId,
    pub other: Option<NodeId>,
    pub dof: Dof,
    pub stiffness: f64,
    pub damping: f64,
}

/// The model as a finite-element program would take it (the thesis's ABAQUS model, section
/// 3.2): beams, solids, springs and dashpots, rigid links, prescribed DOFs.
#[derive(Debug, Clone, Default)]
pub struct FeModel {
    /// The 2D model: beams in the vertical plane with the deflection w and rotation psi only.
    pub planar: bool,
    pub beams: Vec<BeamSet>,
    pub solids: Vec<SolidSet>,
    pub springs: Vec<Spring>,
    /// (node, master) of each rigid link (ABAQUS MPC BEAM).
    pub rigid: Vec<(NodeId, NodeId)>,
    /// DOFs held at zero (not those of linked nodes, which follow their masters).
    pub fixed: Vec<(NodeId, Dof)>,
    /// Whether the case's bed is consistent: the springs to the ground are then its lumped
    /// equivalent (the `lumped` formulation's), not the case's bed.
    pub bed_lumped_from_consistent: bool,
}

/// The DOFs of `dofs` without an equation, but for those of linked nodes.
pub fn fixed_dofs(dofs: &crate::mesh::DofMap, rigid: &[(NodeId, NodeId)]) -> Vec<(NodeId, Dof)> {
    let linked: std::collections::HashSet<NodeId> = rigid.iter().map(|&(n, _)| n).collect();
    (0..dofs.n_nodes())
        .filter(|n| !linked.contains(n))
        .flat_map(|n| dofs.node_dofs(n).iter().map(move |&d| (n, d)))
        .filter(|&(n, d)| dofs.terms(n, d).is_empty())
        .collect()
}

/// Springs to the ground of diagonal (lumped) bed blocks, one per node and DOF (the blocks of
/// faces sharing a node summed).
pub fn ground_springs(blocks: &[crate::assembly::Block]) -> Vec<Spring> {
    let mut per_node: std::collections::BTreeMap<(NodeId, Dof), (f64, f64)> = Default::default();
    for b in blocks {
        let n = b.dofs.len();
        for (i, &key) in b.dofs.iter().enumerate() {
            let e = per_node.entry(key).or_default();
            e.0 += b.stiffness.get(i * n + i).copied().unwrap_or(0.0);
            e.1 += b.damping.get(i * n + i).copied().unwrap_or(0.0);
        }
    }
    per_node
        .into_iter()
        .map(|((node, dof), (stiffness, damping))| Spring { part: "bed", node, other: None, dof, stiffness, damping })
        .collect()
}

/// The node whose DOF an operator is, if it is one DOF of one node (a point on a node, as the
/// rail over a seat).
pub fn operator_node(model: &dyn TrackModel, op: &PointOperator) -> Option<NodeId> {
    match op[..] {
        [(eq, c)] if c.abs() == 1.0 => model.dofs().locate(eq).map(|(node, _)| node),
        _ => None,
    }
}
