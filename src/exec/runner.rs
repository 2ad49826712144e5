//! Runs the cases of a plan on a rayon pool. Finished cases are cached as they complete, so a
//! re-run (or a run resumed after a kill) only computes what is missing; a failing case is
//! recorded with its error and the others finish. At the end `cases.parquet`, one long table
//! per analysis and `manifest.json` are written, each atomically.
//!
//! A study too big for one machine runs as a Slurm job array: each task runs one shard (the
//! cases with index = I mod N) into the shared cache and writes no tables; [`collect`] then
//! assembles the tables from the cache, marking the cases no shard finished.
//!
//! The results folder is locked while a command works in it: exclusively by a run that writes
//! tables and by [`collect`], shared by the shards (which run at the same time, writing only
//! into the cache). Cached results are verified against their checksums before they are
//! used; a damaged one is recomputed (by a run) or reported `not_run` (by [`collect`]).

use super::case::{SharedWork, TABLES, run_case};
use crate::error::{Error, ErrorKind, Result};
use crate::model::schema::{self, Value};
use crate::output::Column;
use crate::output::cache::{Cache, Cleanup, Damage, Entry};
use crate::output::folder::{self, Access, FolderLock, Owner};
use crate::output::{self, CaseOutput, Scalar, Table};
use crate::study::plan::{canonical, canonical_differences};
use crate::study::{Case, Plan, PlannedDesign};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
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
    /// Write into a results folder that holds the tables of another study.
    pub overwrite: bool,
    /// Name, for every case that is not cached, the nearest cached case and what differs.
    pub explain: bool,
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
        if let Some(count) = text.strip_prefix("slurm/") {
            // I from the task id, N as given: resubmitting some tasks of the array
            // (sbatch --array=1,3) keeps each task's shard.
            let count: usize = count
                .trim()
                .parse()
                .map_err(|_| format!("--shard `{text}`: expected slurm/N with N a whole number"))?;
            let v = env("SLURM_ARRAY_TASK_ID").ok_or_else(|| {
                "--shard slurm/N: SLURM_ARRAY_TASK_ID is not set (not inside a job array?)".to_string()
            })?;
            let id = v
                .trim()
                .parse()
                .map_err(|_| format!("--shard slurm/N: SLURM_ARRAY_TASK_ID = `{v}` is not a whole number"))?;
            return Shard::new(id, count);
        }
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
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Reason {
    Cached,
    NotCached(Nearest),
    Forced,
    /// Its cache entry is damaged (a file truncated, changed or missing, or an entry of an
    /// older version without checksums): it runs again.
    Damaged(Damage),
}

/// The cached case closest to one that is not cached: the fewest parameters that differ.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Nearest {
    /// Not looked for (no `--explain`).
    NotAsked,
    /// No cached entry records its parameters.
    NoneCached,
    /// Case `id` of the cache; `differences` are (path, value there, value here), SI.
    Case { id: String, differences: Vec<(String, String, String)> },
}

/// A canonical (SI) value with its unit, as the tables show numbers.
fn shown(path: &str, value: &str) -> String {
    match (value.parse::<f64>(), schema::find(path)) {
        (Ok(x), Some(def)) => {
            let unit = def.kind.describe().0;
            let number = crate::output::text::number(x);
            if unit.is_empty() || unit == "-" { number } else { format!("{number} {unit}") }
        }
        _ => value.to_string(),
    }
}

/// At most this many differences are listed.
const LISTED_DIFFERENCES: usize = 6;

impl Reason {
    pub fn describe(&self) -> String {
        match self {
            Reason::Cached => "cached: a result for exactly these parameters exists and verifies, not run".to_string(),
            Reason::NotCached(Nearest::NotAsked) => {
                "runs: no cached result for these parameters (new or changed case)".to_string()
            }
            Reason::NotCached(Nearest::NoneCached) => {
                "runs: no cached result for these parameters, and no cached case to compare with".to_string()
            }
            Reason::NotCached(Nearest::Case { id, differences }) => {
                let mut listed: Vec<String> = differences
                    .iter()
                    .take(LISTED_DIFFERENCES)
                    .map(|(path, there, here)| match path.as_str() {
                        "engine" => format!(
                            "engine version {there} there, {here} here (results of other versions are not reused)"
                        ),
                        _ => format!("{path} = {} there, {} here", shown(path, there), shown(path, here)),
                    })
                    .collect();
                if differences.len() > LISTED_DIFFERENCES {
                    listed.push(format!("and {} more", differences.len() - LISTED_DIFFERENCES));
                }
                format!(
                    "runs: not cached; the nearest cached case {id} differs in {} parameter(s): {}",
                    differences.len(),
                    listed.join("; ")
                )
            }
            Reason::Forced => "runs: --force".to_string(),
            Reason::Damaged(d) => format!("runs: the cached result is damaged ({d}), so it is recomputed"),
        }
    }
}

