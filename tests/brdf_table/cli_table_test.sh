#!/usr/bin/env bash
# folio-table end to end: a table from folio-sim, then info / eval / slice / check / merge as
# docs/tools.md has them, and clear errors on bad input (exit 1; a bad command line exits 2).
set -u
sim=$1; table=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }
model=$src/assets/models/slab-on-white.model.json
"$sim" run "$model" -o "$tmp/a.gbrdf" --rays 20000 --seed 1 --quiet || fail "folio-sim -o"
"$sim" run "$model" -o "$tmp/b.gbrdf" --rays 20000 --seed 2 --quiet || fail "folio-sim -o (seed 2)"

"$table" info "$tmp/a.gbrdf" --json > "$tmp/info.json" || fail "info"
/usr/bin/python3 - "$tmp/info.json" <<'PY' || fail "info --json keys"
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("format_version", "wavelengths_nm", "isotropic", "transmission", "facets", "max_depth", "bytes", "incidences"):
    assert k in d, k
assert d["wavelengths_nm"] == [550] and d["isotropic"] is True and d["facets"] >= 320
inc = d["incidences"][1]
assert inc["theta_deg"] == 30 and abs(inc["albedo"][0] - 1) < 1e-6, inc
assert 0 < inc["facet_rel_stderr_median"] <= inc["facet_rel_stderr_p90"] < 1.5, inc
PY
"$table" eval "$tmp/a.gbrdf" --wi 30,0 --wo 20,90 --json > "$tmp/eval.json" || fail "eval"
/usr/bin/python3 -c "import json,sys; b=json.load(open(sys.argv[1]))['brdf']; assert len(b)==1 and 0.25<b[0]<0.4, b" "$tmp/eval.json" || fail "eval value"
"$table" slice "$tmp/a.gbrdf" --wi 30,0 --step 5 -o "$tmp/slice.csv" || fail "slice"
[[ $(head -1 "$tmp/slice.csv") == "exit_deg,brdf_550" ]] || fail "slice header: $(head -1 "$tmp/slice.csv")"
[[ $(wc -l < "$tmp/slice.csv") == 38 ]] || fail "slice rows: $(wc -l < "$tmp/slice.csv")"
[[ $(sed -n 2p "$tmp/slice.csv" | cut -d, -f1) == "-90" && $(tail -1 "$tmp/slice.csv" | cut -d, -f1) == "90" ]] || fail "slice range"
# The three lookups: the stored averages are constant over a facet, the default is continuous.
for l in smooth continuous facets; do
  "$table" slice "$tmp/a.gbrdf" --wi 30,0 --step 0.5 --lookup $l -o "$tmp/slice_$l.csv" || fail "slice --lookup $l"
done
/usr/bin/python3 - "$tmp" <<'PY' || fail "slice --lookup: facets repeat values, smooth does not"
import csv, sys
def curve(name):
    rows = list(csv.reader(open(f"{sys.argv[1]}/slice_{name}.csv")))[1:]
    return [float(r[1]) for r in rows if -60 <= float(r[0]) <= 20]
