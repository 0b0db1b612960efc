#!/usr/bin/env bash
# The README's design sweeps: gloss against binder fill and pigment size (a coated sheet:
# calcite spheres in binder over 30 flat walls), opacity against the number of fibre layers (grammage), ISO brightness and b* against
# the cellulose's absorption in the blue. Each writes DIR/<name>/sweep.{csv,json,png}.
#   readme_sweeps.sh BIN_DIR OUT_DIR [RAYS]
set -euo pipefail
bin=$1; out=$2; rays=${3:-20000}
here=$(cd "$(dirname "$0")" && pwd)
"$bin/folio-sim" sweep "$here/coated-sheet.model.json" \
  --set 'sample.components[1].binder_fill=0.6,0.8,0.9,0.95,1.0' \
  --set 'sample.components[1].radius_um=0.3,0.5,0.8' \
  --metrics gloss_20,gloss_60,gloss_75 --rays "$rays" -o "$out/gloss-binder" --quiet
"$bin/folio-sim" sweep "$here/fibre-sheet.model.json" \
  --set 'sample.components[0].layers=1,2,4,8,16' \
  --metrics y_r0,y_rinf,opacity,y_rinf_km --rays "$rays" -o "$out/opacity-layers" --quiet
"$bin/folio-sim" sweep "$here/blue-absorption.model.json" \
  --set 'materials.cellulose.absorption_per_um.a[0]=0.0005,0.002,0.005,0.01,0.02' \
  --metrics r457,y_rinf,cielab_b,cie_whiteness --rays "$rays" -o "$out/brightness-blue" --quiet
