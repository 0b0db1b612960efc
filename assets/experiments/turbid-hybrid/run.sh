#!/usr/bin/env bash
# The hybrid sheet: the matte-coated grade's explicit coating over a turbid bulk given the
# explicit bulk's R and T (inverse adding-doubling, `folio-sim theory slab --invert`), against the
# fully explicit sheet -- the time each takes to its table, their facet errors and their in-plane
# BRDFs. One wavelength (560 nm) and three incidences keep it to minutes.
#   ./folio experiment turbid-hybrid [RAYS] [G]
set -euo pipefail
bin=$1; out=$2; rays=${3:-40000}; g=${4:-0.0}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
/usr/bin/python3 "$here/hybrid.py" "$bin" "$out" "$here/../../models/grades/matte-coated-60.model.json" "$rays" "$g"
