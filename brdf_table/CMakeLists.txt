# folio_table: the .gbrdf contract between simulator and renderers -- the table and the analytic
# lobes alone, on folio_core. Standard library only: a renderer plugin takes these two.
add_library(folio_table STATIC
  src/frame.cpp
  src/geodesic_dome.cpp
  src/dome_mesh.cpp
  src/dome_locator.cpp
  src/dome_reconstruction.cpp
  src/spherical_polygon.cpp
  src/entry_coding.cpp
  src/gbrdf_format.cpp
  src/brdf_table.cpp
  src/table_builder.cpp
  src/table_merge.cpp
  src/table_check.cpp
  src/table_bsdf.cpp
  src/baked_table.cpp
  src/rgl/tensor_file.cpp
  src/rgl/bilinear_warp.cpp
  src/rgl/rgl_bsdf.cpp
  src/rgl/rgl_export.cpp
  src/lobes/ggx.cpp
  src/lobes/fit_model.cpp
  src/lobes/gltf_pbr.cpp)
target_include_directories(folio_table PUBLIC include)
# The baked lookup never reads errno: sqrt without its errno check is a single instruction there.
set_source_files_properties(src/baked_table.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(folio_table PRIVATE folio_warnings PUBLIC folio_core folio_sanitize)

add_executable(folio-table tools/folio_table_main.cpp)
target_compile_definitions(folio-table PRIVATE FOLIO_VERSION="${PROJECT_VERSION}")
# merge finishes the shards of a capture with the simulator's tallies (sim/run/shard.h).
target_link_libraries(folio-table PRIVATE folio_table folio_sim folio_tool nlohmann_json::nlohmann_json folio_warnings)
add_subdirectory(fit)
