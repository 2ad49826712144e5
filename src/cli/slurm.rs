//! `study slurm`: the job-array script that runs a study in shards, then collects it; for a
//! calibration, whose points depend on the fit so far, the script of one task.

use super::{Failure, Result};
use std::path::{Path, PathBuf};

/// A word for a POSIX shell as a person would type it: as is when it has no special
/// character, else quoted.
pub fn shell_word(word: &str) -> String {
    let plain = !word.is_empty() && word.chars().all(|c| c.is_ascii_alphanumeric() || "_./=:@%+,-".contains(c));
    if plain { word.to_string() } else { shell_quote(word) }
}

/// A word for a POSIX shell: single-quoted, with embedded quotes escaped.
pub fn shell_quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn io_error<'a>(action: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> Failure + 'a {
    move |source| slabtrack::output::Error::Io { action, path: path.to_path_buf(), source }.into()
}

/// The job array's settings: how many tasks, where the results go, and what each task asks of
/// the scheduler.
pub struct SlurmJob<'a> {
    pub shards: usize,
    pub out: Option<PathBuf>,
    pub cpus_per_task: usize,
    pub time: &'a str,
    pub mem: &'a str,
    pub partition: Option<String>,
}

/// The sbatch script of a job array that runs the study file `spec` (planned as `plan`) in
/// `job.shards` tasks, each one shard of the cases, all into one results folder.
pub fn slurm_script(plan: &slabtrack::study::Plan, spec: &Path, job: SlurmJob) -> Result<String> {
    let SlurmJob { shards, out, cpus_per_task, time, mem, partition } = job;
    if plan.calibration.is_some() && shards != 1 {
        return Err(Failure::Usage(format!(
            "--shards {shards}: study `{}` is a calibration, whose points depend on the fit so far; it runs as one task (--shards 1), each batch of points on its --cpus-per-task",
            plan.name
        )));
    }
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
    let partition = partition.map(|p| format!("#SBATCH --partition={p}\n")).unwrap_or_default();
    // #SBATCH lines are split like a command line: quote a path with spaces.
    let log = |name: &str| {
        let log = format!("{}/{name}", logs.display());
        if log.contains(char::is_whitespace) { format!("\"{log}\"") } else { log }
    };
    if let Some(c) = &plan.calibration {
        return Ok(format!(
            concat!(
                "#!/bin/bash\n",
                "# slabtrack calibration `{name}`: {parameters} parameter(s), {starts} start(s), one task; each batch\n",
                "# of points runs on the task's {cpus} CPU(s). Submit it: sbatch this_script.sh. The tables are\n",
                "# written when the fit ends. A task cut off by its time limit leaves every point it evaluated\n",
                "# in the cache: resubmit the script and the fit resumes, each point it asks for again read\n",
                "# from the cache. The log ends with the fit; the exit status is 1 when it did not converge.\n",
                "#SBATCH --job-name=slabtrack-{name}\n",
                "#SBATCH --cpus-per-task={cpus}\n",
                "#SBATCH --time={time}\n",
                "#SBATCH --mem={mem}\n",
                "{partition}",
                "#SBATCH --output={log}\n",
                "srun {run} -j \"$SLURM_CPUS_PER_TASK\"\n",
            ),
            name = plan.name,
            parameters = c.parameters.len(),
            starts = c.settings.starts,
            cpus = cpus_per_task,
            time = time,
            mem = mem,
            partition = partition,
            log = log("%j.log"),
            run = run,
        ));
    }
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
        partition = partition,
        log = log("%A_%a.log"),
        run = run,
    ))
}
