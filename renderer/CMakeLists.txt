# folio_render: the path tracer that renders printed paper from .gbrdf tables.
add_library(folio_render STATIC
  src/color_system.cpp
  src/image.cpp
  src/texture.cpp
  src/distribution.cpp
  src/gltf_loader.cpp
  src/subdivision.cpp
  src/accel.cpp
  src/camera.cpp
  src/environment.cpp
  src/lights.cpp
  src/materials.cpp
  src/render_scene.cpp
  src/integrator.cpp
  src/renderer.cpp
  src/film_state.cpp)
target_include_directories(folio_render PUBLIC include PRIVATE ${FOLIO_OSD_INCLUDE_DIR})
target_link_libraries(folio_render PUBLIC folio_table folio_fit_io embree Threads::Threads folio_sanitize
                      PRIVATE TinyGLTF::TinyGLTF OpenEXR::OpenEXR ${FOLIO_OSD_CPU_LIBRARY} PkgConfig::FOLIO_STB folio_warnings)

add_executable(folio-render tools/folio_render_main.cpp)
target_compile_definitions(folio-render PRIVATE FOLIO_VERSION="${PROJECT_VERSION}" FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(folio-render PRIVATE folio_render folio_tool nlohmann_json::nlohmann_json folio_warnings)