/// Something the user should know that does not stop the command.
#[derive(Debug, Clone, PartialEq)]
pub enum Warning {
    /// A cached result failed its verification; `action` says what becomes of the case.
    DamagedEntry { index: usize, id: String, damage: Damage, action: &'static str },
    /// The file system of the results folder has no locks.
    NoLock { dir: PathBuf, reason: String },
    /// The folder's `manifest.json` cannot be read (the study it belongs to is unknown).
    UnreadableManifest { path: PathBuf, reason: String },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::DamagedEntry { index, id, damage, action } => {
                write!(f, "case {index} ({id}): the cached result is damaged: {damage}; {action}")
            }
            Warning::NoLock { dir, reason } => write!(
                f,
                "cannot lock results folder {} ({reason}); going on without the lock: run no other command on it meanwhile",
                dir.display()
            ),
            Warning::UnreadableManifest { path, reason } => {
                write!(f, "{}: cannot be read ({reason}); it is rewritten", path.display())
            }
        }
    }
}

/// What the runner reports while it works.
#[derive(Debug, Clone)]
pub enum Event<'a> {
    /// Why a case of the run will run or be taken from the cache (once per case, first).
    Planned {
        case: &'a Case,
        reason: &'a Reason,
    },
    Warning(Warning),
    Start {
        total: usize,
        cached: usize,
    },
    /// A case starts computing.
    Began {
        case: &'a Case,
    },
    Finished {
        case: &'a Case,
        elapsed_s: f64,
        error: Option<&'a str>,
    },
}

/// What became of a case.
#[derive(Debug)]
pub enum Outcome {
    Done(CaseOutput),
    /// Its error, and the error's kind (`None` for a failure recorded by an older build).
    Failed(String, Option<ErrorKind>),
    /// Not run: --fail-fast stopped the study, or (collecting) no shard finished it.
    NotRun(String),
}

impl Outcome {
    fn status(&self) -> &'static str {
        match self {
            Outcome::Done(_) => "ok",
            Outcome::Failed(..) => "failed",
            Outcome::NotRun(_) => "not_run",
        }
    }

    fn error(&self) -> Option<&str> {
        match self {
            Outcome::Done(_) => None,
            Outcome::Failed(e, _) | Outcome::NotRun(e) => Some(e),
        }
    }

    fn error_kind(&self) -> Option<ErrorKind> {
        match self {
            Outcome::Failed(_, kind) => *kind,
            _ => None,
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
    /// Requested sensitivity outputs that are not numeric summaries of the study (their rows
    /// in `sensitivity.parquet` say so).
    pub unknown_outputs: Vec<String>,
    /// (count, largest estimate [bytes]) of the cases run one at a time for memory.
    pub one_at_a_time: Option<(usize, f64)>,
    /// The memory the machine or job allows [bytes], where known.
    pub memory_limit_bytes: Option<f64>,
}

fn reason(cache: &Cache, case: &Case, force: bool) -> Reason {
    if force {
        return Reason::Forced;
    }
    match cache.check(&case.id) {
        Entry::Valid(()) => Reason::Cached,
        Entry::Missing => Reason::NotCached(Nearest::NotAsked),
        Entry::Damaged(d) => Reason::Damaged(d),
    }
}

/// How far apart the values of differing parameters are: the sum of |ln(a / b)| over the
/// numeric ones (a tie-break between cases that differ in as many parameters).
fn distance(differences: &[(String, String, String)]) -> f64 {
    differences
        .iter()
        .map(|(_, a, b)| match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(a), Ok(b)) if a == b => 0.0,
            (Ok(a), Ok(b)) if a * b > 0.0 => (a / b).ln().abs(),
            _ => 1.0,
        })
        .sum()
}

