#!/usr/bin/python3
"""Writes the window scene (window.gltf) and its two coverage images (front.png, back.png).

An A4 sheet printed on both sides is held up against a bright window: the camera, in the room,
sees the sheet's front (a headline and text) and, through the sheet, the print on its back (a
large figure and its caption), mirrored, as anyone holding a printed page to the light does. The
room is dim; the window, a large emissive panel a hand's width behind the sheet, lights it from
behind. The sheet material binds its tables by default: extras.folio_bind for the front and
extras.folio_bind_back for the back (two-sided tables, capture.sides "both"; the back binding's
tables are read from their fronts: the sheet turned over, printed on top). Both images are read
at the same texture coordinates, so the back's reads mirrored from the front.
Run: /usr/bin/python3 assets/scenes/window/make_scene.py assets/scenes/window
"""
import math, os, sys, textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.patches
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from scene_writer import Gltf, camera, grid, normals  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
W, H = 0.210, 0.297


def figure():
    fig = plt.figure(figsize=(2.10 * 3, 2.97 * 3), dpi=128)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_xlim(0, 1); ax.set_ylim(0, 1); ax.axis("off")
    return fig, ax


def front_png(path):
    """The front: a headline and two columns of text over the upper half, a rule, more text."""
    fig, ax = figure()
    ax.text(0.08, 0.94, "Show-through", fontsize=46, weight="bold", va="top", family="serif")
    ax.plot([0.08, 0.92], [0.86, 0.86], color="black", lw=3)
    text = ("Held to the light, a sheet shows what is printed on its back: the light that passes "
            "through the paper is filtered by the ink on the far side. ") * 20
    lines = textwrap.wrap(text, 30)
    k = 0
    for x0 in (0.08, 0.52):
        y = 0.83
        while y > 0.06 and k < len(lines):
            ax.text(x0, y, lines[k], fontsize=10, va="top", family="serif")
            k += 1
            y -= 0.026
    fig.savefig(path, dpi=128, facecolor="white")
    plt.close(fig)


def back_png(path):
    """The back: a large solid figure (a disc with the letter R cut out of it) and a caption, laid
    out as the back reads when the sheet is turned over -- so, at the front's texture
    coordinates, mirrored left to right."""
    fig, ax = figure()
    ax.add_patch(matplotlib.patches.Ellipse((0.5, 0.56), 0.6, 0.6 * W / H, color="black"))
    ax.text(0.5, 0.56, "R", fontsize=170, weight="bold", color="white", ha="center", va="center", family="sans-serif")
    ax.text(0.5, 0.16, "the back of the sheet", fontsize=26, ha="center", va="center", family="serif", style="italic")
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, ::-1, :3]  # mirrored left to right
    plt.close(fig)
    plt.imsave(path, np.ascontiguousarray(pixels))


def sheet_point(u, v):
    # u across the sheet (x), v down it (y falling); the sheet stands upright facing the camera
    # (+z), bowed a little as a sheet held at its edges is.
    x, y = (u - 0.5) * W, (0.5 - v) * H + 0.2
    z = 0.012 * math.sin(math.pi * u) - 0.006 * math.sin(math.pi * v)
    return [x, y, z]


g = Gltf(environment_color=(0.8, 0.8, 0.85), environment_strength=0.12)
sheet = g.material("sheet", pbrMetallicRoughness={"baseColorFactor": [0.85, 0.85, 0.82, 1], "metallicFactor": 0,
                                                  "roughnessFactor": 0.9},
                   extras={"folio_bind": "paper.gbrdf,inked.gbrdf,front.png",
                           "folio_bind_back": "paper.gbrdf,inked.gbrdf,back.png"})
window = g.material("window", pbrMetallicRoughness={"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0},
                    emissiveFactor=[1.0, 0.97, 0.92], extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 3.0}})
frame = g.material("frame", pbrMetallicRoughness={"baseColorFactor": [0.75, 0.74, 0.7, 1], "metallicFactor": 0,
                                                  "roughnessFactor": 0.6})

pos, uv, idx = grid(8, 10, sheet_point)
g.mesh("sheet", pos, normals(pos, idx), uv, idx, sheet, extras={"subdivide": 2})
# The window: 0.9 x 0.7 m, 0.12 m behind the sheet, facing the room (+z); its frame around it.
pos, uv, idx = grid(1, 1, lambda u, v: [(u - 0.5) * 0.9, 0.2 + (0.5 - v) * 0.7, -0.12])
g.mesh("window", pos, normals(pos, idx), uv, idx, window)
for name, (x0, x1, y0, y1) in {"frame-left": (-0.55, -0.45, -0.25, 0.65), "frame-right": (0.45, 0.55, -0.25, 0.65),
                               "frame-top": (-0.55, 0.55, 0.55, 0.65), "frame-bottom": (-0.55, 0.55, -0.25, -0.15)}.items():
    pos, uv, idx = grid(1, 1, lambda u, v, x0=x0, x1=x1, y0=y0, y1=y1: [x0 + u * (x1 - x0), y1 - v * (y1 - y0), -0.119])
    g.mesh(name, pos, normals(pos, idx), uv, idx, frame)

camera(g, [0.06, 0.24, 0.42], [0.0, 0.2, 0.0], 0.75, 1.5)
g.write(os.path.join(out, "window.gltf"))
front_png(os.path.join(out, "front.png"))
back_png(os.path.join(out, "back.png"))
print("wrote", os.path.join(out, "window.gltf"), "front.png and back.png")
