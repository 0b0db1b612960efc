#pragma once
// An RGL measured-BSDF file (docs/rgl-export.md) evaluated, sampled and its density computed as
// the format defines them (Dupuy & Jakob 2018, "An Adaptive Parameterization for Efficient
// Material Acquisition and Rendering"), which is how pbrt-v4's `measured` material and Mitsuba
// 3's `measured` BSDF read it. The file is parameterised by one direction, wi here (Folio
// exports the light's incidence there; pbrt-v4 and Mitsuba 3 put the camera's side there, the
// same BRDF by reciprocity).
//
// Directions map to the unit square by u(theta) = sqrt(2 theta / pi) and u(phi) = (phi + pi) /
// (2 pi) (phi from atan2, in (-pi, pi]); theta by 2 asin(|w - z| / 2), stable at the pole. With
// wm = (wi + wo) / |wi + wo| the half vector, u_m its point (azimuth measured from wi's on an
// isotropic file, one whose phi_i has at most two nodes), u_i the point of wi:
//   s = R^-1(u_m; phi_i, theta_i)            the vndf warp inverted (bilinear_warp.h)
//   f(wi, wo) cos theta_o = S(s; phi_i, theta_i, lambda) D(u_m) / (4 sigma(u_i))
// D the tabulated NDF, sigma the projected area, S the spectra (or rgb) field, all bilinear on
// their grids and linear across their parameters. The `jacobian` field says whether S holds
// f cos / (D / 4 sigma) (1) or f cos itself (0); pbrt-v4 always multiplies by D / (4 sigma),
// Mitsuba 3 only when it is 1, so a file meant for both has 1.
//
// Sampling draws s from the luminance field (a density over the same square as S), warps it by
// the VNDF to u_m, turns u_m into wm and reflects wi about it; its solid-angle density is
//   pdf(wo) = p_lum(s) p_vndf(u_m) / (4 (wi . wm) max(2 pi^2 u_m,x sin theta_m, 1e-6)),
// 2 pi^2 u sin theta the Jacobian d omega_m / d u_m.
#include <optional>
#include <string>
#include <vector>

#include "folio/bsdf.h"
#include "folio/rgl/bilinear_warp.h"
#include "folio/rgl/tensor_file.h"
#include "folio/vec3.h"

namespace folio {

/// The unit-square coordinates of the format.
double rgl_theta_to_u(double theta_rad);
double rgl_u_to_theta(double u);
double rgl_phi_to_u(double phi_rad);
double rgl_u_to_phi(double u);
/// theta of a unit vector, 2 asin(|w - z| / 2).
double rgl_elevation(const Vec3& w);

struct RglSample {
    std::vector<double> f;  ///< f(wi, wo) per channel, 1/sr
    Vec3 wo;
    double pdf = 0;
};

class RglBsdf {
  public:
    /// Validates the fields (names, dtypes, ranks and the shapes that must agree) as the
    /// renderers do, naming `where` and the field in errors.
    RglBsdf(const TensorFile& file, const std::string& where);
    static RglBsdf load(const std::string& path);

    bool isotropic() const { return m_isotropic; }
    bool rgb() const { return m_rgb; }
    bool jacobian() const { return m_jacobian; }
    /// The channels: the file's wavelengths (nm), or none for an RGB file.
    const std::vector<double>& wavelengths_nm() const { return m_wavelengths; }
    int channel_count() const { return m_rgb ? 3 : static_cast<int>(m_wavelengths.size()); }
    const std::string& description() const { return m_description; }
    const std::vector<double>& theta_i_rad() const { return m_theta_i; }
    const std::vector<double>& phi_i_rad() const { return m_phi_i; }
    int resolution() const { return m_resolution; }

    /// f(wi, wo) (1/sr, no cosine) per channel; 0 when either direction is not above the sheet.
    std::vector<double> f(const Vec3& wi, const Vec3& wo) const;
    /// f at one wavelength (nm), interpolated linearly between the file's as the renderers do.
    double f_at(const Vec3& wi, const Vec3& wo, double wavelength_nm) const;
    /// The solid-angle density of sample()'s wo given wi.
    double pdf(const Vec3& wi, const Vec3& wo) const;
    std::optional<RglSample> sample(const Vec3& wi, double u1, double u2) const;

  private:
    struct Lookup {
        double params[2] = {0, 0};  // phi_i, theta_i
        double u_i[2] = {0, 0};
        double u_m[2] = {0, 0};
        Vec3 wm;
        WarpPoint s;  // the vndf warp inverted at u_m
        bool valid = false;
    };
    Lookup lookup(const Vec3& wi, const Vec3& wo) const;
    /// D / (4 sigma) when the file holds S / (D / 4 sigma), else 1.
    double scale(const Lookup& q) const;
    /// f per channel and the density at one lookup (sample() needs both: one vndf inversion).
    std::vector<double> f_of(const Lookup& q, double cos_o) const;
    double pdf_of(const Lookup& q, const Vec3& wi) const;

    bool m_isotropic = true, m_rgb = false, m_jacobian = true;
    int m_resolution = 0;
    std::string m_description;
    std::vector<double> m_wavelengths, m_theta_i, m_phi_i;
    BilinearWarp m_ndf, m_sigma, m_vndf, m_luminance, m_spectra;
};

/// An RGL file as a Folio Bsdf (bsdf.h), the way a renderer uses it: parameterised by wo, the
/// direction the path arrived along, and sampling wi -- the same BRDF by reciprocity. Channels
/// are the file's wavelengths (or R, G, B); at most kMaxWavelengths of them.
class RglMaterial final : public Bsdf {
  public:
    explicit RglMaterial(RglBsdf file);
    const RglBsdf& file() const { return m_file; }
    int wavelength_count() const override { return m_file.channel_count(); }
    Spectrum f(const Vec3& wi, const Vec3& wo) const override;
    double pdf(const Vec3& wi, const Vec3& wo) const override { return m_file.pdf(wo, wi); }
    std::optional<BsdfSample> sample(const Vec3& wo, double uc, double u1, double u2) const override;

  private:
    RglBsdf m_file;
};

}  // namespace folio
