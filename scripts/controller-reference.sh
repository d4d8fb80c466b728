#!/usr/bin/env bash
# Regenerates the fuzzylite 6 reference outputs of the three built-in controllers: each
# controller is exported by fuzzynav itself (so the test covers the export, not the source file),
# then evaluated by the `fuzzylite` command-line tool (Debian package `fuzzylite`) on the
# committed input grids. tests/controllers_pinned.rs compares our engine with these files.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=tests/fll/controllers
for controller in behaviour motion virtual-targets; do
    name=${controller//-/_}
    cargo run --quiet -- fis export --controller "$controller" -o "$dir/$name.exported.fll"
    fuzzylite -i "$dir/$name.exported.fll" -of fld -d "$dir/$name.inputs.fld" \
        -dheader false -dinputs false -decimals 17 -o "$dir/$name.fuzzylite.fld"
done
