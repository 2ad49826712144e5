#!/usr/bin/env bash
# The Slurm flow of docs/clusters.md on a real single-node Slurm cluster on localhost:
# `study slurm`, sbatch of the job array, a dependent `study collect`, tables compared with a
# local run; then a larger study with one task cancelled mid-run (or, when it finished before
# the cancel reached it, cancelled while held): collect reports its cases not_run, only that
# task is resubmitted, and the tables equal the local run again; then a calibration as one
# task, its tables equal to a local run's.
#
# Usage: scripts/slurm_ci.sh path/to/study-binary
# Installs Debian's slurmctld, slurmd, slurm-client and munge if missing (as root); where they
# cannot be installed it says so and exits 0 with "SKIPPED" (never a silent pass). Every daemon it
# starts is stopped by PID on exit.
set -euo pipefail
study=$(realpath "$1")
repo=$(cd "$(dirname "$0")/.." && pwd)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurmctld slurmd slurm-client munge; } >/dev/null 2>&1; then
    echo "slurm test: SKIPPED: Debian's slurmctld/slurmd/slurm-client/munge could not be installed"
    exit 0
  fi
fi

dir=$(mktemp -d /tmp/slurm-ci.XXXXXX)
chmod 755 "$dir"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

# munge: a key, its run folder, the daemon as the munge user.
mkdir -p /etc/munge /run/munge "$dir/munge"
[ -s /etc/munge/munge.key ] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
chown -R munge:munge /etc/munge /run/munge "$dir/munge"
chmod 700 /etc/munge; chmod 400 /etc/munge/munge.key; chmod 755 /run/munge
runuser -u munge -- munged --foreground --socket=/run/munge/munge.socket.2 \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed" \
  > "$dir/munge/munged.out" 2>&1 &
pids+=($!)

mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
mkdir -p "$dir/state" "$dir/spool"
export SLURM_CONF="$dir/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MailProg=/bin/true
ReturnToService=2
SchedulerParameters=defer_batch
NodeName=localhost CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
sleep 1
slurmctld -D -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$dir/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.5
done
if ! sinfo -h -o %t | grep -qE '^(idle|mix|alloc)'; then
  echo "slurm test: the cluster did not come up"; sinfo || true
  tail -n 20 "$dir/slurmctld.log" "$dir/slurmd.log" || true
  exit 1
fi
echo "slurm test: single-node cluster up ($(sinfo -h -o '%N %c CPUs %m MB'))"

wait_for() { # job ids...: until none is queued or running
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && return 0
    sleep 1
  done
  echo "slurm test: jobs $* did not finish"; squeue; return 1
}

same_tables() { # folder folder: every Parquet table equal
  python3 - "$1" "$2" <<'PY'
import sys, pathlib
import pandas as pd
a, b = map(pathlib.Path, sys.argv[1:])
names = sorted(p.name for p in a.glob("*.parquet"))
assert names == sorted(p.name for p in b.glob("*.parquet")), (names, sorted(p.name for p in b.glob("*.parquet")))
for n in names:
    x, y = pd.read_parquet(a / n), pd.read_parquet(b / n)
    drop = [c for c in ("elapsed_s",) if c in x.columns]
    x, y = x.drop(columns=drop), y.drop(columns=drop)
    pd.testing.assert_frame_equal(x.reset_index(drop=True), y.reset_index(drop=True))
print(f"slurm test: {len(names)} tables equal the local run's")
PY
}

work="$dir/work"; mkdir -p "$work"
cd "$work"

# 1. The flow of docs/clusters.md on the smoke study.
"$study" run "$repo/studies/smoke.yaml" --out "$work/local-smoke" --quiet
"$study" slurm "$repo/studies/smoke.yaml" --shards 2 --out "$work/smoke" --cpus-per-task 1 --time 10 --mem 1G > smoke.sh
jid=$(sbatch --parsable smoke.sh)
cid=$(sbatch --parsable --dependency=afterany:"$jid" --output="$work/smoke/slurm/collect.log" \
  --wrap "$study collect $repo/studies/smoke.yaml --out $work/smoke")
wait_for "$jid" "$cid"
cat "$work/smoke/slurm/collect.log"
same_tables "$work/local-smoke" "$work/smoke"

# 2. A larger study: cancel one task, collect (its cases not_run, exit 1), resubmit that task,
# collect again (the local run's tables). First while the task runs; on a machine fast enough
# that it finished before scancel reached it, again with the task cancelled while held
# (pending), so that the not_run path is always exercised.
spec="$repo/studies/foundation.yaml"
"$study" run "$spec" --out "$work/local-foundation" --quiet
# Cases missing from the collected run: a non-zero count in collect's summary line
# ("... ok (...), N failed or not run"; N = 0 when every task finished).
missing() { grep -qE ', [1-9][0-9]* failed or not run' "$1"; }
cancel_collect_resubmit() { # name, mode (running | held): 0 if the not_run path was exercised
  local name=$1 mode=$2 out="$work/$1" jid jid2 code
  "$study" slurm "$spec" --shards 3 --out "$out" --cpus-per-task 1 --time 10 --mem 1G > "$name.sh"
  if [ "$mode" = held ]; then
    jid=$(sbatch --parsable --hold "$name.sh")
    scancel "${jid}_1"
    scontrol release "${jid}_0" "${jid}_2"
  else
    jid=$(sbatch --parsable "$name.sh")
    for _ in $(seq 120); do
      squeue -h -j "${jid}_1" -o %T 2>/dev/null | grep -q RUNNING && break
      sleep 0.25
    done
    scancel "${jid}_1"
  fi
  wait_for "$jid"
  set +e
  "$study" collect "$spec" --out "$out" > "$name-collect.txt" 2>&1
  code=$?
  set -e
  cat "$name-collect.txt"
  local exercised=0
  if [ "$code" -eq 0 ] && ! missing "$name-collect.txt"; then
    echo "slurm test: NOTE: task 1 finished before it could be cancelled ($mode)"
    exercised=1
  elif [ "$code" -ne 1 ] || ! missing "$name-collect.txt"; then
    echo "slurm test: collect after a cancelled task should list its cases not_run and exit 1 (exit $code)"
    exit 1
  fi
  jid2=$(sbatch --parsable --array=1 "$name.sh")
  wait_for "$jid2"
  "$study" collect "$spec" --out "$out"
  same_tables "$work/local-foundation" "$out"
  return "$exercised"
}
if ! cancel_collect_resubmit foundation running; then
  cancel_collect_resubmit foundation-held held || {
    echo "slurm test: a task cancelled while held still ran"
    exit 1
  }
fi
# 3. A calibration as one task: its tables equal a local run's (the fit is deterministic).
"$study" run "$repo/studies/hammer.yaml" --out "$work/local-hammer" --quiet
"$study" slurm "$repo/studies/hammer.yaml" --shards 1 --out "$work/hammer" --cpus-per-task 2 --time 10 --mem 1G > hammer.sh
jid=$(sbatch --parsable hammer.sh)
wait_for "$jid"
tail -n 3 "$work/hammer/slurm/$jid.log"
same_tables "$work/local-hammer" "$work/hammer"
echo "slurm test: passed"