/// Why each case would run, with the nearest cached case of every case that is not cached
/// (the cached entries' recorded parameters against the case's, `study::plan::canonical`).
fn reasons(cache: &Cache, cases: &[&Case], force: bool, explain: bool) -> Vec<Reason> {
    let mut reasons: Vec<Reason> = cases.par_iter().map(|c| reason(cache, c, force)).collect();
    if !explain || !reasons.iter().any(|r| matches!(r, Reason::NotCached(_))) {
        return reasons;
    }
    let known: Vec<(String, String)> =
        cache.ids().into_par_iter().filter_map(|id| cache.parameters(&id).map(|p| (id, p))).collect();
    reasons.par_iter_mut().zip(cases).for_each(|(r, case)| {
        if let Reason::NotCached(nearest) = r {
            let mine = canonical(&case.config);
            *nearest = known
                .iter()
                .map(|(id, theirs)| (id, canonical_differences(theirs, &mine)))
                .min_by(|(ia, a), (ib, b)| {
                    (a.len().cmp(&b.len())).then(distance(a).total_cmp(&distance(b))).then(ia.cmp(ib))
                })
                .map_or(Nearest::NoneCached, |(id, differences)| Nearest::Case { id: id.clone(), differences });
        }
    });
    reasons
}

/// Why each case of the plan would run, given the cache in `opts.out_dir` (verified).
pub fn explain(plan: &Plan, opts: &RunOptions) -> Result<Vec<Reason>> {
    let cache = Cache::open(&opts.out_dir, Cleanup::Nothing)?;
    let cases: Vec<&Case> = plan.cases.iter().collect();
    Ok(reasons(&cache, &cases, opts.force, opts.explain))
}

fn compute(case: &Case, store: &SharedWork) -> (std::result::Result<CaseOutput, Error>, f64) {
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_case(&case.config, store)))
        .unwrap_or_else(|p| {
            let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
            Err(Error::Panic { message: msg.unwrap_or_default() })
        });
    (outcome, start.elapsed().as_secs_f64())
}

/// Creates the results folder, takes its lock and checks that it is this study's (or free).
pub(super) fn open_folder(
    study: &str,
    opts: &RunOptions,
    access: Access,
    command: &str,
    on_event: &(dyn Fn(Event) + Sync),
) -> Result<FolderLock> {
    let dir = &opts.out_dir;
    output::files::create_dir(dir, "create results folder")?;
    let lock = folder::lock(dir, access, &format!("{command} of study `{study}`"))?;
    if let Some(reason) = &lock.unsupported {
        on_event(Event::Warning(Warning::NoLock { dir: dir.clone(), reason: reason.clone() }));
    }
    match folder::owner(dir) {
        Owner::Study(found) if found != study && !opts.overwrite => {
            return Err(output::Error::ForeignStudy { dir: dir.clone(), found, study: study.to_string() }.into());
        }
        Owner::Unreadable { path, reason } => on_event(Event::Warning(Warning::UnreadableManifest { path, reason })),
        Owner::Unknown { why } if !opts.overwrite => {
            return Err(output::Error::UnknownOwner { dir: dir.clone(), why }.into());
        }
        _ => {}
    }
    Ok(lock)
}

fn damaged(case: &Case, damage: Damage, action: &'static str) -> Event<'static> {
    Event::Warning(Warning::DamagedEntry { index: case.index, id: case.id.clone(), damage, action })
}

/// Runs the study (or `opts.shard` of it) and, unless sharded, writes the tables.
pub fn run_study(plan: &Plan, opts: &RunOptions, on_event: &(dyn Fn(Event) + Sync)) -> Result<StudyReport> {
    crate::solve::sequential_kernels();
    let (access, command) = match opts.shard {
        Some(_) => (Access::Shared, "`study run --shard`"),
        None => (Access::Exclusive, "`study run`"),
    };
    let _lock = open_folder(&plan.name, opts, access, command, on_event)?;
    let cleanup = if opts.shard.is_some() { Cleanup::Nothing } else { Cleanup::Leftovers };
    if cleanup == Cleanup::Leftovers {
        output::files::remove_partial_files(&opts.out_dir)?;
    }
    let cache = Cache::open(&opts.out_dir, cleanup)?;
    let pool = thread_pool(opts)?;
    let chosen: Vec<&Case> = plan.cases.iter().filter(|c| opts.shard.is_none_or(|s| s.selects(c.index))).collect();
    let batch = run_cases(&chosen, &cache, &pool, opts, on_event)?;
    let mut results = batch.results;
    let unknown =
        if opts.shard.is_none() { write_tables(plan, &mut results, opts, Extra::default())? } else { Vec::new() };
    let mut report = report(&results, batch.cached, batch.modal_bases, opts, opts.shard.is_none());
    report.one_at_a_time = batch.one_at_a_time;
    report.memory_limit_bytes = batch.memory_limit_bytes;
    report.unknown_outputs = unknown;
    Ok(report)
}

/// The rayon pool of a run: `opts.threads` workers, or one per core.
pub(super) fn thread_pool(opts: &RunOptions) -> Result<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = opts.threads {
        builder = builder.num_threads(n);
    }
    builder.build().map_err(Error::ThreadPool)
}

