#!/usr/bin/env python3
"""What survives the RGL measured-BSDF format: the shipped tables exported at a sweep of
resolutions, each file read back and compared with its table at 10^4 random direction pairs
below 80 deg (folio-table export's own report), with the file sizes and export times.

  ./folio experiment rgl-export            -> out/experiments/rgl-export/{fidelity.csv,rgl_fidelity.png}
"""
import csv
import json
import os
import subprocess
import sys

bin_dir, out = sys.argv[1], sys.argv[2]
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
os.makedirs(out, exist_ok=True)
tables = {"paper": "assets/scenes/default/paper.gbrdf", "inked": "assets/scenes/default/inked.gbrdf"}
resolutions = [8, 12, 16, 24, 32, 48, 64, 96]
rows = []
for name, rel in tables.items():
    for n in resolutions:
        path = os.path.join(out, f"{name}_{n}.bsdf")
        report = json.loads(subprocess.run(
            [os.path.join(bin_dir, "folio-table"), "export", os.path.join(root, rel), "-o", path,
             "--resolution", str(n), "--json"], check=True, capture_output=True, text=True).stdout)
        f = report["fidelity"]
        row = {"table": name, "resolution": n, "theta_count": report["theta_count"], "bytes": report["bytes"],
               "table_bytes": report["table_bytes"], "export_seconds": round(report["export_seconds"], 3),
               "rms_rel": f["rms_rel"], "median_abs_rel": f["median_abs_rel"], "p90_abs_rel": f["p90_abs_rel"],
               "retro_rms_rel": f["retro_rms_rel"], "mirror_rms_rel": f["mirror_rms_rel"]}
        rows.append(row)
        print(f"{name} {n:3d}: {row['bytes'] / 1e6:7.2f} MB in {row['export_seconds']:.2f} s; RMS "
              f"{100 * row['rms_rel']:.2f} %, median {100 * row['median_abs_rel']:.2f} %, retro "
              f"{100 * row['retro_rms_rel']:.1f} %, mirror {100 * row['mirror_rms_rel']:.2f} %", flush=True)
        os.remove(path)
with open(os.path.join(out, "fidelity.csv"), "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for name, style in (("paper", "-"), ("inked", "--")):
    r = [x for x in rows if x["table"] == name]
    n = [x["resolution"] for x in r]
    for key, label, colour in (("rms_rel", "RMS", "C0"), ("median_abs_rel", "median", "C1"),
                               ("retro_rms_rel", "retro", "C3"), ("mirror_rms_rel", "mirror", "C2")):
        a.loglog(n, [100 * x[key] for x in r], style, marker="o", ms=3, color=colour, label=f"{name}: {label}")
    b.loglog([x["bytes"] / 1e6 for x in r], [100 * x["rms_rel"] for x in r], style, marker="o", ms=3,
             label=f"{name} (table {r[0]['table_bytes'] / 1e6:.2f} MB)")
a.set_xlabel("--resolution (grid nodes a side; theta_i nodes = resolution + 1)")
a.set_ylabel("relative difference to the table (%)")
a.set_title("RGL file against its table, 10^4 pairs below 80 deg")
a.legend(fontsize=7, ncol=2)
a.grid(True, which="both", alpha=0.3)
b.set_xlabel("file size (MB)")
b.set_ylabel("RMS relative difference (%)")
b.set_title("fidelity against size")
b.legend(fontsize=8)
b.grid(True, which="both", alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(out, "rgl_fidelity.png"), dpi=110)
print("wrote", os.path.join(out, "fidelity.csv"), "and rgl_fidelity.png")
