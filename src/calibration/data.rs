//! The data sets of a calibration and their residuals against a case's tables: a measured
//! receptance (thesis section 3.3.1) on ln|H| and on its phase ([`objective::
//! receptance_residuals`]), a measured track stiffness (section 3.2.2) on ln k,
//!   r_i = sqrt(w) (ln k_model(x_i) - ln k_measured(x_i)) / sigma_i,
//! with k_model interpolated linearly between the computed positions, and a measured wheel
//! force (thesis Further Work: "dynamic vertical wheel–rail contact force measured with for
//! example an instrumented wheelset") on the RMS of its dynamic part in one-third-octave bands,
//!   r_b = sqrt(w) ln(RMS_model,b / RMS_measured,b),
//! so that no phase alignment of the measured series with the model's is assumed; and measured
//! natural frequencies (with damping ratios) against the model's complex modes (thesis section
//! 2.3.2, eq. 2.21), each measured mode paired with the model's mode nearest in ln f not yet paired,
//!   r = sqrt(w) ln(f_model / f_measured),  r = sqrt(w) ln(zeta_model / zeta_measured).
//! w is the data
//! set's weight (it multiplies the data set's squared residuals; sigma_i = 1 where the file gives
//! none).

use super::objective;
use crate::analysis::receptance::Response;
use crate::model::analyses::Excitation;
use crate::model::measurement::{ForceAxis, MeasuredForce, MeasuredModes, MeasuredReceptance, MeasuredStiffness};
use crate::results::table::{Column, Table};
use faer::c64;

/// What a data set measured, and where.
#[derive(Debug, Clone, PartialEq)]
pub enum Observation {
    /// A receptance of `response` to a force at `excitation`, at the measured frequencies.
    Receptance { response: Response, excitation: Excitation, measured: MeasuredReceptance },
    /// The track stiffness at the measured positions.
    TrackStiffness { measured: MeasuredStiffness },
    /// The wheel force of `wheelset` (from 1) at `speed` [m/s], compared in `bands`; the model's
    /// run (and a force measured against position) taken over `window` [m] of the wheel's
    /// position; the measured band RMS computed once.
    ContactForce {
        wheelset: usize,
        speed: f64,
        window: (f64, f64),
        bands: Vec<Band>,
        measured_rms: Vec<f64>,
        measured: MeasuredForce,
    },
    /// Natural frequencies (and damping ratios), against the model's complex modes.
    Modes { measured: MeasuredModes },
}

/// A one-third-octave band [Hz]: the exact base-10 centre 10^(n/10) and its edges
/// 10^(±1/20) times it (IEC 61260).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    pub centre: f64,
    pub low: f64,
    pub high: f64,
}

/// The one-third-octave bands whose centres lie in [f_min, f_max].
pub fn third_octave_bands(f_min: f64, f_max: f64) -> Vec<Band> {
    let first = (10.0 * f_min.log10()).ceil() as i32;
    let last = (10.0 * f_max.log10()).floor() as i32;
    (first..=last)
        .map(|n| {
            let centre = 10f64.powf(f64::from(n) / 10.0);
            Band { centre, low: centre * 10f64.powf(-0.05), high: centre * 10f64.powf(0.05) }
        })
        .collect()
}

/// The RMS of the dynamic part of a signal sampled every `dt` [s] in each band, and the number
/// of spectral lines (spacing 1 / (N dt)) each holds: the one-sided power of the signal less its
/// mean summed over the lines in (low, high].
pub fn band_rms(signal: &[f64], dt: f64, bands: &[Band]) -> Vec<(f64, usize)> {
    let mean = signal.iter().sum::<f64>() / signal.len().max(1) as f64;
    let dynamic: Vec<f64> = signal.iter().map(|v| v - mean).collect();
    let power = crate::dynamics::spectrum::one_sided_power(&dynamic, dt);
    bands
        .iter()
        .map(|b| {
            let lines: Vec<f64> = power.iter().filter(|(f, _)| *f > b.low && *f <= b.high).map(|(_, p)| *p).collect();
            (lines.iter().sum::<f64>().sqrt(), lines.len())
        })
        .collect()
}

