#!/usr/bin/env bash
# Error against run time of the two thin-film modes on a 5-film stack on glass (film-modes):
# the analytic mode (Rouard's recursion) and branch tracing of partial waves at falling
# tolerances, the same rays and seed; prints R per incidence, its standard error and the time.
#   ./folio experiment film-modes
set -euo pipefail
bin=$1; out=$2; here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$out"
run() {  # run MODE TOL
  /usr/bin/python3 - "$here/five-films.model.json" "$out/$1-$2.model.json" "$1" "$2" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["capture"]["film_mode"] = sys.argv[3]; m["capture"]["film_tolerance"] = float(sys.argv[4])
json.dump(m, open(sys.argv[2], "w"))
PY
  "$bin/folio-sim" run "$out/$1-$2.model.json" --quiet --report "$out/$1-$2.json" >/dev/null
  /usr/bin/python3 - "$out/$1-$2.json" "$1" "$2" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("%-8s tol %-6s %6.2f s  " % (sys.argv[2], sys.argv[3], r["seconds"]) +
      "  ".join("R(%g deg, 550) %.5f +- %.5f" % (i["theta_deg"], i["reflectance"][1], i["reflectance_stderr"][1]) for i in r["incidences"]))
PY
}
run analytic 1e-6
for tol in 1e-2 1e-3 1e-4 1e-5; do run branch "$tol"; done  # 1e-5 takes minutes
