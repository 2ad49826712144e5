//! A calibration run (thesis Further Work, chapter 6: the model "tuned with respect to real
//! life experimental data"): the study's base case with the fitted parameters set, run through
//! [`Evaluations`] (cached, resumable, `-j`, failures recorded), its tables compared with the
//! data sets by [`calibration::DataSet`], fitted by [`calibration::fit`]; then the fitted case's
//! tables and the calibration's own are written. Orchestration only: the residuals are the
//! data sets', the responses the case's, the estimates the fit's.

use super::evaluations::Evaluations;
use super::runner::{CaseResult, Event, Extra, Outcome, RunOptions, write_tables};
use crate::calibration::{self, DataSet, Fit, Stop};
use crate::error::{Error, Result};
use crate::model::CaseConfig;
use crate::model::schema::{Kind, ParamDef, Value};
use crate::output::{CaseOutput, Column, Table};
use crate::study::plan::case_at;
use crate::study::{Plan, PlannedCalibration};
use std::path::PathBuf;
use std::sync::Mutex;

/// The tables a calibration writes beside its fitted case's.
pub const TABLES: &[&str] = &[
    "calibration",
    "calibration_correlation",
    "calibration_iterations",
    "calibration_residuals",
    "calibration_starts",
];

/// The model a calibration fits: `base` with `parameters` set to each point's values.
pub struct CaseModel<'a> {
    pub base: CaseConfig,
    pub parameters: Vec<&'static ParamDef>,
    pub data: Vec<DataSet>,
    pub evaluations: &'a Evaluations<'a>,
    /// A failure of the folder or the cache (not of a case), kept for the caller.
    failure: Mutex<Option<Error>>,
}

impl<'a> CaseModel<'a> {
    pub fn new(
        base: CaseConfig,
        parameters: Vec<&'static ParamDef>,
        data: Vec<DataSet>,
        evaluations: &'a Evaluations<'a>,
    ) -> Self {
        CaseModel { base, parameters, data, evaluations, failure: Mutex::new(None) }
    }

    /// The case of a point.
    pub fn config(&self, point: &[f64]) -> CaseConfig {
        let mut c = self.base.clone();
        for (def, &x) in self.parameters.iter().zip(point) {
            (def.set)(&mut c, Value::Real(x));
        }
        c
    }

    /// The failure of the folder or the cache that stopped an evaluation, if one did.
    pub fn take_failure(&self) -> Option<Error> {
        self.failure.lock().expect("not poisoned").take()
    }

    /// The residuals of a case's tables against every data set, in the data's order.
    fn residuals_of(&self, out: &CaseOutput) -> std::result::Result<Vec<f64>, String> {
        let mut r = Vec::new();
        for d in &self.data {
            r.extend(d.residuals(&out.tables).map_err(|e| format!("data set {}: {e}", d.label))?);
        }
        Ok(r)
    }
}

impl calibration::Evaluate for CaseModel<'_> {
    fn residuals(&self, points: &[Vec<f64>]) -> Vec<std::result::Result<Vec<f64>, String>> {
        let configs: Vec<CaseConfig> = points.iter().map(|p| self.config(p)).collect();
        match self.evaluations.run(&configs) {
            Err(e) => {
                let message = e.to_string();
                self.failure.lock().expect("not poisoned").get_or_insert(e);
                vec![Err(message); points.len()]
            }
            Ok(results) => results
                .into_iter()
                .map(|r| match r.outcome {
                    Outcome::Done(out) => self.residuals_of(&out),
                    Outcome::Failed(message, _) | Outcome::NotRun(message) => Err(message),
                })
                .collect(),
        }
    }
}

