//! Failures of the track analyses: the model that cannot be built, a point off the track, a
//! solver failure located at its node and DOF, and the layers' own failures passed through.

use crate::mesh::{Dof, NodeId};

#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    #[error(
        "the model would have {equations} equations, more than the limit of {limit}: reduce geometry.bays or mesh.elements_per_bay"
    )]
    TooLarge { equations: usize, limit: usize },

    /// A point operator asked for off the track.
    /// `line` names the line (`rail`, `slab`).
    #[error("invalid parameter `x` = {x_m} (on the {line}): outside the track [0, {length_m}] m")]
    OutsideTrack { line: &'static str, x_m: f64, length_m: f64 },

    /// Something the model kind does not provide (yet).
    #[error("not available in this model: {what}")]
    NotAvailable { what: &'static str },

    /// A solver failure at an equation, with the node and DOF of that equation.
    #[error("{source} (equation {equation} is node {node}, {dof:?})")]
    AtDof { equation: usize, node: NodeId, dof: Dof, source: crate::solve::Error },

    /// The static track stiffness under a rail node is not a positive number.
    #[error("non-finite result in track stiffness: {stiffness_n_per_m:e} N/m at x = {x_m} m")]
    NonFiniteStiffness { x_m: f64, stiffness_n_per_m: f64 },

    #[error(transparent)]
    Assembly(#[from] crate::assembly::Error),

    #[error(transparent)]
    Solve(#[from] crate::solve::Error),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
