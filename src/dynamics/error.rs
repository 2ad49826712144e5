//! Failures of the vehicle–track interaction: a contact step whose forces do not converge, a
//! run whose state stops being finite, and a run whose energy balance shows that the scheme
//! creates energy (the audit of [`super::interaction::EnergyAudit`]).

/// Which part of the coupled state of a run became non-finite.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    ContactForce,
    RailDeflection,
    Vehicle,
}

impl std::fmt::Display for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            State::ContactForce => "contact force",
            State::RailDeflection => "rail deflection under a wheel",
            State::Vehicle => "bogie displacement",
        })
    }
}

#[derive(Debug, Clone, thiserror::Error)]
pub enum Error {
    /// Newton's method for the Hertz contact forces of one step did not converge.
    #[error(
        "the contact force iteration did not converge at t = {t_s:.6} s: {iterations} Newton iterations, residual {residual_n:.3e} N before the last (forces {})",
        newtons(forces_n)
    )]
    ContactNotConverged { t_s: f64, iterations: usize, residual_n: f64, forces_n: Vec<f64> },

    #[error("non-finite result in the contact run at t = {t_s:.6} s ({state})")]
    NonFinite { t_s: f64, state: State },

    /// The energy balance created more than its tolerance: E(t) - E(0) - W(t) > tolerance.
    #[error(
        "the contact run diverged: the integration created {created_j:.3e} J of energy by t = {t_s:.4} s (energy balance tolerance {tolerance_j:.2e} J from the static energy {static_j:.3e} J and the {throughput_j:.3e} J that passed through the contacts); the largest contact force so far is {:.1} kN",
        max_force_n / 1e3
    )]
    Diverged { t_s: f64, created_j: f64, tolerance_j: f64, static_j: f64, throughput_j: f64, max_force_n: f64 },

    /// Step doubling did not bring the contact force within its tolerance
    /// ([`super::analysis::MAX_STEP_HALVINGS`] halvings).
    #[error(
        "time-step control: the contact force still changes by {estimate_n:.1} N RMS (tolerance {tolerance_n:.1} N) between dt = {dt_s:e} s and dt / 2 after {halvings} halvings; lower analyses.contact.dt or raise step_tolerance"
    )]
    StepControl { estimate_n: f64, tolerance_n: f64, dt_s: f64, halvings: usize },

    #[error(transparent)]
    Analysis(#[from] crate::analysis::Error),

    #[error(transparent)]
    Solve(#[from] crate::solve::Error),
}

/// "83385.0 N and 83385.0 N", "1.0 N, 2.0 N and 3.0 N".
fn newtons(forces: &[f64]) -> String {
    let parts: Vec<String> = forces.iter().map(|f| format!("{f:.1} N")).collect();
    match parts.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => "none".into(),
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
