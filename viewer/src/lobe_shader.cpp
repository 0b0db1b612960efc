#include "lobe_shader.h"

namespace folio::view {

// A full-viewport triangle; the fragment shader does the rest.
const char* const kVertexShader = R"(#version 330 core
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

const char* const kFragmentShader = R"(#version 330 core
out vec4 colour;
uniform vec2 u_window;        // window size in pixels
uniform int u_shape;          // 0 sphere, 1 page
uniform vec2 u_centre;        // pixels from the top left
uniform float u_radius;       // pixels
uniform vec3 u_light;         // unit, view space, towards the light
uniform float u_irradiance;
uniform float u_exposure;     // stops
uniform float u_ambient;      // constant radiance times the diffuse albedo
uniform vec3 u_kd, u_ks, u_kr, u_kl;   // lobe amplitudes in linear sRGB
uniform int u_oren_nayar;
uniform float u_sigma, u_ax, u_ay, u_ar, u_cx, u_cy, u_cz, u_n;
uniform vec3 u_page_normal;   // the page's normal (view space); its x axis stays along view x

const float PI = 3.14159265358979323846;

float ggx_distribution(float ax, float ay, vec3 h) {
    float x = h.x / ax, y = h.y / ay;
    float d = x * x + y * y + h.z * h.z;
    return 1.0 / (PI * ax * ay * d * d);
}
float ggx_lambda(float ax, float ay, vec3 w) {
    float a = (w.x * w.x * ax * ax + w.y * w.y * ay * ay) / (w.z * w.z);
    return a / (2.0 * (1.0 + sqrt(1.0 + a)));
}
float ggx_value(float ax, float ay, vec3 wi, vec3 wo) {
    if (!(wi.z > 0.0) || !(wo.z > 0.0)) return 0.0;
    vec3 h = normalize(wi + wo);
    float g2 = 1.0 / (1.0 + ggx_lambda(ax, ay, wi) + ggx_lambda(ax, ay, wo));
    return ggx_distribution(ax, ay, h) * g2 / (4.0 * wi.z * wo.z);
}
float retro_value(float a, vec3 wi, vec3 wo) { return ggx_value(a, a, wi, vec3(-wo.x, -wo.y, wo.z)); }
float oren_nayar_value(float sigma, vec3 wi, vec3 wo) {
    if (!(wi.z > 0.0) || !(wo.z > 0.0)) return 0.0;
    float s2 = sigma * sigma;
    float a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    float b = 0.45 * s2 / (s2 + 0.09);
    float c = max(0.0, wi.x * wo.x + wi.y * wo.y) / max(wi.z, wo.z);
    return (a + b * c) / PI;
}
float lafortune_value(vec3 wi, vec3 wo) {
    if (!(wi.z > 0.0) || !(wo.z > 0.0)) return 0.0;
    float x = u_cx * wi.x * wo.x + u_cy * wi.y * wo.y + u_cz * wi.z * wo.z;
    if (!(x > 1e-30)) return 0.0;
    return (u_n + 1.0) / (2.0 * PI) * exp(u_n * log(x));
}
vec3 brdf(vec3 wi, vec3 wo) {
    float d = u_oren_nayar != 0 ? oren_nayar_value(u_sigma, wi, wo) : ((wi.z > 0.0 && wo.z > 0.0) ? 1.0 / PI : 0.0);
    return u_kd * d + u_ks * ggx_value(u_ax, u_ay, wi, wo) + u_kr * retro_value(u_ar, wi, wo) + u_kl * lafortune_value(wi, wo);
}
float srgb(float x) {
    x = clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}
void main() {
    vec2 px = vec2(gl_FragCoord.x, u_window.y - gl_FragCoord.y);   // from the top left
    vec2 q = (px - u_centre) / u_radius;
    q.y = -q.y;                                                     // view y up
    vec3 n, v;
    if (u_shape == 0) {
        float r2 = dot(q, q);
        if (r2 >= 1.0) discard;
        n = vec3(q, sqrt(1.0 - r2));
        v = vec3(0.0, 0.0, 1.0);
    } else {
        if (abs(q.x) > 1.0 || abs(q.y) > 1.0) discard;
        n = u_page_normal;
        // the page seen from a pinhole 3 radii away: its point under this pixel, and the view
        vec3 py = normalize(cross(n, vec3(1.0, 0.0, 0.0)));
        vec3 p = vec3(q.x, 0.0, 0.0) + py * (-q.y);
        v = normalize(vec3(0.0, 0.0, 3.0) - p);
    }
    // local frame: x the machine direction (view x projected), z the normal
    vec3 t = vec3(1.0, 0.0, 0.0) - n * n.x;
    t = dot(t, t) > 1e-8 ? normalize(t) : vec3(0.0, 1.0, 0.0);
    vec3 b = cross(n, t);
    vec3 wi = vec3(dot(u_light, t), dot(u_light, b), dot(u_light, n));
    vec3 wo = vec3(dot(v, t), dot(v, b), dot(v, n));
    vec3 L = brdf(wi, wo) * max(wi.z, 0.0) * u_irradiance + u_ambient * u_kd;
    float e = exp2(u_exposure);
    colour = vec4(srgb(L.r * e), srgb(L.g * e), srgb(L.b * e), 1.0);
}
)";

}  // namespace folio::view
