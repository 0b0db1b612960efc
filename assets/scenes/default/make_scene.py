#!/usr/bin/python3
"""Writes the default printed-page scene (page.gltf) and its ink-coverage image (coverage.png).

The page is an A4 sheet (0.210 x 0.297 m) lying on a desk, its far corner curled up; its coarse
mesh is refined by Catmull-Clark at load time (extras.subdivide). A window-sized emissive panel
behind the page sends its reflection towards the camera, a dim sky fills in. The page material
"paper" binds the simulated tables by default (extras.folio_bind); `folio-render --bind` replaces
them. Run: /usr/bin/python3 assets/scenes/default/make_scene.py assets/scenes/default
"""
import math, os, sys, textwrap

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from scene_writer import Gltf, camera, grid, normals  # noqa: E402

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
W, H = 0.210, 0.297


def coverage_png(path):
    """Dark is ink: a headline, two columns of text and a picture (a halftone-like figure)."""
    fig = plt.figure(figsize=(2.10 * 4, 2.97 * 4), dpi=128)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_xlim(0, 1); ax.set_ylim(0, 1); ax.axis("off")
    ax.text(0.08, 0.93, "Folio", fontsize=84, weight="bold", va="top", family="serif")
    ax.text(0.08, 0.855, "How paper looks, from its fibres up", fontsize=26, va="top", family="serif", style="italic")
    ax.plot([0.08, 0.92], [0.82, 0.82], color="black", lw=3)
    text = ("Light enters the sheet, meets cell walls, coating pigment and ink, and leaves in directions "
            "that depend on the grain. A virtual goniospectrophotometer traces it through explicit models "
            "of the fibres and writes a table that a renderer samples. ") * 12
    lines = textwrap.wrap(text, 34)
    k = 0
    for col, x0 in enumerate((0.08, 0.52)):
        y = 0.79
        while y > 0.08 and k < len(lines):
            if not (col == 1 and y > 0.40):
                ax.text(x0, y, lines[k], fontsize=12, va="top", family="serif")
                k += 1
            y -= 0.021
    # The picture: the in-plane reflection of an oriented web, drawn as solid ink.
    pic = fig.add_axes([0.52, 0.43, 0.40, 0.35])
    xs = [i / 200 * 170 - 90 for i in range(201)]
    md = [0.3 + 3.0 * math.exp(-((x - 60) / 6) ** 2) for x in xs]
    cd = [0.3 + 1.2 * math.exp(-((x - 60) / 25) ** 2) + 0.4 * math.exp(-((x + 60) / 15) ** 2) for x in xs]
    pic.fill_between(xs, 0, md, color="black")
    pic.fill_between(xs, 0, cd, color="0.55")
    pic.set_xticks([-90, -45, 0, 45, 90]); pic.set_yticks([])
    for s in pic.spines.values():
        s.set_linewidth(2)
    fig.savefig(path, dpi=128, facecolor="white")
    plt.close(fig)


def page_point(u, v):
    # u across the page (x), v down the page (z towards the viewer). The far right corner curls up
    # and the whole sheet bows a little, as a page does that has been handled.
    x, z = (u - 0.5) * W, (v - 0.5) * H
    curl = max(0.0, (u - 0.55) / 0.45) ** 2 * max(0.0, (0.6 - v) / 0.6) ** 1.5
    y = 0.0015 + 0.004 * math.sin(math.pi * u) + 0.045 * curl
    return [x, y, z]


g = Gltf()
paper = g.material("paper", pbrMetallicRoughness={"baseColorFactor": [0.85, 0.85, 0.82, 1], "metallicFactor": 0,
                                                  "roughnessFactor": 0.9},
                   extras={"folio_bind": "paper.gbrdf,inked.gbrdf,coverage.png"})
desk = g.material("desk", pbrMetallicRoughness={"baseColorFactor": [0.36, 0.22, 0.12, 1], "metallicFactor": 0,
                                                "roughnessFactor": 0.45})
mug = g.material("mug", pbrMetallicRoughness={"baseColorFactor": [0.12, 0.25, 0.55, 1], "metallicFactor": 0,
                                              "roughnessFactor": 0.25})
steel = g.material("steel", pbrMetallicRoughness={"baseColorFactor": [0.9, 0.9, 0.92, 1], "metallicFactor": 1,
                                                  "roughnessFactor": 0.3})
window = g.material("window", pbrMetallicRoughness={"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0},
                    emissiveFactor=[1.0, 0.96, 0.9], extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 6.0}})

pos, uv, idx = grid(8, 10, page_point)
g.mesh("page", pos, normals(pos, idx), uv, idx, paper, extras={"subdivide": 3})

pos, uv, idx = grid(1, 1, lambda u, v: [(u - 0.5) * 2.4, 0.0, (v - 0.5) * 1.6 - 0.3])
g.mesh("desk", pos, normals(pos, idx), uv, idx, desk)

# A mug: an open cylinder (side walls, inside and out) with a bottom, beside the page.
def cylinder(r, h, cx, cz, n=48):
    pos, idx = [], []
    for k in range(n + 1):
        a = 2 * math.pi * k / n
        pos += [cx + r * math.cos(a), 0.0, cz + r * math.sin(a), cx + r * math.cos(a), h, cz + r * math.sin(a)]
    for k in range(n):
        a, b, c, d = 2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 3
        idx += [a, b, d, a, d, c]
    return pos, idx
pos, idx = cylinder(0.04, 0.095, 0.19, -0.09)
g.mesh("mug", pos, normals(pos, idx), None, idx, mug)
pos, idx = cylinder(0.037, 0.094, 0.19, -0.09)
g.mesh("mug-inside", pos, [-x for x in normals(pos, idx)], None, [i for t in range(0, len(idx), 3) for i in (idx[t], idx[t + 2], idx[t + 1])], mug)
# A pen: a thin steel cylinder lying on the desk.
pen_pos, pen_idx = [], []
for k in range(17):
    a = 2 * math.pi * k / 16
    for x in (-0.07, 0.07):
        pen_pos += [x, 0.004 + 0.004 * math.sin(a), 0.004 * math.cos(a)]
for k in range(16):
    a, b, c, d = 2 * k, 2 * k + 1, 2 * k + 2, 2 * k + 3
    pen_idx += [a, d, b, a, c, d]
ca, sa = math.cos(0.5), math.sin(0.5)
g.mesh("pen", pen_pos, normals(pen_pos, pen_idx), None, pen_idx, steel,
       matrix=[ca, 0, -sa, 0, 0, 1, 0, 0, sa, 0, ca, 0, -0.17, 0, 0.11, 1])

# The window: a 0.6 x 0.45 m panel behind the page, facing it, so the camera sees its reflection.
wx = lambda u, v: [(u - 0.5) * 0.6, 0.0, (v - 0.5) * 0.45]
pos, uv, idx = grid(1, 1, wx)
tilt = math.radians(62)
c, s = math.cos(tilt), math.sin(tilt)
g.mesh("window", pos, normals(pos, idx), uv, idx, window,
       matrix=[1, 0, 0, 0, 0, -c, s, 0, 0, -s, -c, 0, 0.0, 0.42, -0.62, 1])

# The camera: above the desk, in front of the page, looking down at it at about 40 degrees.
camera(g, [0.0, 0.33, 0.36], [0.0, 0.0, -0.01], 0.72, 1.5)

g.write(os.path.join(out, "page.gltf"))
coverage_png(os.path.join(out, "coverage.png"))
print("wrote", os.path.join(out, "page.gltf"), "and", os.path.join(out, "coverage.png"))