/// What running a batch of cases gave: each case's result in the batch's order, how many came
/// from the cache, the modal bases computed, and the cases that ran one at a time for their
/// memory (how many, and the largest estimate) under the limit.
pub(super) struct Batch {
    pub results: Vec<CaseResult>,
    pub cached: usize,
    pub modal_bases: usize,
    pub one_at_a_time: Option<(usize, f64)>,
    pub memory_limit_bytes: Option<f64>,
}

/// Runs `chosen` in `cache`'s folder on `pool`: cached cases are loaded (a damaged one is
/// recomputed), the others computed with the work they share and stored as they finish; a
/// failure is stored with its kind and, with `fail_fast`, stops the cases not yet begun. The
/// evaluation loop of a study, of a calibration's batches, and of an optimisation's.
pub(super) fn run_cases(
    chosen: &[&Case],
    cache: &Cache,
    pool: &rayon::ThreadPool,
    opts: &RunOptions,
    on_event: &(dyn Fn(Event) + Sync),
) -> Result<Batch> {
    let reasons = pool.install(|| reasons(cache, chosen, opts.force, opts.explain));
    let selected: Vec<(&Case, Reason)> = chosen.iter().copied().zip(reasons).collect();
    for (case, reason) in &selected {
        on_event(Event::Planned { case, reason });
        if let Reason::Damaged(d) = reason {
            on_event(damaged(case, d.clone(), "recomputing it"));
        }
    }
    let cached = selected.iter().filter(|(_, r)| *r == Reason::Cached).count();
    on_event(Event::Start { total: selected.len(), cached });
    let stop = AtomicBool::new(false);
    let store = SharedWork::for_cases(selected.iter().filter(|(_, r)| *r != Reason::Cached).map(|(c, _)| &c.config));
    let run_one = |(case, reason): &(&Case, Reason)| -> Result<CaseResult> {
        let case: &Case = case;
        if *reason == Reason::Cached {
            match cache.load(&case.id) {
                Entry::Valid((out, elapsed)) => {
                    let outcome = Outcome::Done(out);
                    return Ok(CaseResult {
                        index: case.index,
                        id: case.id.clone(),
                        elapsed_s: elapsed,
                        cached: true,
                        outcome,
                    });
                }
                // Changed since it was verified (by another process, or on the disk).
                Entry::Damaged(d) => on_event(damaged(case, d, "recomputing it")),
                Entry::Missing => {
                    on_event(damaged(case, Damage { file: ".".into(), problem: "vanished".into() }, "recomputing it"))
                }
            }
            // Computed after all: the shared work counts it too.
            store.expect(&case.config);
        }
        let (outcome, elapsed_s) = if stop.load(Ordering::SeqCst) {
            (Outcome::NotRun("not run: --fail-fast stopped the study after a failure".to_string()), 0.0)
        } else {
            on_event(Event::Began { case });
            let (outcome, elapsed) = compute(case, &store);
            let outcome = match outcome {
                Ok(out) => {
                    cache.store(&case.id, &out, elapsed, opts.force, &canonical(&case.config))?;
                    Outcome::Done(out)
                }
                Err(e) => {
                    let (kind, message) = (e.kind(), e.to_string());
                    cache.store_failure(&case.id, kind.name(), &message, elapsed)?;
                    if opts.fail_fast {
                        stop.store(true, Ordering::SeqCst);
                    }
                    Outcome::Failed(message, Some(kind))
                }
            };
            on_event(Event::Finished { case, elapsed_s: elapsed, error: outcome.error() });
            (outcome, elapsed)
        };
        Ok(CaseResult { index: case.index, id: case.id.clone(), elapsed_s, cached: false, outcome })
    };
    // Cases that could not run side by side: as many at once as the pool has threads, their
    // estimated memory would exceed what the machine or the job allows. They run one at a time
    // first (each still with the whole pool inside), then the others side by side.
    let threads = pool.current_num_threads() as f64;
    let limit = crate::output::files::memory_limit()?.map(|b| b as f64);
    let alone = |(case, reason): &(&Case, Reason)| {
        *reason != Reason::Cached && limit.is_some_and(|l| case.memory_bytes * threads > l)
    };
    let (heavy, mut light): (Vec<usize>, Vec<usize>) = (0..selected.len()).partition(|&i| alone(&selected[i]));
    // Cases that share a geometry or a modal basis side by side in the order they are handed
    // out, so that each shared result is dropped soon (the results keep the plan's order).
    light.sort_by_cached_key(|&i| super::case::sharing_key(&selected[i].0.config));
    let mut slots: Vec<Option<CaseResult>> = (0..selected.len()).map(|_| None).collect();
    for &i in &heavy {
        slots[i] = Some(pool.install(|| run_one(&selected[i]))?);
    }
    let side_by_side: Vec<CaseResult> =
        pool.install(|| light.par_iter().map(|&i| run_one(&selected[i])).collect::<Result<_>>())?;
    for (&i, result) in light.iter().zip(side_by_side) {
        slots[i] = Some(result);
    }
    let results: Vec<CaseResult> = slots.into_iter().map(|r| r.expect("every selected case ran")).collect();
    let one_at_a_time = (!heavy.is_empty())
        .then(|| (heavy.len(), heavy.iter().map(|&i| selected[i].0.memory_bytes).fold(0.0, f64::max)));
    Ok(Batch { results, cached, modal_bases: store.computed(), one_at_a_time, memory_limit_bytes: limit })
}