/// The samples of a measured force (and their interval [s]) in a window of the wheel's position:
/// a force against position is cut to it, a force against time is taken whole.
pub fn measured_series(m: &MeasuredForce, speed: f64, window: (f64, f64)) -> (Vec<f64>, f64) {
    match m.axis {
        ForceAxis::Time => (m.force_n.clone(), m.step),
        ForceAxis::Position => {
            let inside =
                (0..m.force_n.len()).filter(|&i| (window.0..=window.1).contains(&(m.start + i as f64 * m.step)));
            (inside.map(|i| m.force_n[i]).collect(), m.step / speed)
        }
    }
}

/// One data set of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSet {
    /// How tables and messages name it (`receptance rail_direct seat`, `track_stiffness`).
    pub label: String,
    /// Where it came from (a file's path, or a study's folder and case).
    pub source: String,
    pub observation: Observation,
    /// Multiplies the data set's squared residuals.
    pub weight: f64,
}

/// One compared point: what it is, where, the measured and the model's value (SI), and the
/// weighted residual.
#[derive(Debug, Clone, PartialEq)]
pub struct Compared {
    /// `abs_m_per_n`, `phase_rad` or `stiffness_n_per_m`.
    pub quantity: &'static str,
    /// `freq_hz` or `x_m`.
    pub abscissa_name: &'static str,
    pub abscissa: f64,
    pub measured: f64,
    pub fitted: f64,
    pub residual: f64,
}

fn column<'t>(table: &'t Table, name: &str) -> Option<&'t Column> {
    table.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c)
}

fn table<'t>(tables: &'t [(String, Table)], name: &str) -> Result<&'t Table, String> {
    tables
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, t)| t)
        .ok_or_else(|| format!("the case has no {name} table (request `analyses.{name}`)"))
}

