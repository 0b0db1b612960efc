#!/usr/bin/python3
"""Plots folio-fit --compare CSV: the table's in-plane curve beside the fit's for every incidence
(the middle wavelength), into a PNG beside the CSV."""
import csv, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

path = sys.argv[1]
rows = list(csv.DictReader(open(path)))
tables = [k for k in rows[0] if k.startswith("table_")]
key = tables[len(tables) // 2]
wl = key[len("table_"):]
incs = []
for r in rows:
    inc = (float(r["theta_i"]), float(r["phi_i"]))
    if inc not in incs:
        incs.append(inc)
cols = min(4, len(incs))
nrows = math.ceil(len(incs) / cols)
fig, axes = plt.subplots(nrows, cols, figsize=(3.2 * cols, 2.6 * nrows), squeeze=False)
for ax, inc in zip(axes.flat, incs):
    sel = [r for r in rows if (float(r["theta_i"]), float(r["phi_i"])) == inc]
    x = [float(r["exit_deg"]) for r in sel]
    ax.semilogy(x, [max(float(r[key]), 1e-4) for r in sel], "k-", lw=1.2, label="table")
    ax.semilogy(x, [max(float(r["fit_" + wl]), 1e-4) for r in sel], "r--", lw=1.2, label="fit")
    ax.set_title("theta %g, phi %g" % inc, fontsize=9)
    ax.set_xlim(-90, 90)
    ax.tick_params(labelsize=7)
for ax in list(axes.flat)[len(incs):]:
    ax.axis("off")
axes[0][0].legend(fontsize=7)
fig.supxlabel("exit angle (deg, + towards the mirror)", fontsize=9)
fig.supylabel("BRDF at %s nm (1/sr)" % wl, fontsize=9)
fig.tight_layout()
out = os.path.splitext(path)[0] + ".png"
fig.savefig(out, dpi=100)
print(out)
