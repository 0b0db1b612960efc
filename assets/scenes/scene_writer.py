"""The small glTF 2.0 writer the scene scripts share: meshes with normals and texture coordinates
in one embedded buffer, materials, nodes, a camera looking from an eye at a target."""
import base64, json, math, struct


class Gltf:
    def __init__(self, environment_color=(0.55, 0.62, 0.75), environment_strength=0.35):
        self.j = {"asset": {"version": "2.0", "generator": "folio make_scene.py"}, "scene": 0,
                  "scenes": [{"nodes": [], "extras": {"environment_color": list(environment_color),
                                                      "environment_strength": environment_strength}}],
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


def camera(g, eye, target, yfov, aspect):
    """A perspective camera at eye looking at target, y up."""
    f = [target[i] - eye[i] for i in range(3)]
    l = math.sqrt(sum(x * x for x in f)); f = [x / l for x in f]
    r = [f[1] * 0 - f[2] * 1, f[2] * 0 - f[0] * 0, f[0] * 1 - f[1] * 0]
    l = math.sqrt(sum(x * x for x in r)); r = [x / l for x in r]
    u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]]
    g.j["cameras"].append({"type": "perspective", "perspective": {"yfov": yfov, "aspectRatio": aspect, "znear": 0.01}})
    g.node({"name": "camera", "camera": len(g.j["cameras"]) - 1, "matrix": r + [0] + u + [0] + [-x for x in f] + [0] + eye + [1]})
