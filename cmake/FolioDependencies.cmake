# Every dependency comes from a Debian 12 package (./folio installs them). A missing optional
# dependency switches its part off with one clear message; the simulator's are required.

find_package(Threads REQUIRED)
find_package(embree 3 REQUIRED)            # libembree-dev 3.13
find_package(nlohmann_json 3 REQUIRED)     # nlohmann-json3-dev
find_package(CLI11 2 REQUIRED)             # libcli11-dev

macro(folio_optional_off option why)
  if(${option})
    message(STATUS "Folio: ${option} switched OFF: ${why}")
    set(${option} OFF CACHE BOOL "" FORCE)
  endif()
endmacro()

if(FOLIO_WITH_FIT)
  find_package(Ceres 2 QUIET)              # libceres-dev 2.1
  if(NOT Ceres_FOUND)
    folio_optional_off(FOLIO_WITH_FIT "Ceres not found (apt-get install libceres-dev)")
  endif()
endif()

if(FOLIO_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)   # libopenmpi-dev 4.1, openmpi-bin (mpirun); the C API
  if(NOT MPI_CXX_FOUND)
    folio_optional_off(FOLIO_WITH_MPI "MPI not found (apt-get install libopenmpi-dev openmpi-bin)")
  endif()
endif()

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(FOLIO_STB QUIET IMPORTED_TARGET stb)          # libstb-dev: stb's implementation as a library
endif()

if(FOLIO_WITH_RENDERER)
  find_package(OpenEXR 3 QUIET)            # libopenexr-dev 3.1
  find_package(TinyGLTF QUIET)             # libtinygltf-dev 2.7
  # OpenSubdiv 3.5's CMake config names a static library Debian does not ship: locate it by hand.
  find_library(FOLIO_OSD_CPU_LIBRARY NAMES osdCPU)
  find_path(FOLIO_OSD_INCLUDE_DIR NAMES opensubdiv/far/topologyRefiner.h)
  if(NOT OpenEXR_FOUND)
    folio_optional_off(FOLIO_WITH_RENDERER "OpenEXR not found (apt-get install libopenexr-dev)")
  elseif(NOT TinyGLTF_FOUND)
    folio_optional_off(FOLIO_WITH_RENDERER "tinygltf not found (apt-get install libtinygltf-dev)")
  elseif(NOT FOLIO_OSD_CPU_LIBRARY OR NOT FOLIO_OSD_INCLUDE_DIR)
    folio_optional_off(FOLIO_WITH_RENDERER "OpenSubdiv osdCPU not found (apt-get install libosd-dev)")
  elseif(NOT FOLIO_STB_FOUND)
    folio_optional_off(FOLIO_WITH_RENDERER "stb not found (apt-get install libstb-dev pkg-config)")
  endif()
endif()

if(FOLIO_WITH_VIEWER)
  find_package(glfw3 3.3 QUIET)            # libglfw3-dev
  find_package(OpenGL QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FOLIO_IMGUI QUIET IMPORTED_TARGET imgui)   # libimgui-dev 1.86
  endif()
  if(NOT glfw3_FOUND)
    folio_optional_off(FOLIO_WITH_VIEWER "GLFW not found (apt-get install libglfw3-dev)")
  elseif(NOT OpenGL_FOUND)
    folio_optional_off(FOLIO_WITH_VIEWER "OpenGL not found (apt-get install libgl-dev)")
  elseif(NOT FOLIO_IMGUI_FOUND)
    folio_optional_off(FOLIO_WITH_VIEWER "Dear ImGui not found (apt-get install libimgui-dev)")
  elseif(NOT FOLIO_STB_FOUND)
    folio_optional_off(FOLIO_WITH_VIEWER "stb not found (apt-get install libstb-dev)")
  endif()
endif()

if(FOLIO_WITH_TESTS)
  find_package(GTest REQUIRED)             # libgtest-dev
endif()
if(FOLIO_WITH_BENCHMARKS)
  find_package(benchmark QUIET)            # libbenchmark-dev
  if(NOT benchmark_FOUND)
    folio_optional_off(FOLIO_WITH_BENCHMARKS "Google Benchmark not found (apt-get install libbenchmark-dev)")
  endif()
endif()
