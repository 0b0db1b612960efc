#pragma once
// A loaded scene made ready to render: bound tables loaded (only those bound), the colour
// system they imply, one Material per glTF material, the Embree BVH, the environment (built only
// when the scene has one) and the lights.
#include <memory>
#include <string>
#include <vector>

#include "folio/render/accel.h"
#include "folio/render/color_system.h"
#include "folio/render/environment.h"
#include "folio/render/lights.h"
#include "folio/render/materials.h"
#include "folio/render/scene_desc.h"

namespace folio::render {

/// `--bind MATERIAL=TABLE.gbrdf[,INKED.gbrdf,COVERAGE.png]`, or with `fit` the same shape for
/// `--fit MATERIAL=FIT.json[,INKED.fit.json,COVERAGE.png]` (the fitted lobes instead of tables):
/// the sheet's front (the side the mesh's normals point to). Its back is the tables' back side
/// (two-sided tables, capture.sides "both"), or their front again (one-sided: a symmetric sheet).
/// With `back` (`--bind-back`, extras.folio_bind_back) the binding is what the back shows: the
/// sheet turned over, printed on its back -- each table read from its front, as the simulator
/// models a back print (the sheet turned over, the ink on top) -- and the back's coverage image.
struct TableBinding {
    std::string material, paper, inked, coverage;
    bool fit = false;
    bool back = false;
};
/// Parses the argument of --bind (or --fit, or with back --bind-back); throws folio::Error
/// naming what is malformed.
TableBinding parse_binding(const std::string& argument, bool fit = false, bool back = false);

struct RenderSceneOptions {
    std::vector<TableBinding> bindings;
    bool default_bindings = true;        ///< honour materials' extras.folio_bind
    std::vector<double> wavelengths_nm;  ///< spectral channels when no table or fit sets them (comparisons)
    bool cosine_table_sampling = false;  ///< sample tables by the cosine instead of their own distribution
    bool exact_table_lookup = false;     ///< look tables up themselves instead of their bakes (baked_table.h)
    std::string environment_exr;         ///< overrides the scene's environment when set
    double environment_strength = 1;
};

class RenderScene {
  public:
    RenderScene(SceneDesc desc, const RenderSceneOptions& options);
    RenderScene(const RenderScene&) = delete;  // materials refer to its members
    RenderScene& operator=(const RenderScene&) = delete;

    const SceneDesc& desc() const { return m_desc; }
    const ColorSystem& colour() const { return m_colour; }
    const Accel& accel() const { return *m_accel; }
    const LightSet& lights() const { return *m_lights; }
    const Material& material_of_mesh(int mesh) const;
    /// Materials rendered with tables and with fitted lobes.
    int table_materials() const { return m_table_materials; }
    int fit_materials() const { return m_fit_materials; }
    /// Why the render is spectral or RGB, in a sentence.
    const std::string& colour_note() const { return m_colour_note; }
    const std::vector<std::string>& loaded_tables() const { return m_loaded_tables; }
    /// Bound tables with a back side, and how many transmit.
    const std::vector<std::string>& two_sided_tables() const { return m_two_sided_tables; }
    int transmitting_tables() const { return m_transmitting_tables; }
    /// What baking the bound tables took (0 under RenderSceneOptions::exact_table_lookup).
    double table_bake_seconds() const { return m_table_bake_seconds; }
    size_t table_bake_bytes() const { return m_table_bake_bytes; }

  private:
    SceneDesc m_desc;
    ColorSystem m_colour;
    std::string m_colour_note;
    std::vector<std::string> m_loaded_tables, m_two_sided_tables;
    int m_transmitting_tables = 0;
    double m_table_bake_seconds = 0;
    size_t m_table_bake_bytes = 0;
    int m_table_materials = 0, m_fit_materials = 0;
    std::vector<std::unique_ptr<Material>> m_materials;  // per glTF material, then the default
    std::unique_ptr<Accel> m_accel;
    std::unique_ptr<Environment> m_environment;
    std::unique_ptr<LightSet> m_lights;
};

}  // namespace folio::render
