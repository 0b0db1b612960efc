#!/usr/bin/env bash
# Error against run time for the Figure 3 sheet (10 layers, normal incidence): folio-sim at
# 10^3 ... 10^6 rays, several seeds each, against Scallan-Borch Eq. 1-4. Writes CSV and a plot.
#   run.sh BIN_DIR OUT_DIR [MAX_RAYS] [SEEDS]
set -euo pipefail
bin=$1; out=$2; max_rays=${3:-1000000}; seeds=${4:-4}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
model=$here/../../models/scallan-borch-10.model.json
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# One incidence (normal) of the sheet.
sed 's/"theta_deg": \[0, 30, 60, 80\]/"theta_deg": [0]/' "$model" > "$tmp/fig3.json"
expected=$("$bin/folio-sim" theory sb --layers 10 --ior 1.56 --thickness-um 5 --absorption-per-um 0.002 \
           --theta-deg 0 --json)
csv=$out/convergence.csv
echo "rays,seed,seconds,reflectance,abs_error,stderr" > "$csv"
for rays in 1000 3000 10000 30000 100000 300000 1000000 3000000; do
  (( rays <= max_rays )) || break
  for seed in $(seq 1 "$seeds"); do
    "$bin/folio-sim" run "$tmp/fig3.json" --rays "$rays" --seed "$seed" --quiet --report "$tmp/r.json"
    /usr/bin/python3 - "$tmp/r.json" "$expected" "$rays" "$seed" >> "$csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); e = json.loads(sys.argv[2])["reflectance"]
inc = r["incidences"][0]
R, s = inc["reflectance"][0], inc["reflectance_stderr"][0]
print(f'{sys.argv[3]},{sys.argv[4]},{r["seconds"]:.6f},{R:.8f},{abs(R - e):.8f},{s:.8f}')
PY
  done
done
/usr/bin/python3 "$here/plot.py" "$csv" "$out/convergence.png"
