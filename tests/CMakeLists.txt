# Unit tests (label unit) run in the Release and the sanitizer builds; validation tests compare
# Monte Carlo against theory (label validation); slow ones are labelled slow.
include(GoogleTest)

# folio_gtest(NAME LABEL LIBRARIES... SOURCES src...): a GoogleTest program of Folio's, its tests
# discovered under LABEL, with the tests/ folder on its include path and FOLIO_SOURCE_DIR.
function(folio_gtest name label)
  cmake_parse_arguments(ARG "" "" "LIBRARIES;SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest_main folio_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# The table's own tests need nothing but the table and GoogleTest (no Embree, no simulator): what
# a renderer plugin takes is tested on its own.
folio_gtest(folio_table_tests unit LIBRARIES folio_table SOURCES
  brdf_table/geodesic_dome_test.cpp
  brdf_table/dome_locator_test.cpp
  brdf_table/dome_mesh_test.cpp
  brdf_table/dome_reconstruction_test.cpp
  brdf_table/spherical_polygon_test.cpp
  brdf_table/gbrdf_format_test.cpp
  brdf_table/brdf_table_test.cpp
  brdf_table/gbrdf_regression_test.cpp
  brdf_table/lobes_test.cpp
  brdf_table/bsdf_test.cpp
  brdf_table/baked_table_test.cpp
  brdf_table/running_stats_test.cpp
  brdf_table/table_check_test.cpp
  brdf_table/output_file_test.cpp
  brdf_table/rgl_export_test.cpp
  brdf_table/gltf_pbr_test.cpp)

folio_gtest(folio_unit_tests unit LIBRARIES folio_sim SOURCES
  sim/fresnel_test.cpp
  sim/mueller_test.cpp
  sim/scallan_borch_test.cpp
  sim/kubelka_munk_test.cpp
  sim/spectral_curve_test.cpp
  sim/model_spec_test.cpp
  sim/transport_unit_test.cpp
  sim/plane_stack_test.cpp
  sim/spheres_test.cpp
  sim/fibres_test.cpp
  sim/ink_test.cpp
  sim/film_test.cpp
  sim/model_regression_test.cpp
  sim/colorimetry_test.cpp
  sim/dense_packing_test.cpp
  sim/platelets_test.cpp
  sim/material_library_test.cpp
  sim/radiative_transfer_test.cpp
  sim/exponential_ziggurat_test.cpp
  sim/sheet_summary_test.cpp
  sim/adaptive_stop_test.cpp
  sim/shared_capture_test.cpp
  sim/sobol_test.cpp
  sim/tally_test.cpp)

folio_gtest(folio_validation_tests validation LIBRARIES folio_sim SOURCES
  sim/validation_layers_test.cpp
  sim/validation_dispersive_test.cpp
  sim/validation_stokes_test.cpp
  sim/validation_kubelka_munk_test.cpp
  sim/validation_table_test.cpp
  sim/validation_paper_test.cpp
  sim/validation_two_sided_test.cpp
  sim/validation_instruments_test.cpp
  sim/validation_clay_gloss_test.cpp
  sim/validation_inks_test.cpp
  sim/validation_grades_test.cpp
  sim/validation_turbid_test.cpp
  sim/validation_sampling_test.cpp)

if(FOLIO_WITH_FIT)
  folio_gtest(folio_fit_tests unit LIBRARIES folio_fit Ceres::ceres SOURCES
    fit/fit_test.cpp
    fit/gltf_export_test.cpp)
  add_test(NAME cli.folio_fit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fit/cli_fit_test.sh $<TARGET_FILE:folio-fit> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.folio_fit PROPERTIES LABELS unit)
endif()

if(FOLIO_WITH_VIEWER)
  folio_gtest(folio_view_tests validation LIBRARIES folio_view_preview folio_fit_io PkgConfig::FOLIO_STB SOURCES
    viewer/view_pixel_test.cpp)
  target_compile_definitions(folio_view_tests PRIVATE FOLIO_VIEW="$<TARGET_FILE:folio-view>")
  add_dependencies(folio_view_tests folio-view)
endif()

if(FOLIO_WITH_RENDERER)
  folio_gtest(folio_render_unit_tests unit LIBRARIES folio_render nlohmann_json::nlohmann_json SOURCES
    renderer/bsdf_arena_test.cpp
    renderer/color_image_test.cpp
    renderer/gltf_test.cpp
    renderer/gltf_regression_test.cpp)

  folio_gtest(folio_render_validation_tests validation LIBRARIES folio_render nlohmann_json::nlohmann_json SOURCES
    renderer/render_validation_test.cpp
    renderer/render_translucent_test.cpp)

  add_test(NAME cli.folio_render
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/renderer/cli_render_test.sh $<TARGET_FILE:folio-render> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.folio_render PROPERTIES LABELS unit)
endif()

add_test(NAME cli.folio_sim_measure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli_measure_test.sh $<TARGET_FILE:folio-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.folio_sim_measure PROPERTIES LABELS cli)
add_test(NAME cli.folio_sim_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli_errors_test.sh $<TARGET_FILE:folio-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.folio_sim_errors PROPERTIES LABELS unit)
add_test(NAME cli.folio_sim_checkpoint
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli_checkpoint_test.sh $<TARGET_FILE:folio-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.folio_sim_checkpoint PROPERTIES LABELS validation)
# Shards merged and (with FOLIO_WITH_MPI) mpirun -np 2 and 3: the table of one process.
set(folio_mpirun "")
if(FOLIO_WITH_MPI)
  set(folio_mpirun ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME cli.folio_sim_shards
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim/cli_shard_test.sh $<TARGET_FILE:folio-sim> $<TARGET_FILE:folio-table>
                 ${PROJECT_SOURCE_DIR} ${folio_mpirun})
set_tests_properties(cli.folio_sim_shards PROPERTIES LABELS validation)

if(FOLIO_WITH_BENCHMARKS)
  add_executable(folio_bench bench/transport_bench.cpp)
  target_link_libraries(folio_bench PRIVATE folio_sim benchmark::benchmark folio_warnings)
  # A short run keeps the benchmark program itself tested (label slow).
  add_executable(folio_table_bench bench/table_bench.cpp)
  target_link_libraries(folio_table_bench PRIVATE folio_sim benchmark::benchmark folio_warnings)
  target_include_directories(folio_table_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(folio_table_bench PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Short runs keep the benchmark programs themselves tested (label slow).
  if(FOLIO_WITH_RENDERER)
    add_executable(folio_render_bench bench/render_bench.cpp)
    target_link_libraries(folio_render_bench PRIVATE folio_render benchmark::benchmark folio_warnings)
    target_compile_definitions(folio_render_bench PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME bench.render_smoke COMMAND folio_render_bench --benchmark_min_time=0.01)
    set_tests_properties(bench.render_smoke PROPERTIES LABELS slow)
  endif()
  # How faithful a table is between its samples, against closed forms (README, issue figures).
  add_executable(folio_table_accuracy bench/table_accuracy.cpp)
  target_link_libraries(folio_table_accuracy PRIVATE folio_sim folio_warnings)
  target_include_directories(folio_table_accuracy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(folio_table_accuracy PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME bench.table_accuracy_smoke COMMAND folio_table_accuracy --quick)
  set_tests_properties(bench.table_accuracy_smoke PROPERTIES LABELS slow)
  # Every transport benchmark, the paper-size scenes included (about 40 s), so none can rot.
  add_test(NAME bench.smoke COMMAND folio_bench --benchmark_min_time=0.01)
  add_test(NAME bench.table_smoke COMMAND folio_table_bench --benchmark_min_time=0.01)
  set_tests_properties(bench.smoke bench.table_smoke PROPERTIES LABELS slow)
endif()

# Every input the fuzzers found (and their seed corpora) is read again by ctest: a table, a
# model or a scene, or a clear error.
add_test(NAME gbrdf.fuzz_regressions COMMAND folio_table_tests --gtest_filter=GbrdfRegression.*)
set_tests_properties(gbrdf.fuzz_regressions PROPERTIES LABELS unit
                     ENVIRONMENT "FOLIO_GBRDF_CORPUS=${CMAKE_CURRENT_SOURCE_DIR}/data/gbrdf_corpus")

if(FOLIO_FUZZ)
  function(folio_fuzz_target name library)
    add_executable(${name} fuzz/${name}.cpp)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ${library})
  endfunction()
  folio_fuzz_target(gbrdf_reader_fuzz folio_table)
  folio_fuzz_target(model_parser_fuzz folio_sim)
  if(FOLIO_WITH_RENDERER)
    folio_fuzz_target(gltf_loader_fuzz folio_render)
  endif()
endif()

add_test(NAME cli.folio_table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/brdf_table/cli_table_test.sh $<TARGET_FILE:folio-sim>
                 $<TARGET_FILE:folio-table> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.folio_table PROPERTIES LABELS unit)

# The tree stays formatted (.clang-format, Debian's clang-format).
add_test(NAME format.clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format.clang_format PROPERTIES LABELS unit)