impl DataSet {
    /// The number of residuals it gives.
    pub fn len(&self) -> usize {
        match &self.observation {
            Observation::Receptance { measured, .. } => 2 * measured.freq_hz.len(),
            Observation::TrackStiffness { measured } => measured.x_m.len(),
            Observation::ContactForce { bands, .. } => bands.len(),
            Observation::Modes { measured } => {
                measured.freq_hz.len() * if measured.damping_ratio.is_some() { 2 } else { 1 }
            }
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Its weighted residuals against a case's tables.
    pub fn residuals(&self, tables: &[(String, Table)]) -> Result<Vec<f64>, String> {
        Ok(self.compare(tables)?.into_iter().map(|c| c.residual).collect())
    }

    /// Every point compared against a case's tables, in the residuals' order.
    pub fn compare(&self, tables: &[(String, Table)]) -> Result<Vec<Compared>, String> {
        let scale = self.weight.sqrt();
        match &self.observation {
            Observation::Receptance { response, excitation, measured } => {
                let model = model_receptance(table(tables, "receptance")?, *response, *excitation, &measured.freq_hz)?;
                let data: Vec<c64> =
                    measured.re_m_per_n.iter().zip(&measured.im_m_per_n).map(|(&r, &i)| c64::new(r, i)).collect();
                let weights: Vec<f64> =
                    objective::weights(&measured.weights, data.len()).into_iter().map(|w| w * scale).collect();
                let r = objective::receptance_residuals(&model, &data, &weights);
                let n = data.len();
                let point = |quantity, i: usize, measured: f64, fitted: f64, residual: f64| Compared {
                    quantity,
                    abscissa_name: "freq_hz",
                    abscissa: self.freq(i),
                    measured,
                    fitted,
                    residual,
                };
                let magnitudes = (0..n).map(|i| point("abs_m_per_n", i, data[i].norm(), model[i].norm(), r[i]));
                let phases = (0..n).map(|i| point("phase_rad", i, data[i].arg(), model[i].arg(), r[n + i]));
                Ok(magnitudes.chain(phases).collect())
            }
            Observation::TrackStiffness { measured } => {
                let model = model_stiffness(table(tables, "track_stiffness")?, &measured.x_m)?;
                Ok((0..measured.x_m.len())
                    .map(|i| {
                        let sigma = measured.sigma.as_ref().map_or(1.0, |s| s[i]);
                        let (k, km) = (measured.stiffness_n_per_m[i], model[i]);
                        Compared {
                            quantity: "stiffness_n_per_m",
                            abscissa_name: "x_m",
                            abscissa: measured.x_m[i],
                            measured: k,
                            fitted: km,
                            residual: scale * (km.ln() - k.ln()) / sigma,
                        }
                    })
                    .collect())
            }
            Observation::ContactForce { wheelset, window, bands, measured_rms, .. } => {
                let (series, dt) = model_force(table(tables, "contact_force")?, *wheelset, *window)?;
                let model = band_rms(&series, dt, bands);
                bands
                    .iter()
                    .zip(&model)
                    .zip(measured_rms)
                    .map(|((b, &(rms, lines)), &m)| {
                        if lines == 0 {
                            return Err(format!(
                                "the band {:.1}-{:.1} Hz holds no spectral line of the model's force ({} samples every {dt} s): run a longer `analyses.contact.distance`, or raise `f_min`",
                                b.low,
                                b.high,
                                series.len()
                            ));
                        }
                        Ok(Compared {
                            quantity: "force_rms_n",
                            abscissa_name: "freq_hz",
                            abscissa: b.centre,
                            measured: m,
                            fitted: rms,
                            residual: scale * (rms / m).ln(),
                        })
                    })
                    .collect()
            }
            Observation::Modes { measured } => {
                let pairs = paired_modes(table(tables, "modes")?, &measured.freq_hz)?;
                let point = |quantity, i: usize, m: f64, f: f64| Compared {
                    quantity,
                    abscissa_name: "freq_hz",
                    abscissa: measured.freq_hz[i],
                    measured: m,
                    fitted: f,
                    residual: scale * (f / m).ln(),
                };
                let mut out: Vec<Compared> =
                    pairs.iter().enumerate().map(|(i, p)| point("freq_hz", i, measured.freq_hz[i], p.0)).collect();
                if let Some(z) = &measured.damping_ratio {
                    out.extend(pairs.iter().enumerate().map(|(i, p)| point("damping_ratio", i, z[i], p.1)));
                }
                Ok(out)
            }
        }
    }

    fn freq(&self, i: usize) -> f64 {
        match &self.observation {
            Observation::Receptance { measured, .. } => measured.freq_hz[i],
            Observation::TrackStiffness { measured } => measured.x_m[i],
            Observation::ContactForce { bands, .. } => bands[i].centre,
            Observation::Modes { measured } => measured.freq_hz[i],
        }
    }
}

/// The model's receptance of `response` to `excitation` at `freq_hz` (increasing, each one of
/// the table's frequencies within 1e-9 relative).
fn model_receptance(
    table: &Table,
    response: Response,
    excitation: Excitation,
    freq_hz: &[f64],
) -> Result<Vec<c64>, String> {
    let (Some(Column::Str(responses)), Some(Column::Str(excitations))) =
        (column(table, "response"), column(table, "excitation"))
    else {
        return Err("the receptance table has no response or excitation".into());
    };
    let (Some(Column::F64(f)), Some(Column::F64(re)), Some(Column::F64(im))) =
        (column(table, "freq_hz"), column(table, "re_m_per_n"), column(table, "im_m_per_n"))
    else {
        return Err("the receptance table has no frequencies or values".into());
    };
    let rows: Vec<usize> = (0..table.rows())
        .filter(|&i| {
            responses[i].as_deref() == Some(response.name()) && excitations[i].as_deref() == Some(excitation.name())
        })
        .collect();
    // Both in increasing frequency: one pass matches each measured frequency to its row.
    let mut model = Vec::with_capacity(freq_hz.len());
    let mut next = rows.iter().copied().peekable();
    for &fm in freq_hz {
        while next.next_if(|&i| f[i].is_none_or(|fi| fi < fm * (1.0 - 1e-9))).is_some() {}
        let row = next.next_if(|&i| f[i].is_some_and(|fi| (fi - fm).abs() <= 1e-9 * fm)).ok_or_else(|| {
            format!(
                "the model's {} receptance {} has no frequency {fm} Hz of the measured data",
                response.name(),
                excitation.name()
            )
        })?;
        model.push(c64::new(re[row].unwrap_or(f64::NAN), im[row].unwrap_or(f64::NAN)));
    }
    Ok(model)
}

/// The model's track stiffness at `x_m`, linear between its computed positions.
fn model_stiffness(table: &Table, x_m: &[f64]) -> Result<Vec<f64>, String> {
    let (Some(Column::F64(x)), Some(Column::F64(k))) = (column(table, "x_m"), column(table, "stiffness_n_per_m"))
    else {
        return Err("the track_stiffness table has no positions or stiffnesses".into());
    };
    let points: Vec<(f64, f64)> = x.iter().zip(k).filter_map(|(x, k)| Some(((*x)?, (*k)?))).collect();
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return Err("the model's track stiffness is empty".into());
    };
    let tol = 1e-9 * (last.0 - first.0).abs().max(1.0);
    x_m.iter()
        .map(|&xm| {
            if xm < first.0 - tol || xm > last.0 + tol {
                return Err(format!(
                    "the measured position x = {xm} m is outside the model's window [{}, {}] m (set `analyses.track_stiffness.first_seat`/`last_seat`)",
                    first.0, last.0
                ));
            }
            let j = points.partition_point(|p| p.0 < xm).clamp(1, points.len().max(2) - 1);
            if points.len() == 1 {
                return Ok(points[0].1);
            }
            let ((x0, k0), (x1, k1)) = (points[j - 1], points[j]);
            let t = if x1 > x0 { ((xm - x0) / (x1 - x0)).clamp(0.0, 1.0) } else { 0.0 };
            Ok(k0 + t * (k1 - k0))
        })
        .collect()
}

/// The model's complex modes (frequency, damping ratio) paired with measured frequencies: each
/// measured one, in order, with the model's nearest in ln f that no earlier one took.
fn paired_modes(table: &Table, measured: &[f64]) -> Result<Vec<(f64, f64)>, String> {
    let (Some(Column::Str(kind)), Some(Column::F64(f)), Some(Column::F64(z))) =
        (column(table, "kind"), column(table, "freq_hz"), column(table, "damping_ratio"))
    else {
        return Err("the modes table has no kind, freq_hz or damping_ratio".into());
    };
    let model: Vec<(f64, f64)> = (0..table.rows())
        .filter(|&i| kind[i].as_deref() == Some("complex"))
        .filter_map(|i| Some((f[i]?, z[i]?)))
        .filter(|(f, _)| *f > 0.0)
        .collect();
    if model.len() < measured.len() {
        return Err(format!("the model has {} complex modes for {} measured ones", model.len(), measured.len()));
    }
    let mut taken = vec![false; model.len()];
    measured
        .iter()
        .map(|&fm| {
            let (j, _) = model
                .iter()
                .enumerate()
                .filter(|(j, _)| !taken[*j])
                .map(|(j, m)| (j, (m.0 / fm).ln().abs()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("more model modes than measured ones");
            taken[j] = true;
            Ok(model[j])
        })
        .collect()
}

/// The model's force of `wheelset` over `window` of the wheel's position, and its sampling
/// interval [s].
fn model_force(table: &Table, wheelset: usize, window: (f64, f64)) -> Result<(Vec<f64>, f64), String> {
    let (Some(Column::I64(w)), Some(Column::F64(t)), Some(Column::F64(x)), Some(Column::F64(f))) =
        (column(table, "wheelset"), column(table, "t_s"), column(table, "x_m"), column(table, "force_n"))
    else {
        return Err("the contact_force table has no wheelset, t_s, x_m or force_n".into());
    };
    let rows: Vec<usize> = (0..table.rows())
        .filter(|&i| w[i] == Some(wheelset as i64) && x[i].is_some_and(|x| (window.0..=window.1).contains(&x)))
        .collect();
    if rows.len() < 16 {
        return Err(format!(
            "the model's force of wheelset {wheelset} has {} samples in the window [{}, {}] m",
            rows.len(),
            window.0,
            window.1
        ));
    }
    let times: Vec<f64> = rows.iter().map(|&i| t[i].unwrap_or(f64::NAN)).collect();
    let dt = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    Ok((rows.iter().map(|&i| f[i].unwrap_or(f64::NAN)).collect(), dt))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stiffness_table() -> Table {
        Table::default().f64("x_m", vec![0.0, 1.0, 2.0]).f64("stiffness_n_per_m", vec![1e8, 2e8, 1e8])
    }

    /// The track stiffness is interpolated linearly (1.5e8 N/m halfway), weighed by sqrt(w) /
    /// sigma on ln k, and a position outside the computed window is refused with the window.
    #[test]
    fn stiffness_residuals_interpolate_and_weigh() {
        let data = |x: Vec<f64>, k: Vec<f64>, sigma| DataSet {
            label: "track_stiffness".into(),
            source: "k.csv".into(),
            observation: Observation::TrackStiffness {
                measured: MeasuredStiffness { x_m: x, stiffness_n_per_m: k, sigma, sha256: String::new() },
            },
            weight: 4.0,
        };
        let tables = vec![("track_stiffness".to_string(), stiffness_table())];
        let r = data(vec![0.5, 2.0], vec![1.5e8, 1e8], None).residuals(&tables).unwrap();
        assert!(r[0].abs() < 1e-15 && r[1].abs() < 1e-15, "{r:?}");
        let r = data(vec![1.0], vec![1e8], Some(vec![0.5])).residuals(&tables).unwrap();
        assert!((r[0] - 2.0 * 2f64.ln() / 0.5).abs() < 1e-12, "{r:?}");
        let e = data(vec![2.5], vec![1e8], None).residuals(&tables).unwrap_err();
        assert!(e.contains("x = 2.5 m") && e.contains("[0, 2] m"), "{e}");
        let e = data(vec![1.0], vec![1e8], None).residuals(&[]).unwrap_err();
        assert!(e.contains("analyses.track_stiffness"), "{e}");
    }

    /// Band RMS against Parseval: sines of amplitude 2 at 50 Hz and 1 at 200 Hz (on whole
    /// lines of a 1 s record) give RMS sqrt(2) and sqrt(1/2) in their bands within 1e-11 (beside a mean of 1e5), and
    /// nothing in a band between; the bands' centres are the exact base-10 ones (50.12, 199.5 Hz).
    #[test]
    fn band_rms_follows_parseval() {
        let dt = 1e-3;
        let tau = std::f64::consts::TAU;
        let s: Vec<f64> = (0..1000)
            .map(|i| 1e5 + 2.0 * (tau * 50.0 * i as f64 * dt).sin() + (tau * 200.0 * i as f64 * dt).cos())
            .collect();
        let bands = third_octave_bands(45.0, 210.0);
        assert_eq!(bands.len(), 7);
        assert!((bands[0].centre - 50.118723362727).abs() < 1e-9 && (bands[6].centre - 199.52623149689).abs() < 1e-9);
        let rms = band_rms(&s, dt, &bands);
        assert!((rms[0].0 - 2f64.sqrt()).abs() < 1e-11, "{rms:?}");
        assert!((rms[6].0 - 0.5f64.sqrt()).abs() < 1e-11, "{rms:?}");
        assert!(rms[3].0 < 1e-9 && rms[3].1 == 23, "{rms:?}");
    }
}
