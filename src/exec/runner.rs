//! Runs the cases of a plan on a rayon pool. Finished cases are cached as they complete, so a
//! re-run (or a run resumed after a kill) only computes what is missing; a failing case is
//! recorded with its error and the others finish. At the end `cases.parquet`, one long table
//! per analysis and `manifest.json` are written, each atomically.

use super::case::{ModalStore, run_case};
use crate::error::{Error, Result};
use crate::model::schema::{self, Value};
use crate::output::cache::Cache;
use crate::output::{self, CaseOutput, Scalar, Table};
use crate::study::{Case, Plan};
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// Worker threads; `None` uses every core.
    pub threads: Option<usize>,
    /// Recompute cached cases too.
    pub force: bool,
    /// Stop starting new cases after the first failure.
    pub fail_fast: bool,
    /// Provenance written into every table and the manifest (e.g. spec hash, git commit).
    pub provenance: Vec<(String, String)>,
}

/// Why a case runs or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    Cached,
    NotCached,
    Forced,
}

impl Reason {
    pub fn describe(self) -> &'static str {
        match self {
            Reason::Cached => "cached: a result for exactly these parameters exists, not run",
            Reason::NotCached => "runs: no cached result for these parameters (new or changed case)",
            Reason::Forced => "runs: --force",
        }
    }
}

/// What the runner reports while it works.
#[derive(Debug, Clone)]
pub enum Event<'a> {
    Start { total: usize, cached: usize },
    Finished { case: &'a Case, elapsed_s: f64, error: Option<&'a str> },
}

/// The outcome of one case.
#[derive(Debug)]
pub struct CaseResult {
    pub index: usize,
    pub id: String,
    pub elapsed_s: f64,
    pub cached: bool,
    pub outcome: std::result::Result<CaseOutput, String>,
}

#[derive(Debug)]
pub struct StudyReport {
    pub ok: usize,
    pub cached: usize,
    /// Modal bases computed (cases on the same track share one).
    pub modal_bases: usize,
    /// (case index, case id, error)
    pub failed: Vec<(usize, String, String)>,
    pub out_dir: PathBuf,
}

/// Why each case of the plan would run, given the cache in `opts.out_dir`.
pub fn explain(plan: &Plan, opts: &RunOptions) -> Result<Vec<Reason>> {
    let cache = Cache::open(&opts.out_dir)?;
    Ok(plan
        .cases
        .iter()
        .map(|c| match (opts.force, cache.contains(&c.id)) {
            (true, _) => Reason::Forced,
            (false, true) => Reason::Cached,
            (false, false) => Reason::NotCached,
        })
        .collect())
}

fn compute(case: &Case, store: &ModalStore) -> (std::result::Result<CaseOutput, String>, f64) {
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(&case.config, store)))
        .unwrap_or_else(|p| {
            let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
            Err(Error::NonFinite { what: format!("internal error (panic): {}", msg.unwrap_or_default()) })
        });
    (outcome.map_err(|e| e.to_string()), start.elapsed().as_secs_f64())
}

pub fn run_study(plan: &Plan, opts: &RunOptions, on_event: &(dyn Fn(Event) + Sync)) -> Result<StudyReport> {
    crate::solve::sequential_kernels();
    output::files::create_dir(&opts.out_dir)?;
    output::files::remove_partial_files(&opts.out_dir)?;
    let reasons = explain(plan, opts)?;
    let cache = Cache::open(&opts.out_dir)?;
    let cached = reasons.iter().filter(|r| **r == Reason::Cached).count();
    on_event(Event::Start { total: plan.cases.len(), cached });
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| Error::Assembly(format!("thread pool: {e}")))?;
    let stop = AtomicBool::new(false);
    let to_run = plan.cases.iter().zip(&reasons).filter(|(_, r)| **r != Reason::Cached).map(|(c, _)| &c.config);
    let store = ModalStore::for_cases(to_run);
    let run_one = |(case, reason): (&Case, &Reason)| -> Result<CaseResult> {
        let (outcome, elapsed_s, was_cached) = if *reason == Reason::Cached {
            let (out, elapsed) = cache.load(&case.id)?;
            (Ok(out), elapsed, true)
        } else if stop.load(Ordering::SeqCst) {
            (Err("not run: --fail-fast stopped the study after a failure".to_string()), 0.0, false)
        } else {
            let (outcome, elapsed) = compute(case, &store);
            match &outcome {
                Ok(out) => cache.store(&case.id, out, elapsed)?,
                Err(_) if opts.fail_fast => stop.store(true, Ordering::SeqCst),
                Err(_) => {}
            }
            on_event(Event::Finished { case, elapsed_s: elapsed, error: outcome.as_ref().err().map(String::as_str) });
            (outcome, elapsed, false)
        };
        Ok(CaseResult { index: case.index, id: case.id.clone(), elapsed_s, cached: was_cached, outcome })
    };
    let results: Vec<CaseResult> =
        pool.install(|| plan.cases.par_iter().zip(reasons.par_iter()).map(run_one).collect::<Result<_>>())?;
    write_tables(plan, &results, opts)?;
    let failed: Vec<_> =
        results.iter().filter_map(|r| r.outcome.as_ref().err().map(|e| (r.index, r.id.clone(), e.clone()))).collect();
    Ok(StudyReport {
        ok: results.len() - failed.len(),
        cached,
        modal_bases: store.computed(),
        failed,
        out_dir: opts.out_dir.clone(),
    })
}

