#!/usr/bin/env bash
# The nightly sensitivity sweep, unattended: runs a study into a folder named after the night,
# compares it with the previous night's folder (`study compare`, with the study's own
# `compare:` tolerances and any given here), writes report.md (cases run, cached and failed;
# what changed beyond tolerance and in which case; the sensitivities ranked), report.html (the
# figures, `study report --compare` with the previous night) and compare.json
# beside the tables, keeps the last N nights, and exits non-zero only when a case failed or a
# result moved beyond tolerance (1), or the study could not run at all (its own code, >= 2).
#
# Usage: scripts/nightly.sh [--spec FILE]... [--root results/nightly] [--keep 14]
#                           [--night YYYY-MM-DD] [--study PATH] [-- COMPARE OPTIONS...]
# (--night defaults to today's UTC date; COMPARE OPTIONS go to `study compare`, e.g.
#  --tol 'receptance_*=1e-6'.) Without --spec it runs studies/nightly.yaml (one-at-a-time
# sensitivities around Table 3.1, with the random foundations) and studies/morris.yaml
# (a seeded Morris design), each under its own root ROOT/<study file name>/<night>; with one
# --spec the nights go straight under ROOT. The exit code is the worst of the studies'.
# The binary is `study` on PATH, else ~/.cargo/bin/study (where `cargo install` puts it; cron
# and systemd do not have it on their PATH), else this checkout's target/release/study.
#
# crontab (02:30 every night):
#   30 2 * * * cd /srv/slabtrack && scripts/nightly.sh >> results/nightly/cron.log 2>&1
# systemd: slabtrack-nightly.service (Type=oneshot, WorkingDirectory=/srv/slabtrack,
#   ExecStart=/srv/slabtrack/scripts/nightly.sh) with slabtrack-nightly.timer
#   ([Timer] OnCalendar=*-*-* 02:30:00, Persistent=true).
set -uo pipefail

specs=()
root=results/nightly
keep=14
night=$(date -u +%Y-%m-%d)
study=study
compare_args=()
while [ $# -gt 0 ]; do
    case "$1" in
        --spec) specs+=("$2"); shift 2 ;;
        --root) root=$2; shift 2 ;;
        --keep) keep=$2; shift 2 ;;
        --night) night=$2; shift 2 ;;
        --study) study=$2; shift 2 ;;
        --) shift; compare_args=("$@"); break ;;
        *) echo "nightly.sh: unknown option $1 (see the header of $0)" >&2; exit 2 ;;
    esac
done
case "$keep" in ''|*[!0-9]*) echo "nightly.sh: --keep needs a whole number, got '$keep'" >&2; exit 2 ;; esac
if [ "$keep" -lt 2 ]; then
    echo "nightly.sh: --keep $keep: keep at least 2 nights (tonight and the one to compare with)" >&2
    exit 2
fi
if [ "$study" = study ] && ! command -v study >/dev/null 2>&1; then
    for candidate in "${HOME:-/nonexistent}/.cargo/bin/study" "$(dirname "$0")/../target/release/study"; do
        if [ -x "$candidate" ]; then
            study=$candidate
            break
        fi
    done
fi
if ! command -v "$study" >/dev/null 2>&1; then
    echo "nightly.sh: the study binary '$study' is not found (--study PATH)" >&2
    exit 2
