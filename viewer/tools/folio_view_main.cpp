// folio-view: the fitted lobes on a sphere and a page, live (GLFW, OpenGL 3.3 core, Dear ImGui),
// beside the table's in-plane curve; --screenshot renders headless frames (xvfb-run) and exits.
#define GLFW_INCLUDE_NONE
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "folio/brdf_table.h"
#include "folio/error.h"
#include "folio/fit/fit_json.h"
#include "folio/output_file.h"
#include "folio/tool_main.h"
#include "lobe_shader.h"
#include "preview.h"

namespace {

using namespace folio;
using namespace folio::view;

constexpr int kPanelWidth = 500;  // the controls, left of the views

GLuint compile(GLenum kind, const char* src) {
    const GLuint s = glCreateShader(kind);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw Error(std::string("GLSL: ") + log);
    }
    return s;
}

GLuint program() {
    const GLuint p = glCreateProgram();
    glAttachShader(p, compile(GL_VERTEX_SHADER, kVertexShader));
    glAttachShader(p, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    glLinkProgram(p);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) throw Error("GLSL: the preview program does not link");
    return p;
}

void parse_pair(const std::string& s, double& a, double& b, const char* flag) {
    if (std::sscanf(s.c_str(), "%lf,%lf", &a, &b) != 2)
        throw Error(std::string(flag) + " " + s + ": expected THETA,PHI in degrees");
}

struct Curves {
    std::vector<float> table, fit;
};

// In-plane luminance curves, exit -89..89 deg, for the incidence (theta, phi); recomputed each
// frame (358 evaluations), since lobe toggles change the fit's.
Curves in_plane_curves(const FitModel& model, const BrdfTable* table, const SpectralWeights& w, double theta,
                       double phi) {
    Curves c;
    const Vec3 wi = direction_deg(theta, phi);
    const auto lum = [&](const Spectrum& f) {
        double y = 0;
        for (int i = 0; i < f.n && i < static_cast<int>(w.y.size()); ++i)
            y += w.y[static_cast<size_t>(i)] * f[i];
        return y;
    };
    for (int e = -89; e <= 89; ++e) {
        const Vec3 wo = in_plane_exit_direction(phi, e);
        c.fit.push_back(static_cast<float>(lum(model.f(wi, wo))));
        if (table) c.table.push_back(static_cast<float>(lum(table->f(wi, wo))));
    }
    return c;
}

// Both curves on one log axis, drawn with ImGui's draw list.
void plot_curves(const Curves& c) {
    const ImVec2 size(300, 150);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(25, 25, 30, 255));
    float lo = 1e30f, hi = -1e30f;
    for (const std::vector<float>* v : {&c.table, &c.fit})
        for (float x : *v)
            if (x > 1e-6f) {
                lo = std::min(lo, std::log10(x));
                hi = std::max(hi, std::log10(x));
            }
    if (!(hi > lo)) {
        lo = -3;
        hi = 1;
    }
    const auto draw = [&](const std::vector<float>& v, ImU32 colour) {
        for (size_t i = 1; i < v.size(); ++i) {
            const auto y = [&](float x) {
                return p0.y + size.y * (1 - (std::log10(std::max(x, 1e-6f)) - lo) / (hi - lo));
            };
            const float n = static_cast<float>(v.size() - 1);
            const float x0 = p0.x + size.x * static_cast<float>(i - 1) / n,
                        x1 = p0.x + size.x * static_cast<float>(i) / n;
            dl->AddLine(ImVec2(x0, y(v[i - 1])), ImVec2(x1, y(v[i])), colour, 1.5f);
        }
    };
    draw(c.table, IM_COL32(230, 230, 230, 255));
    draw(c.fit, IM_COL32(255, 90, 60, 255));
    ImGui::Dummy(size);
    ImGui::Text("white: table, red: fit (luminance, log scale %.1f..%.1f)", static_cast<double>(lo),
                static_cast<double>(hi));
}

struct ViewOptions {
    std::string fit_path = std::string(FOLIO_SOURCE_DIR) + "/assets/scenes/default/paper.fit.json";
    std::string table_path, size = "1500x560", screenshot, light;
    int frames = 3;
    double exposure = 0, ambient = 0.05;
    bool no_ui = false, quiet = false;
};