/// What a calibration run gave.
#[derive(Debug)]
pub struct CalibrationReport {
    /// The fit (`None` when every start failed: `problems` says why).
    pub fit: Option<Fit>,
    /// The parameter paths, in the fit's order, and their units.
    pub parameters: Vec<(&'static str, String)>,
    /// Cases the fit asked for (each point once per batch; the cache answers repeats).
    pub evaluations: usize,
    /// Why the calibration is not a success (a start whose model failed, a best start that did
    /// not converge, a fitted case that failed); empty for a result.
    pub problems: Vec<String>,
    /// What is worth saying of a result (another start that stopped at its iteration limit).
    pub warnings: Vec<String>,
    /// The fitted case's status (`ok`, or why not).
    pub fitted: Option<std::result::Result<String, String>>,
    pub out_dir: PathBuf,
}

impl CalibrationReport {
    /// Converged, and no start failed.
    pub fn succeeded(&self) -> bool {
        self.problems.is_empty() && self.fit.as_ref().is_some_and(Fit::converged)
    }
}

fn unit(def: &ParamDef) -> String {
    match def.kind {
        Kind::Real { dim, .. } => dim.to_string(),
        _ => String::new(),
    }
}

/// Runs the calibration of `plan` and writes its tables (those of the fitted case, and
/// [`TABLES`]).
pub fn run_calibration(plan: &Plan, opts: &RunOptions, on_event: &(dyn Fn(Event) + Sync)) -> Result<CalibrationReport> {
    let cal = plan.calibration.as_ref().expect("run_calibration is given a calibration's plan");
    let evaluations = Evaluations::open(&plan.name, opts, on_event)?;
    let model = CaseModel::new(plan.cases[0].config.clone(), cal.defs(), cal.data.clone(), &evaluations);
    let fitted = calibration::fit(&model, &cal.bounds, &cal.settings);
    if let Some(e) = model.take_failure() {
        return Err(e);
    }
    let parameters: Vec<(&'static str, String)> = cal.defs().into_iter().map(|d| (d.path, unit(d))).collect();
    let fit = match fitted {
        Ok(fit) => fit,
        Err(calibration::Error::AllStartsFailed { start, reason }) => {
            return Ok(CalibrationReport {
                fit: None,
                parameters,
                evaluations: evaluations.count(),
                problems: vec![format!("every start failed; the first, start {start}: {reason}")],
                warnings: Vec::new(),
                fitted: None,
                out_dir: opts.out_dir.clone(),
            });
        }
        Err(e) => return Err(e.into()),
    };
    let best = &fit.starts[fit.best];
    // A start whose model failed, or a best start that did not converge, makes the fit no
    // result; another start that stopped at its iteration limit in a basin of higher cost is
    // said, not an error (the multi-start is there to leave such minima behind).
    let mut problems = Vec::new();
    let mut warnings = Vec::new();
    for s in fit.starts.iter().filter(|s| !s.stop.converged()) {
        let what = match &s.failure {
            Some(reason) => format!("start {}: {}: {reason}", s.start, s.stop.describe()),
            None => format!("start {}: {}", s.start, s.stop.describe()),
        };
        if s.stop == Stop::Failed || s.start == fit.best {
            problems.push(what);
        } else {
            warnings.push(format!(
                "{what}, at cost {:.6e} against the best start's {:.6e}: another local minimum, not used",
                s.cost, best.cost
            ));
        }
    }
    let fitted_config = model.config(&best.value);
    // The fitted case, and the first start's (the study's base: what the fit improved on);
    // both are the cache's.
    let mut batch = evaluations.run(&[fitted_config.clone(), plan.cases[0].config.clone()])?;
    let first = batch.pop().expect("two cases ran");
    let mut result = batch.pop().expect("two cases ran");
    let count = evaluations.count();
    let none = CaseOutput::default();
    let initial = match &first.outcome {
        Outcome::Done(out) => out,
        _ => &none,
    };
    let tables = match &result.outcome {
        Outcome::Done(out) => tables(cal, &fit, &parameters, out, initial),
        Outcome::Failed(m, _) | Outcome::NotRun(m) => {
            problems.push(format!("the fitted case failed: {m}"));
            tables(cal, &fit, &parameters, &none, initial)
        }
    };
    let manifest = manifest(cal, &fit, count);
    let status = match &result.outcome {
        Outcome::Done(_) => Ok(result.id.clone()),
        Outcome::Failed(m, _) | Outcome::NotRun(m) => Err(m.clone()),
    };
    // Still inside the folder's lock, which `evaluations` holds.
    write_fitted(plan, cal, fitted_config, &mut result, opts, Extra { tables, manifest: Some(manifest) })?;
    drop(evaluations);
    Ok(CalibrationReport {
        fit: Some(fit),
        parameters,
        evaluations: count,
        problems,
        warnings,
        fitted: Some(status),
        out_dir: opts.out_dir.clone(),
    })
}

/// Writes the fitted case's tables (as case 0 of the folder) with the calibration's.
fn write_fitted(
    plan: &Plan,
    cal: &PlannedCalibration,
    config: CaseConfig,
    result: &mut CaseResult,
    opts: &RunOptions,
    extra: Extra,
) -> Result<()> {
    let mut case = case_at(0, config);
    case.varied = cal.defs().into_iter().map(|d| (d.path, (d.get)(&case.config))).collect();
    result.index = 0;
    let fitted = Plan { cases: vec![case], varied_paths: cal.parameters.clone(), ..plan.clone() };
    write_tables(&fitted, std::slice::from_mut(result), opts, extra)?;
    Ok(())
}

fn str_column(v: Vec<Option<String>>) -> Column {
    Column::Str(v)
}

/// The calibration's tables: the estimates, their correlation, every accepted iterate, the
/// residuals of the fitted case (and of the first start, `initial`), and how each start ended.
fn tables(
    cal: &PlannedCalibration,
    fit: &Fit,
    parameters: &[(&'static str, String)],
    fitted: &CaseOutput,
    initial: &CaseOutput,
) -> Vec<(String, Table)> {
    let e = &fit.estimates;
    let at_bound: Vec<Option<String>> = e
        .iter()
        .zip(&cal.bounds)
        .map(|(e, b)| {
            e.at_bound
                .then(|| if (e.value - b.lower).abs() <= (e.value - b.upper).abs() { "lower" } else { "upper" }.into())
        })
        .collect();
    // A fit that did not converge is no estimate: every row says so, not only the exit status.
    let unconverged =
        (!fit.converged()).then(|| format!("the fit did not converge: {}", fit.starts[fit.best].stop.describe()));
    let notes: Vec<Option<String>> = e
        .iter()
        .map(|e| {
            let all: Vec<String> = unconverged.iter().cloned().chain(e.notes.iter().cloned()).collect();
            (!all.is_empty()).then(|| all.join("; "))
        })
        .collect();
    let estimates = Table::default()
        .str("parameter", parameters.iter().map(|(p, _)| p.to_string()).collect())
        .str("unit", parameters.iter().map(|(_, u)| u.clone()).collect())
        .str("scale", cal.bounds.iter().map(|b| if b.log { "log" } else { "linear" }.to_string()).collect())
        .f64("lower", cal.bounds.iter().map(|b| b.lower).collect())
        .f64("upper", cal.bounds.iter().map(|b| b.upper).collect())
        .f64("initial", e.iter().map(|e| e.initial).collect())
        .f64("value", e.iter().map(|e| e.value).collect())
        .f64("std_error", e.iter().map(|e| e.std_error).collect())
        .f64("ci95_low", e.iter().map(|e| e.ci95_low).collect())
        .f64("ci95_high", e.iter().map(|e| e.ci95_high).collect())
        .with("at_bound", str_column(at_bound))
        .with("note", str_column(notes));
    let mut correlation = Table::default().str("parameter", parameters.iter().map(|(p, _)| p.to_string()).collect());
    for (j, (p, _)) in parameters.iter().enumerate() {
        correlation = correlation.f64(p, fit.correlation.iter().map(|row| row[j]).collect());
    }
    let it = &fit.iterations;
    let mut iterations = Table::default()
        .i64("start", it.iter().map(|i| i.start as i64).collect())
        .i64("iteration", it.iter().map(|i| i.iteration as i64).collect())
        .f64("cost", it.iter().map(|i| i.cost).collect());
    for (j, (p, _)) in parameters.iter().enumerate() {
        iterations = iterations.f64(p, it.iter().map(|i| i.params[j]).collect());
    }
    let s = &fit.starts;
    let mut starts = Table::default()
        .i64("start", s.iter().map(|s| s.start as i64).collect())
        .str("stop", s.iter().map(|s| stop_name(s.stop).to_string()).collect())
        .str("stop_reason", s.iter().map(|s| s.stop.describe().to_string()).collect())
        .i64("iterations", s.iter().map(|s| s.iterations as i64).collect())
        .f64("cost", s.iter().map(|s| s.cost).collect())
        .with("failure", str_column(s.iter().map(|s| s.failure.clone()).collect()))
        .i64("best", s.iter().map(|s| i64::from(s.start == fit.best)).collect());
    for (j, (p, _)) in parameters.iter().enumerate() {
        starts = starts.f64(&format!("initial:{p}"), s.iter().map(|s| s.initial[j]).collect());
    }
    for (j, (p, _)) in parameters.iter().enumerate() {
        starts = starts.f64(p, s.iter().map(|s| s.value[j]).collect());
    }
    let mut residuals = Table::default();
    for d in &cal.data {
        let Ok(points) = d.compare(&fitted.tables) else { continue };
        let n = points.len();
        let first = d.compare(&initial.tables).ok().filter(|p| p.len() == n);
        let of_first = |pick: fn(&calibration::Compared) -> f64| {
            Column::F64((0..n).map(|i| first.as_ref().map(|p| pick(&p[i]))).collect())
        };
        let of = |name: &str| points.iter().map(|p| (p.abscissa_name == name).then_some(p.abscissa)).collect();
        residuals.append(
            Table::default()
                .str("data_set", vec![d.label.clone(); n])
                .str("source", vec![d.source.clone(); n])
                .str("quantity", points.iter().map(|p| p.quantity.to_string()).collect())
                .with("freq_hz", Column::F64(of("freq_hz")))
                .with("x_m", Column::F64(of("x_m")))
                .f64("measured", points.iter().map(|p| p.measured).collect())
                .f64("fitted", points.iter().map(|p| p.fitted).collect())
                .f64("residual", points.iter().map(|p| p.residual).collect())
                .with("initial", of_first(|p| p.fitted))
                .with("initial_residual", of_first(|p| p.residual)),
        );
    }
    [
        ("calibration", estimates),
        ("calibration_correlation", correlation),
        ("calibration_iterations", iterations),
        ("calibration_residuals", residuals),
        ("calibration_starts", starts),
    ]
    .into_iter()
    .filter(|(_, t)| t.rows() > 0)
    .map(|(n, t)| (n.to_string(), t))
    .collect()
}

/// The name of a stopping rule in the tables and the manifest.
pub fn stop_name(stop: Stop) -> &'static str {
    match stop {
        Stop::CostReduction => "ftol",
        Stop::StepSize => "xtol",
        Stop::Gradient => "gtol",
        Stop::Stalled => "stalled",
        Stop::Joined => "joined",
        Stop::Iterations => "max_iterations",
        Stop::Failed => "failed",
    }
}

/// The manifest's record of the calibration: its data sets with their provenance, the
/// settings and stopping rules, and how the fit ended.
fn manifest(cal: &PlannedCalibration, fit: &Fit, evaluations: usize) -> serde_json::Value {
    let data: Vec<serde_json::Value> = cal
        .data
        .iter()
        .map(|d| {
            let sha = match &d.observation {
                calibration::Observation::Receptance { measured, .. } => &measured.sha256,
                calibration::Observation::TrackStiffness { measured } => &measured.sha256,
                calibration::Observation::ContactForce { measured, .. } => &measured.sha256,
                calibration::Observation::Modes { measured } => &measured.sha256,
            };
            serde_json::json!({"data_set": d.label, "source": d.source, "sha256": sha, "weight": d.weight, "residuals": d.len()})
        })
        .collect();
    let s = &cal.settings;
    serde_json::json!({
        "parameters": cal.bounds.iter().map(|b| serde_json::json!({
            "parameter": b.name, "lower": b.lower, "upper": b.upper, "scale": if b.log { "log" } else { "linear" },
            "initial": b.initial,
        })).collect::<Vec<_>>(),
        "data": data,
        "settings": {"starts": s.starts, "max_iterations": s.max_iterations, "ftol": s.ftol, "xtol": s.xtol, "gtol": s.gtol, "seed": s.seed},
        "converged": fit.converged(),
        "best_start": fit.best,
        "cost": fit.starts[fit.best].cost,
        "residual_variance": fit.residual_variance,
        "singular_ratio": fit.singular_ratio,
        "evaluations": evaluations,
        "stops": fit.starts.iter().map(|s| stop_name(s.stop)).collect::<Vec<_>>(),
    })
}
