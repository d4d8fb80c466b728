#!/usr/bin/env bash
# `fis eval` end to end against fuzzylite 6's command line, whole process, on 4-input,
# 2-output, 25-rule engines with curved output terms, 50,000 random rows (ROWS):
#   bench_4in_2out_25rules_gaussian   Gaussian outputs, Maximum, Centroid 1000
#   bench_curved_maximum              Sigmoid, Bell, Gaussian, Cosine, Triangle / Trapezoid
#                                     outputs, Maximum / Minimum, Centroid and Bisector 1000
#   bench_curved_algebraicsum         the same terms, AlgebraicSum / AlgebraicProduct
# (or the engines given as arguments). Both read the rows from a file and write every output;
# the two tools run alternately, RUNS times (default 3) per engine; the script prints each
# engine's wall-clock times, their medians, the ratio and the load while it ran.
# Needs: a release build (cargo build --release), fuzzylite 6, python3.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3}
ROWS=${ROWS:-50000}
if [ $# -gt 0 ]; then ENGINES=("$@"); else
  ENGINES=(tests/fll/bench_4in_2out_25rules_gaussian.fll tests/fll/bench_curved_maximum.fll
           tests/fll/bench_curved_algebraicsum.fll)
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
python3 - "$TMP" "$ROWS" <<'PY'
import random, sys
d, n = sys.argv[1], int(sys.argv[2])
random.seed(13)
rows = [(random.uniform(0, 10), random.uniform(0, 10), random.uniform(-1, 1), random.uniform(0, 9))
        for _ in range(n)]
with open(f"{d}/rows.fld", "w") as f:
    for r in rows:
        f.write(" ".join(f"{v:.6f}" for v in r) + "\n")
with open(f"{d}/rows.csv", "w") as f:
    f.write("front,left,heading,speed\n")
    for r in rows:
        f.write(",".join(f"{v:.6f}" for v in r) + "\n")
PY
now() { date +%s.%N; }
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
printf '%-36s %10s %10s %8s  %s\n' engine "ours (s)" "fl6 (s)" ratio "load (1 min) during"
for engine in "${ENGINES[@]}"; do
  ours=(); theirs=()
  load0=$(cut -d' ' -f1 /proc/loadavg)
  for _ in $(seq "$RUNS"); do
    t0=$(now); ./target/release/fuzzynav fis eval "$engine" "$TMP/rows.csv" > "$TMP/ours.csv"; t1=$(now)
    fuzzylite -i "$engine" -of fld -d "$TMP/rows.fld" -dheader false -dinputs false -decimals 17 \
      -o "$TMP/theirs.fld"; t2=$(now)
    ours+=("$(echo "$t1 - $t0" | bc -l)"); theirs+=("$(echo "$t2 - $t1" | bc -l)")
  done
  load1=$(cut -d' ' -f1 /proc/loadavg)
  mo=$(median "${ours[@]}"); mt=$(median "${theirs[@]}")
  printf '%-36s %10.3f %10.3f %7.1fx  %s -> %s\n' "$(basename "$engine" .fll)" "$mo" "$mt" \
    "$(echo "$mt / $mo" | bc -l)" "$load0" "$load1"
  echo "    runs: ours ${ours[*]}; fuzzylite ${theirs[*]}"
  python3 - "$engine" "$TMP/ours.csv" "$TMP/theirs.fld" <<'PY'
import sys, math, re
text = open(sys.argv[1]).read()
spans = [float(b) - float(a) for a, b in re.findall(r"OutputVariable:.*?\n\s+enabled: \w+\n\s+range: (\S+) (\S+)", text)]
ours = [l.split(",") for l in open(sys.argv[2]).read().split("\n")[1:] if l]
ref = [l.split() for l in open(sys.argv[3]) if l.strip()]
worst = [0.0] * len(spans)
for a, b in zip(ours, ref):
    for i, span in enumerate(spans):
        x, y = float(a[i]), float(b[i])
        if not (math.isnan(x) and math.isnan(y)):
            worst[i] = max(worst[i], abs(x - y) / span)
print("    max |exact - fuzzylite (sampled)| / range per output:", ", ".join(f"{w:.1e}" for w in worst))
PY
done
echo "cores: $(nproc); load now: $(cat /proc/loadavg)"
