"""The captured .gbrdf table against a closed form: a clear slab (n 1.5) on the white Lambertian
backing. In-plane curves from `folio-table slice` at a sampled (30 deg) and an interpolated
(45 deg) incidence beside `folio-sim theory white-slab` (the diffuse part; the mirror spike
R(theta_i) sits in the facet at +theta_i): the stored facet averages (`--lookup facets`, before)
and the default reconstruction (`--lookup smooth`, after), from the same capture.
    run.py BIN_DIR OUT_DIR [RAYS]"""
import csv
import io
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

bin_dir, out = sys.argv[1], sys.argv[2]
rays = sys.argv[3] if len(sys.argv) > 3 else "400000"
os.makedirs(out, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
model = os.path.join(here, "..", "..", "models", "slab-on-white.model.json")
table = os.path.join(out, "slab-on-white.gbrdf")
subprocess.run([os.path.join(bin_dir, "folio-sim"), "run", model, "-o", table, "--rays", rays, "--quiet",
                "--report", os.path.join(out, "report.json")], check=True)


def rows(text):
    return [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")][1:]


fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
for ax, lookup, title in ((axes[0], "facets", "stored facet averages (before)"),
                          (axes[1], "smooth", "default lookup: continuous, noise-aware (after)")):
    for theta, colour, kind in ((30, "C0", "sampled"), (45, "C3", "interpolated")):
        sl = subprocess.run([os.path.join(bin_dir, "folio-table"), "slice", table, "--wi", f"{theta},0", "--step",
                             "0.5", "--lookup", lookup], check=True, capture_output=True, text=True).stdout
        th = subprocess.run([os.path.join(bin_dir, "folio-sim"), "theory", "white-slab", "--ior", "1.5",
                             "--theta-deg", str(theta), "--step", "1"], check=True, capture_output=True,
                            text=True).stdout
        s, t = rows(sl), rows(th)
        ax.plot([float(r[0]) for r in s], [float(r[1]) for r in s], color=colour,
                label=f"table, {theta} deg ({kind} incidence)")
        ax.plot([float(r[0]) for r in t], [float(r[1]) for r in t], "--", color="k" if theta == 30 else "gray",
                label=f"closed form, {theta} deg")
        with open(os.path.join(out, f"slice_{lookup}_{theta}.csv"), "w") as f:
            f.write(sl)
    ax.set_ylim(0, 0.45)
    ax.set_xlabel("exit angle (deg; + mirror side, - light side)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower center")
    ax.grid(alpha=0.3)
axes[0].set_ylabel("BRDF (1/sr)")
fig.suptitle(f"Clear slab on the white backing, {rays} rays per incidence: table vs closed form (mirror facet clipped)",
             fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(out, "white_slab.png"), dpi=110)
print(f"wrote {out}/white_slab.png")
