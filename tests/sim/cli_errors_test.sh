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
expect 2 "" run
expect 2 "" run "$src/assets/models/scallan-borch-10.model.json" --rays -5
expect 2 "" frobnicate
expect 1 "folio-sim: error: theory sb: --theta-deg" theory sb --theta-deg 95
expect 0 "" --help
"$sim" theory sb --layers 10 --ior 1.56 --thickness-um 5 --absorption-per-um 0.002 --theta-deg 60 --json > "$tmp/sb.json"
grep -q '"reflectance":0.392' "$tmp/sb.json" || { echo "FAIL: theory sb --json: $(cat "$tmp/sb.json")"; fails=$((fails+1)); }
echo "$fails failed"
[[ $fails == 0 ]]
