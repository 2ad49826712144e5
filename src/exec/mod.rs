//! Execution: one case as a pure function of its configuration, the parallel runner that runs
//! a planned study and writes its tables, and batches of cases in one folder (the evaluation
//! loop of a calibration).

pub mod calibrate;
pub mod case;
pub mod evaluations;
pub mod export;
pub mod runner;

pub use calibrate::{CalibrationReport, run_calibration};
pub use case::{CaseOutput, SharedWork, run_case};
pub use runner::{Event, Reason, RunOptions, Shard, StudyReport, Warning, collect, explain, run_study};