/// Writes the tables of a study from its cache (after the shards of a job array have run):
/// cases with a result that verifies are `ok`, those whose last run failed `failed`, the others
/// `not_run` (a damaged result too, with a warning: the next run recomputes it).
pub fn collect(plan: &Plan, opts: &RunOptions, on_event: &(dyn Fn(Event) + Sync)) -> Result<StudyReport> {
    let _lock = open_folder(&plan.name, opts, Access::Exclusive, "`study collect`", on_event)?;
    output::files::remove_partial_files(&opts.out_dir)?;
    let cache = Cache::open(&opts.out_dir, Cleanup::Leftovers)?;
    let mut results: Vec<CaseResult> = plan
        .cases
        .par_iter()
        .map(|case| {
            let (outcome, elapsed_s) = match cache.load(&case.id) {
                Entry::Valid((out, elapsed)) => (Outcome::Done(out), elapsed),
                Entry::Damaged(d) => {
                    let error = format!("not run: the cached result is damaged ({d}); `study run` recomputes it");
                    on_event(damaged(case, d, "not collected (`not_run`; `study run` recomputes it)"));
                    (Outcome::NotRun(error), 0.0)
                }
                Entry::Missing => match cache.failure(&case.id) {
                    Some(f) => {
                        let kind = f.kind.as_deref().and_then(ErrorKind::from_name);
                        (Outcome::Failed(f.error, kind), f.elapsed_s)
                    }
                    None => (Outcome::NotRun("not run: no shard has finished this case".to_string()), 0.0),
                },
            };
            CaseResult { index: case.index, id: case.id.clone(), elapsed_s, cached: true, outcome }
        })
        .collect();
    keep_results(plan, &results, opts)?;
    let unknown = write_tables(plan, &mut results, opts, Extra::default())?;
    let cached = results.iter().filter(|r| matches!(r.outcome, Outcome::Done(_))).count();
    let mut report = report(&results, cached, 0, opts, true);
    report.unknown_outputs = unknown;
    Ok(report)
}

