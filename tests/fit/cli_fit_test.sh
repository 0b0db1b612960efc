#!/usr/bin/env bash
# folio-fit's command line: a fit file with the contract's fields, the comparison CSV, clear
# errors (exit 1) and bad command lines (exit 2).
set -u
fit=$1; root=$2
table=$root/assets/scenes/default/paper.gbrdf
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }
"$fit" "$table" -o "$out/p.json" --compare "$out/p.csv" --quiet || fail "fit of the default paper table"
for key in '"model"' '"params"' '"l2_cos"' '"log_rmse"' '"log_rmse_below_80"' '"seconds"' '"per_incidence"'; do
  grep -q "$key" "$out/p.json" || fail "fit file lacks $key"
done
head -1 "$out/p.csv" | grep -q "^theta_i,phi_i,exit_deg,table_400,.*fit_400" || fail "compare CSV header: $(head -1 "$out/p.csv")"
[[ $(wc -l < "$out/p.csv") -gt 100 ]] || fail "compare CSV too short"
# --export-gltf: the material file, and its errors in the fit file.
"$fit" "$table" -o "$out/g.json" --export-gltf "$out/paper.gltf" --quiet || fail "fit --export-gltf"
/usr/bin/python3 - "$out/g.json" "$out/paper.gltf" <<'PY' || fail "--export-gltf: fit file gltf section and the glTF document"
import json, sys
j = json.load(open(sys.argv[1]))["gltf"]
for k in ("file", "material", "error_linear_srgb", "lobe_error_linear_srgb", "samples", "seconds"):
    assert k in j, k
assert 0 < j["error_linear_srgb"]["l2_cos"] < 0.5, j
d = json.load(open(sys.argv[2]))
m = d["materials"][0]
assert d["asset"]["version"] == "2.0" and m["name"] == "paper", d["asset"]
assert m["pbrMetallicRoughness"]["roughnessFactor"] == j["material"]["roughness"]
assert set(d["extensionsUsed"]) == {"KHR_materials_specular", "KHR_materials_ior"}, d["extensionsUsed"]
assert d["buffers"][0]["uri"].startswith("data:application/octet-stream;base64,")
PY
err=$("$fit" "$out/none.gbrdf" -o "$out/x.json" 2>&1); code=$?
[[ $code == 1 && $err == *"folio-fit: error: "*"none.gbrdf"* ]] || fail "missing table: exit $code: $err"
err=$("$fit" "$table" -o "$out/x.json" --model phong 2>&1); code=$?
[[ $code == 1 && $err == *'unknown model "phong"'* ]] || fail "unknown model: exit $code: $err"
err=$("$fit" "$table" -o "$out/x.json" --starts 0,x 2>&1); code=$?
[[ $code == 1 && $err == *"--starts"* ]] || fail "bad starts: exit $code: $err"
"$fit" "$table" 2>/dev/null; code=$?; [[ $code == 2 ]] || fail "no -o: exit $code"
"$fit" --bogus 2>/dev/null; code=$?; [[ $code == 2 ]] || fail "bad flag: exit $code"
[[ $fails == 0 ]] && echo "cli.folio_fit: all passed"
exit $fails
