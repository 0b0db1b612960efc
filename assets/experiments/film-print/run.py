#!/usr/bin/python3
"""A 350 nm TiO2 film (n 2.3, coherent) over the printed coated sheet: the reflectance spectra
per incidence (interference fringes that move with the angle), the in-plane curve at 45 deg for
several wavelengths, and the printed page rendered with it (the film on the ink, plain paper
elsewhere), all in 16 wavelengths.
  ./folio experiment film-print [RAYS]"""
import json, os, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

bin_dir, out = sys.argv[1], sys.argv[2]
rays = sys.argv[3] if len(sys.argv) > 3 else None
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(os.path.dirname(here)))
os.makedirs(out, exist_ok=True)


def sim(name):
    cmd = [os.path.join(bin_dir, "folio-sim"), "run", os.path.join(here, name + ".model.json"), "-o",
           os.path.join(out, name + ".gbrdf"), "--report", os.path.join(out, name + ".json"), "--quiet"]
    if rays:
        cmd += ["--rays", rays]
    subprocess.run(cmd, check=True)
    return json.load(open(os.path.join(out, name + ".json")))


film = sim("film-print")
paper = sim("paper16")
wl = film["wavelengths_nm"]
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
for inc in film["incidences"]:
    a.plot(wl, inc["reflectance"], "o-", ms=3, label="%g deg" % inc["theta_deg"])
a.set_xlabel("wavelength (nm)")
a.set_ylabel("directional-hemispherical reflectance")
a.set_title("350 nm TiO2 film over the blue print: fringes move with the angle")
a.legend(fontsize=8)
csv = os.path.join(out, "film-print.slice45.csv")
subprocess.run([os.path.join(bin_dir, "folio-table"), "slice", os.path.join(out, "film-print.gbrdf"), "--wi", "45,0",
                "--step", "1", "-o", csv], check=True)
rows = [l.strip().split(",") for l in open(csv)]
head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
for k in (1, 4, 7, 10, 13, 16):
    b.semilogy([d[0] for d in data], [max(d[k], 1e-4) for d in data], label=head[k])
b.set_xlabel("exit angle (deg, + towards the mirror)")
b.set_ylabel("BRDF (1/sr)")
b.set_title("in-plane curve at 45 deg incidence")
b.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "film-print.png"), dpi=100)

scene = os.path.join(root, "assets", "scenes", "default")
subprocess.run([os.path.join(bin_dir, "folio-render"), os.path.join(scene, "page.gltf"), "--bind",
                "paper=%s,%s,%s" % (os.path.join(out, "paper16.gbrdf"), os.path.join(out, "film-print.gbrdf"),
                                    os.path.join(scene, "coverage.png")),
                "-o", os.path.join(out, "film-page.exr"), "--spp", "64", "--size", "960x640", "--quiet",
                "--report", os.path.join(out, "film-page.json")], check=True)
print("film-print: %s, %s, %s" % (os.path.join(out, "film-print.png"), csv, os.path.join(out, "film-page.png")))
print("  simulation %.1f s + %.1f s; mirror-side reflectance at 0 deg from %.3f to %.3f over %d-%d nm"
      % (film["seconds"], paper["seconds"], min(film["incidences"][0]["reflectance"]), max(film["incidences"][0]["reflectance"]),
         wl[0], wl[-1]))
