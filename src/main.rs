//! The `study` command: thin glue between the command line and the library.
//!
//! Exit codes (README, "Commands"): 0 done; 1 a case failed or was not run, or `compare` found
//! changes; 2 the command line or the study file is invalid (2 is also clap's code for usage
//! errors); 3 a file or folder of the results (tables, cache) cannot be read or written;
//! 4 the results folder is locked by another process or belongs to another study.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use slabtrack::error::ErrorKind;
use slabtrack::exec::{Event, RunOptions, Shard, StudyReport, collect, run_study};
use slabtrack::model::{CaseConfig, ModelKind, schema};
use slabtrack::output::text::{Align, TextTable};
use slabtrack::study::Plan;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Exit codes.
const CASES_FAILED: u8 = 1;
const INVALID_INPUT: u8 = 2;
const STORAGE: u8 = 3;
const CONFLICT: u8 = 4;
/// Interrupted by SIGINT, SIGTERM or SIGHUP (128 + SIGINT, the shell's convention).
const INTERRUPTED: u8 = 130;

/// Why a command failed.
#[derive(Debug)]
enum Failure {
    Lib(slabtrack::Error),
    /// A wrong argument (`--shard`, `--shards`).
    Usage(String),
}

impl From<slabtrack::Error> for Failure {
    fn from(e: slabtrack::Error) -> Self {
        Failure::Lib(e)
    }
}

impl From<slabtrack::study::Error> for Failure {
    fn from(e: slabtrack::study::Error) -> Self {
        Failure::Lib(e.into())
    }
}

impl From<slabtrack::output::Error> for Failure {
    fn from(e: slabtrack::output::Error) -> Self {
        Failure::Lib(e.into())
    }
}

impl Failure {
    fn exit_code(&self) -> u8 {
        match self {
            Failure::Usage(_) => INVALID_INPUT,
            Failure::Lib(e) => match e.kind() {
                ErrorKind::Input => INVALID_INPUT,
                ErrorKind::Storage | ErrorKind::Computation => STORAGE,
                ErrorKind::Conflict => CONFLICT,
            },
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Lib(e) => write!(f, "{e}"),
            Failure::Usage(m) => write!(f, "{m}"),
        }
    }
}

type Result<T, E = Failure> = std::result::Result<T, E>;