f, s = curve("facets"), curve("smooth")
repeats = lambda c: sum(1 for a, b in zip(c, c[1:]) if a == b)
assert repeats(f) > len(f) // 2 and repeats(s) == 0, (repeats(f), repeats(s), len(f))
PY
# --lookup reciprocal: inside the sampled thetas (this table's are 0/30/60) the pair and its
# swap read the same value; the default lookup does not.
"$table" eval "$tmp/a.gbrdf" --wi 20,0 --wo 35,100 --json --lookup reciprocal > "$tmp/r1.json" || fail "eval --lookup reciprocal"
"$table" eval "$tmp/a.gbrdf" --wi 35,100 --wo 20,0 --json --lookup reciprocal > "$tmp/r2.json" || fail "eval --lookup reciprocal (swapped)"
"$table" eval "$tmp/a.gbrdf" --wi 20,0 --wo 35,100 --json > "$tmp/s1.json" || fail "eval (default)"
"$table" eval "$tmp/a.gbrdf" --wi 35,100 --wo 20,0 --json > "$tmp/s2.json" || fail "eval (default, swapped)"
/usr/bin/python3 - "$tmp" <<'PY' || fail "eval --lookup reciprocal is reciprocal"
import json, sys
v = lambda n: json.load(open(f"{sys.argv[1]}/{n}.json"))["brdf"][0]
assert abs(v("r1") - v("r2")) <= 1e-9 * v("r1"), (v("r1"), v("r2"))
assert abs(v("s1") - v("s2")) > 1e-4 * v("s1"), (v("s1"), v("s2"))
PY
# --lookup baked: what folio-render looks up, the reciprocal lookup on its grid: within a few per
# cent of the reciprocal lookup itself, and equal to it at a sampled incidence and the mirror.
"$table" eval "$tmp/a.gbrdf" --wi 20,0 --wo 35,100 --json --lookup baked > "$tmp/b1.json" || fail "eval --lookup baked"
"$table" eval "$tmp/a.gbrdf" --wi 30,0 --wo 30,180 --json --lookup baked > "$tmp/b2.json" || fail "eval --lookup baked (mirror)"
"$table" eval "$tmp/a.gbrdf" --wi 30,0 --wo 30,180 --json --lookup reciprocal > "$tmp/r3.json" || fail "eval --lookup reciprocal (mirror)"
"$table" slice "$tmp/a.gbrdf" --wi 30,0 --step 5 --lookup baked -o "$tmp/slice_baked.csv" || fail "slice --lookup baked"
/usr/bin/python3 - "$tmp" <<'PY' || fail "eval --lookup baked follows the reciprocal lookup"
import csv, json, math, sys
v = lambda n: json.load(open(f"{sys.argv[1]}/{n}.json"))["brdf"][0]
assert abs(v("b1") - v("r1")) <= 0.05 * v("r1"), (v("b1"), v("r1"))
assert abs(v("b2") - v("r3")) <= 1e-5 * v("r3"), (v("b2"), v("r3"))
rows = list(csv.DictReader(open(f"{sys.argv[1]}/slice_baked.csv")))
assert len(rows) == 37 and all(math.isfinite(float(r["brdf_550"])) for r in rows), rows[:3]
PY
"$table" check "$tmp/a.gbrdf" > "$tmp/check.txt" || fail "check of a good table: $(cat "$tmp/check.txt")"
"$table" merge "$tmp/a.gbrdf" "$tmp/b.gbrdf" -o "$tmp/m.gbrdf" > /dev/null || fail "merge"
"$table" info "$tmp/m.gbrdf" --json | /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); assert d['incidences'][0]['rays']==40000, d['incidences'][0]" || fail "merged ray count"
# Twice the rays on the same facets: the median facet error falls (by ~1/sqrt 2).
"$table" info "$tmp/m.gbrdf" --json | /usr/bin/python3 -c "
import json, sys
m = json.load(sys.stdin)['incidences'][1]['facet_rel_stderr_median']
a = json.load(open(sys.argv[1]))['incidences'][1]['facet_rel_stderr_median']
assert m < 0.85 * a, (m, a)" "$tmp/info.json" || fail "merged facet error"

