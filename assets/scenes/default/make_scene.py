#!/usr/bin/python3
"""Writes the default printed-page scene (page.gltf) and its ink-coverage image (coverage.png).

The page is an A4 sheet (0.210 x 0.297 m) lying on a desk, its far corner curled up; its coarse
mesh is refined by Catmull-Clark at load time (extras.subdivide). A window-sized emissive panel
behind the page sends its reflection towards the camera, a dim sky fills in. The page material
"paper" binds the simulated tables by default (extras.folio_bind); `folio-render --bind` replaces
them. Run: /usr/bin/python3 assets/scenes/default/make_scene.py assets/scenes/default
"""
import base64, json, math, os, struct, sys, textwrap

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


class Gltf:
    def __init__(self):
        self.j = {"asset": {"version": "2.0", "generator": "folio make_scene.py"}, "scene": 0,
                  "scenes": [{"nodes": [], "extras": {"environment_color": [0.55, 0.62, 0.75],
                                                      "environment_strength": 0.35}}],
                  "nodes": [], "meshes": [], "materials": [], "accessors": [], "bufferViews": [],
                  "cameras": [], "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_specular"]}
        self.bin = bytearray()

    def view(self, data):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.j["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)})
        self.bin += data
        return len(self.j["bufferViews"]) - 1

    def accessor(self, values, kind, comp=5126):
        n = {"VEC3": 3, "VEC2": 2, "SCALAR": 1}[kind]
        fmt = "<%d%s" % (len(values), "f" if comp == 5126 else "I")
        a = {"bufferView": self.view(struct.pack(fmt, *values)), "componentType": comp, "count": len(values) // n, "type": kind}
        if kind == "VEC3":
            a["min"] = [min(values[i::3]) for i in range(3)]
            a["max"] = [max(values[i::3]) for i in range(3)]
        self.j["accessors"].append(a)
        return len(self.j["accessors"]) - 1

    def material(self, name, **m):
        self.j["materials"].append(dict(name=name, **m))
        return len(self.j["materials"]) - 1

    def mesh(self, name, pos, nrm, uv, idx, material, extras=None, matrix=None):
        attrs = {"POSITION": self.accessor(pos, "VEC3"), "NORMAL": self.accessor(nrm, "VEC3")}
        if uv:
            attrs["TEXCOORD_0"] = self.accessor(uv, "VEC2")
        m = {"name": name, "primitives": [{"attributes": attrs, "indices": self.accessor(idx, "SCALAR", 5125),
                                           "material": material, "mode": 4}]}
        if extras:
            m["extras"] = extras
        self.j["meshes"].append(m)
        node = {"name": name, "mesh": len(self.j["meshes"]) - 1}
        if matrix:
            node["matrix"] = matrix
        self.node(node)

    def node(self, n):
        self.j["nodes"].append(n)
        self.j["scenes"][0]["nodes"].append(len(self.j["nodes"]) - 1)

    def write(self, path):
        self.j["buffers"] = [{"byteLength": len(self.bin),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        with open(path, "w") as f:
            json.dump(self.j, f, indent=1)


def grid(nu, nv, point):
    """A quad grid as triangle pairs (the order subdivision merges back into quads)."""
    pos, uv, idx = [], [], []
    for j in range(nv + 1):
        for i in range(nu + 1):
            u, v = i / nu, j / nv
            pos += point(u, v)
            uv += [u, v]
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i
            b, c, d = a + 1, a + nu + 1, a + nu + 2
            idx += [a, c, d, a, d, b]
    return pos, uv, idx


def normals(pos, idx):
    n = [0.0] * len(pos)
    for t in range(0, len(idx), 3):
        a, b, c = idx[t:t + 3]
        p = [pos[3 * k:3 * k + 3] for k in (a, b, c)]
        e1 = [p[1][i] - p[0][i] for i in range(3)]
        e2 = [p[2][i] - p[0][i] for i in range(3)]
        cr = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        for k in (a, b, c):
            for i in range(3):
                n[3 * k + i] += cr[i]
    for k in range(0, len(n), 3):
        l = math.sqrt(sum(x * x for x in n[k:k + 3])) or 1.0
        n[k:k + 3] = [x / l for x in n[k:k + 3]]
    return n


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
eye, target = [0.0, 0.33, 0.36], [0.0, 0.0, -0.01]
f = [target[i] - eye[i] for i in range(3)]
l = math.sqrt(sum(x * x for x in f)); f = [x / l for x in f]
r = [f[1] * 0 - f[2] * 1, f[2] * 0 - f[0] * 0, f[0] * 1 - f[1] * 0]
l = math.sqrt(sum(x * x for x in r)); r = [x / l for x in r]
u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
g.j["cameras"].append({"type": "perspective", "perspective": {"yfov": 0.72, "aspectRatio": 1.5, "znear": 0.01}})
g.node({"name": "camera", "camera": 0, "matrix": r + [0] + u + [0] + [-x for x in f] + [0] + eye + [1]})

g.write(os.path.join(out, "page.gltf"))
coverage_png(os.path.join(out, "coverage.png"))
print("wrote", os.path.join(out, "page.gltf"), "and", os.path.join(out, "coverage.png"))