/// A line on stdout, for the commands whose work is not the printing (`run`, `collect`): a
/// closed or full stdout does not stop them.
macro_rules! say {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// A line on stderr; a closed stderr is ignored.
macro_rules! tell {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// Prints what `print` writes to stdout. A reader that went away (`study plan ... | head -1`:
/// EPIPE) ends the printing quietly; any other failure to write is an error.
fn emit(print: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    match print(&mut out).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            // Drop what is still buffered: writing it would only fail again.
            let _ = out.into_parts();
            Ok(())
        }
        Err(source) => {
            Err(slabtrack::output::Error::Io { action: "write to", path: PathBuf::from("standard output"), source }
                .into())
        }
        Ok(()) => Ok(()),
    }
}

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
        /// Write into a results folder that holds the tables of another study (they are
        /// replaced).
        #[arg(long)]
        overwrite: bool,
    },
    /// Write the tables of a study run in shards, from its cache; cases no shard finished are
    /// marked `not_run` (exit code 1).
    Collect {
        spec: PathBuf,
        /// Output folder the shards ran into (default: results/<study name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write into a results folder that holds the tables of another study (they are
        /// replaced).
        #[arg(long)]
        overwrite: bool,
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
        /// Relative change up to which a summary counts as unchanged (default: the study's
        /// `compare: {relative}`, else 1e-9).
        #[arg(long)]
        tolerance: Option<f64>,
        /// Absolute change up to which a summary counts as unchanged, in its unit (default:
        /// the study's `compare: {absolute}`, else 0).
        #[arg(long)]
        absolute: Option<f64>,
        /// Tolerance of one output or of a prefix ending in `*`: OUTPUT=RELATIVE[,ABSOLUTE]
        /// (repeatable; after the study's own).
        #[arg(long = "tol", value_name = "OUTPUT=REL[,ABS]")]
        tol: Vec<String>,
        /// Also write the comparison as JSON to this file (`-`: standard output, instead of
        /// the text).
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
    },
    /// Print the case table of a finished study (a results folder). A table wider than the
    /// terminal is printed in blocks of columns, each repeating the case and the varied
    /// parameters.
    Summary {
        results: PathBuf,
        /// Line width to fit (default: the terminal's; not split when not printing to a
        /// terminal, unless COLUMNS is set). 0: never split.
        #[arg(long)]
        width: Option<usize>,
    },
    /// List every parameter: path, unit, default, allowed range, meaning.
    Params,
    /// Draw the figures of a results folder into <results>/figures: receptance magnitude and
    /// phase, track stiffness along the track, contact force and its spectrum, slab and
    /// foundation envelopes, modes, each summary against each varied parameter, and the
    /// factors of a sensitivity design ranked per output.
    Plot {
        results: PathBuf,
        /// Only these cases (indices or ids, comma-separated).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        /// svg or png.
        #[arg(long, default_value = "svg")]
        format: String,
        /// Folder for the figures (default: <results>/figures; figures of an earlier plot that
        /// this one does not draw are removed from it).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write one self-contained report.html of a results folder: study file, provenance, case
    /// table, failed cases, figures (inline SVG), and the changes against an earlier run.
    Report {
        results: PathBuf,
        /// An earlier results folder of the study: its changes are reported as by `study
        /// compare` (with the tolerances the study records).
        #[arg(long)]
        compare: Option<PathBuf>,
        /// Only these cases (indices or ids, comma-separated).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        /// Path of the page (default: <results>/report.html).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Write one case's model for other codes (README, "Exporting a model"): K, M and C after
    /// the constraints as Matrix Market files with the DOF table and the receptance's point
    /// operators (mtx), the mesh for ParaView (vtu), the model as ABAQUS input (inp).
    Export {
        spec: PathBuf,
        /// The case: its index or its id, as `study plan` lists them.
        #[arg(long)]
        case: String,
        /// Formats to write (repeatable or comma-separated; default: all).
        #[arg(long, value_enum, value_delimiter = ',')]
        format: Vec<ExportFormat>,
        /// Output folder (default: results/<study name>/export/<case id>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// The formats of `study export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ExportFormat {
    /// K.mtx, M.mtx, C.mtx, operators.mtx/.csv, dofs.csv/.parquet, README.txt.
    Mtx,
    /// mesh.vtu.
    Vtu,
    /// model.inp (ABAQUS).
    Inp,
}

impl ExportFormat {
    fn format(self) -> slabtrack::exec::export::Format {
        match self {
            ExportFormat::Mtx => slabtrack::exec::export::Format::Mtx,
            ExportFormat::Vtu => slabtrack::exec::export::Format::Vtu,
            ExportFormat::Inp => slabtrack::exec::export::Format::Inp,
        }
    }
}

fn load(spec: &Path) -> Result<(Plan, String)> {
    let (text, hash) = slabtrack::output::files::read_spec(spec)?;
    let memory = slabtrack::output::files::memory_limit()?;
    let plan = slabtrack::study::load_str(&text, spec, &slabtrack::output::profile::read_profile_csv, memory)?;
    for warning in &plan.warnings {
        eprintln!("warning: {}: {warning}", spec.display());
    }
    Ok((plan, hash))
}

/// A word for a POSIX shell as a person would type it: as is when it has no special
/// character, else quoted.
fn shell_word(word: &str) -> String {
    let plain = !word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || "_./=:@%+,-".contains(c));
    if plain { word.to_string() } else { shell_quote(word) }
}

/// A word for a POSIX shell: single-quoted, with embedded quotes escaped.
fn shell_quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// What every table and export records of where it came from.
fn provenance(spec: &Path, spec_hash: String) -> Vec<(String, String)> {
    vec![
        ("git_commit".to_string(), slabtrack::GIT_COMMIT.to_string()),
        ("spec_file".to_string(), spec.display().to_string()),
        ("spec_sha256".to_string(), spec_hash),
    ]
}

fn options(plan: &Plan, spec: &Path, spec_hash: String, out: Option<PathBuf>, overwrite: bool) -> RunOptions {
    RunOptions {
        overwrite,
        out_dir: out.unwrap_or_else(|| Path::new("results").join(&plan.name)),
        provenance: provenance(spec, spec_hash),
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
        say!(
            "{}: {} case(s) ok ({} from cache), {} failed or not run; {tables}",
            plan.name,
            report.ok,
            report.cached,
            report.failed.len(),
        );
        if report.modal_bases > 0 {
            say!(
                "{}: {} modal basis(es) computed, shared by the cases on the same track",
                plan.name,
                report.modal_bases
            );
        }
        if let (Some((n, most)), Some(limit)) = (report.one_at_a_time, report.memory_limit_bytes) {
            let gib = (1u64 << 30) as f64;
            say!(
                "{}: {n} case(s) run one at a time: each may need up to {:.2} GiB, too much to run several at once in the {:.2} GiB this machine or job allows",
                plan.name,
                most / gib,
                limit / gib
            );
        }
    }
    if !report.unknown_outputs.is_empty() {
        tell!(
            "warning: sensitivity.outputs: {} not a numeric summary of this study (see the notes in sensitivity.parquet)",
            report.unknown_outputs.iter().map(|o| format!("`{o}`")).collect::<Vec<_>>().join(", ")
        );
    }
    if report.failed.is_empty() {
        return ExitCode::SUCCESS;
    }
    tell!("{} case(s) failed:", report.failed.len());
    for (index, id, error) in &report.failed {
        tell!("  case {index} ({id}): {error}");
    }
    ExitCode::from(CASES_FAILED)
}

fn print_comparison(
    o: &mut dyn Write,
    c: &slabtrack::output::compare::Comparison,
    t: &slabtrack::output::compare::Tolerances,
) -> std::io::Result<()> {
    let tolerance = t.relative;
    let bounds = if t.absolute > 0.0 || !t.outputs.is_empty() {
        format!(" (or the absolute and per-output bounds: {} given)", t.outputs.len())
    } else {
        String::new()
    };
    if let Some((a, b)) = &c.studies {
        writeln!(o, "warning: the runs are of different studies: `{a}` (old) and `{b}` (new); compared all the same")?;
    }
    if let Some((a, b)) = &c.models {
        writeln!(o, "warning: the runs are of different model kinds: {a} (old) and {b} (new)")?;
    }
    let on = if c.keys.is_empty() { "the single case of each run".to_string() } else { c.keys.join(", ") };
    writeln!(
        o,
        "{} case(s) matched on {}; {} only in the old run, {} only in the new",
        c.matched,
        if c.by_design { format!("their design points (and {on})") } else { on },
        c.only_old.len(),
        c.only_new.len()
    )?;
    for k in &c.ambiguous_old {
        writeln!(o, "  not matched, several cases of the old run share: {k}")?;
    }
    for k in &c.ambiguous_new {
        writeln!(o, "  not matched, several cases of the new run share: {k}")?;
    }
    for k in &c.only_old {
        writeln!(o, "  only old: {k}")?;
    }
    for k in &c.only_new {
        writeln!(o, "  only new: {k}")?;
    }
    for (path, a, b) in &c.parameters {
        writeln!(o, "parameter {path}: {a} -> {b}")?;
    }
    for (k, a, b) in &c.status {
        writeln!(o, "status {k}: {a} -> {b}")?;
    }
    for p in &c.presence {
        let why = p.reason.as_ref().map_or(String::new(), |r| format!(" ({r})"));
        match (p.old, p.new) {
            (Some(x), None) => {
                writeln!(o, "summary {} for {}: {x:.6e} in the old run, missing in the new{why}", p.column, p.case)?
            }
            (None, Some(y)) => {
                writeln!(o, "summary {} for {}: missing in the old run{why}, {y:.6e} in the new", p.column, p.case)?
            }
            _ => {}
        }
    }
    for t in &c.text {
        writeln!(o, "summary {} for {}: {} -> {}", t.column, t.case, t.old, t.new)?;
    }
    if c.changes.is_empty() {
        return if c.presence.is_empty() && c.text.is_empty() {
            writeln!(o, "no summary changed by more than {tolerance:e} (relative){bounds}")
        } else {
            writeln!(o, "no value present in both runs changed by more than {tolerance:e} (relative){bounds}")
        };
    }
    let mut table = TextTable::new(
        &["summary", "max change", "old", "new", "tolerance", "case"],
        &[Align::Left, Align::Right, Align::Right, Align::Right, Align::Right, Align::Left],
    );
    let show = |v: Option<f64>| v.map_or("null".to_string(), |x| format!("{x:.6e}"));
    for ch in &c.changes {
        let tol = if ch.tolerance.1 > 0.0 {
            format!("{:.0e} or {:.3e}", ch.tolerance.0, ch.tolerance.1)
        } else {
            format!("{:.0e}", ch.tolerance.0)
        };
        table.push(vec![
            ch.column.clone(),
            format!("{:.3e}", ch.relative),
            show(ch.old),
            show(ch.new),
            tol,
            ch.case.clone(),
        ]);
    }
    o.write_all(table.render(None).as_bytes())
}

fn print_params(o: &mut dyn Write) -> std::io::Result<()> {
    let defaults = CaseConfig::default();
    let mut t = TextTable::new(&["path", "model", "unit", "default", "allowed", "meaning"], &[Align::Left; 6]);
    for def in schema::all_params() {
        let (unit, range) = def.kind.describe();
        let model = if schema::applies(def.path, ModelKind::Track2d) { "both" } else { "track3d" };
        t.push(vec![
            def.path.to_string(),
            model.to_string(),
            unit.to_string(),
            (def.get)(&defaults).to_string(),
            range,
            def.doc.to_string(),
        ]);
    }
    o.write_all(t.render(None).as_bytes())
}

fn print_plan(o: &mut dyn Write, plan: &Plan) -> std::io::Result<()> {
    let mut headers = vec!["case", "case_id"];
    headers.extend(plan.varied_paths.iter().copied());
    let mut align = vec![Align::Right, Align::Left];
    align.extend(plan.varied_paths.iter().map(|_| Align::Right));
    let mut t = TextTable::new(&headers, &align);
    t.keys = 2;
    for c in &plan.cases {
        let mut row = vec![c.index.to_string(), c.id.clone()];
        row.extend(c.varied.iter().map(|(_, v)| v.to_string()));
        t.push(row);
    }
    o.write_all(t.render(terminal_width()).as_bytes())
}

/// The width of the terminal on stdout; else `COLUMNS` if set; else none (lines are not split,
/// for files and pipes).
fn terminal_width() -> Option<usize> {
    if std::io::stdout().is_terminal()
        && let Some((_, w)) = console::Term::stdout().size_checked()
    {
        return Some(w as usize);
    }
    std::env::var("COLUMNS").ok()?.trim().parse().ok().filter(|w| *w > 0)
}

/// Counts of a run, for the progress lines and the message on an interrupt.
#[derive(Debug, Default)]
struct Counts {
    total: usize,
    /// Cases taken from the cache.
    cached: usize,
    /// Cases computed by this run (ok or failed).
    computed: usize,
    failed: usize,
    running: usize,
    started: Option<Instant>,
    last_log: Option<Instant>,
}

impl Counts {
    fn done(&self) -> usize {
        self.cached + self.computed
    }

    /// Remaining time from the rate of the cases this run computed (cases in parallel
    /// included); `None` before the first finishes.
    fn eta(&self) -> Option<Duration> {
        let elapsed = self.started?.elapsed();
        (self.computed > 0)
            .then(|| elapsed.mul_f64(self.total.saturating_sub(self.done()) as f64 / self.computed as f64))
    }
}

/// A duration as `1h02m`, `3m05s` or `12s`.
fn short(d: Duration) -> String {
    let s = d.as_secs();
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

/// The time now in UTC, ISO 8601 (`2026-12-16T09:41:07Z`), for log lines.
fn timestamp() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    utc(secs)
}

/// Seconds since 1970-01-01T00:00:00Z as ISO 8601 UTC: days to a proleptic Gregorian date by
/// Hinnant's `civil_from_days` (eras of 400 years).
fn utc(secs: u64) -> String {
    let (days, rest) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", rest / 3600, rest % 3600 / 60, rest % 60)
}

/// Progress: a bar on a terminal, a timestamped log line every 10 s otherwise (with elapsed
/// time and ETA), nothing with --quiet (but for warnings); with --explain, why each case runs.
struct Progress {
    bar: Option<ProgressBar>,
    log: bool,
    explain: bool,
    state: Arc<Mutex<Counts>>,
}

impl Progress {
    fn new(quiet: bool, explain: bool) -> Self {
        let tty = std::io::stderr().is_terminal();
        Progress { bar: None, log: !quiet && !tty, explain, state: Arc::default() }.with_bar(!quiet && tty)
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
    /// A line on stderr, above the bar if there is one.
    fn line(&self, line: String) {
        match &self.bar {
            Some(b) => b.println(line),
            None => tell!("{line}"),
        }
    }
    fn log_line(&self, s: &Counts) {
        let eta = s.eta().map_or("ETA unknown".to_string(), |d| format!("ETA {}", short(d)));
        let elapsed = s.started.map_or(Duration::ZERO, |t| t.elapsed());
        tell!(
            "{} study: {}/{} done ({} cached, {} failed, {} running), {} elapsed, {eta}",
            timestamp(),
            s.done(),
            s.total,
            s.cached,
            s.failed,
            s.running,
            short(elapsed)
        );
    }
    fn event(&self, e: Event) {
        let mut s = self.state.lock().expect("progress lock");
        match e {
            Event::Planned { case, reason } => {
                if self.explain {
                    let line = format!("case {:>4} {}: {}", case.index, case.id, reason.describe());
                    match &self.bar {
                        Some(b) => b.suspend(|| say!("{line}")),
                        None => say!("{line}"),
                    }
                }
                return;
            }
            Event::Warning(w) => {
                self.line(format!("warning: {w}"));
                return;
            }
            Event::Start { total, cached } => {
                (s.total, s.cached, s.started) = (total, cached, Some(Instant::now()));
                if let Some(b) = &self.bar {
                    b.set_length(total as u64);
                    b.set_position(cached as u64);
                }
                if self.log {
                    tell!("{} study: {total} case(s), {cached} cached, {} to run", timestamp(), total - cached);
                    s.last_log = Some(Instant::now());
                }
            }
            Event::Began { .. } => {
                s.running += 1;
                return;
            }
            Event::Finished { case, error, .. } => {
                s.computed += 1;
                s.running = s.running.saturating_sub(1);
                if let Some(err) = error {
                    s.failed += 1;
                    if self.bar.is_some() || self.log {
                        self.line(format!("case {} ({}) failed: {err}", case.index, case.id));
                    }
                }
            }
        }
        if let Some(b) = &self.bar {
            b.set_position(s.done() as u64);
            b.set_message(format!("{} cached, {} failed", s.cached, s.failed));
        } else if self.log && (s.last_log.is_none_or(|t| t.elapsed() > Duration::from_secs(10)) || s.done() == s.total)
        {
            s.last_log = Some(Instant::now());
            self.log_line(&s);
        }
    }
    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }

    /// On SIGINT, SIGTERM (Slurm's `scancel`, a time limit) or SIGHUP: says what is kept and
    /// how to resume, then exits with 130. Every finished case is already in the cache (stored
    /// atomically); the cases still running are lost, and no tables are written.
    fn exit_on_interrupt(&self, out_dir: PathBuf, rerun: String) {
        let state = Arc::clone(&self.state);
        let bar = self.bar.clone();
        let handler = move || {
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let s = state.lock().unwrap_or_else(|e| e.into_inner());
            tell!(
                "{} interrupted: {} of {} case(s) are done and kept in the cache of {} ({} computed now, {} from \
                 before; {} failed); {} running case(s) lost; the tables are not updated. Run `{rerun}` to resume: \
                 it computes only what is missing.",
                timestamp(),
                s.done(),
                s.total,
                out_dir.display(),
                s.computed,
                s.cached,
                s.failed,
                s.running,
            );
            std::process::exit(INTERRUPTED.into());
        };
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            Ok(mut signals) => {
                std::thread::spawn(move || {
                    if signals.forever().next().is_some() {
                        handler();
                    }
                });
            }
            Err(e) => tell!("warning: cannot catch interrupts ({e}); an interrupted run still resumes from its cache"),
        }
    }
}

