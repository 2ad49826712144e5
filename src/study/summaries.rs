//! The numeric summaries a case writes to `cases.parquet`, by the analyses it runs: the names
//! a sensitivity block's `outputs` may give. A test runs cases of every analysis and model kind
//! and checks that every numeric summary they write is listed here.

use crate::model::{CaseConfig, ModelKind};

/// The numeric summaries a case with `config` can write (some may be empty in a given case:
/// a resonance not found, a step-size estimate without step control).
pub fn numeric(config: &CaseConfig) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let add = |out: &mut Vec<String>, names: &[&str]| out.extend(names.iter().map(|n| n.to_string()));
    let a = &config.analyses;
    if config.needs_modal_basis() {
        add(
            &mut out,
            &[
                "modes_count",
                "modes_ritz_vectors",
                "modes_max_hz",
                "modes_max_residual",
                "modes_max_orthogonality_error",
            ],
        );
    }
    if config.model == ModelKind::Track3d {
        add(&mut out, &["vtk_static_max_m_per_n"]);
    }
    if a.track_stiffness.is_some() {
        add(
            &mut out,
            &[
                "stiffness_min_n_per_m",
                "stiffness_min_x_m",
                "stiffness_max_n_per_m",
                "stiffness_max_x_m",
                "stiffness_mean_n_per_m",
            ],
        );
    }
    if a.receptance.is_some() {
        for peak in ["receptance_peak1", "receptance_peak2", "pinned_pinned", "pinned_pinned_dip"] {
            out.push(format!("{peak}_hz"));
            out.push(format!("{peak}_m_per_n"));
        }
    }
    if let Some(c) = &a.contact {
        add(&mut out, &["contact_step_difference_n", "contact_dt_s", "contact_static_load_n", "contact_lowpass_hz"]);
        for w in 1..=config.train.wheelsets() {
            for name in [
                "contact_force_max_n",
                "contact_force_min_n",
                "contact_force_mean_n",
                "contact_force_std_n",
                "dynamic_amplification",
                "contact_loss_s",
                "contact_loss_events",
                "seat_passing_amplitude_n",
            ] {
                out.push(format!("{name}_w{w}"));
            }
        }
        if c.slab_response {
            add(
                &mut out,
                &[
                    "slab_moment_max_nm",
                    "slab_moment_min_nm",
                    "foundation_force_max_n_per_m",
                    "foundation_pressure_max_pa",
                ],
            );
        }
    }
    out
}