fi
if [ ${#specs[@]} -eq 0 ]; then
    specs=(studies/nightly.yaml studies/morris.yaml)
    split_roots=1
else
    split_roots=$(( ${#specs[@]} > 1 ? 1 : 0 ))
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One study's night: run, compare with its previous night, report, prune. Returns 0, 1
# (a failed case or a change beyond tolerance) or the study's own code (>= 2).
one_night() {
local spec=$1 root=$2
mkdir -p "$root"
local out="$root/$night"

# The previous night: the latest other results folder of this root, by name.
local prev="" d run_rc cmp_rc report_note
rm -f "$tmp"/*
for d in $(ls -1 "$root" | sort); do
    if [ -f "$root/$d/manifest.json" ] && [ "$root/$d" != "$out" ] && [[ "$d" < "$night" ]]; then
        prev="$root/$d"
    fi
done

"$study" run "$spec" --out "$out" >"$tmp/run.txt" 2>"$tmp/run.err"
run_rc=$?
if [ "$run_rc" -ge 2 ]; then
    echo "nightly.sh: $spec did not run (exit $run_rc):" >&2
    cat "$tmp/run.err" >&2
    return "$run_rc"
fi

cmp_rc=0
if [ -n "$prev" ]; then
    "$study" compare "$prev" "$out" --json "$out/compare.json" "${compare_args[@]}" >"$tmp/compare.txt" 2>&1
    cmp_rc=$?
    if [ "$cmp_rc" -ge 2 ]; then
        echo "nightly.sh: cannot compare $prev with $out (exit $cmp_rc):" >&2
        cat "$tmp/compare.txt" >&2
        return "$cmp_rc"
    fi
fi
"$study" summary "$out" --width 0 >"$tmp/summary.txt" 2>&1 || true
# The page with the figures (and the changes against the previous night).
report_note="report.html"
if [ -n "$prev" ]; then
    "$study" report "$out" --compare "$prev" >"$tmp/report.txt" 2>&1 || report_note="not written: $(tail -n 1 "$tmp/report.txt")"
else
    "$study" report "$out" >"$tmp/report.txt" 2>&1 || report_note="not written: $(tail -n 1 "$tmp/report.txt")"
fi

{
    echo "# Nightly $night: $(basename "$spec")"
    echo
    echo "- run: $(grep -m1 'case(s) ok' "$tmp/run.txt" || echo 'no summary line')"
    echo "- figures and case table: [report.html](report.html) ($report_note)"
    if [ "$run_rc" -ne 0 ]; then
        echo "- **failed cases**:"
        grep '^  case ' "$tmp/run.err" | sed 's/^  /  - /'
    fi
    if [ -z "$prev" ]; then
        echo "- compared with: nothing (first night in $root)"
    elif [ "$cmp_rc" -eq 0 ]; then
        echo "- compared with $(basename "$prev"): no change beyond tolerance"
    else
        echo "- compared with $(basename "$prev"): **changes beyond tolerance** (compare.json: the largest change of each summary, with its case)"
    fi
    if [ -n "$prev" ]; then
        echo
        echo "## Changes since $(basename "$prev")"
        echo
        echo '```text'
        cat "$tmp/compare.txt"
        echo '```'
    fi
    if grep -q '^sensitivity.parquet:' "$tmp/summary.txt"; then
        echo
        echo "## Sensitivities, largest effect first"
        echo
        echo '```text'
        sed -n '/^sensitivity.parquet:/,$p' "$tmp/summary.txt" | tail -n +2
        echo '```'
    fi
} >"$out/report.md"

# Keep the last $keep nights (folders with a manifest, by name).
local nights=() i excess
for d in $(ls -1 "$root" | sort); do
    [ -f "$root/$d/manifest.json" ] && nights+=("$d")
done
excess=$(( ${#nights[@]} - keep ))
for ((i = 0; i < excess; i++)); do
    rm -rf "${root:?}/${nights[$i]}"
done

echo "nightly $night: $(grep -m1 'case(s) ok' "$tmp/run.txt"); report: $out/report.md"
if [ "$run_rc" -ne 0 ] || [ "$cmp_rc" -ne 0 ]; then
    return 1
fi
return 0
}

worst=0
for spec in "${specs[@]}"; do
    if [ "$split_roots" -eq 1 ]; then
        name=$(basename "$spec")
        one_night "$spec" "$root/${name%.*}"
    else
        one_night "$spec" "$root"
    fi
    rc=$?
    [ "$rc" -gt "$worst" ] && worst=$rc
done
exit "$worst"