/// WIDTHxHEIGHT, each within [kMinSize, kMaxSize].
std::pair<int, int> parse_size(const std::string& size) {
    constexpr int kMinSize = 64, kMaxSize = 8192;
    int width = 0, height = 0;
    if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < kMinSize || height < kMinSize ||
        width > kMaxSize || height > kMaxSize)
        throw Error("--size " + size + ": expected WIDTHxHEIGHT, each " + std::to_string(kMinSize) + ".." +
                    std::to_string(kMaxSize));
    return {width, height};
}

/// GLFW and an OpenGL 3.3 core window for the life of the object; released on any exit.
class GlWindow {
  public:
    GlWindow(int width, int height, bool resizable) {
        if (!glfwInit()) throw Error("cannot initialise GLFW (no display? run under xvfb-run)");
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        glfwWindowHint(GLFW_RESIZABLE, resizable ? GLFW_TRUE : GLFW_FALSE);
        m_window = glfwCreateWindow(width, height, "folio-view", nullptr, nullptr);
        if (!m_window) {
            glfwTerminate();
            throw Error("cannot open an OpenGL 3.3 core window (no display or no GL 3.3? run under xvfb-run "
                        "with Mesa)");
        }
        glfwMakeContextCurrent(m_window);
        glfwSwapInterval(resizable ? 1 : 0);
    }
    GlWindow(const GlWindow&) = delete;
    GlWindow& operator=(const GlWindow&) = delete;
    ~GlWindow() {
        glfwDestroyWindow(m_window);
        glfwTerminate();
    }
    GLFWwindow* get() const { return m_window; }

  private:
    GLFWwindow* m_window = nullptr;
};

/// Dear ImGui on the window for the life of the object (nothing when off).
class ImGuiSession {
  public:
    ImGuiSession(GLFWwindow* window, bool on) : m_on(on) {
        if (!on) return;
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 330 core");
    }
    ImGuiSession(const ImGuiSession&) = delete;
    ImGuiSession& operator=(const ImGuiSession&) = delete;
    ~ImGuiSession() {
        if (!m_on) return;
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    bool on() const { return m_on; }

  private:
    bool m_on;
};

/// What the viewer shows: the fit (read once: its lobes and its reported errors), the table it
/// came from if given, and the controls' state.
struct Preview {
    FitModel model;
    nlohmann::json fit_error;  // the fit file's "error" object, or null
    std::string fit_path;
    std::unique_ptr<BrdfTable> table;
    SpectralWeights weights;
    PreviewSettings settings;
    double inc_theta = 45, inc_phi = 0;  // the in-plane curves' incidence

    Preview(const nlohmann::json& fit, const ViewOptions& o)
        : model(fit::params_from_json(fit, o.fit_path)),
          fit_error(fit.is_object() && fit.contains("error") ? fit["error"] : nlohmann::json()),
          fit_path(o.fit_path), weights(spectral_weights(model.params().wavelengths_nm)) {
        if (!o.table_path.empty()) table = std::make_unique<BrdfTable>(BrdfTable::load(o.table_path));
        settings.exposure_stops = o.exposure;
        settings.ambient = o.ambient;
        if (!o.light.empty())
            parse_pair(o.light, settings.light_theta_deg, settings.light_phi_deg, "--light");
    }
};

/// Dragging in the views turns the light.
class LightDrag {
  public:
    void update(GLFWwindow* window, bool ui, PreviewSettings& s) {
        double mx, my;
        glfwGetCursorPos(window, &mx, &my);
        const bool down = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS &&
                          !(ui && ImGui::GetIO().WantCaptureMouse);
        if (down && m_dragging) {
            s.light_phi_deg = std::fmod(s.light_phi_deg + (mx - m_last_x) * 0.5 + 360.0, 360.0);
            s.light_theta_deg = std::clamp(s.light_theta_deg + (my - m_last_y) * 0.3, 0.0, 89.0);
        }
        m_dragging = down;
        m_last_x = mx;
        m_last_y = my;
    }

