#!/usr/bin/python3
"""RMSE against time for table and cosine sampling (reports of run.sh), as CSV and a plot.

The reference's own noise is removed: RMSE_true^2 = RMSE_measured^2 - rms(sigma_ref)^2. A line
RMSE = a t^-1/2 is fitted to each; at equal error the time ratio is (a_cosine / a_table)^2.
"""
import json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]
ref = json.load(open(os.path.join(out, "reference.json")))
ref_noise = ref["pixel_stderr_rms"]
rows, fits = [], {}
plt.figure(figsize=(6.4, 4.4))
for sampling, colour in (("table", "tab:blue"), ("cosine", "tab:orange")):
    r = json.load(open(os.path.join(out, sampling + ".json")))
    pts = [(p["seconds"], p["spp"], math.sqrt(max(p["rmse"] ** 2 - ref_noise ** 2, 1e-30))) for p in r["progress"]]
    for t, spp, e in pts:
        rows.append((sampling, spp, t, e))
    # slope of log rmse against log time, and a = rmse t^1/2 from the points past 4 spp
    late = [(math.log(t), math.log(e)) for t, spp, e in pts if spp >= 4]
    n = len(late)
    mx, my = sum(x for x, _ in late) / n, sum(y for _, y in late) / n
    slope = sum((x - mx) * (y - my) for x, y in late) / sum((x - mx) ** 2 for x, _ in late)
    a = math.exp(sum(y + 0.5 * x for x, y in late) / n)
    fits[sampling] = (slope, a)
    plt.loglog([p[0] for p in pts], [p[2] for p in pts], "o-", color=colour,
               label="%s sampling (slope %.2f)" % (sampling, slope))
ts = [rows[0][2], rows[-1][2]]
plt.loglog(ts, [fits["table"][1] * t ** -0.5 for t in ts], "k--", lw=0.8, label="t^-1/2")
ratio = (fits["cosine"][1] / fits["table"][1]) ** 2
plt.xlabel("render time (s)")
plt.ylabel("RMSE against the reference")
plt.title("Default page: error against run time\ncosine sampling needs %.2fx the time for equal error" % ratio)
plt.legend()
plt.grid(True, which="both", alpha=0.3)
plt.tight_layout()
plt.savefig(os.path.join(out, "convergence.png"), dpi=110)
with open(os.path.join(out, "convergence.csv"), "w") as f:
    f.write("sampling,spp,seconds,rmse\n")
    for row in rows:
        f.write("%s,%d,%.4f,%.6g\n" % row)
print("reference noise (rms pixel stderr) %.3g" % ref_noise)
for s, (slope, a) in fits.items():
    print("%s sampling: slope %.3f, RMSE x sqrt(t) = %.4g" % (s, slope, a))
print("time to equal error, cosine / table: %.2f" % ratio)
