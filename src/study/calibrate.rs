//! Planning a calibration: the `calibrate:` block checked against the study's analyses and its
//! measurements read and cut to their bands, before any case runs. Computes nothing.

use super::error::{Span, SpecIssue};
use super::spec::{CalibrateSpec, DataSource, DataSpec};
use crate::calibration::data::{band_rms, measured_series, third_octave_bands};
use crate::calibration::{DataSet, Observation, Parameter, Settings};
use crate::model::CaseConfig;
use crate::model::measurement::{Measured, MeasuredKind, MeasuredReceptance, MeasuredStiffness, Weights};
use crate::model::schema::{self, ParamDef, Value};

/// Reads a data set's measurement (a file, or another study's case), as the study names it.
pub type MeasuredReader<'a> = dyn Fn(&DataSpec) -> Result<Measured, String> + 'a;

/// A calibration as planned: the parameters with their bounds and first start, the data sets
/// cut to their bands, and the fit's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedCalibration {
    /// The fitted parameters' paths.
    pub parameters: Vec<&'static str>,
    /// The fit's view of them (bounds in SI, scale, first start).
    pub bounds: Vec<Parameter>,
    pub data: Vec<DataSet>,
    pub settings: Settings,
}

impl PlannedCalibration {
    /// The fitted parameters' registry entries.
    pub fn defs(&self) -> Vec<&'static ParamDef> {
        self.parameters.iter().map(|p| schema::find(p).expect("calibrated parameters are registry paths")).collect()
    }

    /// The residuals the data give.
    pub fn residuals(&self) -> usize {
        self.data.iter().map(DataSet::len).sum()
    }
}

fn issue(span: Span, path: impl Into<String>, message: impl Into<String>) -> SpecIssue {
    SpecIssue { span, path: path.into(), message: message.into() }
}

/// Checks the calibration against the case `config` (the study's base with the first start)
/// and reads its data; every problem is a located issue.
pub fn plan_calibration(
    cal: &CalibrateSpec,
    config: &CaseConfig,
    measured: &MeasuredReader,
) -> Result<PlannedCalibration, Vec<SpecIssue>> {
    let mut issues = Vec::new();
    let mut parameters = Vec::new();
    let mut bounds = Vec::new();
    for f in &cal.parameters {
        let shown = format!("calibrate.parameters.{}", f.path);
        let def = schema::find(f.path).expect("calibrated parameters are registry paths");
        if !schema::applies(f.path, config.model) {
            issues.push(issue(f.span, &shown, format!("is not a parameter of model {}", config.model.name())));
            continue;
        }
        if !schema::used_by_analyses(config, f.path) {
            issues.push(issue(
                f.span,
                &shown,
                "no requested analysis reads it, so no data set can determine it: request the analysis that does, or leave the parameter out",
            ));
            continue;
        }
        let initial = match (def.get)(config) {
            Value::Real(x) => x,
            other => unreachable!("a real parameter's value is real, found {other}"),
        };
        if !(f.from..=f.to).contains(&initial) {
            issues.push(issue(
                f.span,
                &shown,
                format!(
                    "its base value {initial} is outside the bounds [{}, {}]: give the first start as `initial:`, or change `base:`",
                    f.from, f.to
                ),
            ));
            continue;
        }
        parameters.push(def.path);
        bounds.push(Parameter {
            name: f.path.to_string(),
            lower: f.from,
            upper: f.to,
            log: f.log,
            initial: Some(initial),
        });
    }
    let mut data = Vec::new();
    for d in &cal.data {
        match data_set(d, d.index, config, measured) {
            Ok(set) => data.push(set),
            Err(e) => issues.push(e),
        }
    }
    let residuals: usize = data.iter().map(DataSet::len).sum();
    if issues.is_empty() && cal.complete && residuals <= bounds.len() {
        issues.push(issue(
            cal.span,
            "calibrate.data",
            format!(
                "{residuals} residuals for {} parameters: a fit needs more data points than parameters",
                bounds.len()
            ),
        ));
    }
    if !issues.is_empty() {
        return Err(issues);
    }
    let settings =
        Settings { starts: cal.starts, max_iterations: cal.max_iterations, seed: cal.seed, ..Settings::default() };
    Ok(PlannedCalibration { parameters, bounds, data, settings })
}