  private:
    double m_last_x = 0, m_last_y = 0;
    bool m_dragging = false;
};

/// The sphere and the page, drawn by the lobe shader with the fit's parameters.
void draw_views(GLuint prog, GLuint vao, const Preview& v, int fw, int fh, bool ui) {
    const auto uni = [&](const char* n) { return glGetUniformLocation(prog, n); };
    const PreviewSettings& s = v.settings;
    glViewport(0, 0, fw, fh);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glUseProgram(prog);
    glBindVertexArray(vao);
    const std::array<Rgb3, kLobeCount> amp = lobe_rgb(v.model, v.weights, s);
    const LobeParams& p = v.model.params();
    const Vec3 l = light_direction(s);
    const double tilt = radians(s.page_tilt_deg);
    glUniform2f(uni("u_window"), static_cast<float>(fw), static_cast<float>(fh));
    glUniform3f(uni("u_light"), static_cast<float>(l.x), static_cast<float>(l.y), static_cast<float>(l.z));
    glUniform1f(uni("u_irradiance"), static_cast<float>(s.irradiance));
    glUniform1f(uni("u_exposure"), static_cast<float>(s.exposure_stops));
    glUniform1f(uni("u_ambient"), static_cast<float>(s.ambient));
    const char* names[kLobeCount] = {"u_kd", "u_ks", "u_kr", "u_kl"};
    for (int k = 0; k < kLobeCount; ++k)
        glUniform3f(uni(names[k]), static_cast<float>(amp[static_cast<size_t>(k)][0]),
                    static_cast<float>(amp[static_cast<size_t>(k)][1]),
                    static_cast<float>(amp[static_cast<size_t>(k)][2]));
    glUniform1i(uni("u_oren_nayar"), p.oren_nayar ? 1 : 0);
    glUniform1f(uni("u_sigma"), static_cast<float>(p.sigma));
    glUniform1f(uni("u_ax"), static_cast<float>(p.alpha_x));
    glUniform1f(uni("u_ay"), static_cast<float>(p.alpha_y));
    glUniform1f(uni("u_ar"), static_cast<float>(p.alpha_r));
    glUniform1f(uni("u_cx"), static_cast<float>(p.cx));
    glUniform1f(uni("u_cy"), static_cast<float>(p.cy));
    glUniform1f(uni("u_cz"), static_cast<float>(p.cz));
    glUniform1f(uni("u_n"), static_cast<float>(p.n));
    glUniform3f(uni("u_page_normal"), 0.0f, static_cast<float>(std::sin(tilt)),
                static_cast<float>(std::cos(tilt)));
    for (int shape = 0; shape < 2; ++shape) {
        const int left = ui ? kPanelWidth : 0;
        const Disk d = shape == 0 ? sphere_layout(fw, fh, left) : page_layout(fw, fh, left);
        glUniform1i(uni("u_shape"), shape);
        glUniform2f(uni("u_centre"), static_cast<float>(d.cx), static_cast<float>(d.cy));
        glUniform1f(uni("u_radius"), static_cast<float>(d.radius));
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
}

/// The controls panel: the fit's name and errors, light, exposure, lobes, the in-plane curves.
void draw_panel(Preview& v, int fh) {
    PreviewSettings& s = v.settings;
    const LobeParams& p = v.model.params();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), static_cast<float>(fh)),
                             ImGuiCond_Always);
    ImGui::Begin("folio-view", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::Text("%s  (%s)", p.model_name().c_str(), v.fit_path.c_str());
    if (v.fit_error.is_object())
        ImGui::Text("fit error: l2_cos %.3f  log_rmse %.4f  below 80: %.4f", v.fit_error.value("l2_cos", 0.0),
                    v.fit_error.value("log_rmse", 0.0), v.fit_error.value("log_rmse_below_80", 0.0));
    float lt = static_cast<float>(s.light_theta_deg), lp = static_cast<float>(s.light_phi_deg);
    if (ImGui::SliderFloat("light theta", &lt, 0, 89)) s.light_theta_deg = lt;
    if (ImGui::SliderFloat("light phi", &lp, 0, 360)) s.light_phi_deg = lp;
    float ex = static_cast<float>(s.exposure_stops), am = static_cast<float>(s.ambient);
    if (ImGui::SliderFloat("exposure", &ex, -4, 4)) s.exposure_stops = ex;
    if (ImGui::SliderFloat("ambient", &am, 0, 0.5f)) s.ambient = am;
    const char* lobe_names[kLobeCount] = {"diffuse", "specular (GGX)", "retro", "Lafortune"};
    for (int k = 0; k < kLobeCount; ++k) {
        if (!p.lobes.contains(static_cast<Lobe>(k))) continue;
        if (ImGui::Checkbox(lobe_names[k], &s.enabled[k]))
            v.model.set_enabled(static_cast<Lobe>(k), s.enabled[k]);
    }
    float it = static_cast<float>(v.inc_theta), ip = static_cast<float>(v.inc_phi);
    if (ImGui::SliderFloat("incidence theta", &it, 0, 89)) v.inc_theta = it;
    if (ImGui::SliderFloat("incidence phi", &ip, 0, 360)) v.inc_phi = ip;
    plot_curves(in_plane_curves(v.model, v.table.get(), v.weights, v.inc_theta, v.inc_phi));
    ImGui::Text("%.1f frames/s", static_cast<double>(ImGui::GetIO().Framerate));
    ImGui::End();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

/// The back buffer as a PNG (rows flipped to top-down), written through write_output.
void save_screenshot(const std::string& path, int fw, int fh) {
    std::vector<unsigned char> px(static_cast<size_t>(fw) * static_cast<size_t>(fh) * 3), flipped(px.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, fw, fh, GL_RGB, GL_UNSIGNED_BYTE, px.data());
    const size_t row = static_cast<size_t>(fw) * 3;
    for (int y = 0; y < fh; ++y)
        std::copy(px.begin() + static_cast<long>(static_cast<size_t>(fh - 1 - y) * row),
                  px.begin() + static_cast<long>(static_cast<size_t>(fh - y) * row),
                  flipped.begin() + static_cast<long>(static_cast<size_t>(y) * row));
    std::vector<unsigned char> png;  // encoded in memory
    if (!stbi_write_png_to_func(
            [](void* out, void* data, int bytes) {
                auto* v = static_cast<std::vector<unsigned char>*>(out);
                v->insert(v->end(), static_cast<unsigned char*>(data),
                          static_cast<unsigned char*>(data) + bytes);
            },
            &png, fw, fh, 3, flipped.data(), fw * 3))
        throw Error(path + ": cannot encode PNG");
    write_output_bytes(path, png.data(), png.size());
}

int run(const ViewOptions& o) {
    const auto [width, height] = parse_size(o.size);
    Preview view(fit::read_fit_json(o.fit_path), o);
    const GlWindow window(width, height, o.screenshot.empty());
    const GLuint prog = program();
    GLuint vao = 0;
    glGenVertexArrays(1, &vao);
    const ImGuiSession ui(window.get(), !o.no_ui);
    LightDrag drag;
    for (int frame = 1; !glfwWindowShouldClose(window.get()); ++frame) {
        glfwPollEvents();
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window.get(), &fw, &fh);
        drag.update(window.get(), ui.on(), view.settings);
        draw_views(prog, vao, view, fw, fh, ui.on());
        if (ui.on()) draw_panel(view, fh);
        if (!o.screenshot.empty() && frame >= o.frames) {
            save_screenshot(o.screenshot, fw, fh);
            if (!o.quiet)
                std::printf("folio-view: %d frames, wrote %s (%dx%d)\n", frame, o.screenshot.c_str(), fw, fh);
            break;
        }
        glfwSwapBuffers(window.get());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"folio-view: interactive preview of fitted lobes beside their table"};
    app.set_version_flag("--version", std::string("folio-view ") + FOLIO_VERSION);
    ViewOptions o;
    int threads = 1;
    int64_t seed = 0;
    app.add_option("fit", o.fit_path, "fit file from folio-fit (default: the default paper's)")
        ->capture_default_str();
    app.add_option("--table", o.table_path,
                   "the table the fit came from: its in-plane curve beside the fit's");
    app.add_option("--size", o.size, "window size WxH")->capture_default_str();
    app.add_option("--screenshot", o.screenshot, "render --frames frames, write the last as PNG, exit");
    app.add_option("--frames", o.frames, "frames before the screenshot")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--light", o.light, "light direction THETA,PHI (deg, from the view axis)");
    app.add_option("--exposure", o.exposure, "stops");
    app.add_option("--ambient", o.ambient, "constant radiance times the diffuse albedo")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--no-ui", o.no_ui, "the two views only, no controls");
    app.add_flag("--quiet", o.quiet, "no status line after the screenshot");
    // Every folio tool takes --threads and --seed; the viewer draws on the GPU and draws nothing
    // at random, so both are accepted and change nothing.
    app.add_option("--threads", threads, "accepted like every tool's; the GPU does the work");
    app.add_option("--seed", seed, "accepted like every tool's; nothing is random");
    return folio::tool_main("folio-view", app, argc, argv, [&] { return run(o); });
}
