#!/usr/bin/env bash
# ./folio demo: simulates the Figure 3 sheet (10 Scallan-Borch cell-wall layers, ior 1.56,
# 5 um, absorption 0.002/um) at four incidences, writes its tagged-incidence BRDF table, and
# prints both beside the closed-form theory.
set -euo pipefail
root=$1
bin=$root/build/release/bin
out=$root/out/demo
mkdir -p "$out"
model=$root/assets/models/scallan-borch-10.model.json
echo "folio demo: simulating $model"
"$bin/folio-sim" run "$model" -o "$out/scallan-borch-10.gbrdf" --report "$out/report.json"
echo
echo "Scallan-Borch / stack of plates for the same sheet (unpolarised):"
for theta in 0 30 60 80; do
  printf '  theta %4s  ' "$theta"
  "$bin/folio-sim" theory sb --layers 10 --ior 1.56 --thickness-um 5 --absorption-per-um 0.002 \
    --theta-deg "$theta" --polarization unpolarized
done
echo
"$bin/folio-table" info "$out/scallan-borch-10.gbrdf"
"$bin/folio-table" check "$out/scallan-borch-10.gbrdf"
echo
echo "outputs: $out/report.json (report), $out/scallan-borch-10.gbrdf (table)"
