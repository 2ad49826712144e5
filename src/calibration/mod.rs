//! Calibration: fitting a track model's parameters to measurements (receptances, track
//! stiffness, wheel–rail forces), the calibration and validation the thesis leaves open
//! (Table 3.1; Further Work, chapter 6). A layer of its own over the model, of which it reads
//! only the measurements' types: [`fit`] is bounded nonlinear least squares with multi-start
//! and the estimates' intervals and identifiability; [`objective`] holds the residuals it
//! minimises and their weights; [`data`] the data sets and their residuals against a case's tables; [`reference`] is the closed-form problem it is verified on. The fit evaluates its model as batches of points
//! ([`fit::Evaluate`]), so that a study can run each batch as cases.

pub mod data;
pub mod error;
pub mod fit;
pub mod objective;
pub mod reference;

pub use data::{Compared, DataSet, Observation};
pub use error::{Error, Result};
pub use fit::{Estimate, Evaluate, Fit, Parameter, Settings, Stop, fit};
