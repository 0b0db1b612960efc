# folio-view: the fitted lobes live (GLFW, OpenGL 3.3 core, Dear ImGui with its GLFW/OpenGL3
# backends from Debian's libimgui.a).

# The preview's layout and colours, shared with the pixel test's CPU reference.
add_library(folio_view_preview STATIC src/preview.cpp)
target_include_directories(folio_view_preview PUBLIC src)
target_link_libraries(folio_view_preview PUBLIC folio_table PRIVATE folio_warnings)

add_executable(folio-view tools/folio_view_main.cpp src/lobe_shader.cpp)
target_compile_definitions(folio-view PRIVATE FOLIO_VERSION="${PROJECT_VERSION}" FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(folio-view PRIVATE folio_view_preview folio_fit_io folio_tool glfw OpenGL::GL PkgConfig::FOLIO_IMGUI PkgConfig::FOLIO_STB folio_warnings)

