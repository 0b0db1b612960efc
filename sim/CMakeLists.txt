# folio_sim: optics, materials, microstructure builders, transport, capture, theory.
add_library(folio_sim STATIC
  src/optics/fresnel.cpp
  src/optics/mueller.cpp
  src/material/spectral_curve.cpp
  src/material/material.cpp
  src/material/material_library.cpp
  src/theory/scallan_borch.cpp
  src/theory/stack_of_plates.cpp
  src/theory/kubelka_munk.cpp
  src/theory/lambertian_backing.cpp
  src/theory/clear_slab.cpp
  src/theory/thin_film.cpp
  src/theory/sphere_scattering.cpp
  src/theory/radiative_transfer.cpp
  src/theory/adding_doubling.cpp
  src/theory/quadrature.cpp
  src/optics/film_stack.cpp
  src/model/json_reader.cpp
  src/model/model_spec.cpp
  src/model/spectrum_reader.cpp
  src/geometry/sample_scene.cpp
  src/geometry/plane_stack.cpp
  src/geometry/scene_builder.cpp
  src/geometry/component_registry.cpp
  src/geometry/layers.cpp
  src/geometry/formation.cpp
  src/geometry/halfspace.cpp
  src/geometry/spheres.cpp
  src/geometry/dense_packing.cpp
  src/geometry/platelets.cpp
  src/geometry/particle_deposition.cpp
  src/geometry/sphere_components.cpp
  src/geometry/fibres.cpp
  src/geometry/fibre_web.cpp
  src/geometry/ink.cpp
  src/geometry/film.cpp
  src/geometry/turbid.cpp
  src/transport/path_tracer.cpp
  src/capture/tally.cpp
  src/run/simulate.cpp
  src/run/checkpoint.cpp
  src/run/shard.cpp
  src/run/experiment.cpp
  src/run/measure.cpp
  src/instruments/colorimetry.cpp
  src/instruments/instrument_geometry.cpp)
target_include_directories(folio_sim PUBLIC include)
target_link_libraries(folio_sim PUBLIC folio_table embree nlohmann_json::nlohmann_json Threads::Threads
                      folio_sanitize PRIVATE folio_warnings)

add_executable(folio-sim tools/folio_sim_main.cpp tools/measure_command.cpp tools/sweep_command.cpp
               tools/materials_command.cpp)
target_compile_definitions(folio-sim PRIVATE FOLIO_VERSION="${PROJECT_VERSION}" FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(folio-sim PRIVATE folio_sim folio_tool folio_warnings)
if(FOLIO_WITH_MPI)
  target_sources(folio-sim PRIVATE tools/mpi_rank_group.cpp)
  target_compile_definitions(folio-sim PRIVATE FOLIO_WITH_MPI=1)
  target_link_libraries(folio-sim PRIVATE MPI::MPI_CXX)
endif()
