#!/usr/bin/env bash
# Regenerates the fuzzylite 6 reference data under tests/fll/ used by crates/fuzzy/tests/fuzzy_parity.rs.
#
# For each engine tests/fll/NAME.fll:
#   NAME.export.fll  our exporter's output (written by `UPDATE_SNAPSHOTS=1 cargo test -p fuzzynav-fuzzy --test fuzzy_parity`)
#   NAME.in.fld      input grid (engine input order, space separated, no header)
#   NAME.ref.fld     fuzzylite 6 outputs for NAME.export.fll on that grid, 17 decimals
#   NAME.fl6.fll     fuzzylite 6's own re-export of NAME.export.fll (17 decimals)
# Needs: fuzzylite 6 (apt-get install fuzzylite), python3, cargo.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=tests/fll

UPDATE_SNAPSHOTS=1 cargo test -p fuzzynav-fuzzy --test fuzzy_parity bless_exports -- --exact >/dev/null

python3 - "$DIR" <<'PY'
import itertools, sys
d = sys.argv[1]
def frange(lo, step, n):
    return [repr(round(lo + step * i, 10)) for i in range(n)]
grids = {
    "mamdani_min_max_centroid": [frange(-0.5, 0.125, 45), frange(-3.5, 0.175, 41)],
    "product_sum_bisector_mom": [frange(-12, 0.5, 49), frange(-6, 0.25, 49)],
    "weighted_average": [frange(0, 0.25, 13), frange(0, 0.25, 13), frange(-180, 30, 13)],
    "bench_4in_2out_25rules": [frange(0, 0.93, 12), frange(0, 1.13, 10), frange(-1, 0.35, 7), frange(0, 1.7, 6)],
}
for name, axes in grids.items():
    with open(f"{d}/{name}.in.fld", "w") as f:
        for row in itertools.product(*axes):
            f.write(" ".join(row) + "\n")
PY

for f in "$DIR"/*.export.fll; do
  name=$(basename "$f" .export.fll)
  fuzzylite -i "$f" -of fld -d "$DIR/$name.in.fld" -dheader false -dinputs false -decimals 17 \
    -o "$DIR/$name.ref.fld"
  fuzzylite -i "$f" -of fll -decimals 17 -o "$DIR/$name.fl6.fll"
  echo "$name: $(wc -l < "$DIR/$name.in.fld") rows"
done

# Feature engines (tests/fll/features/, crates/fuzzy/tests/fuzzy_features.rs): every term, hedge, norm,
# defuzzifier, Takagi-Sugeno, and MATLAB .fis files read by fuzzylite's own .fis importer.
#   NAME.in.fld   input grid;   NAME.ref.fld   fuzzylite 6 on NAME.fll (or NAME.fis)
# The .fis references raise fuzzylite's import resolution (100) to 100000, so that they
# are a high-resolution reference; NAME.fis.fl6.fll keeps fuzzylite's import as it is.
FEAT=tests/fll/features
python3 - "$FEAT" <<'PY'
import sys, glob, os
d = sys.argv[1]
def axis(lo, hi, n):
    # An irrational-looking step, so that no grid point sits on a vertex or a jump.
    step = (hi - lo) / (n - 1)
    return [repr(round(min(hi, lo + 0.013 * step + step * i), 10)) for i in range(n)]
for path in sorted(glob.glob(f"{d}/*.fll")) + sorted(glob.glob(f"{d}/*.fis")):
    name = os.path.splitext(os.path.basename(path))[0]
    text = open(path).read()
    if path.endswith(".fis"):
        ranges = []
        for block in text.split("[Input")[1:]:
            r = block.split("Range=[")[1].split("]")[0].split()
            ranges.append((float(r[0]), float(r[1])))
    else:
        ranges = []
        for block in text.split("InputVariable:")[1:]:
            r = block.split("range:")[1].split("\n")[0].split()
            ranges.append((float(r[0]), float(r[1])))
    n = 163 if len(ranges) == 1 else 17
    rows = [[]]
    for lo, hi in ranges:
        rows = [r + [v] for r in rows for v in axis(lo, hi, n)]
    with open(f"{d}/{name}.in.fld", "w") as f:
        for r in rows:
            f.write(" ".join(r) + "\n")
PY
for f in "$FEAT"/*.fll; do
  name=$(basename "$f" .fll)
  fuzzylite -i "$f" -of fld -d "$FEAT/$name.in.fld" -dheader false -dinputs false -decimals 17 \
    -o "$FEAT/$name.ref.fld"
  echo "$name: $(wc -l < "$FEAT/$name.in.fld") rows"
done
for f in "$FEAT"/*.fis; do
  name=$(basename "$f" .fis)
  fuzzylite -i "$f" -if fis -of fll -decimals 17 -o "$FEAT/$name.fis.fl6.fll"
  sed -E 's/defuzzifier: (Centroid|Bisector|MeanOfMaximum|SmallestOfMaximum|LargestOfMaximum) 100$/defuzzifier: \1 100000/' \
    "$FEAT/$name.fis.fl6.fll" > "$FEAT/$name.fis.hires.tmp.fll"
  fuzzylite -i "$FEAT/$name.fis.hires.tmp.fll" -of fld -d "$FEAT/$name.in.fld" -dheader false \
    -dinputs false -decimals 17 -o "$FEAT/$name.ref.fld"
  rm "$FEAT/$name.fis.hires.tmp.fll"
  echo "$name.fis: $(wc -l < "$FEAT/$name.in.fld") rows"
done
