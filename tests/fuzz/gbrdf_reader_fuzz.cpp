// libFuzzer target for the .gbrdf reader: any bytes give a table or a folio::Error, never a
// crash, a sanitizer report or an unbounded allocation. Built with clang (FOLIO_FUZZ=ON):
//   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFOLIO_FUZZ=ON
//   cmake --build build/fuzz --target gbrdf_reader_fuzz
//   build/fuzz/bin/gbrdf_reader_fuzz -max_total_time=600 -rss_limit_mb=2048 corpus/ tests/data/gbrdf_corpus
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "folio/brdf_table.h"
#include "folio/error.h"
#include "folio/gbrdf_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        folio::TableData t = folio::decode_gbrdf(data, size, "fuzz");
        // A table that decodes must also be usable.
        const folio::BrdfTable table(std::move(t), "fuzz");
        const folio::Spectrum f = table.f(folio::direction_deg(30, 10), folio::direction_deg(40, 200));
        const std::optional<folio::ExitSample> s =
            table.sample_exit(folio::direction_deg(30, 10), 0.3, 0.6, 0.2);
        if (!f.is_valid() || (s && !(s->pdf > 0 && std::isfinite(s->pdf)))) __builtin_trap();
    } catch (const folio::Error&) {
    }
    return 0;
}
