//! Execution: one case as a pure function of its configuration, and the parallel runner that
//! runs a planned study and writes its tables.

pub mod case;
pub mod export;
pub mod runner;

pub use case::{CaseOutput, SharedWork, run_case};
pub use runner::{Event, Reason, RunOptions, Shard, StudyReport, Warning, collect, explain, run_study};