# A two-sided sheet (capture.sides "both"): two clear walls under a coating, its four parts.
cp "$src/tests/data/models/two-walls-coated.model.json" "$tmp/two.json"  # two clear walls under a coating, both sides
"$sim" run "$tmp/two.json" -o "$tmp/two.gbrdf" --quiet || fail "folio-sim sides both"
"$sim" run "$tmp/two.json" -o "$tmp/two_b.gbrdf" --seed 2 --quiet || fail "folio-sim sides both (seed 2)"
"$table" info "$tmp/two.gbrdf" --json | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
assert d['format_version'] == 3 and d['two_sided'] and d['transmission'], d
b = d['back']['incidences']
assert len(b) == 2 and all(i['albedo'][0] + i['transmittance'][0] <= 1 + 1e-6 for i in b), b
" || fail "info of a two-sided table"
# convert: the same table as version 2 (plain, two-sided) and back to 3, byte for byte the original;
# every lookup the same.
"$table" convert "$tmp/two.gbrdf" -o "$tmp/two_v2.gbrdf" --format-version 1 > "$tmp/convert.json" || fail "convert to 1"
/usr/bin/python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))
assert c['format_version'] == 2 and c['bytes'] > c['from_bytes'], c" "$tmp/convert.json" || fail "convert report"
"$table" info "$tmp/two_v2.gbrdf" --json | /usr/bin/python3 -c "
import json, sys; assert json.load(sys.stdin)['format_version'] == 2" || fail "info of the converted table"
"$table" convert "$tmp/two_v2.gbrdf" -o "$tmp/two_v3.gbrdf" > /dev/null || fail "convert to 3"
cmp -s "$tmp/two.gbrdf" "$tmp/two_v3.gbrdf" || fail "version 3 -> 2 -> 3 is not the same file"
for f in two two_v2; do
  "$table" eval "$tmp/$f.gbrdf" --wi 150,0 --wo 30,180 --json > "$tmp/$f.eval.json" || fail "eval $f"
done
cmp -s "$tmp/two.eval.json" "$tmp/two_v2.eval.json" || fail "versions 2 and 3 of one table look up differently"
if "$table" convert "$tmp/two.gbrdf" -o "$tmp/x.gbrdf" --format-version 2 2> "$tmp/err.txt"; then
  fail "convert accepted --format-version 2"
fi
grep -q "format-version" "$tmp/err.txt" || fail "convert's refusal does not name the option"
for pair in "30,0 150,180" "150,0 120,180" "150,0 30,180"; do
  set -- $pair
  "$table" eval "$tmp/two.gbrdf" --wi "$1" --wo "$2" --json | /usr/bin/python3 -c "
import json, sys; b = json.load(sys.stdin)['brdf']; assert 0 < b[0] < 10, b" || fail "eval two-sided --wi $1 --wo $2"
done
"$table" slice "$tmp/two.gbrdf" --wi 150,0 --transmitted --step 10 | /usr/bin/python3 -c "
import csv, sys; rows = list(csv.reader(sys.stdin))[1:]; assert len(rows) == 19 and all(float(r[1]) > 0 for r in rows[1:-1]), rows
" || fail "slice --transmitted of the back"
"$table" check "$tmp/two.gbrdf" > "$tmp/check2.txt" || fail "check of a two-sided table: $(cat "$tmp/check2.txt")"
grep -q "reciprocity (transmission front to back): .*(ok)" "$tmp/check2.txt" || fail "check names the transmission reciprocity: $(cat "$tmp/check2.txt")"
"$table" merge "$tmp/two.gbrdf" "$tmp/two_b.gbrdf" -o "$tmp/two_m.gbrdf" > /dev/null || fail "merge two-sided"
"$table" info "$tmp/two_m.gbrdf" --json | /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); assert d['back']['incidences'][1]['rays']==40000, d['back']" || fail "merged back ray count"

# The RGL measured-BSDF export (docs/rgl-export.md): the file, its report, and info / eval on it.
"$table" export "$tmp/a.gbrdf" -o "$tmp/a.bsdf" --resolution 16 --json > "$tmp/export.json" || fail "export"
/usr/bin/python3 - "$tmp/export.json" <<'PY' || fail "export --json report"
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("output", "bytes", "table_bytes", "resolution", "theta_count", "phi_count", "seconds", "fidelity"):
    assert k in d, k
