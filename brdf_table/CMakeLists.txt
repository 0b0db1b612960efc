# folio_table: the .gbrdf contract between simulator and renderers. Standard library only.
add_library(folio_table STATIC
  src/crc32.cpp
  src/cie.cpp
  src/frame.cpp
  src/geodesic_dome.cpp
  src/spherical_polygon.cpp
  src/gbrdf_format.cpp
  src/brdf_table.cpp
  src/table_builder.cpp
  src/table_merge.cpp
  src/table_check.cpp
  src/output_file.cpp
  src/lobes/ggx.cpp
  src/lobes/fit_model.cpp)
target_include_directories(folio_table PUBLIC include)
target_link_libraries(folio_table PRIVATE folio_warnings PUBLIC folio_sanitize)

# folio_tool: what every folio-* executable shares around CLI11 (tool_main.h).
add_library(folio_tool INTERFACE)
target_include_directories(folio_tool INTERFACE tools/include)
target_link_libraries(folio_tool INTERFACE CLI11::CLI11)

add_executable(folio-table tools/folio_table_main.cpp)
target_compile_definitions(folio-table PRIVATE FOLIO_VERSION="${PROJECT_VERSION}")
target_link_libraries(folio-table PRIVATE folio_table folio_tool nlohmann_json::nlohmann_json folio_warnings)
add_subdirectory(fit)