/// Refuses to collect when the folder's tables hold cases of the plan as `ok` that the cache
/// no longer has: their results cannot be rebuilt, and `not_run` would replace them.
fn keep_results(plan: &Plan, results: &[CaseResult], opts: &RunOptions) -> Result<()> {
    let path = opts.out_dir.join("cases.parquet");
    if !path.exists() || folder::owner(&opts.out_dir) != Owner::Study(plan.name.clone()) {
        return Ok(());
    }
    let Ok(old) = output::parquet::read(&path) else { return Ok(()) };
    let column = |name: &str| old.columns.iter().find(|(n, _)| n == name).map(|(_, c)| c);
    let (Some(Column::Str(ids)), Some(Column::Str(status))) = (column("case_id"), column("status")) else {
        return Ok(());
    };
    let was_ok: std::collections::HashSet<&str> = ids
        .iter()
        .zip(status)
        .filter(|(_, s)| s.as_deref() == Some("ok"))
        .filter_map(|(id, _)| id.as_deref())
        .collect();
    let lost: Vec<&str> = results
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::NotRun(_)) && was_ok.contains(r.id.as_str()))
        .map(|r| r.id.as_str())
        .collect();
    if lost.is_empty() {
        return Ok(());
    }
    let mut ids = lost.iter().take(4).map(|id| id.to_string()).collect::<Vec<_>>().join(", ");
    if lost.len() > 4 {
        ids += &format!(" and {} more", lost.len() - 4);
    }
    Err(output::Error::WouldLoseResults { dir: opts.out_dir.clone(), count: lost.len(), ids }.into())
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
        unknown_outputs: Vec::new(),
        one_at_a_time: None,
        memory_limit_bytes: None,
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
    rec.push(("model".to_string(), Scalar::Str(case.config.model.name().to_string())));
    for def in schema::case_params(&case.config).filter(|d| d.path != "model") {
        rec.push((def.path.to_string(), scalar(&(def.get)(&case.config))));
    }
    rec.push(("status".into(), Scalar::Str(result.outcome.status().into())));
    rec.push(("error".into(), result.outcome.error().map_or(Scalar::Null, |e| Scalar::Str(e.to_string()))));
    let kind = result.outcome.error_kind().map_or(Scalar::Null, |k| Scalar::Str(k.name().to_string()));
    rec.push(("error_kind".into(), kind));
    rec.push(("elapsed_s".into(), Scalar::F64(result.elapsed_s)));
    if let Outcome::Done(out) = &result.outcome {
        rec.extend(out.summaries.iter().cloned());
    }
    rec
}

/// The design of a sensitivity study as a table ([`crate::sensitivity::design_table`]), with
/// the case of each point.
pub fn design_table(plan: &Plan, planned: &PlannedDesign) -> Table {
    let ids: Vec<String> = planned.cases.iter().map(|&c| plan.cases[c].id.clone()).collect();
    crate::sensitivity::design_table(&planned.design, &ids, &planned.cases)
}

/// Tables a run writes beside its cases' (a calibration's), and its entry of the manifest.
#[derive(Default)]
pub(super) struct Extra {
    pub tables: Vec<(String, Table)>,
    /// The manifest's `calibration` entry.
    pub manifest: Option<serde_json::Value>,
}