/// One data set: its analysis requested, its measurement read, cut to its band and checked
/// against what the analysis computes.
fn data_set(d: &DataSpec, i: usize, config: &CaseConfig, measured: &MeasuredReader) -> Result<DataSet, SpecIssue> {
    let shown = format!("calibrate.data[{i}]");
    let source = match &d.source {
        DataSource::File(name) => name.clone(),
        DataSource::Study { folder, case } => format!("{folder} case {case}"),
    };
    let analyses = &config.analyses;
    let requested = match d.kind {
        MeasuredKind::Receptance => analyses.receptance.is_some(),
        MeasuredKind::TrackStiffness => analyses.track_stiffness.is_some(),
        MeasuredKind::ContactForce => analyses.contact.is_some(),
        MeasuredKind::Modes => analyses.modes,
    };
    if !requested {
        return Err(issue(
            d.span,
            format!("{shown}.kind"),
            format!(
                "a {} data set needs `analyses.{}`, which the study does not request",
                d.kind.name(),
                d.kind.analysis()
            ),
        ));
    }
    let source_path = match d.source {
        DataSource::File(_) => format!("{shown}.file"),
        DataSource::Study { .. } => format!("{shown}.from_study"),
    };
    let read = measured(d).map_err(|m| issue(d.source_span, &source_path, m))?;
    let observation = match (d.kind, read) {
        (MeasuredKind::Receptance, Measured::Receptance(m)) => {
            let settings = analyses.receptance.as_ref().expect("checked above");
            let excitation = d.excitation.expect("a receptance data set has its excitation");
            if !settings.excitations.contains(&excitation) {
                return Err(issue(
                    d.span,
                    format!("{shown}.excitation"),
                    format!(
                        "`{}` is not one of the receptance's excitations ({}): add it to `analyses.receptance.excitations`",
                        excitation.name(),
                        settings.excitations.iter().map(|e| e.name()).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            let m = receptance_in_band(m, d.band).map_err(|e| issue(d.span, &shown, e))?;
            on_sweep(&m.freq_hz, &settings.frequencies(), settings.f_step).map_err(|e| issue(d.span, &shown, e))?;
            Observation::Receptance { response: d.response, excitation, measured: m }
        }
        (MeasuredKind::TrackStiffness, Measured::TrackStiffness(m)) => {
            let w = analyses.track_stiffness.as_ref().expect("checked above");
            let m = stiffness_in_window(m, d.window).map_err(|e| issue(d.span, &shown, e))?;
            let (a, b) = (config.track.seat_x(w.first_seat), config.track.seat_x(w.last_seat));
            let tol = 1e-9 * b.abs().max(1.0);
            if let Some(x) = m.x_m.iter().find(|&&x| x < a - tol || x > b + tol) {
                return Err(issue(
                    d.span,
                    &shown,
                    format!(
                        "the measured position x = {x} m is outside the computed window [{a}, {b}] m (seats {} to {}): widen `analyses.track_stiffness`, or cut the data with x_min/x_max",
                        w.first_seat, w.last_seat
                    ),
                ));
            }
            Observation::TrackStiffness { measured: m }
        }
        (MeasuredKind::ContactForce, Measured::ContactForce(m)) => contact_force(d, &shown, config, m)?,
        (MeasuredKind::Modes, Measured::Modes(m)) => {
            let (lo, hi) = (d.band.0.unwrap_or(0.0), d.band.1.unwrap_or(f64::INFINITY));
            let keep: Vec<usize> = (0..m.freq_hz.len()).filter(|&i| (lo..=hi).contains(&m.freq_hz[i])).collect();
            if keep.is_empty() {
                return Err(issue(
                    d.span,
                    &shown,
                    format!("the band [{lo}, {hi}] Hz holds none of the measured modes"),
                ));
            }
            let f_max = config.modes.f_max;
            if let Some(&i) = keep.iter().find(|&&i| m.freq_hz[i] >= f_max) {
                return Err(issue(
                    d.span,
                    &shown,
                    format!(
                        "the measured mode at {} Hz is not below `modes.f_max` = {f_max} Hz, the modes the model computes: raise it, or cut the data with f_max",
                        m.freq_hz[i]
                    ),
                ));
            }
            let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
            let measured = crate::model::measurement::MeasuredModes {
                freq_hz: pick(&m.freq_hz),
                damping_ratio: m.damping_ratio.as_deref().map(pick),
                sha256: m.sha256,
            };
            Observation::Modes { measured }
        }
        (kind, _) => unreachable!("the reader of a {} data set returns one", kind.name()),
    };
    let label = match &observation {
        Observation::Receptance { response, excitation, .. } => {
            format!("{i}: receptance {} {}", response.name(), excitation.name())
        }
        Observation::TrackStiffness { .. } => format!("{i}: track_stiffness"),
        Observation::ContactForce { wheelset, .. } => format!("{i}: contact_force wheelset {wheelset}"),
        Observation::Modes { .. } => format!("{i}: modes"),
    };
    Ok(DataSet { label, source, observation, weight: d.weight })
}

/// A measured wheel force: at the model's speed, its one-third-octave bands in [f_min, f_max]
/// each holding spectral lines of the measured series below its Nyquist frequency, and a
/// dynamic force in each.
fn contact_force(
    d: &DataSpec,
    shown: &str,
    config: &CaseConfig,
    m: crate::model::measurement::MeasuredForce,
) -> Result<Observation, SpecIssue> {
    let speed = d.speed.expect("a contact force data set has its speed");
    let model = config.vehicle.speed;
    if ((speed - model) / model).abs() > 1e-3 {
        return Err(issue(
            d.span,
            format!("{shown}.speed"),
            format!(
                "the force was measured at {speed} m/s ({:.1} km/h), the model runs at `vehicle.speed` = {model} m/s ({:.1} km/h): set the model's speed to the measurement's",
                speed * 3.6,
                model * 3.6
            ),
        ));
    }
    let (f_min, f_max) = (d.band.0.expect("checked when read"), d.band.1.expect("checked when read"));
    let bands = third_octave_bands(f_min, f_max);
    if bands.is_empty() {
        return Err(issue(d.span, shown, format!("[{f_min}, {f_max}] Hz holds no one-third-octave centre")));
    }
    let window = (d.window.0.unwrap_or(f64::NEG_INFINITY), d.window.1.unwrap_or(f64::INFINITY));
    let (series, dt) = measured_series(&m, speed, window);
    if series.len() < 16 {
        return Err(issue(d.span, shown, format!("the window holds {} of the measured samples", series.len())));
    }
    let nyquist = 0.5 / dt;
    if let Some(b) = bands.iter().find(|b| b.high > nyquist) {
        return Err(issue(
            d.span,
            format!("{shown}.f_max"),
            format!(
                "the band at {:.0} Hz reaches {:.0} Hz, above the measurement's Nyquist frequency {nyquist:.0} Hz (a sample every {dt} s)",
                b.centre, b.high
            ),
        ));
    }
    let rms = band_rms(&series, dt, &bands);
    if let Some((b, _)) = bands.iter().zip(&rms).find(|(_, (r, lines))| *lines == 0 || *r <= 0.0) {
        return Err(issue(
            d.span,
            format!("{shown}.f_min"),
            format!(
                "the band at {:.1} Hz holds no measured force ({} samples over {:.3} s give lines every {:.2} Hz): raise f_min, or measure longer",
                b.centre,
                series.len(),
                series.len() as f64 * dt,
                1.0 / (series.len() as f64 * dt)
            ),
        ));
    }
    Ok(Observation::ContactForce {
        wheelset: d.wheelset,
        speed,
        window,
        bands,
        measured_rms: rms.into_iter().map(|(r, _)| r).collect(),
        measured: m,
    })
}

/// The points of `m` in the band [lo, hi] (either end open).
fn receptance_in_band(m: MeasuredReceptance, band: (Option<f64>, Option<f64>)) -> Result<MeasuredReceptance, String> {
    let (lo, hi) = (band.0.unwrap_or(f64::NEG_INFINITY), band.1.unwrap_or(f64::INFINITY));
    let keep: Vec<usize> = (0..m.freq_hz.len()).filter(|&i| (lo..=hi).contains(&m.freq_hz[i])).collect();
    if keep.len() < 2 {
        return Err(format!(
            "the band [{lo}, {hi}] Hz holds {} of the measured frequencies (the data span [{}, {}] Hz); a data set needs two",
            keep.len(),
            m.freq_hz[0],
            m.freq_hz[m.freq_hz.len() - 1]
        ));
    }
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let weights = match &m.weights {
        Weights::Equal => Weights::Equal,
        Weights::Coherence(c) => Weights::Coherence(pick(c)),
        Weights::Sigma(s) => Weights::Sigma(pick(s)),
    };
    Ok(MeasuredReceptance {
        freq_hz: pick(&m.freq_hz),
        re_m_per_n: pick(&m.re_m_per_n),
        im_m_per_n: pick(&m.im_m_per_n),
        weights,
        sha256: m.sha256,
    })
}

/// Every measured frequency is one of the sweep's (within 1e-9 relative).
fn on_sweep(measured: &[f64], sweep: &[f64], step: f64) -> Result<(), String> {
    let (first, last) = (sweep[0], sweep[sweep.len() - 1]);
    let (a, b) = (measured[0], measured[measured.len() - 1]);
    if b < first || a > last {
        return Err(format!(
            "the measured frequencies [{a}, {b}] Hz do not overlap the receptance's sweep [{first}, {last}] Hz: set `analyses.receptance.f_min`/`f_max`, or the data set's f_min/f_max"
        ));
    }
    for &f in measured {
        let k = ((f - first) / step).round();
        let on = k >= 0.0 && (k as usize) < sweep.len() && (sweep[k as usize] - f).abs() <= 1e-9 * f.abs().max(1.0);
        if !on {
            return Err(format!(
                "the measured frequency {f} Hz is not on the receptance's sweep ({first} Hz to {last} Hz every {step} Hz): choose `analyses.receptance` f_min, f_max and f_step so that it computes every measured frequency, or cut the data with f_min/f_max"
            ));
        }
    }
    Ok(())
}

/// The points of `m` in the window [lo, hi] (either end open).
fn stiffness_in_window(m: MeasuredStiffness, band: (Option<f64>, Option<f64>)) -> Result<MeasuredStiffness, String> {
    let (lo, hi) = (band.0.unwrap_or(f64::NEG_INFINITY), band.1.unwrap_or(f64::INFINITY));
    let keep: Vec<usize> = (0..m.x_m.len()).filter(|&i| (lo..=hi).contains(&m.x_m[i])).collect();
    if keep.is_empty() {
        return Err(format!(
            "the window [{lo}, {hi}] m holds none of the measured positions (the data span [{}, {}] m)",
            m.x_m[0],
            m.x_m[m.x_m.len() - 1]
        ));
    }
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    Ok(MeasuredStiffness {
        x_m: pick(&m.x_m),
        stiffness_n_per_m: pick(&m.stiffness_n_per_m),
        sigma: m.sigma.as_deref().map(pick),
        sha256: m.sha256,
    })
}
