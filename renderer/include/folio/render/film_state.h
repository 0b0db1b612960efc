#pragma once
// A render's film saved to continue it (folio-render --save-film / --resume-film): per pixel and
// channel the running statistics of its samples (running_stats.h), the passes done and the key
// of the render that made them. Pass s of pixel p always draws from the stream (seed, s, p) and
// each pixel's statistics take one sample per pass in pass order, so a render resumed from the
// film after P passes makes the image of the uninterrupted render, byte for byte -- what the
// float EXR alone cannot give (its means are rounded and its spread is not there).
//
// Layout, little-endian: "FOLIOFLM", u32 version 1, the key (u64 bytes, text), i32 width, i32
// height, i32 passes, then width x height x 3 of (i64 n, f64 mean, f64 m2), u32 CRC-32.
// Written to a temporary name and renamed into place.
#include <string>
#include <vector>

#include "folio/running_stats.h"

namespace folio::render {

struct FilmState {
    int width = 0, height = 0, spp = 0;
    /// What the render was: "name=value" lines (scene fingerprint, size, seed, integrator,
    /// bindings, ...) that a resumed render must repeat.
    std::string key;
    std::vector<RunningStats> stats;  ///< (y * width + x) * 3 + channel
};

void write_film_state(const FilmState& f, const std::string& path);
/// Reads and validates it, and refuses one whose key differs from `expected`, naming the first
/// line that differs.
FilmState read_film_state(const std::string& path, const std::string& expected);

}  // namespace folio::render
