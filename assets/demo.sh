#!/usr/bin/env bash
# ./folio demo: the whole pipeline on the embedded default.
#  1. the Figure 3 sheet (10 Scallan-Borch layers) beside its closed-form theory;
#  2. the default coated sheet, printed (assets/models/default.model.json) and unprinted
#     (default-paper.model.json): spectral tables with standard errors and run times;
#  3. the printed page mock-up (assets/scenes/default/) rendered with those tables.
set -euo pipefail
root=$1
bin=$root/build/release/bin
out=$root/out/demo
mkdir -p "$out"
py=/usr/bin/python3

echo "== 1. Scallan-Borch sheet against theory"
model=$root/assets/models/scallan-borch-10.model.json
"$bin/folio-sim" run "$model" -o "$out/scallan-borch-10.gbrdf" --report "$out/scallan-borch-10.report.json" --quiet
$py - "$out/scallan-borch-10.report.json" <<'PY'
import json, subprocess, sys
r = json.load(open(sys.argv[1]))
print("  theta   simulated R        theory R   |dev|/sigma")
for i in r["incidences"]:
    t = json.loads(subprocess.check_output([sys.argv[1].rsplit("/out/", 1)[0] + "/build/release/bin/folio-sim", "theory", "sb",
        "--layers", "10", "--ior", "1.56", "--thickness-um", "5", "--absorption-per-um", "0.002",
        "--theta-deg", str(i["theta_deg"]), "--polarization", "unpolarized", "--json"]))
    R, s = i["reflectance"][0], i["reflectance_stderr"][0]
    print("  %5.1f   %.4f +- %.4f   %.4f     %.1f" % (i["theta_deg"], R, s, t["reflectance"], abs(R - t["reflectance"]) / s))
print("  %d rays in %.1f s (%.3g rays/s)" % (r["rays"], r["seconds"], r["rays_per_second"]))
PY

echo
echo "== 2. The default coated sheet, unprinted and printed"
for name in default-paper default; do
  "$bin/folio-sim" run "$root/assets/models/$name.model.json" -o "$out/$name.gbrdf" --report "$out/$name.report.json" --quiet
  "$bin/folio-table" check "$out/$name.gbrdf" >/dev/null
done
$py - "$out/default-paper.report.json" "$out/default.report.json" <<'PY'
import json, sys
for path, what in zip(sys.argv[1:], ("unprinted", "printed")):
    r = json.load(open(path))
    wl = r["wavelengths_nm"]
    print("  %s: %d rays in %.1f s; reflectance (+- standard error) by wavelength:" % (what, r["rays"], r["seconds"]))
    print("    theta " + "".join("%9d" % w for w in wl))
    for i in r["incidences"]:
        print("    %5.1f " % i["theta_deg"] + "".join("%9.3f" % x for x in i["reflectance"]) +
              "   +- %.3f" % max(i["reflectance_stderr"]))
PY

echo
echo "== 3. The printed page mock-up"
"$bin/folio-render" "$root/assets/scenes/default/page.gltf" \
  --bind "paper=$out/default-paper.gbrdf,$out/default.gbrdf,$root/assets/scenes/default/coverage.png" \
  -o "$out/page.exr" --spp 32 --size 960x640 --report "$out/page.render.json" --quiet
$py - "$out/page.render.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
m, e = r["mean_rgb"], r["mean_rgb_stderr"]
print("  %dx%d, %d spp in %.1f s (%.3g samples/s, %.3g rays/s); %s" % (r["size"][0], r["size"][1], r["spp"], r["seconds"],
      r["samples_per_second"], r["rays_per_second"], r["colour"]))
print("  image mean RGB %.4f %.4f %.4f, standard error %.1e" % (m[0], m[1], m[2], max(e)))
PY

echo
echo "outputs in $out:"
echo "  scallan-borch-10.gbrdf, default-paper.gbrdf, default.gbrdf   tables (folio-table info FILE)"
echo "  *.report.json                                                  simulation reports"
echo "  page.exr, page.png, page.render.json                           the rendered page and its report"