/// Writes the tables; returns the requested sensitivity outputs that are not summaries.
/// The cases' own tables are moved out of `results` into the study's.
pub(super) fn write_tables(
    plan: &Plan,
    results: &mut [CaseResult],
    opts: &RunOptions,
    extra: Extra,
) -> Result<Vec<String>> {
    let mut meta = vec![
        ("slabtrack_version".to_string(), crate::study::ENGINE_VERSION.to_string()),
        ("study".to_string(), plan.name.clone()),
    ];
    meta.extend(opts.provenance.iter().cloned());
    let dir: &Path = &opts.out_dir;
    // Until the manifest is written, the folder says that its tables are being replaced.
    let spec_hash = meta.iter().find(|(k, _)| k == "spec_sha256").map_or("", |(_, v)| v.as_str());
    folder::begin_writing(dir, &plan.name, spec_hash)?;
    let records: Vec<_> = plan.cases.iter().zip(results.iter()).map(|(c, r)| case_record(c, r)).collect();
    let cases_table = Table::from_records(&records);
    output::parquet::write(&dir.join("cases.parquet"), &cases_table, &meta)?;
    let mut written: Vec<String> = vec!["cases".into()];
    let mut unknown = Vec::new();
    if let Some(planned) = &plan.design {
        let design = design_table(plan, planned);
        output::parquet::write(&dir.join("design.parquet"), &design, &meta)?;
        let indices = crate::sensitivity::indices(
            &planned.design,
            &planned.cases,
            &cases_table,
            planned.outputs.as_deref(),
            planned.seed,
        )?;
        output::parquet::write(&dir.join("sensitivity.parquet"), &indices.table, &meta)?;
        unknown = indices.unknown_outputs;
        written.extend(["design".to_string(), "sensitivity".to_string()]);
    }
    for (name, table) in &extra.tables {
        output::parquet::write(&dir.join(format!("{name}.parquet")), table, &meta)?;
        written.push(name.clone());
    }
    let mut long: Vec<(String, Table)> = Vec::new();
    for r in results.iter_mut() {
        let Outcome::Done(out) = &mut r.outcome else { continue };
        for (name, table) in std::mem::take(&mut out.tables) {
            let rows = table.keyed("case_id", &r.id);
            match long.iter_mut().find(|(n, _)| *n == name) {
                Some((_, t)) => t.append(rows),
                None => long.push((name, rows)),
            }
        }
    }
    for (name, table) in &long {
        output::parquet::write(&dir.join(format!("{name}.parquet")), table, &meta)?;
    }
    let mut drawings = Vec::new();
    for r in results.iter() {
        let Outcome::Done(out) = &r.outcome else { continue };
        for (_, bytes) in out.files.iter().filter(|(n, _)| n == super::case::DRAWING) {
            drawings.push(format!("{}.vtu", r.id));
            output::folder::write_drawing(dir, &format!("{}.vtu", r.id), bytes)?;
        }
    }
    folder::remove_stale_drawings(dir, &drawings)?;
    written.extend(long.iter().map(|(n, _)| n.to_string()));
    let known: Vec<&str> = ["cases", "design", "sensitivity"]
        .into_iter()
        .chain(TABLES.iter().copied())
        .chain(super::calibrate::TABLES.iter().copied())
        .collect();
    folder::remove_stale_tables(dir, &written, &known)?;
    let cases: Vec<serde_json::Value> = plan
        .cases
        .iter()
        .zip(results.iter())
        .map(|(c, r)| {
            let params: serde_json::Map<String, serde_json::Value> = schema::case_params(&c.config)
                .map(|d| (d.path.to_string(), serde_json::Value::String((d.get)(&c.config).to_string())))
                .collect();
            serde_json::json!({
                "case_id": c.id, "case_index": c.index,
                "status": r.outcome.status(),
                "error": r.outcome.error(), "error_kind": r.outcome.error_kind().map(|k| k.name()), "cached": r.cached, "elapsed_s": r.elapsed_s,
                "parameters": params,
            })
        })
        .collect();
    let provenance: serde_json::Map<String, serde_json::Value> =
        meta.iter().map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone()))).collect();
    let sensitivity = plan.design.as_ref().map(|p| {
        serde_json::json!({
            "method": p.design.method.name(), "factors": p.design.factors, "points": p.design.points.len(),
            "seed": p.seed, "levels": p.design.levels,
        })
    });
    let calibration = extra.manifest;
    let manifest = serde_json::json!({
        "tool": "slabtrack", "study": plan.name, "provenance": provenance, "varied": plan.varied_paths,
        "tables": written, "drawings": drawings, "cases": cases, "sensitivity": sensitivity,
        "calibration": calibration,
        "compare": plan.compare.as_ref().map(|c| serde_json::json!({
            "relative": c.relative, "absolute": c.absolute,
            "outputs": c.outputs.iter().map(|(o, r, a)| serde_json::json!({"output": o, "relative": r, "absolute": a})).collect::<Vec<_>>(),
        })),
    });
    output::files::write_json(&dir.join("manifest.json"), &manifest)?;
    folder::end_writing(dir)?;
    Ok(unknown)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `slurm/N` takes I from the array task id and N as written, so a resubmitted subset of
    /// the array (`sbatch --array=2`) keeps its shard; `slurm` takes both from the array.
    #[test]
    fn slurm_shards_from_the_task_id() {
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| vars.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
        };
        let only_two =
            env(&[("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_MIN", "2"), ("SLURM_ARRAY_TASK_COUNT", "1")]);
        assert_eq!(Shard::parse("slurm/3", only_two), Ok(Shard { index: 2, count: 3 }));
        assert_eq!(Shard::parse("slurm", only_two), Ok(Shard { index: 0, count: 1 }));
        assert!(Shard::parse("slurm/2", only_two).unwrap_err().contains("0 <= I < N"));
        assert!(Shard::parse("slurm/x", only_two).is_err());
        assert!(Shard::parse("slurm/3", env(&[])).unwrap_err().contains("SLURM_ARRAY_TASK_ID is not set"));
    }
}
