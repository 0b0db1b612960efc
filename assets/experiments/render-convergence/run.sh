#!/usr/bin/env bash
# Error against run time of the default page render: RMSE against a long reference (another
# seed) after 1, 2, 4, ... samples per pixel, with the tables' own importance sampling and with
# cosine sampling in its place. Writes convergence.csv and convergence.png.
#   ./folio experiment render-convergence [SIZE] [REFERENCE_SPP] [MAX_SPP]
set -euo pipefail
bin=$1; out=$2; size=${3:-320x214}; ref_spp=${4:-2048}; max_spp=${5:-128}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$out"
if [[ ! -f $out/reference.exr || ! -f $out/reference.json ]] || ! grep -q "\"spp\": $ref_spp," "$out/reference.json"; then
  echo "reference: $ref_spp spp at $size (seed 1000)"
  "$bin/folio-render" -o "$out/reference.exr" --size "$size" --spp "$ref_spp" --seed 1000 --report "$out/reference.json" --quiet
fi
for sampling in table cosine; do
  echo "$sampling sampling: up to $max_spp spp"
  "$bin/folio-render" -o "$out/$sampling.exr" --size "$size" --spp "$max_spp" --seed 1 --table-sampling "$sampling" \
    --reference "$out/reference.exr" --report "$out/$sampling.json" --quiet
done
/usr/bin/python3 "$here/plot.py" "$out"
