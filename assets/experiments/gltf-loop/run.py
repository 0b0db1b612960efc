#!/usr/bin/env python3
"""The glTF export's loop: the default sheet's table fitted (folio-fit --export-gltf), the default
page rendered with the table, with the fitted lobes and with the exported glTF material through
folio-render's own glTF path (--material), each against a long render of the table; a second
table render with another seed checks the noise model: a render's RMSE against the reference is
sqrt(bias^2 + s^2 + s_ref^2), s and s_ref the renders' own pixel standard errors (their reports'
pixel_stderr_rms), so the bias of the material, what is left beyond the noise, is
sqrt(RMSE^2 - s^2 - s_ref^2) -- about 0 for the second table render. The page is unprinted (the
glTF material has no print) and every render is spectral at the table's wavelengths.

  ./folio experiment gltf-loop [SPP] [REFERENCE_SPP]   -> out/experiments/gltf-loop/
"""
import json
import math
import os
import subprocess
import sys

bin_dir, out = sys.argv[1], sys.argv[2]
spp = int(sys.argv[3]) if len(sys.argv) > 3 else 256
ref_spp = int(sys.argv[4]) if len(sys.argv) > 4 else 1024
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
os.makedirs(out, exist_ok=True)
table = os.path.join(root, "assets/scenes/default/paper.gbrdf")
size = "480x320"


def run(*args):
    return subprocess.run(list(args), check=True, capture_output=True, text=True).stdout


fit, gltf = os.path.join(out, "paper.fit.json"), os.path.join(out, "paper.gltf")
print(run(os.path.join(bin_dir, "folio-fit"), table, "-o", fit, "--export-gltf", gltf).strip())
wavelengths = ",".join(f"{w:g}" for w in json.load(open(fit))["params"]["wavelengths_nm"])
render = os.path.join(bin_dir, "folio-render")
ref = os.path.join(out, "reference.exr")
common = ["--size", size, "--quiet", "--wavelengths", wavelengths]
run(render, "-o", ref, "--bind", f"paper={table}", "--spp", str(ref_spp), "--seed", "1",
    "--report", os.path.join(out, "reference.json"), *common)
ref_report = json.load(open(os.path.join(out, "reference.json")))
cases = {"table (seed 2)": ["--bind", f"paper={table}"],
         "fitted lobes (--fit)": ["--fit", f"paper={fit}"],
         "glTF material (--material)": ["--material", f"paper={gltf}"]}
s_ref = ref_report["pixel_stderr_rms"]
mean_ref = sum(ref_report["mean_rgb"]) / 3
rows = []
for name, args in cases.items():
    tag = name.split()[0].lower()
    exr = os.path.join(out, f"{tag}.exr")
    report = os.path.join(out, f"{tag}.json")
    run(render, "-o", exr, "--spp", str(spp), "--seed", "2", "--reference", ref, "--report", report, *args, *common)
    j = json.load(open(report))
    rmse, s = j["rmse_vs_reference"], j["pixel_stderr_rms"]
    b2 = rmse * rmse - s * s - s_ref * s_ref
    bias = math.sqrt(max(0.0, b2))
    rows.append((name, rmse, s, bias, b2, j["seconds"]))
    print(f"{name:28s} RMSE {rmse:.5f} (its noise {s:.5f}, the reference's {s_ref:.5f}): bias {bias:.5f} = "
          f"{100 * bias / mean_ref:.2f} % of the mean pixel ({j['seconds']:.1f} s, {spp} spp)", flush=True)
with open(os.path.join(out, "loop.json"), "w") as fh:
    json.dump({"spp": spp, "reference_spp": ref_spp, "size": size, "reference_seconds": ref_report["seconds"],
               "reference_pixel_stderr_rms": s_ref, "reference_mean": mean_ref,
               "rows": [{"render": r[0], "rmse_vs_reference": r[1], "pixel_stderr_rms": r[2], "bias": r[3],
                         "bias_squared": r[4], "bias_rel_mean": r[3] / mean_ref, "seconds": r[5]} for r in rows],
               "gltf": json.load(open(fit))["gltf"]}, fh, indent=2)

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np

imgs = [mpimg.imread(os.path.join(out, f"{n}.png"))[..., :3] for n in ("reference", "fitted", "gltf")]
fig, ax = plt.subplots(1, 4, figsize=(16, 3.2))
titles = ["table (reference)", "fitted lobes", "exported glTF material", "glTF - table (x4, grey = 0)"]
for a, im, t in zip(ax, imgs + [np.clip(0.5 + 4 * (imgs[2] - imgs[0]), 0, 1)], titles):
    a.imshow(im)
    a.set_title(t, fontsize=10)
    a.axis("off")
fig.tight_layout()
fig.savefig(os.path.join(out, "gltf_loop.png"), dpi=100)
print("wrote", os.path.join(out, "loop.json"), "and gltf_loop.png")
