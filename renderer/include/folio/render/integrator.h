#pragma once
// Unidirectional path tracing with next-event estimation and multiple importance sampling
// (Veach 1997, ch. 9; power heuristic, beta = 2): at every vertex one light sample and one
// material sample; emission found by a material sample is weighted against the light
// sampling density, and vice versa. Russian roulette from the fourth vertex on, with survival
// probability min(0.95, max channel of the throughput). The strategies can be switched off
// one at a time, which is how the tests check that each estimator alone agrees with MIS.
#include <cstdint>

#include "folio/render/render_scene.h"
#include "folio/rng.h"

namespace folio::render {

enum class Strategy {
    Mis,        ///< light and material sampling, power heuristic
    BsdfOnly,   ///< material sampling only (punctual lights then contribute nothing)
    LightOnly,  ///< light sampling only (emission is found by next-event estimation alone)
};

struct IntegratorOptions {
    int max_depth = 12;
    Strategy strategy = Strategy::Mis;
};

struct PathStats {
    uint64_t rays = 0;  ///< closest-hit and shadow queries
};

/// Radiance arriving at o from direction -d (d the unit ray direction).
Channels trace_path(const RenderScene& scene, const IntegratorOptions& options, Vec3 o, Vec3 d, Rng& rng,
                    PathStats& stats);

}  // namespace folio::render
