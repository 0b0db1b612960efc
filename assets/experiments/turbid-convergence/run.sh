#!/usr/bin/env bash
# Error against run time of the turbid transport on van de Hulst's slab (tau = 2, albedo 0.9,
# g = 0.75, index-matched, normal incidence; tabulated R 0.09739, T 0.66096), one thread:
# the distance to the tabulated values and the reported standard error, 10^4 ... MAX_RAYS rays.
#   ./folio experiment turbid-convergence [MAX_RAYS]
set -euo pipefail
bin=$1; out=$2; max_rays=${3:-3200000}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
csv=$out/turbid_convergence.csv
echo "rays,seconds,photons_per_second,R,R_stderr,T,T_stderr" > "$csv"
for rays in 10000 20000 50000 100000 200000 500000 1000000 3200000; do
  (( rays <= max_rays )) || break
  "$bin/folio-sim" run "$here/van-de-hulst.model.json" --rays "$rays" --threads 1 --quiet --report "$out/r.json"
  /usr/bin/python3 - "$out/r.json" >> "$csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); i = r["incidences"][0]
print(f'{r["rays"]},{r["seconds"]:.4f},{r["rays_per_second"]:.4g},{i["reflectance"][0]:.6g},'
      f'{i["reflectance_stderr"][0]:.3g},{i["transmittance"][0]:.6g},{i["transmittance_stderr"][0]:.3g}')
PY
done
rm -f "$out/r.json"
/usr/bin/python3 "$here/plot.py" "$csv" "$out/turbid_convergence.png"
cat "$csv"
