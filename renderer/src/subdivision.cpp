#include "folio/render/subdivision.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <memory>

#include "folio/error.h"

namespace folio::render {
namespace {

using namespace OpenSubdiv;

// Primvar buffers for Far::PrimvarRefiner: Clear and AddWithWeight are all it needs.
struct Point3 {
    double x = 0, y = 0, z = 0;
    void Clear(void* = nullptr) { x = y = z = 0; }
    void AddWithWeight(const Point3& s, float weight) {
        const double w = weight;
        x += w * s.x;
        y += w * s.y;
        z += w * s.z;
    }
};
struct Point2 {
    double u = 0, v = 0;
    void Clear(void* = nullptr) { u = v = 0; }
    void AddWithWeight(const Point2& s, float weight) {
        const double w = weight;
        u += w * s.u;
        v += w * s.v;
    }
};

// Faces of the control mesh: consecutive triangles (u, v, w) and (v, u, x) that share the edge
// u-v in opposite directions become the quad (v, w, u, x).
void control_faces(const MeshDesc& mesh, std::vector<int>& sizes, std::vector<Far::Index>& verts) {
    const auto& t = mesh.triangles;
    for (size_t i = 0; i < t.size(); ++i) {
        bool merged = false;
        if (i + 1 < t.size()) {
            for (int e = 0; e < 3 && !merged; ++e) {
                const uint32_t u = t[i][e], v = t[i][(e + 1) % 3], w = t[i][(e + 2) % 3];
                for (int f = 0; f < 3 && !merged; ++f) {
                    if (t[i + 1][f] != v || t[i + 1][(f + 1) % 3] != u) continue;
                    const uint32_t x = t[i + 1][(f + 2) % 3];
                    if (x == w) continue;
                    sizes.push_back(4);
                    for (uint32_t q : {v, w, u, x})
                        verts.push_back(static_cast<Far::Index>(q));
                    merged = true;
                }
            }
        }
        if (merged) {
            ++i;
            continue;
        }
        sizes.push_back(3);
        for (uint32_t q : t[i])
            verts.push_back(static_cast<Far::Index>(q));
    }
}

}  // namespace

void subdivide_catmull_clark(MeshDesc& mesh, int levels) {
    if (levels <= 0) return;
    if (levels > kMaxSubdivisionLevels)
        throw Error("mesh \"" + mesh.name + "\": at most " + std::to_string(kMaxSubdivisionLevels) +
                    " subdivision levels");
    std::vector<int> sizes;
    std::vector<Far::Index> verts;
    control_faces(mesh, sizes, verts);

    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    Far::TopologyDescriptor desc;
    desc.numVertices = static_cast<int>(mesh.positions.size());
    desc.numFaces = static_cast<int>(sizes.size());
    desc.numVertsPerFace = sizes.data();
    desc.vertIndicesPerFace = verts.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    std::unique_ptr<Far::TopologyRefiner> refiner(
        Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    if (!refiner)
        throw Error("mesh \"" + mesh.name + "\": OpenSubdiv cannot refine this topology (non-manifold?)");
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));

    const size_t total = static_cast<size_t>(refiner->GetNumVerticesTotal());
    std::vector<Point3> p(total);
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        p[i] = {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z};
    const bool has_uv = !mesh.uvs.empty();
    std::vector<Point2> uv(has_uv ? total : 0);
    for (size_t i = 0; has_uv && i < mesh.uvs.size(); ++i)
        uv[i] = {mesh.uvs[i][0], mesh.uvs[i][1]};

    Far::PrimvarRefiner primvar(*refiner);
    size_t offset = 0;
    for (int level = 1; level <= levels; ++level) {
        const size_t n_prev = static_cast<size_t>(refiner->GetLevel(level - 1).GetNumVertices());
        Point3* p_src = &p[offset];
        Point3* p_dst = &p[offset + n_prev];
        primvar.Interpolate(level, p_src, p_dst);
        if (has_uv) {
            Point2* uv_src = &uv[offset];
            Point2* uv_dst = &uv[offset + n_prev];
            primvar.InterpolateVarying(level, uv_src, uv_dst);
        }
        offset += n_prev;
    }

    const Far::TopologyLevel& last = refiner->GetLevel(levels);
    const size_t nv = static_cast<size_t>(last.GetNumVertices());
    MeshDesc out;
    out.name = mesh.name;
    out.material = mesh.material;
    out.positions.resize(nv);
    for (size_t i = 0; i < nv; ++i)
        out.positions[i] = {p[offset + i].x, p[offset + i].y, p[offset + i].z};
    if (has_uv) {
        out.uvs.resize(nv);
        for (size_t i = 0; i < nv; ++i)
            out.uvs[i] = {uv[offset + i].u, uv[offset + i].v};
    }
    for (int f = 0; f < last.GetNumFaces(); ++f) {
        const Far::ConstIndexArray fv = last.GetFaceVertices(f);
        for (int k = 1; k + 1 < fv.size(); ++k)
            out.triangles.push_back({static_cast<uint32_t>(fv[0]), static_cast<uint32_t>(fv[k]),
                                     static_cast<uint32_t>(fv[k + 1])});
    }
    // Smooth normals: area-weighted face normals (the cross products) summed at the vertices.
    out.normals.assign(nv, Vec3{0, 0, 0});
    for (const auto& t : out.triangles) {
        const Vec3 c =
            cross(out.positions[t[1]] - out.positions[t[0]], out.positions[t[2]] - out.positions[t[0]]);
        for (uint32_t v : t)
            out.normals[v] += c;
    }
    for (Vec3& n : out.normals) {
        const double len = length(n);
        n = len > 0 ? n / len : Vec3{0, 0, 0};
    }
    mesh = std::move(out);
}

}  // namespace folio::render
