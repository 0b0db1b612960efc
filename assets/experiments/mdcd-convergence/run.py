"""Error against run time for an anisotropic experiment: the MD/CD ratio of the mirror peak at
75 deg (Fig. 7's figure of merit) on an oriented web, at growing ray counts and several seeds.
Prints, and writes as CSV and a plot, the ratio's relative spread against rays and seconds, and
how many rays (and seconds) it takes to know it to +-5 %.
    run.py BIN_DIR OUT_DIR [SEEDS]"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

bin_dir, out = sys.argv[1], sys.argv[2]
seeds = int(sys.argv[3]) if len(sys.argv) > 3 else 4
os.makedirs(out, exist_ok=True)
model = {
    "name": "mdcd", "light": {"wavelengths_nm": [670], "polarization": "s"},
    "incidence": {"theta_deg": [75], "phi_deg": [0, 90]}, "rays_per_incidence": 1000, "seed": 1,
    "materials": {"cellulose": {"ior": 1.56, "absorption_per_um": 0.002}},
    "sample": {"tile_um": [220, 200], "components": [
        {"type": "fiber_web", "fibers_per_layer": 10, "layers": 5, "length_um": 200, "outer_diameter_um": 20,
         "lumen_diameter_um": 10, "flatten": 0.5, "orientation": "aligned", "material": "cellulose"}]},
    "capture": {"transmission": False, "max_depth": 2, "target_rel_error": 0.05}}
# max_depth 2 fixes the facets: the mirror lobe along MD is a line, so its facet value depends
# on the facet size, and a dome refined differently at each ray count would mix that
# discretisation into the Monte Carlo error measured here.
rows = []
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "mdcd.model.json")
    json.dump(model, open(path, "w"))
    for rays in (2500, 5000, 10000, 20000, 40000, 80000, 160000):
        for seed in range(1, seeds + 1):
            model["seed"] = seed
            json.dump(model, open(path, "w"))
            d = os.path.join(tmp, f"r{rays}s{seed}")
            subprocess.run([os.path.join(bin_dir, "folio-sim"), "experiment", path, "-o", d, "--rays", str(rays),
                            "--quiet"], check=True, capture_output=True)
            report = json.load(open(os.path.join(d, "report.json")))
            curves = list(csv.reader(open(os.path.join(d, "mdcd.inplane.csv"))))
            header = curves[0]
            at75 = next(r for r in curves[1:] if float(r[0]) == 75)
            md = float(at75[header.index("t75_p0")])
            cd = float(at75[header.index("t75_p90")])
            rows.append({"rays": rays, "seed": seed, "seconds": report["seconds"], "md_cd": md / cd})
with open(os.path.join(out, "mdcd.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
summary = []
for rays in sorted({r["rays"] for r in rows}):
    sel = [r for r in rows if r["rays"] == rays]
    mean = sum(r["md_cd"] for r in sel) / len(sel)
    sd = math.sqrt(sum((r["md_cd"] - mean) ** 2 for r in sel) / (len(sel) - 1))
    secs = sum(r["seconds"] for r in sel) / len(sel)
    summary.append((rays, secs, mean, sd / mean))
    print(f"{rays:6d} rays  {secs:6.2f} s  MD/CD {mean:.3f}  relative spread {100 * sd / mean:.1f} %")
enough = next((s for i, s in enumerate(summary) if all(t[3] <= 0.05 for t in summary[i:])), None)
print("known to +-5 %: " + (f"{enough[0]} rays per incidence, {enough[1]:.1f} s" if enough else "not within these runs"))
fig, ax = plt.subplots(figsize=(5.5, 4))
ax.loglog([s[1] for s in summary], [s[3] for s in summary], "o-", label="relative spread of MD/CD over seeds")
ax.axhline(0.05, color="gray", ls=":", label="5 %")
ax.set_xlabel("run time (s), 2 threads")
ax.set_ylabel("relative error")
ax.set_title("MD/CD ratio of the 75 deg mirror peak: error vs time")
ax.legend(fontsize=8)
ax.grid(True, which="both", alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "mdcd.png"), dpi=120)
