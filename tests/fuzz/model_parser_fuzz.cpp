// libFuzzer target for the model-file parser: any bytes give a ModelSpec or a folio::Error, never
// a crash, a sanitizer report, another exception type or an unbounded allocation (the memory
// estimate refuses what cannot fit before anything is built). Built with clang (FOLIO_FUZZ=ON):
//   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DFOLIO_FUZZ=ON
//   cmake --build build/fuzz --target model_parser_fuzz
//   build/fuzz/bin/model_parser_fuzz -max_total_time=600 -rss_limit_mb=2048 -dict=tests/fuzz/model.dict \
//       corpus/ tests/data/model_corpus
// Every input kept in tests/data/model_corpus is parsed again by ctest (ModelRegression).
#include <cstddef>
#include <cstdint>
#include <string>

#include "folio/error.h"
#include "folio/model/json_reader.h"
#include "folio/model/model_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const folio::Json j =
            folio::parse_json_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.model.json");
        const folio::ModelSpec m = folio::parse_model(j, "fuzz.model.json");
        (void)m.incidences();
    } catch (const folio::Error&) {
    }
    return 0;
}
