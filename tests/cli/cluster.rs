//! Clusters: shards, `collect` and the Slurm script.

use super::*;

/// A study run as three shards (as the tasks of a Slurm job array would: the last one through
/// the SLURM_ARRAY_* variables) into one cache, then collected, gives the same tables as one
/// run; shards write no tables, and collecting before every shard has run marks the missing
/// cases `not_run` with exit code 1.
#[test]
fn sharded_run_and_collect_equal_a_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let spec = write_spec(
        dir.path(),
        "sharded.yaml",
        concat!(
            "study: sharded\nbase:\n  geometry: {bays: 40}\n  mesh: {elements_per_bay: 2}\n",
            "analyses:\n  track_stiffness: {first_seat: 19, last_seat: 23}\n",
            "  receptance: {seat: 21, f_max: 600 Hz, f_step: 20 Hz}\n",
            "grid:\n  foundation.stiffness: [50 MN/m^3, 100 MN/m^3, 200 MN/m^3]\n  pads.stiffness: [40 MN/m, 80 MN/m]\n",
        ),
    );
    let spec = spec.to_str().unwrap();
    let o = study(&["run", spec, "--out", "single", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let o = study(&["run", spec, "--out", "sharded", "--shard", "0/3"], dir.path());
    assert!(o.status.success() && text(&o).contains("study collect"), "{}", text(&o));
    assert!(!dir.path().join("sharded/cases.parquet").exists(), "a shard writes no tables");
    let o = study(&["collect", spec, "--out", "sharded"], dir.path());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let status = read(&dir.path().join("sharded/cases.parquet")).column("status").unwrap().str().unwrap().clone();
    let statuses: Vec<&str> = (0..6).map(|i| status.get(i).unwrap()).collect();
    assert_eq!(statuses, ["ok", "not_run", "not_run", "ok", "not_run", "not_run"]);
    let o = study(&["run", spec, "--out", "sharded", "--shard", "1/3", "--quiet"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let o = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["run", spec, "--out", "sharded", "--shard", "slurm", "--quiet"])
        .envs([("SLURM_ARRAY_TASK_ID", "12"), ("SLURM_ARRAY_TASK_MIN", "10"), ("SLURM_ARRAY_TASK_COUNT", "3")])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    collect_equals_single_run(dir.path(), spec);
    let bad = study(&["run", spec, "--shard", "3/3"], dir.path());
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad).contains("0 <= I < N"), "{}", text(&bad));
    let no_env = study(&["run", spec, "--shard", "slurm"], dir.path());
    assert!(text(&no_env).contains("SLURM_ARRAY_TASK_ID is not set"), "{}", text(&no_env));
}

/// `study slurm` prints a job-array script: one task per shard, each running its shard into
/// the shared output folder, and the dependent collect job to submit after it. The script runs
/// (bash, with a stand-in `srun`) as the two tasks, and collecting gives both cases.
#[test]
fn slurm_script_runs_one_shard_per_task() {
    let dir = tempfile::tempdir().unwrap();
    let spec = repo("studies/smoke.yaml");
    let o =
        study(&["slurm", spec.to_str().unwrap(), "--shards", "2", "--out", "out", "--time", "00:10:00"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let script = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(script.starts_with("#!/bin/bash"), "{script}");
    for line in
        ["#SBATCH --array=0-1", "#SBATCH --time=00:10:00", "--shard \"slurm/2\"", "collect", "--dependency=afterany"]
    {
        assert!(script.contains(line), "missing `{line}`:\n{script}");
    }
    assert!(dir.path().join("out/slurm").is_dir(), "log folder exists before submission");
    // Run the script as the two array tasks would, with `srun` standing in for Slurm's.
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    std::fs::write(bin.join("srun"), "#!/bin/sh\nexec \"$@\"\n").unwrap();
    std::fs::write(dir.path().join("job.sh"), &script).unwrap();
    Command::new("chmod").arg("+x").arg(bin.join("srun")).status().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    for task in ["0", "1"] {
        let o = Command::new("bash")
            .arg("job.sh")
            .env("PATH", &path)
            .envs([("SLURM_ARRAY_TASK_ID", task), ("SLURM_ARRAY_TASK_MIN", "0"), ("SLURM_ARRAY_TASK_COUNT", "2")])
            .env("SLURM_CPUS_PER_TASK", "1")
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "task {task}: {}", text(&o));
    }
    let o = study(&["collect", spec.to_str().unwrap(), "--out", "out"], dir.path());
    assert!(o.status.success(), "{}", text(&o));
    let status = read(&dir.path().join("out/cases.parquet")).column("status").unwrap().str().unwrap().clone();
    assert_eq!((0..2).map(|i| status.get(i).unwrap()).collect::<Vec<_>>(), ["ok", "ok"]);
    let o = study(&["slurm", spec.to_str().unwrap(), "--shards", "3"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("needs 1 to 2"), "{}", text(&o));
}
