//! The `study` command: thin glue between the command line and the library.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use sha2::{Digest, Sha256};
use slabtrack::exec::{RunOptions, run_study};
use slabtrack::model::{CaseConfig, schema};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "study", version, about = "Parameter studies of slab-track dynamics")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a study and write its tables under results/<study>/ (or --out).
    Run {
        spec: PathBuf,
        /// Output folder (default: results/<study name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores).
        #[arg(short = 'j', long)]
        jobs: Option<usize>,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a study file without running it.
    Check { spec: PathBuf },
    /// Print the expanded case table without running.
    Plan { spec: PathBuf },
    /// List every parameter: path, unit, default, allowed range, meaning.
    Params,
}

fn load(spec: &Path) -> Result<(slabtrack::study::Plan, String)> {
    let text = std::fs::read_to_string(spec).with_context(|| format!("{}: cannot read", spec.display()))?;
    let hash: String = Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
    Ok((slabtrack::study::load_str(&text, spec)?, hash))
}

fn print_params() {
    let defaults = CaseConfig::default();
    println!("{:<40} {:<10} {:<14} {:<28} meaning", "path", "unit", "default", "allowed");
    for def in schema::PARAMS {
        let (unit, range) = def.kind.describe();
        println!("{:<40} {:<10} {:<14} {:<28} {}", def.path, unit, (def.get)(&defaults).to_string(), range, def.doc);
    }
}

fn print_plan(plan: &slabtrack::study::Plan) {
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

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Params => print_params(),
        Command::Check { spec } => {
            let (plan, _) = load(&spec)?;
            println!("{}: ok, {} case(s)", spec.display(), plan.cases.len());
        }
        Command::Plan { spec } => print_plan(&load(&spec)?.0),
        Command::Run { spec, out, jobs, quiet } => {
            let (plan, spec_hash) = load(&spec)?;
            let out_dir = out.unwrap_or_else(|| Path::new("results").join(&plan.name));
            let report = run_study(&plan, &RunOptions { out_dir, threads: jobs, spec_hash })?;
            if !quiet {
                println!(
                    "{}: {} case(s) ok, {} failed; tables in {}",
                    plan.name,
                    report.ok,
                    report.failed.len(),
                    report.out_dir.display()
                );
            }
            if !report.failed.is_empty() {
                for (index, id, error) in &report.failed {
                    eprintln!("case {index} ({id}) failed: {error}");
                }
                return Ok(ExitCode::from(1));
            }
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
