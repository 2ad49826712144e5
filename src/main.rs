//! The `study` command: thin glue between the command line and the library.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use sha2::{Digest, Sha256};
use slabtrack::exec::{Event, RunOptions, Shard, StudyReport, collect, explain, run_study};
use slabtrack::model::{CaseConfig, schema};
use slabtrack::study::Plan;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(name = "study", version, about = "Parameter studies of slab-track dynamics")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study; tables go to results/<study>/ (or --out). Cached cases are not rerun.
    Run {
        spec: PathBuf,
        /// Output folder (default: results/<study name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(short = 'j', long)]
        jobs: Option<usize>,
        /// Rerun every case, cached or not.
        #[arg(long)]
        force: bool,
        /// Stop starting cases after the first failure.
        #[arg(long)]
        fail_fast: bool,
        /// Say why each case runs (or is taken from the cache), then run.
        #[arg(long)]
        explain: bool,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
        /// Run only shard I of N (the cases with index I mod N) into the cache and write no
        /// tables; `slurm` takes I and N from the Slurm job array. Then `study collect`.
        #[arg(long, value_name = "I/N|slurm")]
        shard: Option<String>,
    },
    /// Write the tables of a study run in shards, from its cache; cases no shard finished are
    /// marked `not_run` (exit code 1).
    Collect {
        spec: PathBuf,
        /// Output folder the shards ran into (default: results/<study name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print a Slurm job-array script that runs the study in shards (submit it with sbatch,
    /// then `study collect`, e.g. as a dependent job: the script's header shows how).
    Slurm {
        spec: PathBuf,
        /// Number of array tasks.
        #[arg(long)]
        shards: usize,
        /// Output folder on a file system every node sees (default: results/<study name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// CPUs per task (worker threads of each shard).
        #[arg(long, default_value_t = 2)]
        cpus_per_task: usize,
        /// Time limit per task (Slurm format).
        #[arg(long, default_value = "01:00:00")]
        time: String,
        /// Memory per task (Slurm format).
        #[arg(long, default_value = "4G")]
        mem: String,
        /// Partition, if the cluster needs one.
        #[arg(long)]
        partition: Option<String>,
    },
    /// Validate a study file without running it.
    Check { spec: PathBuf },
    /// Print the expanded case table without running.
    Plan { spec: PathBuf },
    /// Compare two results folders of a study: cases matched on the parameters the new run
    /// varies; reports parameters that differ and summaries that changed (exit 1 if any).
    Compare {
        old: PathBuf,
        new: PathBuf,
        /// Relative change below which a summary counts as unchanged.
        #[arg(long, default_value_t = 1e-9)]
        tolerance: f64,
    },
    /// Print the case table of a finished study (a results folder).
    Summary { results: PathBuf },
    /// List every parameter: path, unit, default, allowed range, meaning.
    Params,
}

fn load(spec: &Path) -> Result<(Plan, String)> {
    let text = std::fs::read_to_string(spec).with_context(|| format!("{}: cannot read", spec.display()))?;
    let hash: String = Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
    Ok((slabtrack::study::load_str(&text, spec, &slabtrack::output::profile::read_profile_csv)?, hash))
}

/// A word for a POSIX shell: single-quoted, with embedded quotes escaped.
fn shell_quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn options(plan: &Plan, spec: &Path, spec_hash: String, out: Option<PathBuf>) -> RunOptions {
    RunOptions {
        out_dir: out.unwrap_or_else(|| Path::new("results").join(&plan.name)),
        provenance: vec![
            ("git_commit".to_string(), slabtrack::GIT_COMMIT.to_string()),
            ("spec_file".to_string(), spec.display().to_string()),
            ("spec_sha256".to_string(), spec_hash),
        ],
        ..RunOptions::default()
    }
}

/// Prints the outcome; exit code 1 if a case failed or was not run.
fn finish(plan: &Plan, report: &StudyReport, quiet: bool) -> ExitCode {
    if !quiet {
        let tables = if report.tables_written {
            format!("tables in {}", report.out_dir.display())
        } else {
            format!("results cached in {} (tables: `study collect`)", report.out_dir.display())
        };
        println!(
            "{}: {} case(s) ok ({} from cache), {} failed or not run; {tables}",
            plan.name,
            report.ok,
            report.cached,
            report.failed.len(),
        );
        if report.modal_bases > 0 {
            println!(
                "{}: {} modal basis(es) computed, shared by the cases on the same track",
                plan.name, report.modal_bases
            );
        }
    }
    if report.failed.is_empty() {
        return ExitCode::SUCCESS;
    }
    eprintln!("{} case(s) failed:", report.failed.len());
    for (index, id, error) in &report.failed {
        eprintln!("  case {index} ({id}): {error}");
    }
    ExitCode::from(1)
}

