//! One case: build the track, run the requested analyses, return summaries and long tables.

use crate::analysis::TrackModel2d;
use crate::analysis::receptance::{self, ReceptanceCurve};
use crate::analysis::stiffness::{self, TrackStiffness};
use crate::assembly::track2d::bed_modulus_at_nodes;
use crate::error::Result;
use crate::model::CaseConfig;
pub use crate::output::CaseOutput;
use crate::output::{Scalar, Table};

fn put(out: &mut CaseOutput, name: &str, v: Option<f64>) {
    out.summaries.push((name.to_string(), v.map_or(Scalar::Null, Scalar::F64)));
}

fn stiffness_table(s: &TrackStiffness) -> Table {
    Table::default().f64("x_m", s.x.clone()).f64("stiffness_n_per_m", s.stiffness.clone())
}

fn receptance_table(curves: &[ReceptanceCurve]) -> Table {
    let mut t = Table::default();
    for c in curves {
        let n = c.frequency.len();
        t.append(
            Table::default()
                .str("response", vec![c.response.name().to_string(); n])
                .str("excitation", vec![c.excitation.name().to_string(); n])
                .f64("freq_hz", c.frequency.clone())
                .f64("re_m_per_n", c.value.iter().map(|z| z.re).collect())
                .f64("im_m_per_n", c.value.iter().map(|z| z.im).collect())
                .f64("abs_m_per_n", c.value.iter().map(|z| z.norm()).collect())
                .f64("phase_rad", c.value.iter().map(|z| z.im.atan2(z.re)).collect()),
        );
    }
    t
}

/// Runs one case. Pure: the same configuration gives the same output.
pub fn run_case(config: &CaseConfig) -> Result<CaseOutput> {
    let model = TrackModel2d::new(&config.track)?;
    let mut out = CaseOutput::default();
    let bed = bed_modulus_at_nodes(&config.track, &model.mesh);
    out.tables.push((
        "foundation".into(),
        Table::default().f64("x_m", model.mesh.x.clone()).f64("bed_modulus_n_per_m3", bed),
    ));
    if let Some(window) = &config.analyses.track_stiffness {
        let s = stiffness::track_stiffness(&model, window)?;
        let sum = s.summary();
        put(&mut out, "stiffness_min_n_per_m", Some(sum.min));
        put(&mut out, "stiffness_min_x_m", Some(sum.x_min));
        put(&mut out, "stiffness_max_n_per_m", Some(sum.max));
        put(&mut out, "stiffness_max_x_m", Some(sum.x_max));
        put(&mut out, "stiffness_mean_n_per_m", Some(sum.mean));
        out.tables.push(("track_stiffness".into(), stiffness_table(&s)));
    }
    if let Some(settings) = &config.analyses.receptance {
        let curves = receptance::receptance(&model, settings)?;
        let s = receptance::summarize(&curves);
        for (i, p) in s.peaks.iter().enumerate() {
            put(&mut out, &format!("receptance_peak{}_hz", i + 1), p.map(|p| p.frequency));
            put(&mut out, &format!("receptance_peak{}_m_per_n", i + 1), p.map(|p| p.magnitude));
        }
        put(&mut out, "pinned_pinned_hz", s.pinned_pinned_peak.map(|p| p.frequency));
        put(&mut out, "pinned_pinned_m_per_n", s.pinned_pinned_peak.map(|p| p.magnitude));
        put(&mut out, "pinned_pinned_dip_hz", s.pinned_pinned_dip.map(|p| p.frequency));
        out.tables.push(("receptance".into(), receptance_table(&curves)));
    }
    Ok(out)
}
