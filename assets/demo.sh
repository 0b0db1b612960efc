#!/usr/bin/env bash
# ./folio demo: the whole pipeline on the embedded default.
#  1. the Figure 3 sheet (10 Scallan-Borch layers) beside its closed-form theory;
#  2. the demo's sheet, the matte-coated grade (assets/models/grades/matte-coated-60), unprinted
#     (assets/models/default-paper.model.json) and printed with a 1 um film of process cyan
#     (default.model.json): spectral tables with standard errors and run times;
#  3. the lobes fitted to both tables (folio-fit), with their errors;
#  4. the printed page mock-up (assets/scenes/default/) rendered with the tables and with the fits;
#  5. a sheet printed on both sides held against a bright window (assets/scenes/window/): the
#     tables are two-sided (capture.sides "both"), so the page on the desk transmits and the
#     window shows the back print through the sheet.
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
echo "== 2. The matte-coated sheet (60 g/m2), unprinted and printed in process cyan"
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
    # Captured from both sides (capture.sides "both"): R and T of each side at 560 nm.
    if r.get("back_incidences"):
        k = min(range(len(wl)), key=lambda j: abs(wl[j] - 560))
        print("    both sides at %d nm: theta  R front  T front   R back  T back" % wl[k])
        for f, b in zip(r["incidences"], r["back_incidences"]):
            print("                       %5.1f %8.3f %8.3f %8.3f %7.3f" % (f["theta_deg"], f["reflectance"][k],
                  f["transmittance"][k], b["reflectance"][k], b["transmittance"][k]))
PY

if [[ -x $bin/folio-fit ]]; then
  echo
  echo "== 3. Analytic lobes fitted to the tables"
  for name in default-paper default; do
    "$bin/folio-fit" "$out/$name.gbrdf" -o "$out/$name.fit.json" --compare "$out/$name.compare.csv" --quiet
  done
  $py - "$out/default-paper.fit.json" "$out/default.fit.json" <<'PY'
import json, sys
for path, what in zip(sys.argv[1:], ("unprinted", "printed")):
    f = json.load(open(path))
    e, p = f["error"], f["params"]
    print("  %s: %s in %.1f s; l2_cos %.3f, log_rmse %.4f (%.4f below 80 deg); alpha %.3f, retro alpha %.3f"
          % (what, f["model"], f["seconds"], e["l2_cos"], e["log_rmse"], e["log_rmse_below_80"], p["alpha_x"], p.get("alpha_r", 0)))
PY
fi

echo
echo "== 4. The printed page mock-up"
coverage=$root/assets/scenes/default/coverage.png
"$bin/folio-render" "$root/assets/scenes/default/page.gltf" \
  --bind "paper=$out/default-paper.gbrdf,$out/default.gbrdf,$coverage" \
  -o "$out/page.exr" --spp 32 --size 960x640 --report "$out/page.render.json" --quiet
reports=("$out/page.render.json")
if [[ -f $out/default.fit.json ]]; then
  "$bin/folio-render" "$root/assets/scenes/default/page.gltf" \
    --fit "paper=$out/default-paper.fit.json,$out/default.fit.json,$coverage" --reference "$out/page.exr" \
    -o "$out/page-fit.exr" --spp 32 --size 960x640 --report "$out/page-fit.render.json" --quiet
  reports+=("$out/page-fit.render.json")
fi
$py - "${reports[@]}" <<'PY'
import json, sys
for path, what in zip(sys.argv[1:], ("tables", "fitted lobes")):
    r = json.load(open(path))
    m, e = r["mean_rgb"], r["mean_rgb_stderr"]
    print("  with %s: %dx%d, %d spp in %.1f s (%.3g samples/s); %s" % (what, r["size"][0], r["size"][1], r["spp"],
          r["seconds"], r["samples_per_second"], r["colour"]))
    print("    image mean RGB %.4f %.4f %.4f, standard error %.1e, pixel noise %.3f" % (m[0], m[1], m[2], max(e), r["pixel_stderr_rms"]))
    if "rmse_vs_reference" in r:
        print("    RMSE against the table render %.4f (same seed: common random numbers, so mostly the fit's error)" % r["rmse_vs_reference"])
PY

echo
echo "== 5. A sheet printed on both sides, against a window"
window=$root/assets/scenes/window
"$bin/folio-render" "$window/window.gltf" \
  --bind "sheet=$out/default-paper.gbrdf,$out/default.gbrdf,$window/front.png" \
  --bind-back "sheet=$out/default-paper.gbrdf,$out/default.gbrdf,$window/back.png" \
  -o "$out/window.exr" --spp 32 --size 720x480 --exposure -1 --report "$out/window.render.json" --quiet
$py - "$out/window.render.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
m = r["mean_rgb"]
print("  %dx%d, %d spp in %.1f s (%.3g samples/s); image mean RGB %.4f %.4f %.4f, pixel noise %.3f"
      % (r["size"][0], r["size"][1], r["spp"], r["seconds"], r["samples_per_second"], m[0], m[1], m[2], r["pixel_stderr_rms"]))
PY

echo
echo "outputs in $out:"
echo "  scallan-borch-10.gbrdf, default-paper.gbrdf, default.gbrdf   tables (folio-table info FILE)"
echo "  *.report.json                                                  simulation reports"
echo "  *.fit.json, *.compare.csv/.png                                 fitted lobes, in-plane curves of table and fit"
echo "  page.exr, page.png, page-fit.exr, page-fit.png, *.render.json  the rendered page (tables, fits) and reports"
echo "  window.exr, window.png                                         the two-sided sheet against the window"