fn print_comparison(c: &slabtrack::output::compare::Comparison, tolerance: f64) {
    println!(
        "{} case(s) matched on the varied parameters; {} only in the old run, {} only in the new",
        c.matched,
        c.only_old.len(),
        c.only_new.len()
    );
    for k in &c.only_old {
        println!("  only old: {k}");
    }
    for k in &c.only_new {
        println!("  only new: {k}");
    }
    for (path, a, b) in &c.parameters {
        println!("parameter {path}: {a} -> {b}");
    }
    for (k, a, b) in &c.status {
        println!("status {k}: {a} -> {b}");
    }
    if c.changes.is_empty() {
        println!("no summary changed by more than {tolerance:e} (relative)");
        return;
    }
    println!("{:<36} {:>12}  {:>14} {:>14}  case", "summary", "max change", "old", "new");
    let show = |v: Option<f64>| v.map_or("null".to_string(), |x| format!("{x:.6e}"));
    for ch in &c.changes {
        println!("{:<36} {:>12.3e}  {:>14} {:>14}  {}", ch.column, ch.relative, show(ch.old), show(ch.new), ch.case);
    }
}

fn print_params() {
    let defaults = CaseConfig::default();
    println!("{:<40} {:<10} {:<16} {:<30} meaning", "path", "unit", "default", "allowed");
    for def in schema::PARAMS {
        let (unit, range) = def.kind.describe();
        println!("{:<40} {:<10} {:<16} {:<30} {}", def.path, unit, (def.get)(&defaults).to_string(), range, def.doc);
    }
}

fn print_plan(plan: &Plan) {
    print!("{:>5}  {:<16}", "case", "case_id");
    for p in &plan.varied_paths {
        print!("  {p}");
    }
    println!();
    for c in &plan.cases {
        print!("{:>5}  {:<16}", c.index, c.id);
        for (_, v) in &c.varied {
            print!("  {v}");
        }
        println!();
    }
}

/// Progress: a bar on a terminal, a log line every few seconds otherwise, nothing with --quiet.
struct Progress {
    bar: Option<ProgressBar>,
    log: bool,
    state: Mutex<(usize, usize, usize, usize, Instant)>,
}

