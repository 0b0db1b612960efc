# folio_table: the .gbrdf contract between simulator and renderers. Standard library only.
add_library(folio_table STATIC
  src/geodesic_dome.cpp)
target_include_directories(folio_table PUBLIC include)
target_link_libraries(folio_table PRIVATE folio_warnings PUBLIC folio_sanitize)
