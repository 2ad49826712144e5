//! The `study` command: parses the command line, runs the command ([`cli::commands::run`]) and
//! maps its failure to an exit code ([`cli::Failure::exit_code`]).

mod cli;

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::commands::run(cli::args::Cli::parse().command) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
