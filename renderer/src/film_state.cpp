#include "folio/render/film_state.h"

#include <algorithm>
#include <sstream>

#include "folio/error.h"
#include "folio/state_file.h"

namespace folio::render {
namespace {

/// The first line of `a` that `b` does not have at the same place, or "" when they agree.
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream x(a), y(b);
    std::string la, lb;
    while (true) {
        const bool ga = static_cast<bool>(std::getline(x, la)), gb = static_cast<bool>(std::getline(y, lb));
        if (!ga && !gb) return "";
        if (!ga || !gb || la != lb)
            return (ga ? la : "(nothing)") + " against this render's " + (gb ? lb : "(nothing)");
    }
}

const StateKind kFilm{{'F', 'O', 'L', 'I', 'O', 'F', 'L', 'M'}, 1, "film", "folio-render"};

}  // namespace

void write_film_state(const FilmState& f, const std::string& path) {
    StateWriter w(kFilm);
    w.reserve(f.stats.size() * 24 + f.key.size() + 64);
    w.put_string(f.key);
    w.put<int32_t>(f.width);
    w.put<int32_t>(f.height);
    w.put<int32_t>(f.spp);
    for (const RunningStats& s : f.stats) {
        w.put<int64_t>(s.n);
        w.put<double>(s.mean);
        w.put<double>(s.m2);
    }
    w.write(path);
}

FilmState read_film_state(const std::string& path, const std::string& expected) {
    StateReader r(path, kFilm);
    FilmState f;
    f.key = r.string();
    const std::string diff = first_difference(f.key, expected);
    if (!diff.empty())
        throw Error(path + ": the saved film is of another render (" + diff +
                    "); resume with the scene, options and bindings that made it");
    f.width = r.get<int32_t>();
    f.height = r.get<int32_t>();
    f.spp = r.get<int32_t>();
    const uint64_t count =
        static_cast<uint64_t>(std::max(0, f.width)) * static_cast<uint64_t>(std::max(0, f.height)) * 3;
    if (f.width < 1 || f.height < 1 || f.spp < 1 || r.remaining() != count * 24)
        throw Error(path + ": the saved film's size does not match its pixels");
    f.stats.resize(count);
    for (RunningStats& s : f.stats) {
        s.n = r.get<int64_t>();
        s.mean = r.get<double>();
        s.m2 = r.get<double>();
    }
    return f;
}

}  // namespace folio::render
