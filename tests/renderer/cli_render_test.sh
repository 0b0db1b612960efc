#!/usr/bin/env bash
# folio-render's command line: exit 0 with an EXR, a PNG and a report; exit 1 with a message that
# names the file for bad input; exit 2 for a bad command line.
set -u
render=$1; root=$2
data=$root/tests/data/render
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
fails=0
expect() {  # expect CODE PATTERN -- ARGS...
  local code=$1 pattern=$2; shift 3
  local err; err=$("$render" "$@" 2>&1 >/dev/null); local got=$?
  if [[ $got != "$code" ]]; then echo "FAIL: exit $got (expected $code): $*"; echo "$err"; fails=$((fails+1)); return; fi
  if [[ -n $pattern ]] && ! grep -q -- "$pattern" <<<"$err"; then echo "FAIL: no '$pattern' in: $err"; fails=$((fails+1)); fi
}
expect 0 "" -- "$data/quad.gltf" -o "$out/q.exr" --size 16x12 --spp 2 --quiet --report "$out/q.json"
[[ -s $out/q.exr && -s $out/q.png && -s $out/q.json ]] || { echo "FAIL: outputs missing"; fails=$((fails+1)); }
for key in spp seconds samples_per_second progress; do
  grep -q "\"$key\"" "$out/q.json" || { echo "FAIL: report lacks $key"; fails=$((fails+1)); }
done
expect 0 "" -- "$data/quad.gltf" -o "$out/r.exr" --size 16x12 --spp 3 --quiet --reference "$out/q.exr" --report "$out/r.json"
grep -q '"rmse_vs_reference"' "$out/r.json" || { echo "FAIL: no rmse_vs_reference"; fails=$((fails+1)); }
# --time-limit stops after the pass that crosses it, with every pixel at the same sample count.
expect 0 "" -- "$data/quad.gltf" -o "$out/t.exr" --size 32x24 --spp 1000000 --time-limit 0.3 --quiet --report "$out/t.json"
grep -q '"stopped_by_time_limit": true' "$out/t.json" || { echo "FAIL: --time-limit did not stop the render"; fails=$((fails+1)); }
expect 1 "folio-render: error: .*nothing.gltf: no such file" -- "$out/nothing.gltf" -o "$out/x.exr"
expect 1 "missing-buffer.gltf" -- "$data/missing-buffer.gltf" -o "$out/x.exr"
expect 1 "no material of that name (the scene has \"paper\")" -- "$data/quad.gltf" --bind ink=x.gbrdf -o "$out/x.exr"
expect 1 "nothing.gbrdf" -- "$data/quad.gltf" --bind paper=$out/nothing.gbrdf -o "$out/x.exr"
win=$root/assets/scenes/window
expect 0 "" -- "$win/window.gltf" -o "$out/w.exr" --size 24x16 --spp 2 --quiet --report "$out/w.json"
grep -q 'window/paper.gbrdf' "$out/w.json" || { echo "FAIL: the window scene's extras did not bind its tables"; fails=$((fails+1)); }
expect 0 "" -- "$win/window.gltf" -o "$out/w2.exr" --size 24x16 --spp 2 --quiet --bind-back "sheet=$win/paper.gbrdf"
expect 1 "the material's front is not bound" -- "$data/quad.gltf" --bind-back "paper=$win/paper.gbrdf" -o "$out/x.exr"
expect 1 "--bind-back paper=x,,y: a coverage image needs an inked table" -- "$data/quad.gltf" --bind-back "paper=x,,y" -o "$out/x.exr"
# --save-film / --resume-film: a time-limited or short render continued to more samples is the
# uninterrupted render, byte for byte; a film of another render is refused by name.
expect 0 "" -- "$data/quad.gltf" -o "$out/f8.exr" --size 16x12 --spp 8 --quiet
expect 0 "" -- "$data/quad.gltf" -o "$out/f3.exr" --size 16x12 --spp 3 --quiet --save-film "$out/f3.film"
expect 0 "" -- "$data/quad.gltf" -o "$out/f8r.exr" --size 16x12 --spp 8 --quiet --resume-film "$out/f3.film" --report "$out/f8r.json"
cmp -s "$out/f8.exr" "$out/f8r.exr" || { echo "FAIL: the resumed render differs from the uninterrupted one"; fails=$((fails+1)); }
/usr/bin/python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['resumed_from_spp'] == 3" "$out/f8r.json" || { echo "FAIL: resumed_from_spp"; fails=$((fails+1)); }
expect 1 "the saved film is of another render (seed=1 against this render's seed=4)" -- "$data/quad.gltf" -o "$out/x.exr" --size 16x12 --spp 8 --seed 4 --resume-film "$out/f3.film"
expect 1 "the saved film has 3 spp already" -- "$data/quad.gltf" -o "$out/x.exr" --size 16x12 --spp 3 --resume-film "$out/f3.film"
expect 1 "not a folio-render film" -- "$data/quad.gltf" -o "$out/x.exr" --size 16x12 --spp 8 --resume-film "$data/quad.gltf"
# --material: the scene's material dressed in another file's (e.g. folio-fit --export-gltf).
expect 0 "" -- "$data/quad.gltf" -o "$out/m.exr" --size 16x12 --spp 2 --quiet --material "paper=$data/quad.gltf" --wavelengths 450,550,650 --report "$out/m.json"
/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1]))['colour']; assert c.startswith('spectral: 3'), c" "$out/m.json" || { echo "FAIL: --wavelengths makes the render spectral"; fails=$((fails+1)); }
expect 1 "--material ink=.*no material of that name" -- "$data/quad.gltf" -o "$out/x.exr" --material "ink=$data/quad.gltf"
expect 1 "expected MATERIAL=FILE.gltf" -- "$data/quad.gltf" -o "$out/x.exr" --material "paper"
expect 1 "is also bound by --bind" -- "$data/quad.gltf" -o "$out/x.exr" --material "paper=$data/quad.gltf" --bind paper=x.gbrdf
expect 1 "expected WIDTHxHEIGHT" -- "$data/quad.gltf" --size 16by12 -o "$out/x.exr"
expect 1 "reference is 16x12" -- "$data/quad.gltf" --size 8x8 --reference "$out/q.exr" -o "$out/x.exr"
# Outputs that cannot be written: a clear error, nothing left beside a device.
if [[ -c /dev/full ]]; then  # a full disk (absent in some chroots)
  expect 1 "folio-render: error: /dev/full: cannot write: No space left on device" -- "$data/quad.gltf" -o /dev/full --size 16x12 --spp 1 --quiet
  [[ -c /dev/full && ! -e /dev/full.png && ! -e /dev/full.tmp ]] || { echo "FAIL: files left beside /dev/full"; fails=$((fails+1)); }
fi
expect 1 "cannot write: no such directory" -- "$data/quad.gltf" -o "$out/none/x.exr" --size 16x12 --spp 1 --quiet
expect 1 "$out/none/r.json: cannot write: no such directory" -- "$data/quad.gltf" -o "$out/y.exr" --size 16x12 --spp 1 --quiet --report "$out/none/r.json"
expect 2 "" -- --spp 0
expect 2 "" -- --no-such-flag
expect 0 "" -- --version
[[ $fails == 0 ]] && echo "cli.folio_render: all passed"
exit $fails
