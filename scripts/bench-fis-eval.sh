#!/usr/bin/env bash
# `fis eval` end to end against fuzzylite 6's command line on the 4-input, 2-output, 25-rule
# Centroid engine with Gaussian output terms (tests/fll/bench_4in_2out_25rules_gaussian.fll),
# 50,000 random rows. Both read the rows from a file and write every output; wall-clock
# times of alternating runs, median of RUNS (default 3), and the load while they ran.
# Needs: a release build (cargo build --release), fuzzylite 6, python3.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3}
ENGINE=tests/fll/bench_4in_2out_25rules_gaussian.fll
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
python3 - "$TMP" <<'PY'
import random, sys
d = sys.argv[1]
random.seed(13)
rows = [(random.uniform(0, 10), random.uniform(0, 10), random.uniform(-1, 1), random.uniform(0, 9))
        for _ in range(50000)]
with open(f"{d}/rows.fld", "w") as f:
    for r in rows:
        f.write(" ".join(f"{v:.6f}" for v in r) + "\n")
with open(f"{d}/rows.csv", "w") as f:
    f.write("front,left,heading,speed\n")
    for r in rows:
        f.write(",".join(f"{v:.6f}" for v in r) + "\n")
PY
now() { date +%s.%N; }
ours=(); theirs=()
for _ in $(seq "$RUNS"); do
  t0=$(now); ./target/release/fuzzynav fis eval "$ENGINE" "$TMP/rows.csv" > "$TMP/ours.csv"; t1=$(now)
  fuzzylite -i "$ENGINE" -of fld -d "$TMP/rows.fld" -dheader false -dinputs false -decimals 17 \
    -o "$TMP/theirs.fld"; t2=$(now)
  ours+=("$(echo "$t1 - $t0" | bc -l)"); theirs+=("$(echo "$t2 - $t1" | bc -l)")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
mo=$(median "${ours[@]}"); mt=$(median "${theirs[@]}")
python3 - "$TMP/ours.csv" "$TMP/theirs.fld" <<'PY'
import sys, math
ours = [l.split(",") for l in open(sys.argv[1]).read().split("\n")[1:] if l]
ref = [l.split() for l in open(sys.argv[2]) if l.strip()]
worst = [0.0, 0.0]
for a, b in zip(ours, ref):
    for i, span in enumerate((2.0, 1.0)):
        x, y = float(a[i]), float(b[i])
        if not (math.isnan(x) and math.isnan(y)):
            worst[i] = max(worst[i], abs(x - y) / span)
print(f"rows: {len(ours)}; max |ours - fuzzylite (Centroid 1000, sampled)| / range: "
      f"steer {worst[0]:.2e}, throttle {worst[1]:.2e}")
PY
echo "fuzzynav fis eval (exact): ${ours[*]} s, median $mo s"
echo "fuzzylite 6 CLI:           ${theirs[*]} s, median $mt s"
echo "speed-up (medians): $(echo "$mt / $mo" | bc -l | cut -c1-5)x"
echo "load: $(uptime)"
