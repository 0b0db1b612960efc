// libFuzzer target for the .gbrdf reader: any bytes give a table or a folio::Error, never a
// crash, a sanitizer report or an unbounded allocation. Built with clang (FOLIO_FUZZ=ON):
//   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFOLIO_FUZZ=ON
//   cmake --build build/fuzz --target gbrdf_reader_fuzz
//   build/fuzz/bin/gbrdf_reader_fuzz -max_total_time=600 -rss_limit_mb=2048 corpus/ tests/data/gbrdf_corpus
#include <cstddef>
#include <cstdint>

#include "folio/brdf_table.h"
#include "folio/error.h"
#include "folio/gbrdf_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        folio::TableData t = folio::decode_gbrdf(data, size, "fuzz");
        // A table that decodes must also be usable.
        const folio::BrdfTable table(std::move(t), "fuzz");
        double f[64];
        table.f(folio::direction_deg(30, 10), folio::direction_deg(40, 200), f);
        folio::BxdfSample s;
        table.sample_f(folio::direction_deg(30, 10), 0.3, 0.6, 0.2, s);
    } catch (const folio::Error&) {
    }
    return 0;
}
