#!/usr/bin/env bash
# Reference data for `Integration::Fuzzylite` (`fis eval --compat fuzzylite`,
# crates/fuzzy/tests/fuzzy_compat.rs): fuzzylite 6's own outputs where tests/fll/ does not have them yet.
#   tests/fll/features/NAME.fis.compat.fld    fuzzylite 6 on NAME.fis as its .fis importer
#                                             reads it (resolution 100) over NAME.in.fld
#   tests/fll/controllers/NAME.fis            the bundled controller exported as .fis
#   tests/fll/controllers/NAME.fis.fuzzylite.fld  fuzzylite 6 on that file over NAME.inputs.fld
#   tests/fll/NAME.in.fld, NAME.ref.fld       a 4 x 4 x 4 x 4 grid and fuzzylite 6's outputs
#                                             for the benchmark engines with curved outputs
# The other engines under tests/fll/ already have fuzzylite 6's outputs at their declared
# resolution (scripts/fuzzylite-reference.sh, scripts/controller-reference.sh).
# Needs: fuzzylite 6 (apt-get install fuzzylite), python3, a build of fuzzynav.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZYNAV=${FUZZYNAV:-./target/release/fuzzynav}
run_fl() { # engine, extra import flags, inputs, output
  fuzzylite -i "$1" $2 -of fld -d "$3" -dheader false -dinputs false -decimals 17 -o "$4"
}
for f in tests/fll/features/*.fis; do
  name=${f%.fis}
  run_fl "$f" "-if fis" "$name.in.fld" "$name.fis.compat.fld"
  echo "$f: $(wc -l < "$name.in.fld") rows"
done
for c in behaviour motion virtual_targets; do
  dir=tests/fll/controllers
  "$FUZZYNAV" fis export --controller "${c//_/-}" -o "$dir/$c.fis"
  run_fl "$dir/$c.fis" "-if fis" "$dir/$c.inputs.fld" "$dir/$c.fis.fuzzylite.fld"
  echo "$dir/$c.fis: $(wc -l < "$dir/$c.inputs.fld") rows"
done
for name in bench_4in_2out_25rules_gaussian bench_curved_maximum bench_curved_algebraicsum; do
  python3 - "tests/fll/$name.in.fld" <<'PY'
import itertools, sys
# An irrational-looking step, so that no grid point sits on a vertex.
axes = [[0.37 + 2.9 * i for i in range(4)], [0.21 + 3.1 * i for i in range(4)],
        [-0.93 + 0.61 * i for i in range(4)], [0.13 + 2.7 * i for i in range(4)]]
with open(sys.argv[1], "w") as f:
    for row in itertools.product(*axes):
        f.write(" ".join(repr(round(v, 10)) for v in row) + "\n")
PY
  run_fl "tests/fll/$name.fll" "" "tests/fll/$name.in.fld" "tests/fll/$name.ref.fld"
  echo "tests/fll/$name.fll: $(wc -l < "tests/fll/$name.in.fld") rows"
done
