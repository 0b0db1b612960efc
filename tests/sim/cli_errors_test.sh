#!/usr/bin/env bash
# folio-sim on bad input: "folio-sim: error: <file>: <what>" and exit 1; a bad command line exits 2;
# never a signal.
set -u
sim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
expect() {  # expect CODE FRAGMENT ARGS...
  local code=$1 fragment=$2; shift 2
  "$sim" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [[ $rc != "$code" ]] || { [[ -n $fragment ]] && ! grep -qF -- "$fragment" "$tmp/err"; }; then
    echo "FAIL: folio-sim $* -> exit $rc, stderr: $(cat "$tmp/err")"; fails=$((fails+1))
  else
    echo "ok: folio-sim $* -> exit $rc"
  fi
}
printf '{ "name": "x", \n "light": [\n' > "$tmp/broken.json"
expect 1 "folio-sim: error: $tmp/broken.json:3:1: malformed JSON" run "$tmp/broken.json"
expect 1 "folio-sim: error: $tmp/missing.json: cannot open file" run "$tmp/missing.json"
sed 's/"gap_um": 5/"gap_um": -5/' "$src/assets/models/scallan-borch-10.model.json" > "$tmp/neg.json"
expect 1 "sample.components[0].gap_um: expected a number >= 0, got -5" run "$tmp/neg.json"
expect 1 "above the limit" run "$src/assets/models/scallan-borch-10.model.json" --rays 100000000000 --quiet
# Outputs that cannot be written: a clear error, no partial file, the device untouched.
expect 1 "folio-sim: error: $tmp/no/such/t.gbrdf: cannot write: no such directory" run "$src/assets/models/scallan-borch-10.model.json" --rays 2000 --quiet -o "$tmp/no/such/t.gbrdf"
if [[ -c /dev/full ]]; then  # a full disk (absent in some chroots)
  expect 1 "folio-sim: error: /dev/full: cannot write: No space left on device" run "$src/assets/models/scallan-borch-10.model.json" --rays 2000 --quiet -o /dev/full
  [[ -c /dev/full && ! -e /dev/full.tmp ]] || { echo "FAIL: /dev/full replaced or a temporary left"; fails=$((fails+1)); }
fi
expect 1 "folio-sim: error: $tmp/none/r.json: cannot write: no such directory" run "$src/assets/models/scallan-borch-10.model.json" --rays 2000 --quiet -o "$tmp/t.gbrdf" --report "$tmp/none/r.json"
# A sample that cannot fit in memory is refused before it is built, with the estimate.
cat > "$tmp/huge.json" <<'JSON'
{"name": "huge", "light": {"wavelengths_nm": [550]}, "incidence": {"theta_deg": [0]}, "materials": {"c": {"ior": 1.6}},
 "sample": {"tile_um": [1000, 1000], "components": [{"type": "spheres", "radius_um": 0.1, "volume_fraction": 0.3,
  "thickness_um": 100, "material": "c"}]}}
JSON
expect 1 "sample.components[0].type: the sample needs an estimated 1.43e+03 GB to build, most of it for spheres (7.2e+09 spheres" run "$tmp/huge.json"
expect 2 "" run
expect 2 "" run "$src/assets/models/scallan-borch-10.model.json" --rays -5
expect 2 "" frobnicate
expect 1 "folio-sim: error: theory sb: --theta-deg" theory sb --theta-deg 95
expect 0 "" --help
"$sim" theory sb --layers 10 --ior 1.56 --thickness-um 5 --absorption-per-um 0.002 --theta-deg 60 --json > "$tmp/sb.json"
grep -q '"reflectance":0.392' "$tmp/sb.json" || { echo "FAIL: theory sb --json: $(cat "$tmp/sb.json")"; fails=$((fails+1)); }
expect 1 "folio-sim: error: theory slab: --g must lie in (-1, 1)" theory slab --g 1
expect 1 "folio-sim: error: theory slab: --invert takes R,T" theory slab --invert 0.1
expect 1 "" theory slab --n 1.5 --invert 0.01,0.5   # below the faces' own reflection: no such slab
"$sim" theory slab --tau 2 --albedo 0.9 --g 0.75 --json > "$tmp/slab.json"
grep -q '"reflectance":0.0973' "$tmp/slab.json" || { echo "FAIL: theory slab --json: $(cat "$tmp/slab.json")"; fails=$((fails+1)); }
"$sim" theory slab --g 0.75 --n 1.5 --invert 0.12675,0.49316 --json > "$tmp/inv.json"
grep -q '"converged":true' "$tmp/inv.json" && grep -q '"tau":2.000' "$tmp/inv.json" ||
  { echo "FAIL: theory slab --invert: $(cat "$tmp/inv.json")"; fails=$((fails+1)); }
echo "$fails failed"
[[ $fails == 0 ]]
