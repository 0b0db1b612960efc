#pragma once
// Surface materials. A material gives the BSDF (bsdf.h) at a shading point and turns its values
// into the film's channels. Local shading frame: z the shading normal turned to the viewer's
// side, x the surface's u direction (dp/du: the sheet's machine direction for tables), both
// directions pointing away from the surface (conventions.h). Light arriving from below
// (wi.z < 0) passes only through a BSDF that transmits (a thin sheet: both sides at one place).
// The viewer is on a surface's front (the side its authored normal points to) or its back; the
// frame from the back is the front's turned over about x, so a two-sided table's back reads in
// it directly (conventions.h, flip_side).
#include <memory>

#include "folio/blend_bsdf.h"
#include "folio/bsdf.h"
#include "folio/lobes/gltf_pbr.h"
#include "folio/render/bsdf_arena.h"
#include "folio/render/color_system.h"
#include "folio/render/scene_desc.h"

namespace folio::render {

struct ShadingPoint {
    double u = 0, v = 0;  ///< texture coordinates
};

enum class Side { Front, Back };

class Material {
  public:
    virtual ~Material() = default;
    /// The BSDF at sp; what varies over the surface is built in `arena` (valid until it is
    /// cleared), the rest is the material's own.
    virtual const Bsdf& bsdf(const ShadingPoint& sp, Side side, BsdfArena& arena) const = 0;
    /// The BSDF's values (per its wavelengths) as the film's channels.
    virtual Channels to_channels(const Spectrum& f) const = 0;
    /// Whether the material has a grain: its frame's x must follow the surface's u direction.
    virtual bool anisotropic() const { return false; }
};

class MetallicRoughnessMaterial final : public Material {
  public:
    MetallicRoughnessMaterial(const MaterialDesc& desc, const SceneDesc& scene, const ColorSystem& colour);
    const Bsdf& bsdf(const ShadingPoint& sp, Side side, BsdfArena& arena) const override;
    Channels to_channels(const Spectrum& f) const override;

  private:
    /// The glTF BRDF (lobes/gltf_pbr.h) of these factors, per film channel.
    GltfPbrBsdf::Params params_of(const Rgb& base, double metallic, double roughness) const;
    MaterialDesc m_desc;
    const Texture* m_base_texture = nullptr;
    const Texture* m_mr_texture = nullptr;
    const ColorSystem& m_colour;
    std::unique_ptr<GltfPbrBsdf> m_constant;  ///< the BSDF when no texture varies it
};

/// One side of a printed sheet: the paper's BSDF seen from that side, the sheet printed on that
/// side seen from it, the same printed sheet seen from the other side (a two-sided table's back:
/// the print showing through), and the coverage image of that side's print.
struct SheetSide {
    std::shared_ptr<const Bsdf> paper, inked, inked_from_behind;
    std::shared_ptr<const Texture> coverage;
};

/// A printed paper from simulated tables (or the lobes fitted to them), sampled by the tables'
/// own importance sampling -- or, for comparison, by the cosine. Each side's print has its
/// coverage c (1 - luminance of its image: dark is ink; c = 0 without an inked BSDF, 1 without
/// an image). The viewer on side A, the other side B, sees the mixture
///   (1 - c_A) [(1 - c_B) paper_A + c_B inked_B from behind] + c_A inked_A,
/// nested BlendBsdfs: where A is printed its print is what A shows; elsewhere B's print shows
/// through as B's printed sheet seen from behind -- in reflection and in transmission, as its
/// table captured it. Both sides' images are read at the same texture coordinates, so print on
/// the back reads mirrored from the front, as on paper.
class SheetMaterial final : public Material {
  public:
    SheetMaterial(SheetSide front, SheetSide back, const ColorSystem& colour, bool cosine_sampling);
    const Bsdf& bsdf(const ShadingPoint& sp, Side side, BsdfArena& arena) const override;
    Channels to_channels(const Spectrum& f) const override;
    bool anisotropic() const override { return true; }
    /// The coverage of the print on `side` at sp.
    double coverage(const ShadingPoint& sp, Side side = Side::Front) const;

  private:
    SheetSide m_side[2];
    const ColorSystem& m_colour;
    bool m_cosine;
};

}  // namespace folio::render
