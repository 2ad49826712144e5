//! The command line's arguments (clap).

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "study", version, about = "Parameter studies of slab-track dynamics")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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
        /// Print nothing but errors and warnings.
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
    /// Print the expanded case table without running (values in engineering units).
    Plan {
        spec: PathBuf,
        /// Print values in SI units instead.
        #[arg(long)]
        si: bool,
    },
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
    /// List every parameter: path, unit, default, allowed range, meaning (values in engineering
    /// units, as a study file may write them).
    Params {
        /// Print values in SI units instead.
        #[arg(long)]
        si: bool,
    },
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
    /// Write one case's model for other codes (docs/export.md): K, M and C after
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
pub enum ExportFormat {
    /// K.mtx, M.mtx, C.mtx, operators.mtx/.csv, dofs.csv/.parquet, README.txt.
    Mtx,
    /// mesh.vtu.
    Vtu,
    /// model.inp (ABAQUS).
    Inp,
}

impl ExportFormat {
    pub fn format(self) -> slabtrack::exec::export::Format {
        match self {
            ExportFormat::Mtx => slabtrack::exec::export::Format::Mtx,
            ExportFormat::Vtu => slabtrack::exec::export::Format::Vtu,
            ExportFormat::Inp => slabtrack::exec::export::Format::Inp,
        }
    }
}