impl Progress {
    fn new(quiet: bool) -> Self {
        let tty = std::io::stderr().is_terminal();
        Progress { bar: None, log: !quiet && !tty, state: Mutex::new((0, 0, 0, 0, Instant::now())) }
            .with_bar(!quiet && tty)
    }
    fn with_bar(mut self, on: bool) -> Self {
        if on {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {msg}  ETA {eta}").expect("valid template"),
            );
            bar.enable_steady_tick(Duration::from_millis(200));
            self.bar = Some(bar);
        }
        self
    }
    fn event(&self, e: Event) {
        let mut s = self.state.lock().expect("progress lock");
        let (done, total, cached, failed, last_log) = &mut *s;
        match e {
            Event::Start { total: t, cached: c } => {
                (*total, *cached, *done) = (t, c, c);
                if let Some(b) = &self.bar {
                    b.set_length(t as u64);
                    b.set_position(c as u64);
                }
                if self.log {
                    eprintln!("study: {t} case(s), {c} cached, {} to run", t - c);
                }
            }
            Event::Finished { case, error, .. } => {
                *done += 1;
                if let Some(err) = error {
                    *failed += 1;
                    let line = format!("case {} ({}) failed: {err}", case.index, case.id);
                    match &self.bar {
                        Some(b) => b.println(line),
                        None if self.log => eprintln!("{line}"),
                        None => {}
                    }
                }
            }
        }
        let msg = format!("{cached} cached, {failed} failed");
        if let Some(b) = &self.bar {
            b.set_position(*done as u64);
            b.set_message(msg);
        } else if self.log && (last_log.elapsed() > Duration::from_secs(10) || *done == *total) {
            *last_log = Instant::now();
            eprintln!("study: {done}/{total} done, {msg}");
        }
    }
    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Params => print_params(),
        Command::Check { spec } => {
            let (plan, _) = load(&spec)?;
            println!("{}: ok, {} case(s)", spec.display(), plan.cases.len());
        }
        Command::Plan { spec } => print_plan(&load(&spec)?.0),
        Command::Summary { results } => {
            // SAFETY: no other thread exists yet; polars reads these when it formats the table.
            unsafe {
                for (k, v) in [
                    ("POLARS_FMT_MAX_COLS", "100"),
                    ("POLARS_FMT_MAX_ROWS", "1000"),
                    ("POLARS_TABLE_WIDTH", "4000"),
                    ("POLARS_FMT_STR_LEN", "40"),
                ] {
                    if std::env::var_os(k).is_none() {
                        std::env::set_var(k, v);
                    }
                }
            }
            println!("{}", slabtrack::output::summary::cases(&results)?);
        }
        Command::Compare { old, new, tolerance } => {
            let c = slabtrack::output::compare::compare(&old, &new, tolerance)?;
            print_comparison(&c, tolerance);
            return Ok(if c.identical() { ExitCode::SUCCESS } else { ExitCode::from(1) });
        }
        Command::Collect { spec, out } => {
            let (plan, spec_hash) = load(&spec)?;
            let opts = options(&plan, &spec, spec_hash, out);
            return Ok(finish(&plan, &collect(&plan, &opts)?, false));
        }
        Command::Slurm { spec, shards, out, cpus_per_task, time, mem, partition } => {
            let (plan, _) = load(&spec)?;
            anyhow::ensure!(
                (1..=plan.cases.len()).contains(&shards),
                "--shards {shards}: needs 1 to {} (the number of cases)",
                plan.cases.len()
            );
            let out = std::path::absolute(out.unwrap_or_else(|| Path::new("results").join(&plan.name)))?;
            let logs = out.join("slurm");
            std::fs::create_dir_all(&logs).with_context(|| format!("{}: cannot create", logs.display()))?;
            let (exe, spec) = (std::env::current_exe()?, std::path::absolute(&spec)?);
            let q = |p: &Path| shell_quote(&p.display().to_string());
            let run = format!("{} run {} --out {}", q(&exe), q(&spec), q(&out));
            let collect = format!("{} collect {} --out {}", q(&exe), q(&spec), q(&out));
            print!(
                concat!(
                    "#!/bin/bash\n",
                    "# slabtrack study `{name}`: {cases} case(s) in {shards} shard(s) (case i runs in task i mod {shards}).\n",
                    "# Submit, then collect the tables once every task has ended:\n",
                    "#   jid=$(sbatch --parsable this_script.sh)\n",
                    "#   sbatch --dependency=afterany:$jid --wrap \"{collect}\"\n",
                    "# A task cut off by its time limit leaves its finished cases in the cache: resubmit, and\n",
                    "# only what is missing runs.\n",
                    "#SBATCH --job-name=slabtrack-{name}\n",
                    "#SBATCH --array=0-{last}\n",
                    "#SBATCH --cpus-per-task={cpus}\n",
                    "#SBATCH --time={time}\n",
                    "#SBATCH --mem={mem}\n",
                    "{partition}",
                    "#SBATCH --output={log}\n",
                    "srun {run} --shard slurm -j \"$SLURM_CPUS_PER_TASK\" --quiet\n",
                ),
                name = plan.name,
                cases = plan.cases.len(),
                shards = shards,
                collect = collect,
                last = shards - 1,
                cpus = cpus_per_task,
                time = time,
                mem = mem,
                partition = partition.map(|p| format!("#SBATCH --partition={p}\n")).unwrap_or_default(),
                // #SBATCH lines are split like a command line: quote a path with spaces.
                log = {
                    let log = format!("{}/%A_%a.log", logs.display());
                    if log.contains(char::is_whitespace) { format!("\"{log}\"") } else { log }
                },
                run = run,
            );
        }
        Command::Run { spec, out, jobs, force, fail_fast, explain: why, quiet, shard } => {
            let (plan, spec_hash) = load(&spec)?;
            let mut opts = options(&plan, &spec, spec_hash, out);
            opts.threads = jobs;
            opts.force = force;
            opts.fail_fast = fail_fast;
            opts.shard =
                shard.map(|s| Shard::parse(&s, |k| std::env::var(k).ok())).transpose().map_err(anyhow::Error::msg)?;
            if why {
                for (case, reason) in plan.cases.iter().zip(explain(&plan, &opts)?) {
                    println!("case {:>4} {}: {}", case.index, case.id, reason.describe());
                }
            }
            let progress = Progress::new(quiet);
            let report = run_study(&plan, &opts, &|e| progress.event(e))?;
            progress.finish();
            return Ok(finish(&plan, &report, quiet));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
