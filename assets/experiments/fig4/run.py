"""Figure 4 of Schramm & Meyer: formation lowers reflectance. Uniform layers against sheets of
50 x 50 um cells whose layer counts are Gaussian (sigma 3) or Poisson distributed, with Eq. 5
(realised histogram) and Eq. 6 (Poisson) from theory. Normal incidence, 670 nm.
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


def stack_r(n):
    return fr.theory_sb(bin_dir, layers=n, ior=1.56, thickness_um=5, absorption_per_um=0.002,
                        theta_deg=0, polarization="s")["reflectance"]


r_of = {n: stack_r(n) for n in range(0, 80)}
rows = []
for mean in [1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20]:
    uniform = fr.simulate(bin_dir, fr.layers_model(mean), rays=rays, seed=mean)["incidences"][0]
    for dist in ("gaussian", "poisson"):
        model = fr.layers_model(mean, tile=1000)
        comp = {"type": "formation", "mean_layers": mean, "distribution": dist, "cell_um": 50,
                "material": "cellulose", "thickness_um": 5, "gap_um": 5}
        if dist == "gaussian":
            comp["sigma"] = 3
        model["sample"]["components"] = [comp]
        r = fr.simulate(bin_dir, model, rays=rays, seed=100 + mean)
        inc = r["incidences"][0]
        fractions = r["components"][0]["fractions"]
        eq5 = sum(f * r_of[k] for k, f in enumerate(fractions) if k > 0)
        eq6 = fr.theory_sb(bin_dir, formation="poisson", mean_layers=mean, ior=1.56, thickness_um=5,
                           absorption_per_um=0.002, theta_deg=0)["reflectance"]
        rows.append({"mean_layers": mean, "distribution": dist,
                     "realised_mean": r["components"][0]["mean_layers"],
                     "reflectance": inc["reflectance"][0], "stderr": inc["reflectance_stderr"][0],
                     "eq5": eq5, "eq6": eq6, "uniform": uniform["reflectance"][0],
                     "uniform_stderr": uniform["reflectance_stderr"][0], "uniform_theory": r_of[mean]})
with open(os.path.join(out, "fig4.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)

fig, ax = plt.subplots(figsize=(6, 4.2))
means = sorted({r["mean_layers"] for r in rows})
uni = [next(r for r in rows if r["mean_layers"] == m) for m in means]
ax.plot(means, [r["uniform_theory"] for r in uni], "-", color="k", label="uniform, Eq. 4")
ax.errorbar(means, [r["uniform"] for r in uni], yerr=[4 * r["uniform_stderr"] for r in uni], fmt="D",
            ms=4, color="k", label="uniform, folio-sim")
for dist, colour in (("gaussian", "C3"), ("poisson", "C0")):
    sel = [r for r in rows if r["distribution"] == dist]
    # At the realised mean: clamping negative Gaussian draws to 0 raises the mean of thin sheets.
    ax.errorbar([r["realised_mean"] for r in sel], [r["reflectance"] for r in sel],
                yerr=[4 * r["stderr"] for r in sel], fmt="o", ms=4, color=colour,
                label=f"{dist} formation, folio-sim (at realised mean)")
    ax.plot([r["realised_mean"] for r in sel], [r["eq5"] for r in sel], "--", color=colour,
            label=f"{dist}: Eq. 5 with the realised histogram")
pois = [r for r in rows if r["distribution"] == "poisson"]
ax.plot([r["mean_layers"] for r in pois], [r["eq6"] for r in pois], ":", color="C0", label="Eq. 6 (Poisson)")
ax.set_xlabel("(average) number of layers")
ax.set_ylabel("reflectance")
ax.set_title("Figure 4: formation lowers reflectance")
ax.legend(fontsize=7)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig4.png"), dpi=120)
print(f"fig4: wrote {out}/fig4.png")
