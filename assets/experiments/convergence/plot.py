"""Plots |error| and sigma against run time for the convergence study; prints the fitted slopes.

The Monte Carlo error must fall as t^(-1/2): the slope of log(rms error) and of log(sigma)
against log(seconds) is reported, and of both against log(rays).
"""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


rows = list(csv.DictReader(open(sys.argv[1])))
by_rays = defaultdict(list)
for r in rows:
    by_rays[int(r["rays"])].append(r)
rays = sorted(by_rays)
seconds = [sum(float(r["seconds"]) for r in by_rays[n]) / len(by_rays[n]) for n in rays]
rms = [math.sqrt(sum(float(r["abs_error"]) ** 2 for r in by_rays[n]) / len(by_rays[n])) for n in rays]
sigma = [sum(float(r["stderr"]) for r in by_rays[n]) / len(by_rays[n]) for n in rays]

print(f"slope of rms error vs rays: {slope(rays, rms):.3f} (expected -0.5)")
print(f"slope of sigma vs rays:     {slope(rays, sigma):.3f} (expected -0.5)")
print(f"slope of rms error vs time: {slope(seconds, rms):.3f}")
print(f"slope of sigma vs time:     {slope(seconds, sigma):.3f}")

fig, ax = plt.subplots(figsize=(6, 4.2))
ax.loglog(seconds, rms, "o-", label="rms |R - Scallan-Borch| over seeds")
ax.loglog(seconds, sigma, "s--", label="reported standard error")
ref = [sigma[-1] * math.sqrt(seconds[-1] / t) for t in seconds]
ax.loglog(seconds, ref, ":", color="gray", label=r"$\propto t^{-1/2}$")
for n, t, e in zip(rays, seconds, rms):
    ax.annotate(f"{n:g}", (t, e), textcoords="offset points", xytext=(4, 4), fontsize=7)
ax.set_xlabel("run time (s), 2 threads")
ax.set_ylabel("error in reflectance")
ax.set_title("Figure 3 sheet (10 layers, normal incidence): error vs time")
ax.legend(fontsize=8)
ax.grid(True, which="both", alpha=0.3)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print(f"wrote {sys.argv[2]}")