/// An I/O error of the command itself (not of the library), with what it was doing.
fn io_error<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> Failure + 'a {
    move |source| slabtrack::output::Error::Io { action, path: path.to_path_buf(), source }.into()
}

fn slurm_script(
    spec: &Path,
    shards: usize,
    out: Option<PathBuf>,
    cpus_per_task: usize,
    time: &str,
    mem: &str,
    partition: Option<String>,
) -> Result<String> {
    let (plan, _) = load(spec)?;
    if !(1..=plan.cases.len()).contains(&shards) {
        return Err(Failure::Usage(format!(
            "--shards {shards}: needs 1 to {} (the number of cases)",
            plan.cases.len()
        )));
    }
    let out = out.unwrap_or_else(|| Path::new("results").join(&plan.name));
    let out = std::path::absolute(&out).map_err(io_error("resolve", &out))?;
    let logs = out.join("slurm");
    slabtrack::output::files::create_dir(&logs, "create log folder")?;
    let exe = std::env::current_exe().map_err(io_error("locate", Path::new("the study executable")))?;
    let spec = std::path::absolute(spec).map_err(io_error("resolve", spec))?;
    let q = |p: &Path| shell_quote(&p.display().to_string());
    let run = format!("{} run {} --out {}", q(&exe), q(&spec), q(&out));
    let collect = format!("{} collect {} --out {}", q(&exe), q(&spec), q(&out));
    Ok(format!(
        concat!(
            "#!/bin/bash\n",
            "# slabtrack study `{name}`: {cases} case(s) in {shards} shard(s) (case i runs in task i mod {shards}).\n",
            "# Submit, then collect the tables once every task has ended:\n",
            "#   jid=$(sbatch --parsable this_script.sh)\n",
            "#   sbatch --dependency=afterany:$jid --output={collect_log} --wrap \"{collect}\"\n",
            "# A task cut off by its time limit leaves its finished cases in the cache: resubmit it\n",
            "# alone (sbatch --array=I this_script.sh; the shard count is written below), and only\n",
            "# what is missing runs. Each task's log ends with what it ran.\n",
            "#SBATCH --job-name=slabtrack-{name}\n",
            "#SBATCH --array=0-{last}\n",
            "#SBATCH --cpus-per-task={cpus}\n",
            "#SBATCH --time={time}\n",
            "#SBATCH --mem={mem}\n",
            "{partition}",
            "#SBATCH --output={log}\n",
            "srun {run} --shard \"slurm/{shards}\" -j \"$SLURM_CPUS_PER_TASK\" --quiet\n",
        ),
        name = plan.name,
        cases = plan.cases.len(),
        shards = shards,
        collect = collect,
        collect_log = q(&logs.join("collect-%j.log")),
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
    ))
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Params => emit(print_params)?,
        Command::Check { spec } => {
            let (plan, _) = load(&spec)?;
            emit(|o| writeln!(o, "{}: ok, {} case(s)", spec.display(), plan.cases.len()))?;
        }
        Command::Plan { spec } => {
            let plan = load(&spec)?.0;
            emit(|o| print_plan(o, &plan))?;
        }
        Command::Summary { results, width } => {
            let table = slabtrack::output::summary::cases(&results)?;
            let varied = slabtrack::output::summary::varied_paths(&results)?;
            let width = match width {
                Some(0) => None,
                Some(w) => Some(w),
                None => terminal_width(),
            };
            let mut text = TextTable::from_frame(&table, if width.is_some() { 60 } else { usize::MAX });
            // Rows are named by the case index and the varied parameters in every block.
            let names: Vec<&str> = table.get_column_names().iter().map(|c| c.as_str()).collect();
            text.keys = names
                .iter()
                .take_while(|c| **c == "case_id" || **c == "case_index" || varied.iter().any(|v| v == *c))
                .count();
            emit(|o| o.write_all(text.render(width).as_bytes()))?;
            if let Some(ranked) = slabtrack::output::summary::ranking(&results)? {
                let mut text = TextTable::from_frame(&ranked, if width.is_some() { 60 } else { usize::MAX });
                text.keys = 2;
                emit(|o| {
                    writeln!(o, "\nsensitivity.parquet: factors per output, largest effect first")?;
                    o.write_all(text.render(width).as_bytes())
                })?;
            }
        }
        Command::Plot { results, cases, format, out } => {
            use slabtrack::output::{chart::Format, figures};
            let format = match format.as_str() {
                "svg" => Format::Svg,
                "png" => Format::Png,
                other => return Err(Failure::Usage(format!("--format `{other}`: allowed are svg and png"))),
            };
            let _lock = slabtrack::output::folder::lock_for_reading(&results)?;
            let selected = figures::cases(&results, &cases)?;
            if selected.list.is_empty() {
                return Err(Failure::Usage(format!(
                    "--cases {}: no case of {} has that index or id (see `study summary`)",
                    cases.join(","),
                    results.display()
                )));
            }
            let own = out.is_none();
            let dir = out.unwrap_or_else(|| results.join("figures"));
            let all = figures::figures(&results, &selected)?;
            let written = figures::write_figures(&all, format, &dir)?;
            if own {
                figures::remove_other_figures(&dir, &written)?;
            }
            emit(|o| writeln!(o, "{} figures in {}", written.len(), dir.display()))?;
        }
        Command::Report { results, compare, cases, out } => {
            use slabtrack::output::{chart, figures, report};
            let _lock = slabtrack::output::folder::lock_for_reading(&results)?;
            let selected = figures::cases(&results, &cases)?;
            let all = figures::figures(&results, &selected)?;
            let drawn = figures::draw_all(&all, chart::Format::Svg)?;
            let page = report::report(&results, &selected, &drawn, compare.as_deref(), &timestamp())?;
            let path = out.unwrap_or_else(|| results.join("report.html"));
            slabtrack::output::files::write_atomic(&path, page.as_bytes())?;
            emit(|o| writeln!(o, "{} ({} figures)", path.display(), drawn.len()))?;
        }
        Command::Compare { old, new, tolerance, absolute, tol, json } => {
            use slabtrack::output::compare::{Tolerances, compare, recorded_tolerances, to_json};
            let mut t: Tolerances = recorded_tolerances(&new)?;
            t.relative = tolerance.unwrap_or(t.relative);
            t.absolute = absolute.unwrap_or(t.absolute);
            for entry in &tol {
                t.outputs.push(Tolerances::parse_entry(entry).map_err(|m| Failure::Usage(format!("--tol {m}")))?);
            }
            let c = compare(&old, &new, &t)?;
            match json.as_deref() {
                Some(p) if p == Path::new("-") => {
                    emit(|o| writeln!(o, "{}", serde_json::to_string_pretty(&to_json(&c)).unwrap_or_default()))?
                }
                Some(p) => {
                    slabtrack::output::files::write_json(p, &to_json(&c))?;
                    emit(|o| print_comparison(o, &c, &t))?;
                }
                None => emit(|o| print_comparison(o, &c, &t))?,
            }
            return Ok(if c.identical() { ExitCode::SUCCESS } else { ExitCode::from(CASES_FAILED) });
        }
        Command::Collect { spec, out, overwrite } => {
            let (plan, spec_hash) = load(&spec)?;
            let opts = options(&plan, &spec, spec_hash, out, overwrite);
            let progress = Progress::new(true, false);
            return Ok(finish(&plan, &collect(&plan, &opts, &|e| progress.event(e))?, false));
        }
        Command::Export { spec, case, format, out } => {
            let (plan, spec_hash) = load(&spec)?;
            let case = slabtrack::exec::export::find_case(&plan, &case)?;
            let mut formats: Vec<_> =
                if format.is_empty() { vec![ExportFormat::Mtx, ExportFormat::Vtu, ExportFormat::Inp] } else { format }
                    .into_iter()
                    .map(ExportFormat::format)
                    .collect();
            formats.sort();
            formats.dedup();
            let dir = out.unwrap_or_else(|| Path::new("results").join(&plan.name).join("export").join(&case.id));
            let written =
                slabtrack::exec::export::export_case(&plan, case, &formats, &dir, &provenance(&spec, spec_hash))?;
            emit(|o| {
                writeln!(o, "{}: case {} ({}) exported to {}", plan.name, case.index, case.id, dir.display())?;
                for p in &written {
                    writeln!(o, "  {}", p.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()))?;
                }
                Ok(())
            })?;
        }
        Command::Slurm { spec, shards, out, cpus_per_task, time, mem, partition } => {
            let script = slurm_script(&spec, shards, out, cpus_per_task, &time, &mem, partition)?;
            emit(|o| o.write_all(script.as_bytes()))?;
        }
        Command::Run { spec, out, jobs, force, fail_fast, explain, quiet, shard, overwrite } => {
            let (plan, spec_hash) = load(&spec)?;
            let mut opts = options(&plan, &spec, spec_hash, out, overwrite);
            opts.threads = jobs;
            opts.force = force;
            opts.fail_fast = fail_fast;
            opts.shard =
                shard.map(|s| Shard::parse(&s, |k| std::env::var(k).ok())).transpose().map_err(Failure::Usage)?;
            opts.explain = explain;
            let progress = Progress::new(quiet, explain);
            // Resuming recomputes only what is missing: without --force, which would redo all.
            let rerun: Vec<String> = std::env::args().filter(|a| a != "--force").map(|a| shell_word(&a)).collect();
            progress.exit_on_interrupt(opts.out_dir.clone(), rerun.join(" "));
            let report = run_study(&plan, &opts, &|e| progress.event(e));
            progress.finish();
            if let Ok(r) = &report {
                let exported = slabtrack::exec::export::export_study(&plan, r, &opts.provenance)?;
                if exported > 0 && !quiet {
                    say!("{}: {exported} case(s) exported to {}", plan.name, r.out_dir.join("export").display());
                }
            }
            // A shard always ends its log with what it ran (a Slurm task's log says so).
            let quiet = quiet && opts.shard.is_none();
            return Ok(finish(&plan, &report?, quiet));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        Err(e) => {
            tell!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

#[cfg(test)]
mod tests {
    /// Against dates computed by `date -u -d @SECS` (GNU coreutils).
    #[test]
    fn utc_timestamps_match_gnu_date() {
        for (secs, text) in [
            (0, "1970-01-01T00:00:00Z"),
            (951_782_400, "2000-02-29T00:00:00Z"),
            (1_781_601_667, "2026-06-16T09:21:07Z"),
            (4_107_542_399, "2100-02-28T23:59:59Z"),
        ] {
            assert_eq!(super::utc(secs), text);
        }
    }
}
