#!/usr/bin/env bash
# Batch scaling from 1 thread to 2 (issue 15): the same batch run REPS times on each thread
# count, interleaved, with wall time, the process's CPU time (user + system, from bash's
# `time`), CPUs busy (CPU / wall) and the load average before each run. Rows are checked
# identical between thread counts (wall_time_s aside).
#
#   scripts/batch-scaling.sh                     # target/release/fuzzynav, 3 repetitions
#   BIN=/path/to/fuzzynav REPS=5 scripts/batch-scaling.sh
#   SEEDS=0..50 scripts/batch-scaling.sh         # a longer batch
#
# The batch: the paper's four scenarios x proposed, baseline x SEEDS (default 0..25), sonar
# noise 0.01 m, start/target jitter 0.1 m, obstacle jitter 0.05 m (the figures in
# docs/batch.md). On a machine with other load, compare the CPU-s columns: their ratio is the
# work the second thread adds, whatever the load took from the wall time.
set -euo pipefail
BIN=${BIN:-target/release/fuzzynav}
REPS=${REPS:-3}
SEEDS=${SEEDS:-0..25}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
SCENARIOS="scenarios/simple_field.ron scenarios/complex_field.ron scenarios/deep_u_trap.ron scenarios/complex_field_deep_trap.ron"
TIMEFORMAT='%R %U %S'
printf '%-4s %-7s %8s %8s %6s %9s  %s\n' rep threads wall_s cpu_s cpus runs/s "load (1, 5, 15 min)"
for rep in $(seq 1 "$REPS"); do
    for threads in 1 2; do
        load=$(cut -d' ' -f1-3 /proc/loadavg)
        # shellcheck disable=SC2086
        times=$( { time "$BIN" batch $SCENARIOS --methods proposed,baseline --seeds "$SEEDS" \
            --sonar-noise 0.01 --start-jitter 0.1 --target-jitter 0.1 --obstacle-jitter 0.05 \
            --threads "$threads" --no-progress \
            --csv "$OUT/t$threads.csv" --json "$OUT/t$threads.jsonl" > "$OUT/stdout"; } 2>&1 )
        read -r wall user sys <<< "$times"
        runs_per_s=$(grep -o '[0-9.]* runs/s' "$OUT/stdout" | cut -d' ' -f1)
        awk -v r="$rep" -v t="$threads" -v w="$wall" -v u="$user" -v s="$sys" -v rs="$runs_per_s" -v l="$load" \
            'BEGIN { printf "%-4s %-7s %8.2f %8.2f %6.2f %9s  %s\n", r, t, w, u + s, (u + s) / w, rs, l }'
    done
    # Every column but wall_time_s (the 13th) must match between the thread counts.
    if ! cmp -s <(cut -d, -f1-12,14- "$OUT/t1.csv") <(cut -d, -f1-12,14- "$OUT/t2.csv"); then
        echo "rows differ between 1 and 2 threads" >&2
        exit 1
    fi
done
