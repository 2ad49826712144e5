//! The commands: each reads its inputs through the library, runs it, and prints.

use super::args::{Command, ExportFormat};
use super::print::{finish, print_comparison, print_params, print_plan, terminal_width};
use super::progress::{Progress, timestamp};
use super::slurm::{SlurmJob, shell_word, slurm_script};
use super::{CASES_FAILED, Failure, Result, emit};
use slabtrack::exec::{RunOptions, Shard, collect, run_study};
use slabtrack::output::text::TextTable;
use slabtrack::study::Plan;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Reads and plans a study file, printing its warnings; the plan and the file's hash.
pub fn load(spec: &Path) -> Result<(Plan, String)> {
    let (text, hash) = slabtrack::output::files::read_spec(spec)?;
    let memory = slabtrack::output::files::memory_limit()?;
    let plan = slabtrack::study::load_str(&text, spec, &slabtrack::output::measured::Disk, memory)?;
    for warning in &plan.warnings {
        eprintln!("warning: {}: {warning}", spec.display());
    }
    Ok((plan, hash))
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

/// Runs a command; its exit code on success.
pub fn run(command: Command) -> Result<ExitCode> {
    match command {
        Command::Params { si } => emit(|o| print_params(o, si)).map(|()| ExitCode::SUCCESS),
        Command::Check { spec } => {
            let (plan, _) = load(&spec)?;
            let what = match &plan.calibration {
                Some(c) => calibration_line(c),
                None => format!("{} case(s)", plan.cases.len()),
            };
            emit(|o| writeln!(o, "{}: ok, {what}", spec.display())).map(|()| ExitCode::SUCCESS)
        }
        Command::Plan { spec, si } => {
            let plan = load(&spec)?.0;
            emit(|o| {
                print_plan(o, &plan, si)?;
                match &plan.calibration {
                    Some(c) => print_calibration_plan(o, c),
                    None => Ok(()),
                }
            })
            .map(|()| ExitCode::SUCCESS)
        }
        Command::Summary { results, width } => summary(results, width),
        Command::Plot { results, cases, format, out } => plot(results, cases, format, out),
        Command::Report { results, compare, cases, out } => report(results, compare, cases, out),
        Command::Compare { old, new, tolerance, absolute, tol, json } => {
            compare(old, new, tolerance, absolute, tol, json)
        }
        Command::Collect { spec, out, overwrite } => {
            let (plan, spec_hash) = load(&spec)?;
            refuse_calibration(&plan, "study collect")?;
            let opts = options(&plan, &spec, spec_hash, out, overwrite);
            let progress = Progress::new(true, false);
            Ok(finish(&plan, &collect(&plan, &opts, &|e| progress.event(e))?, false))
        }
        Command::Export { spec, case, format, out } => export(spec, case, format, out),
        Command::Slurm { spec, shards, out, cpus_per_task, time, mem, partition } => {
            let (plan, _) = load(&spec)?;
            let job = SlurmJob { shards, out, cpus_per_task, time: &time, mem: &mem, partition };
            let script = slurm_script(&plan, &spec, job)?;
            emit(|o| o.write_all(script.as_bytes())).map(|()| ExitCode::SUCCESS)
        }
        Command::Run { spec, out, jobs, force, fail_fast, explain, quiet, shard, overwrite } => {
            let mut opts = RunOptions { threads: jobs, force, fail_fast, explain, ..RunOptions::default() };
            opts.shard =
                shard.map(|s| Shard::parse(&s, |k| std::env::var(k).ok())).transpose().map_err(Failure::Usage)?;
            run_study_command(&spec, out, opts, quiet, overwrite)
        }
    }
}

/// `study summary`: the cases table and, for a sensitivity study, the factors ranked.
fn summary(results: PathBuf, width: Option<usize>) -> Result<ExitCode> {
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
    text.keys =
        names.iter().take_while(|c| **c == "case_id" || **c == "case_index" || varied.iter().any(|v| v == *c)).count();
    emit(|o| o.write_all(text.render(width).as_bytes()))?;
    if let Some(c) = slabtrack::output::summary::calibration(&results)? {
        print_calibration(&c, width)?;
    }
    if let Some(ranked) = slabtrack::output::summary::ranking(&results)? {
        let mut text = TextTable::from_frame(&ranked, if width.is_some() { 60 } else { usize::MAX });
        text.keys = 2;
        emit(|o| {
            writeln!(o, "\nsensitivity.parquet: factors per output, largest effect first")?;
            o.write_all(text.render(width).as_bytes())
        })?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `study plot`: the figures of a results folder.
fn plot(results: PathBuf, cases: Vec<String>, format: String, out: Option<PathBuf>) -> Result<ExitCode> {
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
    Ok(ExitCode::SUCCESS)
}

/// `study report`: the HTML report of a results folder.
fn report(results: PathBuf, compare: Option<PathBuf>, cases: Vec<String>, out: Option<PathBuf>) -> Result<ExitCode> {
    use slabtrack::output::{chart, figures, report};
    let _lock = slabtrack::output::folder::lock_for_reading(&results)?;
    let selected = figures::cases(&results, &cases)?;
    let all = figures::figures(&results, &selected)?;
    let drawn = figures::draw_all(&all, chart::Format::Svg)?;
    let page = report::report(&results, &selected, &drawn, compare.as_deref(), &timestamp())?;
    let path = out.unwrap_or_else(|| results.join("report.html"));
    slabtrack::output::files::write_atomic(&path, page.as_bytes())?;
    emit(|o| writeln!(o, "{} ({} figures)", path.display(), drawn.len()))?;
    Ok(ExitCode::SUCCESS)
}

/// `study compare`: two runs case by case; exit 1 if a summary changed beyond its tolerance.
fn compare(
    old: PathBuf,
    new: PathBuf,
    tolerance: Option<f64>,
    absolute: Option<f64>,
    tol: Vec<String>,
    json: Option<PathBuf>,
) -> Result<ExitCode> {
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
    Ok(if c.identical() { ExitCode::SUCCESS } else { ExitCode::from(CASES_FAILED) })
}

/// `study export`: one case's matrices, mesh and ABAQUS input.
fn export(spec: PathBuf, case: String, format: Vec<ExportFormat>, out: Option<PathBuf>) -> Result<ExitCode> {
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
    let written = slabtrack::exec::export::export_case(&plan, case, &formats, &dir, &provenance(&spec, spec_hash))?;
    emit(|o| {
        writeln!(o, "{}: case {} ({}) exported to {}", plan.name, case.index, case.id, dir.display())?;
        for p in &written {
            writeln!(o, "  {}", p.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()))?;
        }
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

/// `study run`: the cases (or one shard), their tables and exports; exit 1 if a case failed.
/// `given` holds the threads, `--force`, `--fail-fast`, `--explain` and the shard.
fn run_study_command(
    spec: &Path,
    out: Option<PathBuf>,
    given: RunOptions,
    quiet: bool,
    overwrite: bool,
) -> Result<ExitCode> {
    let (plan, spec_hash) = load(spec)?;
    let folder = options(&plan, spec, spec_hash, out, overwrite);
    let opts = RunOptions { out_dir: folder.out_dir, provenance: folder.provenance, overwrite, ..given };
    if plan.calibration.is_some() {
        if opts.shard.is_some() {
            refuse_calibration(&plan, "study run --shard")?;
        }
        return run_calibration_command(&plan, &opts, quiet);
    }
    let progress = Progress::new(quiet, opts.explain);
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
    Ok(finish(&plan, &report?, quiet))
}

/// A calibration runs in one process: each batch of its points depends on the fit so far.
fn refuse_calibration(plan: &Plan, command: &str) -> Result<()> {
    if plan.calibration.is_none() {
        return Ok(());
    }
    Err(Failure::Usage(format!(
        "{command}: study `{}` is a calibration, whose points depend on the fit so far: it runs as one `study run`, which runs each batch of points on every core (`-j`), caches each case and resumes where a killed run stopped",
        plan.name
    )))
}

/// `calibration of N parameter(s) against M data set(s) (R residuals)`.
fn calibration_line(c: &slabtrack::study::PlannedCalibration) -> String {
    format!(
        "calibration of {} parameter(s) against {} data set(s) ({} residuals), {} start(s)",
        c.parameters.len(),
        c.data.len(),
        c.residuals(),
        c.settings.starts
    )
}

/// What `study plan` shows of a calibration: its parameters with their bounds, its data sets.
fn print_calibration_plan(o: &mut dyn Write, c: &slabtrack::study::PlannedCalibration) -> std::io::Result<()> {
    writeln!(o, "\n{}", calibration_line(c))?;
    for b in &c.bounds {
        let scale = if b.log { "log" } else { "linear" };
        let initial = b.initial.map_or_else(|| "-".to_string(), |x| x.to_string());
        writeln!(o, "  {}: [{}, {}] ({scale}), first start {initial}", b.name, b.lower, b.upper)?;
    }
    for d in &c.data {
        writeln!(o, "  data set {}: {} residuals from {}, weight {}", d.label, d.len(), d.source, d.weight)?;
    }
    Ok(())
}

/// Prints a calibration's estimates, starts and fit per data set, as `study summary` does.
fn print_calibration(c: &slabtrack::output::summary::CalibrationSummary, width: Option<usize>) -> Result<()> {
    let limit = if width.is_some() { 60 } else { usize::MAX };
    let mut estimates = TextTable::from_frame(&c.estimates, limit);
    estimates.keys = 1;
    let mut starts = TextTable::from_frame(&c.starts, limit);
    starts.keys = 1;
    emit(|o| {
        writeln!(o, "\ncalibration.parquet: the fitted parameters (95 % intervals from the Jacobian at the optimum)")?;
        o.write_all(estimates.render(width).as_bytes())?;
        writeln!(o, "\ncalibration_starts.parquet: how each start stopped")?;
        o.write_all(starts.render(width).as_bytes())?;
        if let Some(r) = &c.residuals {
            let mut residuals = TextTable::from_frame(r, limit);
            residuals.keys = 2;
            writeln!(o, "\ncalibration_residuals.parquet: the fit per data set (weighted residuals)")?;
            o.write_all(residuals.render(width).as_bytes())?;
        }
        Ok(())
    })
}

/// `study run` of a calibration: the fit, its tables, and what it found; exit 1 when a start
/// failed or the fit did not converge, with the reason.
fn run_calibration_command(plan: &Plan, opts: &RunOptions, quiet: bool) -> Result<ExitCode> {
    let progress = Progress::new(true, opts.explain);
    let report = slabtrack::exec::run_calibration(plan, opts, &|e| progress.event(e));
    progress.finish();
    let report = report?;
    if !quiet {
        if let Some(fit) = &report.fit {
            let best = &fit.starts[fit.best];
            say!(
                "{}: calibration {} after {} case evaluation(s): best start {} ({}, {} iteration(s), cost {:.6e}); tables in {}",
                plan.name,
                if fit.converged() { "converged" } else { "did not converge" },
                report.evaluations,
                best.start,
                best.stop.describe(),
                best.iterations,
                best.cost,
                report.out_dir.display()
            );
        }
        if let Some(c) = slabtrack::output::summary::calibration(&report.out_dir)? {
            print_calibration(&c, terminal_width())?;
        }
    }
    for e in report.fit.iter().flat_map(|f| &f.estimates) {
        for note in &e.notes {
            tell!("warning: {}: {note}", e.name);
        }
    }
    for w in &report.warnings {
        tell!("warning: {}: {w}", plan.name);
    }
    for p in &report.problems {
        tell!("{}: {p}", plan.name);
    }
    Ok(if report.succeeded() { ExitCode::SUCCESS } else { ExitCode::from(CASES_FAILED) })
}
