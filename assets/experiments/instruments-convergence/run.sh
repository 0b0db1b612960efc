#!/usr/bin/env bash
# Error against run time of two instruments on a coated sheet (assets/sweeps/coated-sheet): gloss_75 (its own
# channel) and opacity (the black-cavity and pad channels), at 2 500 ... 160 000 rays per channel.
# The error is the jackknife standard error the measurement reports, the time its channels' time.
#   run.sh BIN_DIR OUT_DIR [MAX_RAYS]
set -euo pipefail
bin=$1; out=$2; max_rays=${3:-160000}
here=$(cd "$(dirname "$0")" && pwd)
model=$here/../../sweeps/coated-sheet.model.json
mkdir -p "$out"
csv=$out/instruments_convergence.csv
echo "metric,rays,seconds,value,stderr" > "$csv"
for rays in 2500 5000 10000 20000 40000 80000 160000; do
  (( rays <= max_rays )) || break
  for metric in gloss_75 opacity; do
    "$bin/folio-sim" measure "$model" --metrics "$metric" --rays "$rays" --quiet --report "$out/m.json"
    /usr/bin/python3 - "$out/m.json" "$metric" "$rays" >> "$csv" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); m = j["metrics"][sys.argv[2]]
seconds = sum(c["seconds"] for c in j["channels"])
print(f'{sys.argv[2]},{sys.argv[3]},{seconds:.4f},{m["value"]:.6g},{m["stderr"]:.6g}')
PY
  done
done
rm -f "$out/m.json"
/usr/bin/python3 "$here/plot.py" "$csv" "$out/instruments_convergence.png"
