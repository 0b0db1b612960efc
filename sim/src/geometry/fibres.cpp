#include "folio/geometry/fibres.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>

namespace folio {

namespace {

struct Local {
    Vec3 o, d;  // x along the axis, y across, z up
};

/// cos and sin of a cylinder's azimuth: computed once per fibre for the scene's queries (the
/// trigonometry had been a sixth of a fibre web's transport time), or per call otherwise.
struct AxisTrig {
    double cu = 1, su = 0;
    explicit AxisTrig(const EllipticCylinder& c) : cu(std::cos(c.angle_rad)), su(std::sin(c.angle_rad)) {}
};

Local to_local(const EllipticCylinder& c, const AxisTrig& a, const Vec3& o, const Vec3& d) {
    const double cu = a.cu, su = a.su;
    const Vec3 p = o - c.centre;
    return {{cu * p.x + su * p.y, -su * p.x + cu * p.y, p.z},
            {cu * d.x + su * d.y, -su * d.x + cu * d.y, d.z}};
}

Vec3 to_world(const AxisTrig& a, const Vec3& n) {
    return {a.cu * n.x - a.su * n.y, a.su * n.x + a.cu * n.y, n.z};
}

// Every crossing of the surface, unsorted: the lateral surface (y/a)^2 + (z/b)^2 = 1 with
// |x| <= h, and the two caps x = +-h inside the ellipse.
int crossings(const EllipticCylinder& c, const Local& r, double t[4], Vec3 n[4]) {
    int k = 0;
    const double oy = r.o.y / c.a, oz = r.o.z / c.b, dy = r.d.y / c.a, dz = r.d.z / c.b;
    const double A = dy * dy + dz * dz, B = oy * dy + oz * dz, C = oy * oy + oz * oz - 1;
    if (A > 0) {
        const double disc = B * B - A * C;
        if (disc >= 0) {
            const double q = -B - std::copysign(std::sqrt(disc), B);
            const double roots[2] = {q / A, q != 0 ? C / q : -B / A};
            for (double root : roots) {
                const double x = r.o.x + root * r.d.x;
                if (std::fabs(x) > c.half_length) continue;
                const double y = r.o.y + root * r.d.y, z = r.o.z + root * r.d.z;
                t[k] = root;
                n[k] = normalize(Vec3{0, y / (c.a * c.a), z / (c.b * c.b)});
                ++k;
            }
        }
    }
    if (r.d.x != 0) {
        for (double side : {-1.0, 1.0}) {
            const double root = (side * c.half_length - r.o.x) / r.d.x;
            const double y = (r.o.y + root * r.d.y) / c.a, z = (r.o.z + root * r.d.z) / c.b;
            if (y * y + z * z > 1) continue;
            t[k] = root;
            n[k] = {side, 0, 0};
            ++k;
        }
    }
    return k;
}

}  // namespace

Vec3 EllipticCylinder::axis() const {
    return {std::cos(angle_rad), std::sin(angle_rad), 0};
}

std::pair<double, double> EllipticCylinder::footprint_half_extent() const {
    const Vec3 u = axis();
    return {std::fabs(u.x) * half_length + std::fabs(u.y) * a,
            std::fabs(u.y) * half_length + std::fabs(u.x) * a};
}

namespace {

// Of all crossings of the ray, the one with the smallest finite score.
template <class Score>
bool pick_crossing(const EllipticCylinder& c, const AxisTrig& a, const Vec3& o, const Vec3& d, Score score,
                   double& t_out, Vec3& normal) {
    const Local r = to_local(c, a, o, d);
    double t[4];
    Vec3 n[4];
    const int k = crossings(c, r, t, n);
    int best = -1;
    double best_score = 0;
    for (int i = 0; i < k; ++i) {
        const double s = score(t[i]);
        if (std::isfinite(s) && (best < 0 || s < best_score)) {
            best = i;
            best_score = s;
        }
    }
    if (best < 0) return false;
    t_out = t[best];
    normal = to_world(a, n[best]);
    return true;
}

bool intersect_cylinder(const EllipticCylinder& c, const AxisTrig& a, const Vec3& o, const Vec3& d,
                        double t_min, double t_max, double& t_out, Vec3& normal) {
    const double inf = std::numeric_limits<double>::infinity();
    return pick_crossing(
        c, a, o, d, [&](double t) { return t > t_min && t < t_max ? t : inf; }, t_out, normal);
}

bool nearest_cylinder_hit(const EllipticCylinder& c, const AxisTrig& a, const Vec3& o, const Vec3& d,
                          double t_guess, double& t_out, Vec3& normal) {
    return pick_crossing(
        c, a, o, d, [&](double t) { return std::fabs(t - t_guess); }, t_out, normal);
}

}  // namespace

bool EllipticCylinder::intersect(const Vec3& o, const Vec3& d, double t_min, double t_max, double& t_out,
                                 Vec3& normal) const {
    return intersect_cylinder(*this, AxisTrig(*this), o, d, t_min, t_max, t_out, normal);
}

bool EllipticCylinder::nearest_hit(const Vec3& o, const Vec3& d, double t_guess, double& t_out,
                                   Vec3& normal) const {
    return nearest_cylinder_hit(*this, AxisTrig(*this), o, d, t_guess, t_out, normal);
}

bool EllipticCylinder::contains(const Vec3& p) const {
    const Local r = to_local(*this, AxisTrig(*this), p, {1, 0, 0});
    const double y = r.o.y / a, z = r.o.z / b;
    return std::fabs(r.o.x) <= half_length && y * y + z * z <= 1;
}

double EllipticCylinder::half_thickness_at(double x, double y) const {
    return half_thickness_at(x, y, axis());
}

namespace {

struct FibreData {
    std::vector<EllipticCylinder> cylinders;  // primitive i
    std::vector<AxisTrig> trig;               // its azimuth's cos and sin
    std::vector<bool> is_lumen;
    int32_t wall, lumen, outside;
};

void fibre_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* data = static_cast<const FibreData*>(args->geometryUserPtr);
    const EllipticCylinder& c = data->cylinders[args->primID];
    const auto [ex, ey] = c.footprint_half_extent();
    RTCBounds* b = args->bounds_o;
    const double pad = 1e-6 * (c.half_length + c.a);
    b->lower_x = static_cast<float>(c.centre.x - ex - pad);
    b->lower_y = static_cast<float>(c.centre.y - ey - pad);
    b->lower_z = static_cast<float>(c.centre.z - c.b - pad);
    b->upper_x = static_cast<float>(c.centre.x + ex + pad);
    b->upper_y = static_cast<float>(c.centre.y + ey + pad);
    b->upper_z = static_cast<float>(c.centre.z + c.b + pad);
}

void fibre_intersect(const RTCIntersectFunctionNArguments* args) {
    const auto* data = static_cast<const FibreData*>(args->geometryUserPtr);
    const EllipticCylinder& c = data->cylinders[args->primID];
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const Vec3 o{RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i),
                     RTCRayN_org_z(ray, args->N, i)};
        const Vec3 d{RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i),
                     RTCRayN_dir_z(ray, args->N, i)};
        double t;
        Vec3 n;
        if (!intersect_cylinder(c, data->trig[args->primID], o, d, RTCRayN_tnear(ray, args->N, i),
                                RTCRayN_tfar(ray, args->N, i), t, n))
            continue;
        RTCRayN_tfar(ray, args->N, i) = static_cast<float>(t);
        RTCHitN_Ng_x(hit, args->N, i) = static_cast<float>(n.x);
        RTCHitN_Ng_y(hit, args->N, i) = static_cast<float>(n.y);
        RTCHitN_Ng_z(hit, args->N, i) = static_cast<float>(n.z);
        RTCHitN_u(hit, args->N, i) = 0;
        RTCHitN_v(hit, args->N, i) = 0;
        RTCHitN_primID(hit, args->N, i) = args->primID;
        RTCHitN_geomID(hit, args->N, i) = args->geomID;
        RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
    }
}

