#include "folio/render/integrator.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace folio::render {
namespace {

double power_heuristic(double a, double b) {
    const double a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0;
}

// The local frame at a hit: z the shading normal on the viewer's side, x the surface's u
// direction for materials with a grain.
Basis shading_frame(const Vec3& ns, const Vec3& dpdu, bool grain) {
    if (grain) {
        const Vec3 s = dpdu - ns * dot(ns, dpdu);
        const double l = length(s);
        if (l > 1e-12 && std::isfinite(l)) {
            const Vec3 su = s / l;
            return Basis(su, cross(ns, su), ns);
        }
    }
    return Basis(ns);
}

}  // namespace

Channels trace_path(const RenderScene& scene, const IntegratorOptions& options, Vec3 o, Vec3 d, Rng& rng,
                    PathStats& stats) {
    const int n = scene.colour().channels();
    const LightSet& lights = scene.lights();
    Channels radiance(n), beta(n, 1.0f);
    double prev_pdf = 0;  // solid-angle density of the material sample that made this ray
    bool from_camera = true;
    Vec3 prev_p = o;
    BsdfArena arena;

    for (int depth = 0; depth <= options.max_depth; ++depth) {
        SurfaceHit hit;
        ++stats.rays;
        const bool found = scene.accel().intersect(o, d, 1e30, hit);
        // Emission reached by this ray: weighted against light sampling unless it is the only way.
        const auto weight_of = [&](double light_pdf) {
            if (from_camera || options.strategy == Strategy::BsdfOnly) return 1.0;
            if (options.strategy == Strategy::LightOnly) return 0.0;
            return power_heuristic(prev_pdf, light_pdf);
        };
        if (!found) {
            if (const Environment* env = lights.environment()) {
                const double w = weight_of(lights.pdf_environment(d));
                if (w > 0) radiance += beta * env->radiance(d) * w;
            }
            break;
        }
        if (lights.is_emissive(hit.mesh)) {
            const double w = weight_of(lights.pdf_emitter(hit.mesh, prev_p, hit.p, hit.ng));
            if (w > 0) radiance += beta * lights.emitted(hit.mesh, hit.ng, -d) * w;
        }
        if (depth == options.max_depth) break;

        // Both normals on the viewer's side; the side of the surface (its authored normal's,
        // accel.h) the viewer is on picks a two-sided sheet's front or back.
        const Vec3 wo_world = -d;
        Vec3 ng = hit.ng, ns = hit.ns;
        const Side side = dot(ng, wo_world) < 0 ? Side::Back : Side::Front;
        if (side == Side::Back) ng = -ng;
        if (dot(ns, ng) < 0) ns = -ns;
        const Material& material = scene.material_of_mesh(hit.mesh);
        const Basis frame = shading_frame(ns, hit.dpdu, material.anisotropic());
        const Vec3 wo = frame.to_local(wo_world);
        if (!(wo.z > 1e-9)) break;  // shading normal turned away from the viewer: no reflection
        arena.clear();
        const Bsdf& bsdf = material.bsdf(ShadingPoint{hit.u, hit.v}, side, arena);
        const bool transmits = bsdf.transmits();
        const double offset = scene.accel().offset(hit.p);
        // Rays leave from the side they go to: a thin sheet is a surface, both its sides at one
        // place, so a transmitted ray starts just behind it.
        const auto origin_towards = [&](const Vec3& w) {
            return hit.p + ng * (dot(w, ng) > 0 ? offset : -offset);
        };
        // A direction the local frame and the geometry agree on: above both, or (transmission)
        // below both.
        const auto usable = [&](const Vec3& w_world, double local_z) {
            const double g = dot(w_world, ng);
            return local_z > 0 ? g > 0 : (transmits && local_z < 0 && g < 0);
        };

        // Next-event estimation, lights behind a transmitting surface included. The shadow ray
        // goes first: a table lookup costs several shadow rays, and a light behind a sheet is
        // often hidden (a page on a desk sees the lamp through itself only from below the desk).
        if (options.strategy != Strategy::BsdfOnly && !lights.empty()) {
            LightSample ls;
            const double ul = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
            if (lights.sample(hit.p, ul, u1, u2, ls)) {
                const Vec3 wi = frame.to_local(ls.wi);
                const double tmax = std::isfinite(ls.distance) ? ls.distance * (1 - 1e-5) - offset : 1e30;
                if (usable(ls.wi, wi.z) && tmax > 0) {
                    ++stats.rays;
                    if (!scene.accel().occluded(origin_towards(ls.wi), ls.wi, tmax)) {
                        const BsdfEval e = bsdf.eval(wi, wo);
                        const Channels f = material.to_channels(e.f);
                        if (!f.is_black()) {
                            const double w = (ls.delta || options.strategy == Strategy::LightOnly)
                                                 ? 1.0
                                                 : power_heuristic(ls.pdf, e.pdf);
                            radiance += beta * f * ls.radiance * (std::fabs(wi.z) * w / ls.pdf);
                        }
                    }
                }
            }
        }

        // Material sampling: the next ray.
        const double uc = rng.uniform(), u1 = rng.uniform(), u2 = rng.uniform();
        const std::optional<BsdfSample> s = bsdf.sample(wo, uc, u1, u2);
        if (!s) break;
        const Vec3 wi_world = frame.to_world(s->wi);
        if (!usable(wi_world, s->wi.z)) break;  // on the other side of the geometric surface
        beta *= material.to_channels(s->f) * (std::fabs(s->wi.z) / s->pdf);
        if (!beta.is_valid() || beta.is_black()) break;
        prev_pdf = s->pdf;
        prev_p = hit.p;
        from_camera = false;
        o = origin_towards(wi_world);
        d = normalize(wi_world);
        if (depth >= 3) {
            const double q = std::min(0.95, static_cast<double>(beta.max()));
            if (rng.uniform() >= q) break;
            beta *= 1.0 / q;
        }
    }
    return radiance;
}

}  // namespace folio::render
