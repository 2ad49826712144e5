//! Linear-algebra algorithms on assembled matrices. Knows nothing of railways.

pub mod band_ldlt;
pub mod banded;
pub mod eigen;
pub mod error;
pub mod harmonic;
pub mod lanczos;
pub mod ldlt;
pub mod modal;
pub mod newmark;
pub mod statics;

pub use error::{Error, Result};

/// Runs faer's kernels on the calling thread: parallelism comes from running cases and
/// frequencies side by side on the rayon pool, so a factorization never spawns its own work.
pub fn sequential_kernels() {
    faer::set_global_parallelism(faer::Par::Seq);
}
