#!/usr/bin/env python3
"""How faithful a table is between its samples, as curves: a Lambert + GGX capture against the
analytic BRDF at 10^4 random direction pairs below 80 deg (folio_table_accuracy, section 4), RMS
relative error against the number of sampled incidences (3, 5, 7, 10, spread over 0-80 deg) and
against the rays per incidence (30 000 ... 10^6), for the four lookups of the same rays.

  ./folio experiment table-accuracy [--plot-only]
      -> out/experiments/table-accuracy/{lambert_ggx.csv,table_accuracy.txt,table_accuracy.png}
  (--plot-only: plot the CSV already there; folio_table_accuracy takes about 3 minutes)
"""
import csv
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

bin_dir, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
path = os.path.join(out, "lambert_ggx.csv")
if "--plot-only" not in sys.argv[3:]:
    subprocess.run([os.path.join(bin_dir, "folio_table_accuracy"), "--lambert-ggx-csv", path], check=True,
                   stdout=open(os.path.join(out, "table_accuracy.txt"), "w"))
rows = list(csv.DictReader(open(path)))
lookups = ["facets", "continuous", "smooth", "reciprocal"]
colours = {"facets": "C7", "continuous": "C0", "smooth": "C3", "reciprocal": "C2"}
labels = {"facets": "facets (stored averages)", "continuous": "continuous", "smooth": "smooth (default)",
          "reciprocal": "reciprocal"}


def rms(lookup, incidences, rays):
    for r in rows:
        if r["lookup"] == lookup and int(r["incidences"]) == incidences and int(r["rays"]) == rays:
            return 100 * float(r["rms_rel"])
    raise KeyError((lookup, incidences, rays))


counts = sorted({int(r["incidences"]) for r in rows})
ray_counts = sorted({int(r["rays"]) for r in rows})
fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
for lookup in lookups:
    for rays, style in ((ray_counts[0], "--"), (ray_counts[-1], "-")):
        axes[0].plot(counts, [rms(lookup, n, rays) for n in counts], style, marker="o", color=colours[lookup],
                     label=f"{labels[lookup]}, {rays:,} rays".replace(",", " "))
    axes[1].plot(ray_counts, [rms(lookup, counts[-1], r) for r in ray_counts], "-", marker="o",
                 color=colours[lookup], label=labels[lookup])
axes[0].set_xlabel("sampled incidences (0 ... 80 deg)")
axes[0].set_ylabel("RMS relative error at 10^4 random pairs (%)")
axes[0].set_xticks(counts)
axes[0].set_title("against the incidences sampled")
axes[1].set_xscale("log")
axes[1].set_yscale("log")
axes[1].set_xlabel("rays per incidence")
axes[1].set_title(f"against rays, {counts[-1]} incidences")
# 1/sqrt(N) from the first point of the default lookup, for the eye.
r0, e0 = ray_counts[0], rms("smooth", counts[-1], ray_counts[0])
axes[1].plot(ray_counts, [e0 * (r0 / r) ** 0.5 for r in ray_counts], ":", color="k", label="1/sqrt(N)")
for ax in axes:
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.tick_params(axis="y", which="minor", labelsize=7)
    ax.grid(alpha=0.3, which="both")
axes[0].legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.15))
axes[1].legend(fontsize=7, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.15))
fig.suptitle("Lambert + GGX capture against the analytic BRDF")
fig.tight_layout()
fig.savefig(os.path.join(out, "table_accuracy.png"), dpi=110)
print("wrote", path, "and", os.path.join(out, "table_accuracy.png"))
