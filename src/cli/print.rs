//! What the commands print: the end of a run, comparisons, the parameter list, plans.

use super::CASES_FAILED;
use slabtrack::exec::StudyReport;
use slabtrack::model::{CaseConfig, ModelKind, schema};
use slabtrack::output::text::{Align, TextTable};
use slabtrack::study::Plan;
use std::io::{IsTerminal, Write};
use std::process::ExitCode;

/// Prints the outcome; exit code 1 if a case failed or was not run.
pub fn finish(plan: &Plan, report: &StudyReport, quiet: bool) -> ExitCode {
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

pub fn print_comparison(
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

/// Every parameter: path, model, unit, default, allowed range, meaning; values in engineering
/// units (or SI with `si`), as a study file may write them.
pub fn print_params(o: &mut dyn Write, si: bool) -> std::io::Result<()> {
    let defaults = CaseConfig::default();
    let mut t = TextTable::new(&["path", "model", "unit", "default", "allowed", "meaning"], &[Align::Left; 6]);
    for def in schema::all_params() {
        let (unit, range) = def.kind.describe_shown(si);
        let model = if schema::applies(def.path, ModelKind::Track2d) { "both" } else { "track3d" };
        t.push(vec![
            def.path.to_string(),
            model.to_string(),
            unit.to_string(),
            def.kind.shown(&(def.get)(&defaults), si),
            range,
            def.doc.to_string(),
        ]);
    }
    o.write_all(t.render(None).as_bytes())
}

/// The cases of a plan: index, id and the varied parameters, each headed by its unit, in
/// engineering units (or SI with `si`).
pub fn print_plan(o: &mut dyn Write, plan: &Plan, si: bool) -> std::io::Result<()> {
    let kinds: Vec<Option<schema::Kind>> = plan.varied_paths.iter().map(|p| schema::find(p).map(|d| d.kind)).collect();
    let named: Vec<String> = plan
        .varied_paths
        .iter()
        .zip(&kinds)
        .map(|(p, k)| match k.map(|k| k.shown_unit(si)) {
            Some(u) if !u.is_empty() => format!("{p} [{u}]"),
            _ => p.to_string(),
        })
        .collect();
    let mut headers = vec!["case", "case_id"];
    headers.extend(named.iter().map(String::as_str));
    let mut align = vec![Align::Right, Align::Left];
    align.extend(plan.varied_paths.iter().map(|_| Align::Right));
    let mut t = TextTable::new(&headers, &align);
    t.keys = 2;
    for c in &plan.cases {
        let mut row = vec![c.index.to_string(), c.id.clone()];
        row.extend(c.varied.iter().zip(&kinds).map(|((_, v), k)| match k {
            Some(k) => k.shown(v, si),
            None => v.to_string(),
        }));
        t.push(row);
    }
    o.write_all(t.render(terminal_width()).as_bytes())
}

/// The width of the terminal on stdout; else `COLUMNS` if set; else none (lines are not split,
/// for files and pipes).
pub fn terminal_width() -> Option<usize> {
    if std::io::stdout().is_terminal()
        && let Some((_, w)) = console::Term::stdout().size_checked()
    {
        return Some(w as usize);
    }
    std::env::var("COLUMNS").ok()?.trim().parse().ok().filter(|w| *w > 0)
}
