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
# docs/batch.md). Each repetition also runs two 1-thread batches at once in two processes:
# the speed-up the machine itself allows. On a machine with other load, compare the
# cpu_s/batch column: its ratio is the work the second thread adds, whatever the load took
# from the wall time.
set -euo pipefail
BIN=${BIN:-target/release/fuzzynav}
REPS=${REPS:-3}
SEEDS=${SEEDS:-0..25}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
SCENARIOS="scenarios/simple_field.ron scenarios/complex_field.ron scenarios/deep_u_trap.ron scenarios/complex_field_deep_trap.ron"
TIMEFORMAT='%R %U %S'
run_batch() { # threads csv json
    # shellcheck disable=SC2086
    "$BIN" batch $SCENARIOS --methods proposed,baseline --seeds "$SEEDS" \
        --sonar-noise 0.01 --start-jitter 0.1 --target-jitter 0.1 --obstacle-jitter 0.05 \
        --threads "$1" --no-progress --csv "$2" --json "$3" > "$2.stdout"
}
report() { # label times work(batches)
    read -r wall user sys <<< "$2"
    awk -v r="$rep" -v t="$1" -v w="$wall" -v u="$user" -v s="$sys" -v n="$3" -v l="$(cut -d' ' -f1-3 /proc/loadavg)" \
        'BEGIN { printf "%-4s %-9s %8.2f %8.2f %6.2f %11.2f  %s\n", r, t, w, u + s, (u + s) / w, (u + s) / n, l }'
}
printf '%-4s %-9s %8s %8s %6s %11s  %s\n' rep threads wall_s cpu_s cpus cpu_s/batch "load after (1, 5, 15 min)"
for rep in $(seq 1 "$REPS"); do
    for threads in 1 2; do
        times=$( { time run_batch "$threads" "$OUT/t$threads.csv" "$OUT/t$threads.jsonl"; } 2>&1 )
        report "$threads" "$times" 1
    done
    # The ceiling the machine gives: two 1-thread batches at once, in two processes (nothing
    # shared but the machine). If 2 threads in one process do worse than this, something in
    # the process is shared.
    times=$( { time { run_batch 1 "$OUT/p1.csv" "$OUT/p1.jsonl" & run_batch 1 "$OUT/p2.csv" "$OUT/p2.jsonl"; wait; }; } 2>&1 )
    report "2 procs" "$times" 2
    # Every column but wall_time_s (the 13th) must match between the thread counts.
    if ! cmp -s <(cut -d, -f1-12,14- "$OUT/t1.csv") <(cut -d, -f1-12,14- "$OUT/t2.csv"); then
        echo "rows differ between 1 and 2 threads" >&2
        exit 1
    fi
done
