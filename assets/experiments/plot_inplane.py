"""In-plane curves of an experiment, one panel per incidence angle, machine direction (solid)
and cross direction (dashed), like the paper's figures.
    plot_inplane.py CURVES.csv OUT.png TITLE"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = list(csv.reader(open(sys.argv[1])))
header, data = rows[0], rows[1:]
exit_deg = [float(r[0]) for r in data]
curves = defaultdict(dict)
for i, name in enumerate(header):
    if i == 0 or name.endswith("_stderr"):
        continue
    theta, phi = name[1:].split("_p")
    curves[float(theta)][float(phi)] = [float(r[i]) for r in data]
thetas = sorted(curves)
fig, axes = plt.subplots(1, len(thetas), figsize=(3.2 * len(thetas), 3.2), squeeze=False)
for ax, theta in zip(axes[0], thetas):
    for phi, values in sorted(curves[theta].items()):
        style = "-" if phi == 0 else "--"
        label = "MD (phi 0)" if phi == 0 else ("CD (phi 90)" if phi == 90 else f"phi {phi:g}")
        ax.plot(exit_deg, values, style, label=label)
    ax.set_yscale("log")
    ax.set_title(f"{sys.argv[3]}: {theta:g} deg incidence", fontsize=8)
    ax.set_xlabel("exit angle (deg)", fontsize=8)
    ax.axvline(theta, color="gray", lw=0.5)
    ax.axvline(-theta, color="gray", lw=0.5, ls=":")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
axes[0][0].set_ylabel("BRDF (1/sr)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