class FibreSurfaces final : public SurfaceSet {
  public:
    explicit FibreSurfaces(std::shared_ptr<FibreData> data) : m_data(std::move(data)) {}
    SurfaceHit resolve(uint32_t prim_id, const Vec3& o, const Vec3& d, double t_float) const override {
        const EllipticCylinder& c = m_data->cylinders[prim_id];
        SurfaceHit h;
        if (!nearest_cylinder_hit(c, m_data->trig[prim_id], o, d, t_float, h.t, h.normal)) {
            h.t = t_float;
            h.normal = {0, 0, 1};
        }
        const bool lumen = m_data->is_lumen[prim_id];
        h.front = lumen ? m_data->wall : m_data->outside;
        h.back = lumen ? m_data->lumen : m_data->wall;
        return h;
    }

  private:
    std::shared_ptr<FibreData> m_data;
};

}  // namespace

GeometrySource fibre_geometry(std::vector<Fibre> fibres, int32_t wall, int32_t lumen, int32_t outside) {
    auto data = std::make_shared<FibreData>();
    data->wall = wall;
    data->lumen = lumen;
    data->outside = outside;
    for (const Fibre& f : fibres) {
        data->cylinders.push_back(f.wall);
        data->is_lumen.push_back(false);
        if (f.lumen.a > 0 && f.lumen.b > 0 && f.lumen.half_length > 0) {
            data->cylinders.push_back(f.lumen);
            data->is_lumen.push_back(true);
        }
    }
    for (const EllipticCylinder& c : data->cylinders)
        data->trig.emplace_back(c);
    GeometrySource src;
    src.primitives = data->cylinders.size();
    src.orientations.oblique = true;
    src.make = [data](void* device) -> void* {
        RTCGeometry g = rtcNewGeometry(static_cast<RTCDevice>(device), RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(data->cylinders.size()));
        rtcSetGeometryUserData(g, data.get());
        rtcSetGeometryBoundsFunction(g, fibre_bounds, nullptr);
        rtcSetGeometryIntersectFunction(g, fibre_intersect);
        rtcCommitGeometry(g);
        return g;
    };
    src.surfaces = std::make_unique<FibreSurfaces>(data);
    return src;
}

}  // namespace folio
