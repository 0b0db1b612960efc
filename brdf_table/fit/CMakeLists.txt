# folio_fit_io: fit files and error metrics (no Ceres), read by the renderer and the viewer.
# folio_fit + folio-fit: the Ceres fit (FOLIO_WITH_FIT).
add_library(folio_fit_io STATIC src/fit_samples.cpp src/fit_json.cpp src/gltf_material.cpp)
target_include_directories(folio_fit_io PUBLIC include)
target_link_libraries(folio_fit_io PUBLIC folio_table nlohmann_json::nlohmann_json folio_sanitize PRIVATE folio_warnings)

if(FOLIO_WITH_FIT)
  add_library(folio_fit STATIC src/lobe_fit.cpp src/gltf_export.cpp)
  target_link_libraries(folio_fit PUBLIC folio_fit_io PRIVATE Ceres::ceres folio_warnings)

  add_executable(folio-fit tools/folio_fit_main.cpp)
  target_compile_definitions(folio-fit PRIVATE FOLIO_VERSION="${PROJECT_VERSION}" FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(folio-fit PRIVATE folio_fit folio_tool folio_warnings)
endif()
