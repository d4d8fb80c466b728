#!/usr/bin/env bash
# Regenerates the fuzzylite 6 reference data under tests/fll/ used by tests/fuzzy_parity.rs.
#
# For each engine tests/fll/NAME.fll:
#   NAME.export.fll  our exporter's output (written by `FUZZYNAV_BLESS=1 cargo test --test fuzzy_parity`)
#   NAME.in.fld      input grid (engine input order, space separated, no header)
#   NAME.ref.fld     fuzzylite 6 outputs for NAME.export.fll on that grid, 17 decimals
#   NAME.fl6.fll     fuzzylite 6's own re-export of NAME.export.fll (17 decimals)
# Needs: fuzzylite 6 (apt-get install fuzzylite), python3, cargo.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=tests/fll

FUZZYNAV_BLESS=1 cargo test --test fuzzy_parity bless_exports -- --exact >/dev/null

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
