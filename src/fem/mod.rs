//! Element routines: small pure functions returning local matrices. No global indices.

pub mod beam3d;
pub mod quadrature;
pub mod tet10;
pub mod timoshenko2d;
pub mod tri6;

/// Two-node spring (or dashpot) along one DOF: k [[1, -1], [-1, 1]].
pub fn spring(k: f64) -> [[f64; 2]; 2] {
    [[k, -k], [-k, k]]
}
