#include "folio/render/environment.h"

#include <algorithm>
#include <cmath>

#include "folio/cie.h"
#include "folio/conventions.h"

namespace folio::render {
namespace {

void direction_to_uv(const Vec3& d, double& u, double& v) {
    const double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    const double phi = std::atan2(d.x, -d.z);
    u = std::clamp(phi / (2 * kPi) + 0.5, 0.0, std::nextafter(1.0, 0.0));
    v = std::clamp(theta / kPi, 0.0, std::nextafter(1.0, 0.0));
}

Vec3 uv_to_direction(double u, double v) {
    const double theta = v * kPi, phi = (u - 0.5) * 2 * kPi;
    const double st = std::sin(theta);
    return {st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
}

}  // namespace

std::unique_ptr<Environment> Environment::create(const EnvironmentDesc& desc, const ColorSystem& colour) {
    if (!desc.present()) return nullptr;
    std::unique_ptr<Environment> env(new Environment());
    env->m_colour = &colour;
    if (desc.exr_path.empty()) {
        Rgb c = desc.color;
        for (double& x : c)
            x *= desc.strength;
        env->m_constant_radiance = colour.from_rgb_emission(c);
        env->m_mean_luminance = colour.luminance(env->m_constant_radiance);
        return env;
    }
    env->m_constant = false;
    env->m_image = read_exr(desc.exr_path);
    Image& im = env->m_image;
    for (size_t i = 0; i < im.rgba.size(); ++i)
        if (i % 4 != 3) im.rgba[i] = std::max(0.0f, im.rgba[i] * static_cast<float>(desc.strength));
    std::vector<double> w(static_cast<size_t>(im.width) * static_cast<size_t>(im.height));
    double sum = 0, sum_weights = 0;
    for (int y = 0; y < im.height; ++y) {
        const double sin_theta = std::sin(kPi * (y + 0.5) / im.height);
        for (int x = 0; x < im.width; ++x) {
            const float* p = im.pixel(x, y);
            const double lum = linear_srgb_luminance(p[0], p[1], p[2]);
            w[static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x)] =
                lum * sin_theta;
            sum += lum * sin_theta;
            sum_weights += sin_theta;
        }
    }
    env->m_mean_luminance = sum_weights > 0 ? sum / sum_weights : 0;
    env->m_distribution = Distribution2D(w, im.width, im.height);
    return env;
}

Channels Environment::radiance(const Vec3& dir) const {
    if (m_constant) return m_constant_radiance;
    double u, v;
    direction_to_uv(dir, u, v);
    const float* p = m_image.pixel(static_cast<int>(u * m_image.width), static_cast<int>(v * m_image.height));
    return m_colour->from_rgb_emission({p[0], p[1], p[2]});
}

bool Environment::sample(double u1, double u2, Vec3& dir, Channels& radiance_out, double& pdf_out) const {
    if (m_constant) {
        // Uniform on the sphere: pdf 1 / 4 pi.
        const double z = 1 - 2 * u1, r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u2;
        dir = {r * std::cos(phi), z, r * std::sin(phi)};
        pdf_out = 1.0 / (4 * kPi);
        radiance_out = m_constant_radiance;
        return true;
    }
    double u, v, pdf_uv;
    m_distribution.sample(u1, u2, u, v, pdf_uv);
    const double sin_theta = std::sin(v * kPi);
    if (!(pdf_uv > 0) || !(sin_theta > 0)) return false;
    dir = uv_to_direction(u, v);
    pdf_out = pdf_uv / (2 * kPi * kPi * sin_theta);
    radiance_out = radiance(dir);
    return std::isfinite(pdf_out);
}

double Environment::pdf(const Vec3& dir) const {
    if (m_constant) return 1.0 / (4 * kPi);
    double u, v;
    direction_to_uv(dir, u, v);
    const double sin_theta = std::sin(v * kPi);
    if (!(sin_theta > 0)) return 0;
    return m_distribution.pdf(u, v) / (2 * kPi * kPi * sin_theta);
}

}  // namespace folio::render
