//! Runs the cases of a plan on a rayon pool. Finished cases are cached as they complete, so a
//! re-run (or a run resumed after a kill) only computes what is missing; a failing case is
//! recorded with its error and the others finish. At the end `cases.parquet`, one long table
//! per analysis and `manifest.json` are written, each atomically.
//!
//! A study too big for one machine runs as a Slurm job array: each task runs one shard (the
//! cases with index = I mod N) into the shared cache and writes no tables; [`collect`] then
//! assembles the tables from the cache, marking the cases no shard finished.

use super::case::{ModalStore, run_case};
use crate::error::{Error, Result};
use crate::model::schema::{self, Value};
use crate::output::cache::{Cache, Cleanup};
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
    /// Run only this shard of the cases, into the cache, without writing tables.
    pub shard: Option<Shard>,
}

/// Shard `index` of `count`: the cases whose index is `index` modulo `count` (round robin, so
/// that every shard gets a similar mix of a grid's cases).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// `I/N` with 0 <= I < N, or `slurm`: the task of a Slurm job array, I = SLURM_ARRAY_TASK_ID
    /// - SLURM_ARRAY_TASK_MIN, N = SLURM_ARRAY_TASK_COUNT, read through `env`.
    pub fn parse(text: &str, env: impl Fn(&str) -> Option<String>) -> std::result::Result<Shard, String> {
        if text == "slurm" {
            let var = |name: &str| -> std::result::Result<usize, String> {
                let v =
                    env(name).ok_or_else(|| format!("--shard slurm: {name} is not set (not inside a job array?)"))?;
                v.trim().parse().map_err(|_| format!("--shard slurm: {name} = `{v}` is not a whole number"))
            };
            let (id, min, count) =
                (var("SLURM_ARRAY_TASK_ID")?, var("SLURM_ARRAY_TASK_MIN")?, var("SLURM_ARRAY_TASK_COUNT")?);
            return Shard::new(id.checked_sub(min).ok_or("--shard slurm: task id below the array's minimum")?, count);
        }
        let bad = || format!("--shard `{text}`: expected I/N with 0 <= I < N (e.g. 3/8), or `slurm`");
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        Shard::new(i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?)
    }

    fn new(index: usize, count: usize) -> std::result::Result<Shard, String> {
        if index < count { Ok(Shard { index, count }) } else { Err(format!("shard {index}/{count}: needs 0 <= I < N")) }
    }

    pub fn selects(&self, case_index: usize) -> bool {
        case_index % self.count == self.index
    }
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

/// What became of a case.
#[derive(Debug)]
pub enum Outcome {
    Done(CaseOutput),
    Failed(String),
    /// Not run: --fail-fast stopped the study, or (collecting) no shard finished it.
    NotRun(String),
}

impl Outcome {
    fn status(&self) -> &'static str {
        match self {
            Outcome::Done(_) => "ok",
            Outcome::Failed(_) => "failed",
            Outcome::NotRun(_) => "not_run",
        }
    }

    fn error(&self) -> Option<&str> {
        match self {
            Outcome::Done(_) => None,
            Outcome::Failed(e) | Outcome::NotRun(e) => Some(e),
        }
    }
}

#[derive(Debug)]
pub struct CaseResult {
    pub index: usize,
    pub id: String,
    pub elapsed_s: f64,
    pub cached: bool,
    pub outcome: Outcome,
}

#[derive(Debug)]
pub struct StudyReport {
    /// Cases of the plan this run dealt with (all, or one shard's).
    pub selected: usize,
    pub ok: usize,
    pub cached: usize,
    /// Modal bases computed (cases on the same track share one).
    pub modal_bases: usize,
    /// (case index, case id, error) of the cases that failed or were not run
    pub failed: Vec<(usize, String, String)>,
    pub out_dir: PathBuf,
    /// Whether the tables were written (not by a shard).
    pub tables_written: bool,
}

