cmake_minimum_required(VERSION 3.25)
project(folio VERSION 0.1.0 LANGUAGES CXX)

# Folio: a virtual goniospectrophotometer for paper and the renderer that uses its tables.
# Dependency direction (README, "Layout"): core <- brdf_table <- sim, renderer, viewer; nothing
# points back.

option(FOLIO_WITH_RENDERER "Build folio-render (Embree, tinygltf, OpenSubdiv, OpenEXR)" ON)
option(FOLIO_WITH_VIEWER "Build folio-view (GLFW, OpenGL, Dear ImGui)" ON)
option(FOLIO_WITH_FIT "Build folio-fit (Ceres)" ON)
option(FOLIO_WITH_MPI "folio-sim runs one capture over the ranks of mpirun (Open MPI)" ON)
option(FOLIO_WITH_TESTS "Build the GoogleTest suites" ON)
option(FOLIO_WITH_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FOLIO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FOLIO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/FolioWarnings.cmake)
include(cmake/FolioDependencies.cmake)

add_subdirectory(core)
add_subdirectory(brdf_table)
add_subdirectory(sim)
if(FOLIO_WITH_RENDERER)
  add_subdirectory(renderer)
endif()
if(FOLIO_WITH_VIEWER)
  add_subdirectory(viewer)
endif()

if(FOLIO_WITH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

message(STATUS "Folio ${PROJECT_VERSION}: simulator ON, fit ${FOLIO_WITH_FIT}, "
               "renderer ${FOLIO_WITH_RENDERER}, viewer ${FOLIO_WITH_VIEWER}, "
               "tests ${FOLIO_WITH_TESTS}, benchmarks ${FOLIO_WITH_BENCHMARKS}, sanitize ${FOLIO_SANITIZE}")
