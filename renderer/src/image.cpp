#include "folio/render/image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "folio/error.h"
#include "folio/output_file.h"

#include <stb_image.h>
#include <stb_image_write.h>

namespace folio::render {
namespace {}  // namespace

Image read_exr(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such file");
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const long w = static_cast<long>(dw.max.x) - dw.min.x + 1,
                   h = static_cast<long>(dw.max.y) - dw.min.y + 1;
        if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || w * h > (1l << 28))
            throw Error(path + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                        " is out of range");
        const Imf::ChannelList& ch = file.header().channels();
        for (const char* name : {"R", "G", "B"})
            if (!ch.findChannel(name))
                throw Error(path + ": no channel " + name + " (an RGB image is expected)");
        Image img(static_cast<int>(w), static_cast<int>(h));
        Imf::FrameBuffer fb;
        char* base = reinterpret_cast<char*>(img.rgba.data()) -
                     (static_cast<long>(dw.min.x) + static_cast<long>(dw.min.y) * w) * 4 *
                         static_cast<long>(sizeof(float));
        const size_t xs = 4 * sizeof(float), ys = xs * static_cast<size_t>(w);
        fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys, 1, 1, 0.0));
        fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys, 1, 1, 0.0));
        fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys, 1, 1, 0.0));
        fb.insert("A", Imf::Slice(Imf::FLOAT, base + 3 * sizeof(float), xs, ys, 1, 1, 1.0));
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        for (float& v : img.rgba)
            if (!std::isfinite(v)) v = 0.0f;
        return img;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable OpenEXR file (" + e.what() + ")");
    }
}

namespace {

/// OpenEXR's output into memory: the file is then written through write_output, which checks
/// every byte (OpenEXR's own file stream does not report a full disk).
class MemoryOStream final : public Imf::OStream {
  public:
    explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}
    void write(const char c[], int n) override {
        const size_t end = m_pos + static_cast<size_t>(n);
        if (end > bytes.size()) bytes.resize(end);
        std::copy(c, c + n, bytes.begin() + static_cast<long>(m_pos));
        m_pos = end;
    }
    uint64_t tellp() override { return m_pos; }
    void seekp(uint64_t pos) override { m_pos = static_cast<size_t>(pos); }
    std::vector<char> bytes;

  private:
    size_t m_pos = 0;
};

}  // namespace

void write_exr(const std::string& path, const Image& img) {
    MemoryOStream stream(path);
    try {
        Imf::Header header(img.width, img.height);
        for (const char* name : {"R", "G", "B", "A"})
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(stream, header);
        Imf::FrameBuffer fb;
        char* base = const_cast<char*>(reinterpret_cast<const char*>(img.rgba.data()));
        const size_t xs = 4 * sizeof(float), ys = xs * static_cast<size_t>(img.width);
        const char* names[4] = {"R", "G", "B", "A"};
        for (int c = 0; c < 4; ++c)
            fb.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
        file.setFrameBuffer(fb);
        file.writePixels(img.height);
    } catch (const std::exception& e) {
        throw Error(path + ": cannot encode OpenEXR (" + e.what() + ")");
    }
    write_output_bytes(path, stream.bytes.data(), stream.bytes.size());
}

// sRGB transfer curve, IEC 61966-2-1: 12.92 x below 0.0031308, else 1.055 x^(1/2.4) - 0.055.
double srgb_encode(double x) {
    if (!(x > 0)) return 0;
    if (x >= 1) return 1;
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double e) {
    if (!(e > 0)) return 0;
    if (e >= 1) return 1;
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

void write_png(const std::string& path, const Image& img, double exposure_stops) {
    const double scale = std::exp2(exposure_stops);
    std::vector<unsigned char> bytes(static_cast<size_t>(img.width) * static_cast<size_t>(img.height) * 3);
    for (size_t i = 0, n = bytes.size() / 3; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const double v =
                srgb_encode(static_cast<double>(img.rgba[i * 4 + static_cast<size_t>(c)]) * scale);
            bytes[i * 3 + static_cast<size_t>(c)] = static_cast<unsigned char>(std::lround(v * 255.0));
        }
    // stb encodes in memory; the bytes go out through write_output (errors with their reason).
    std::vector<unsigned char> png;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    if (!stbi_write_png_to_func(append, &png, img.width, img.height, 3, bytes.data(), img.width * 3))
        throw Error(path + ": cannot encode PNG");
    write_output_bytes(path, png.data(), png.size());
}

Texels read_8bit_image(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such file");
    int w = 0, h = 0, c = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &c, 4);
    if (!data)
        throw Error(path + ": not a readable image (" +
                    (stbi_failure_reason() ? stbi_failure_reason() : "unknown") + ")");
    Texels t;
    t.width = w;
    t.height = h;
    t.channels = c;
    t.rgba.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
    for (size_t i = 0; i < t.rgba.size(); ++i)
        t.rgba[i] = data[i] / 255.0f;
    stbi_image_free(data);
    return t;
}

}  // namespace folio::render
