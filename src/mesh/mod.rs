//! Geometry and degrees of freedom; no physics.

pub mod dofmap;
pub mod solid;
pub mod track2d;
pub mod track3d;

pub use dofmap::{Dof, DofMap, DofMapBuilder, NodeId};
pub use track2d::Track2dMesh;
