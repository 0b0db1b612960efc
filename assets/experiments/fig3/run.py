"""Figure 3 of Schramm & Meyer: reflectance against the number of layers, simulation (points with
4-sigma bars) against Scallan-Borch Eq. 1-4 (line). Normal incidence, ior 1.56, 5 um walls,
absorption 0.002/um, plus the oblique stack of plates at 60 deg for s and p.
    run.py BIN_DIR OUT_DIR [RAYS]"""
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import folio_runner as fr  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

bin_dir, out = sys.argv[1], sys.argv[2]
rays = int(sys.argv[3]) if len(sys.argv) > 3 else 100000
os.makedirs(out, exist_ok=True)
counts = [1, 2, 3, 4, 5, 7, 10, 15, 20, 25, 30, 40, 50]
rows = []
for n in counts:
    for pol, theta in (("unpolarized", 0), ("s", 60), ("p", 60)):
        r = fr.simulate(bin_dir, fr.layers_model(n, theta=(theta,), polarization=pol), rays=rays, seed=n)
        inc = r["incidences"][0]
        t = fr.theory_sb(bin_dir, layers=n, ior=1.56, thickness_um=5, absorption_per_um=0.002,
                         theta_deg=theta, polarization=pol)
        rows.append({"layers": n, "polarization": pol, "theta_deg": theta,
                     "reflectance": inc["reflectance"][0], "stderr": inc["reflectance_stderr"][0],
                     "theory": t["reflectance"], "seconds": r["seconds"]})
with open(os.path.join(out, "fig3.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)

fig, ax = plt.subplots(figsize=(6, 4.2))
for (pol, theta), colour in ((("unpolarized", 0), "C0"), (("s", 60), "C1"), (("p", 60), "C2")):
    sel = [r for r in rows if r["polarization"] == pol and r["theta_deg"] == theta]
    ax.plot([r["layers"] for r in sel], [r["theory"] for r in sel], "-", color=colour,
            label=f"Scallan-Borch, {theta} deg {pol}")
    ax.errorbar([r["layers"] for r in sel], [r["reflectance"] for r in sel],
                yerr=[4 * r["stderr"] for r in sel], fmt="D", ms=4, color=colour, capsize=2,
                label=f"folio-sim, {theta} deg {pol}")
worst = max(abs(r["reflectance"] - r["theory"]) / r["stderr"] for r in rows)
ax.set_xlabel("number of layers n")
ax.set_ylabel("reflectance")
ax.set_title(f"Figure 3: {rays} rays per point; worst deviation {worst:.1f} sigma")
ax.legend(fontsize=7)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig3.png"), dpi=120)
print(f"fig3: {len(rows)} points, worst deviation {worst:.2f} sigma; wrote {out}/fig3.png")