/// Why each case of the plan would run, given the cache in `opts.out_dir`.
pub fn explain(plan: &Plan, opts: &RunOptions) -> Result<Vec<Reason>> {
    let cache = Cache::open(&opts.out_dir, Cleanup::Nothing)?;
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

/// Runs the study (or `opts.shard` of it) and, unless sharded, writes the tables.
pub fn run_study(plan: &Plan, opts: &RunOptions, on_event: &(dyn Fn(Event) + Sync)) -> Result<StudyReport> {
    crate::solve::sequential_kernels();
    output::files::create_dir(&opts.out_dir)?;
    let cleanup = if opts.shard.is_some() { Cleanup::Nothing } else { Cleanup::Leftovers };
    if cleanup == Cleanup::Leftovers {
        output::files::remove_partial_files(&opts.out_dir)?;
    }
    let cache = Cache::open(&opts.out_dir, cleanup)?;
    let selected: Vec<(&Case, Reason)> = plan
        .cases
        .iter()
        .zip(explain(plan, opts)?)
        .filter(|(c, _)| opts.shard.is_none_or(|s| s.selects(c.index)))
        .collect();
    let cached = selected.iter().filter(|(_, r)| *r == Reason::Cached).count();
    on_event(Event::Start { total: selected.len(), cached });
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| Error::Assembly(format!("thread pool: {e}")))?;
    let stop = AtomicBool::new(false);
    let store = ModalStore::for_cases(selected.iter().filter(|(_, r)| *r != Reason::Cached).map(|(c, _)| &c.config));
    let run_one = |&(case, reason): &(&Case, Reason)| -> Result<CaseResult> {
        let (outcome, elapsed_s, was_cached) = if reason == Reason::Cached {
            let (out, elapsed) = cache.load(&case.id)?;
            (Outcome::Done(out), elapsed, true)
        } else if stop.load(Ordering::SeqCst) {
            (Outcome::NotRun("not run: --fail-fast stopped the study after a failure".to_string()), 0.0, false)
        } else {
            let (outcome, elapsed) = compute(case, &store);
            let outcome = match outcome {
                Ok(out) => {
                    cache.store(&case.id, &out, elapsed)?;
                    Outcome::Done(out)
                }
                Err(e) => {
                    cache.store_failure(&case.id, &e, elapsed)?;
                    if opts.fail_fast {
                        stop.store(true, Ordering::SeqCst);
                    }
                    Outcome::Failed(e)
                }
            };
            on_event(Event::Finished { case, elapsed_s: elapsed, error: outcome.error() });
            (outcome, elapsed, false)
        };
        Ok(CaseResult { index: case.index, id: case.id.clone(), elapsed_s, cached: was_cached, outcome })
    };
    let results: Vec<CaseResult> = pool.install(|| selected.par_iter().map(run_one).collect::<Result<_>>())?;
    if opts.shard.is_none() {
        write_tables(plan, &results, opts)?;
    }
    Ok(report(&results, cached, store.computed(), opts, opts.shard.is_none()))
}

/// Writes the tables of a study from its cache (after the shards of a job array have run):
/// cases with a result are `ok`, those whose last run failed `failed`, the others `not_run`.
pub fn collect(plan: &Plan, opts: &RunOptions) -> Result<StudyReport> {
    let cache = Cache::open(&opts.out_dir, Cleanup::Leftovers)?;
    output::files::remove_partial_files(&opts.out_dir)?;
    let results = plan
        .cases
        .iter()
        .map(|case| {
            let (outcome, elapsed_s) = if cache.contains(&case.id) {
                let (out, elapsed) = cache.load(&case.id)?;
                (Outcome::Done(out), elapsed)
            } else if let Some((error, elapsed)) = cache.failure(&case.id)? {
                (Outcome::Failed(error), elapsed)
            } else {
                (Outcome::NotRun("not run: no shard has finished this case".to_string()), 0.0)
            };
            Ok(CaseResult { index: case.index, id: case.id.clone(), elapsed_s, cached: true, outcome })
        })
        .collect::<Result<Vec<_>>>()?;
    write_tables(plan, &results, opts)?;
    let cached = results.iter().filter(|r| matches!(r.outcome, Outcome::Done(_))).count();
    Ok(report(&results, cached, 0, opts, true))
}

fn report(results: &[CaseResult], cached: usize, modal_bases: usize, opts: &RunOptions, tables: bool) -> StudyReport {
    let failed: Vec<_> =
        results.iter().filter_map(|r| r.outcome.error().map(|e| (r.index, r.id.clone(), e.to_string()))).collect();
    StudyReport {
        selected: results.len(),
        ok: results.len() - failed.len(),
        cached,
        modal_bases,
        failed,
        out_dir: opts.out_dir.clone(),
        tables_written: tables,
    }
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
    rec.push(("status".into(), Scalar::Str(result.outcome.status().into())));
    rec.push(("error".into(), result.outcome.error().map_or(Scalar::Null, |e| Scalar::Str(e.to_string()))));
    rec.push(("elapsed_s".into(), Scalar::F64(result.elapsed_s)));
    if let Outcome::Done(out) = &result.outcome {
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
        let Outcome::Done(out) = &r.outcome else { continue };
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
                "status": r.outcome.status(),
                "error": r.outcome.error(), "cached": r.cached, "elapsed_s": r.elapsed_s,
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
