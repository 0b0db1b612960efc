"""Error against run time on van de Hulst's slab: |R - 0.09739| and |T - 0.66096| with the
reported standard errors, log-log, and the 1/sqrt(t) slope through the first error bar.
    plot.py CONVERGENCE.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REFERENCE = {"R": 0.09739, "T": 0.66096}  # van de Hulst (1980), the slab of MCML's manual
rows = [r for r in csv.DictReader(open(sys.argv[1]))]
t = [float(r["seconds"]) for r in rows]
fig, ax = plt.subplots(figsize=(5, 3.6))
for key, colour in (("R", "C0"), ("T", "C1")):
    err = [abs(float(r[key]) - REFERENCE[key]) for r in rows]
    sig = [float(r[key + "_stderr"]) for r in rows]
    ax.loglog(t, sig, "o-", color=colour, label=f"{key}: reported standard error")
    ax.loglog(t, err, "x", color=colour, label=f"{key}: |simulated - tabulated|")
    ax.loglog(t, [sig[0] * (t[0] / x) ** 0.5 for x in t], ":", color=colour, lw=1)
rate = float(rows[-1]["photons_per_second"])
ax.set_xlabel("run time (s, one thread)")
ax.set_ylabel("error")
ax.set_title(f"turbid slab (van de Hulst): error against run time\n{rate / 1e6:.2f} M photons/s; dotted: 1/sqrt(t)",
             fontsize=9)
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