assert d["resolution"] == 16 and d["theta_count"] == 17 and d["phi_count"] == 1, d
f = d["fidelity"]
assert f["pairs"] == 10000 and 0 < f["rms_rel"] < 0.5 and f["median_abs_rel"] <= f["p90_abs_rel"], f
PY
"$table" info "$tmp/a.bsdf" --json | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin)
assert d['format'] == 'rgl-bsdf' and d['isotropic'] and d['jacobian'] and d['wavelengths_nm'] == [550], d
assert d['fields']['spectra']['shape'] == [1, 17, 1, 16, 16], d['fields']
" || fail "info of an RGL file"
"$table" eval "$tmp/a.bsdf" --wi 30,0 --wo 20,90 --json > "$tmp/eval_rgl.json" || fail "eval of an RGL file"
/usr/bin/python3 -c "
import json, sys
a = json.load(open(sys.argv[1]))['brdf'][0]; b = json.load(open(sys.argv[2]))['brdf'][0]
assert abs(a - b) < 0.1 * b, (a, b)" "$tmp/eval_rgl.json" "$tmp/eval.json" || fail "the RGL file's f near the table's"
"$table" export "$tmp/a.gbrdf" -o "$tmp/a_rgb.bsdf" --resolution 8 --rgb > /dev/null || fail "export --rgb"
"$table" eval "$tmp/a_rgb.bsdf" --wi 30,0 --wo 20,90 | grep -q "^G: " || fail "eval of an RGB file names its channels"

expect() {  # expect CODE FRAGMENT ARGS...
  local code=$1 fragment=$2; shift 2
  "$table" "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [[ $rc != "$code" ]] || { [[ -n $fragment ]] && ! grep -qF -- "$fragment" "$tmp/err"; }; then
    fail "folio-table $* -> exit $rc, stderr: $(cat "$tmp/err")"
  else
    echo "ok: folio-table $* -> exit $rc"
  fi
}
head -c 100 "$tmp/a.gbrdf" > "$tmp/truncated.gbrdf"
expect 1 "folio-table: error: $tmp/truncated.gbrdf: the header describes" info "$tmp/truncated.gbrdf"
echo "hello" > "$tmp/text.gbrdf"
expect 1 "truncated file" info "$tmp/text.gbrdf"
cp "$tmp/a.gbrdf" "$tmp/flipped.gbrdf"; printf '\x55' | dd of="$tmp/flipped.gbrdf" bs=1 seek=300 conv=notrunc 2>/dev/null
expect 1 "checksum mismatch" info "$tmp/flipped.gbrdf"
expect 1 "cannot open file" info "$tmp/nothing.gbrdf"
expect 1 "--wi: expected THETA,PHI" eval "$tmp/a.gbrdf" --wi 30 --wo 10,0
expect 1 "--wo: theta must lie in [0, 90)" eval "$tmp/a.gbrdf" --wi 30,0 --wo 190,0
expect 1 "needs a transmission dome (capture.transmission true)" eval "$tmp/a.gbrdf" --wi 30,0 --wo 120,0
expect 1 "needs a two-sided table" eval "$tmp/a.gbrdf" --wi 120,0 --wo 30,0
sed 's/"wavelengths_nm": \[550\]/"wavelengths_nm": [600]/' "$model" > "$tmp/other.json"
"$sim" run "$tmp/other.json" -o "$tmp/c.gbrdf" --rays 5000 --quiet
expect 1 "cannot merge tables of different models: the wavelengths differ" merge "$tmp/a.gbrdf" "$tmp/c.gbrdf" -o "$tmp/x.gbrdf"
expect 1 "one is two-sided" merge "$tmp/a.gbrdf" "$tmp/two.gbrdf" -o "$tmp/x.gbrdf"
expect 2 "" eval "$tmp/a.gbrdf"
expect 2 "--lookup: nearest not in {smooth,reciprocal,baked,continuous,facets}" eval "$tmp/a.gbrdf" --wi 30,0 --wo 10,0 --lookup nearest
expect 1 "--resolution 2: expected 4..256" export "$tmp/a.gbrdf" -o "$tmp/x.bsdf" --resolution 2
expect 1 "reflects only" eval "$tmp/a.bsdf" --wi 30,0 --wo 120,0
head -c 200 "$tmp/a.bsdf" > "$tmp/cut.bsdf"
expect 1 "$tmp/cut.bsdf: field" info "$tmp/cut.bsdf"
expect 2 "" frobnicate
echo "$fails failed"
[[ $fails == 0 ]]
