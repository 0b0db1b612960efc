"""Builds and measures the hybrid sheet against the explicit one (see run.sh).
    hybrid.py BIN OUT GRADE_MODEL RAYS G"""
import copy
import csv
import json
import math
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

bin_dir, out, grade_path, rays, g = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
sim, table = bin_dir + "/folio-sim", bin_dir + "/folio-table"
WAVELENGTH, THETAS = 560, [0, 30, 60]

grade = json.load(open(grade_path))
grade["light"]["wavelengths_nm"] = [WAVELENGTH]
grade["capture"] = {"assume_isotropic": True, "max_depth": 5, "target_rel_error": 0.05}
bulk_component = grade["sample"]["components"][0]
thickness = bulk_component["thickness_um"]


def write(model, name):
    path = f"{out}/{name}.model.json"
    json.dump(model, open(path, "w"), indent=1)
    return path


def run(model_path, name, extra):
    report = f"{out}/{name}.report.json"
    subprocess.run([sim, "run", model_path, "--report", report, "--quiet"] + extra, check=True)
    return json.load(open(report))


# 1. The explicit bulk alone at normal incidence: its R and T.
bulk = copy.deepcopy(grade)
bulk["name"] = "explicit-bulk"
bulk["incidence"] = {"theta_deg": [0], "phi_deg": [0]}
bulk["sample"]["components"] = [bulk_component]
for key in ("basis_weight_g_m2", "caliper_um"):
    bulk["sample"].pop(key, None)
b = run(write(bulk, "explicit-bulk"), "explicit-bulk", ["--rays", "200000"])
R, T = b["incidences"][0]["reflectance"][0], b["incidences"][0]["transmittance"][0]

# 2. The turbid slab with that R and T (index 1: light leaves a porous bulk through its pores).
fit = json.loads(subprocess.run([sim, "theory", "slab", "--g", str(g), "--n", "1", "--invert", f"{R},{T}", "--json"],
                                capture_output=True, text=True).stdout)
mu_t = fit["tau"] / thickness * 1000  # per mm
turbid = {"type": "turbid", "thickness_um": thickness, "mu_s_per_mm": fit["albedo"] * mu_t,
          "mu_a_per_mm": (1 - fit["albedo"]) * mu_t, "g": g, "ior": 1.0}
tb = copy.deepcopy(bulk)
tb["name"] = "turbid-bulk"
tb["sample"]["components"] = [turbid]
t = run(write(tb, "turbid-bulk"), "turbid-bulk", ["--rays", "200000"])

# 3. The whole sheet both ways, tables at the same rays.
sheets = {}
for name, first in (("explicit", bulk_component), ("hybrid", turbid)):
    m = copy.deepcopy(grade)
    m["name"] = name
    m["incidence"] = {"theta_deg": THETAS, "phi_deg": [0]}
    m["sample"]["components"][0] = first
    r = run(write(m, name), name, ["--rays", str(rays), "-o", f"{out}/{name}.gbrdf"])
    info = json.loads(subprocess.run([table, "info", f"{out}/{name}.gbrdf", "--json"], capture_output=True,
                                     text=True, check=True).stdout)
    sheets[name] = (r, info)
    for theta in THETAS:
        subprocess.run([table, "slice", f"{out}/{name}.gbrdf", "--wi", f"{theta},0", "--step", "1", "-o",
                        f"{out}/{name}.{theta}.csv"], check=True)

summary = {"wavelength_nm": WAVELENGTH, "g": g, "bulk": {
    "explicit": {"R": R, "T": T, "transport_seconds": b["seconds"] - b["build_seconds"],
                 "segments_per_ray": b["segments"] / b["rays"], "rays": b["rays"]},
    "turbid": {"R": t["incidences"][0]["reflectance"][0], "T": t["incidences"][0]["transmittance"][0],
               "transport_seconds": t["seconds"] - t["build_seconds"], "segments_per_ray": t["segments"] / t["rays"],
               "rays": t["rays"], "fit": fit}}, "sheet": {}}
fig, axes = plt.subplots(1, len(THETAS), figsize=(12, 3.6))
for k, theta in enumerate(THETAS):
    rows = {n: list(csv.DictReader(open(f"{out}/{n}.{theta}.csv"))) for n in sheets}
    x = [float(r["exit_deg"]) for r in rows["explicit"]]
    key = [c for c in rows["explicit"][0] if c.startswith("brdf_")][0]
    for n, style in (("explicit", "k-"), ("hybrid", "r--")):
        axes[k].semilogy(x, [float(r[key]) for r in rows[n]], style, label=n)
    rel = [float(h[key]) / float(e[key]) - 1 for e, h in zip(rows["explicit"], rows["hybrid"])
           if abs(float(e["exit_deg"])) < 80 and float(e[key]) > 0]
    summary["sheet"][f"theta_{theta}"] = {"rms_relative_difference_below_80": math.sqrt(sum(d * d for d in rel) / len(rel))}
    axes[k].set_title(f"theta {theta}: RMS difference {100 * summary['sheet'][f'theta_{theta}']['rms_relative_difference_below_80']:.1f} %",
                      fontsize=9)
    axes[k].set_xlabel("exit angle (deg, + towards the mirror)")
axes[0].set_ylabel(f"BRDF at {WAVELENGTH} nm (1/sr)")
axes[0].legend(fontsize=8)
for n, (r, info) in sheets.items():
    errs = [i["facet_rel_stderr_median"] for i in info["incidences"]]
    summary["sheet"][n] = {"transport_seconds": r["seconds"] - r["build_seconds"], "build_seconds": r["build_seconds"],
                           "segments_per_ray": r["segments"] / r["rays"], "rays_per_incidence": rays,
                           "facet_error_median": errs}
fig.suptitle(f"matte-coated grade: explicit bulk against a turbid bulk (g {g}) with its R and T; "
             f"{rays} rays per incidence", fontsize=10)
fig.tight_layout()
fig.savefig(f"{out}/turbid_hybrid.png", dpi=100)
json.dump(summary, open(f"{out}/summary.json", "w"), indent=1)
print(json.dumps(summary, indent=1))