fn scalar(v: &Value) -> Scalar {
    match v {
        Value::Real(x) => Scalar::F64(*x),
        Value::Int(i) => Scalar::I64(*i),
        other => Scalar::Str(other.to_string()),
    }
}

/// One row of `cases`: id, index, every parameter by its path, status, error, time, summaries.
fn case_record(case: &Case, result: &CaseResult) -> Vec<(String, Scalar)> {
    let mut rec = vec![
        ("case_id".to_string(), Scalar::Str(case.id.clone())),
        ("case_index".to_string(), Scalar::I64(case.index as i64)),
    ];
    for def in schema::PARAMS {
        rec.push((def.path.to_string(), scalar(&(def.get)(&case.config))));
    }
    let (status, error) = match &result.outcome {
        Ok(_) => ("ok", Scalar::Null),
        Err(e) => ("failed", Scalar::Str(e.clone())),
    };
    rec.push(("status".into(), Scalar::Str(status.into())));
    rec.push(("error".into(), error));
    rec.push(("elapsed_s".into(), Scalar::F64(result.elapsed_s)));
    if let Ok(out) = &result.outcome {
        rec.extend(out.summaries.iter().cloned());
    }
    rec
}

fn write_tables(plan: &Plan, results: &[CaseResult], opts: &RunOptions) -> Result<()> {
    let mut meta = vec![
        ("slabtrack_version".to_string(), crate::ENGINE_VERSION.to_string()),
        ("study".to_string(), plan.name.clone()),
    ];
    meta.extend(opts.provenance.iter().cloned());
    let records: Vec<_> = plan.cases.iter().zip(results).map(|(c, r)| case_record(c, r)).collect();
    output::parquet::write(&opts.out_dir.join("cases.parquet"), &Table::from_records(&records), &meta)?;
    let mut long: Vec<(&str, Table)> = Vec::new();
    for r in results {
        let Ok(out) = &r.outcome else { continue };
        for (name, table) in &out.tables {
            let rows = table.clone().keyed("case_id", &r.id);
            match long.iter_mut().find(|(n, _)| n == name) {
                Some((_, t)) => t.append(rows),
                None => long.push((name, rows)),
            }
        }
    }
    for (name, table) in &long {
        output::parquet::write(&opts.out_dir.join(format!("{name}.parquet")), table, &meta)?;
    }
    let cases: Vec<serde_json::Value> = plan
        .cases
        .iter()
        .zip(results)
        .map(|(c, r)| {
            let params: serde_json::Map<String, serde_json::Value> = schema::PARAMS
                .iter()
                .map(|d| (d.path.to_string(), serde_json::Value::String((d.get)(&c.config).to_string())))
                .collect();
            serde_json::json!({
                "case_id": c.id, "case_index": c.index,
                "status": if r.outcome.is_ok() { "ok" } else { "failed" },
                "error": r.outcome.as_ref().err(), "cached": r.cached, "elapsed_s": r.elapsed_s,
                "parameters": params,
            })
        })
        .collect();
    let provenance: serde_json::Map<String, serde_json::Value> =
        meta.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect();
    let manifest = serde_json::json!({
        "tool": "slabtrack", "provenance": provenance, "varied": plan.varied_paths, "cases": cases,
    });
    output::files::write_json(&opts.out_dir.join("manifest.json"), &manifest)
}
