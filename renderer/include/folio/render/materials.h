#pragma once
// Surface materials. All work in the local shading frame: z the shading normal turned to the
// viewer's side, x the surface's u direction (dp/du: the sheet's machine direction for tables),
// both directions pointing away from the surface, wi towards the light, wo towards the viewer,
// f without the cosine (conventions.h). Light arriving from below (wi.z <= 0) is not reflected.
#include <memory>

#include "folio/brdf_table.h"
#include "folio/render/color_system.h"
#include "folio/render/scene_desc.h"

namespace folio::render {

struct ShadingPoint {
    double u = 0, v = 0;           ///< texture coordinates
    mutable double coverage = -1;  ///< a table material's ink coverage here, once looked up
};

class Material {
  public:
    virtual ~Material() = default;
    virtual Channels f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const = 0;
    /// Draws wi for the viewer direction wo with solid-angle density pdf(sp, wi, wo), and f there.
    virtual bool sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                        double& pdf, Channels& f) const = 0;
    virtual double pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const = 0;
    /// f and pdf together (what next-event estimation needs).
    virtual Channels f_pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo, double& pdf_out) const {
        pdf_out = pdf(sp, wi, wo);
        return f(sp, wi, wo);
    }
    /// Whether the material has a grain: its frame's x must follow the surface's u direction.
    virtual bool anisotropic() const { return false; }
};

/// glTF metallic-roughness: Lambertian diffuse (1 - metallic) base / pi plus GGX with Smith
/// masking and Schlick's Fresnel, F0 = mix(0.04 specular, base, metallic), alpha = roughness^2
/// (glTF 2.0 spec, Appendix B). Sampling picks the lobes in proportion to their albedo estimates.
class MetallicRoughnessMaterial final : public Material {
  public:
    MetallicRoughnessMaterial(const MaterialDesc& desc, const SceneDesc& scene, const ColorSystem& colour);
    Channels f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const override;
    bool sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                double& pdf, Channels& f) const override;
    double pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const override;
    Channels f_pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo, double& pdf_out) const override;

  private:
    struct Params {
        Channels diffuse;  ///< (1 - metallic)(1 - F0_dielectric) base: the diffuse albedo
        Channels f0;       ///< Fresnel at normal incidence
        double alpha;
        double specular_probability;
    };
    /// The parameters at sp: the constant ones, or those of the textures written into scratch.
    const Params& params(const ShadingPoint& sp, Params& scratch) const;
    Params params_of(const Rgb& base, double metallic, double roughness) const;
    Channels f_of(const Params& p, const Vec3& wi, const Vec3& wo) const;
    double pdf_of(const Params& p, const Vec3& wi, const Vec3& wo) const;
    MaterialDesc m_desc;
    bool m_textured = false;
    Params m_constant;  ///< the parameters when no texture varies them
    const Texture* m_base_texture = nullptr;
    const Texture* m_mr_texture = nullptr;
    const ColorSystem& m_colour;
};

/// A printed paper from simulated tables (or the lobes fitted to them, both BxDFs):
/// f = (1 - c) f_paper + c f_inked, c the ink coverage at the hit (1 - luminance of the
/// coverage image: dark is ink; c = 0 without an inked BxDF). The BRDF is reciprocal, so it is
/// evaluated with the viewer as the table's incidence, f(wi, wo) = f_table(wo, wi): then one
/// lookup of the viewer's neighbouring incidences serves evaluation, density and sampling,
/// which draws from the tables' own importance sampling -- or, for comparison, from the
/// cosine -- mixed with weights 1 - c, c.
class SheetMaterial final : public Material {
  public:
    SheetMaterial(std::shared_ptr<const BxDF> paper, std::shared_ptr<const BxDF> inked,
                  std::shared_ptr<const Texture> coverage, const ColorSystem& colour, bool cosine_sampling);
    Channels f(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const override;
    bool sample(const ShadingPoint& sp, const Vec3& wo, double uc, double u1, double u2, Vec3& wi,
                double& pdf, Channels& f) const override;
    double pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo) const override;
    Channels f_pdf(const ShadingPoint& sp, const Vec3& wi, const Vec3& wo, double& pdf_out) const override;
    bool anisotropic() const override { return true; }
    double coverage(const ShadingPoint& sp) const;

  private:
    std::shared_ptr<const BxDF> m_paper, m_inked;
    std::shared_ptr<const Texture> m_coverage;
    const ColorSystem& m_colour;
    bool m_cosine;
};

}  // namespace folio::render
