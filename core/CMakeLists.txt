# folio_core: what every part of Folio stands on -- vectors, directions and the conventions, the
# random numbers, the one error type, running statistics, colour (CIE 1931), outputs written
# safely. Standard library only; everything else depends on it, it on nothing.
add_library(folio_core STATIC
  src/blend_bsdf.cpp
  src/cie.cpp
  src/cie_tables.cpp
  src/crc32.cpp
  src/state_file.cpp
  src/output_file.cpp
  src/parallel.cpp
  src/polarization.cpp)
target_include_directories(folio_core PUBLIC include)
target_link_libraries(folio_core PRIVATE folio_warnings PUBLIC Threads::Threads folio_sanitize)

# folio_tool: what every folio-* executable shares around CLI11 (tool_main.h).
add_library(folio_tool INTERFACE)
target_include_directories(folio_tool INTERFACE tools/include)
target_link_libraries(folio_tool INTERFACE CLI11::CLI11 folio_core)
