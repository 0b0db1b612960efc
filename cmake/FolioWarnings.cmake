# Warnings and sanitizer flags live on INTERFACE targets, linked by Folio's own targets only.
add_library(folio_warnings INTERFACE)
target_compile_options(folio_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
                       -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2)

add_library(folio_sanitize INTERFACE)
if(FOLIO_SANITIZE)
  target_compile_options(folio_sanitize INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(folio_sanitize INTERFACE -fsanitize=address,undefined)
endif()
if(FOLIO_FUZZ)
  # Coverage instrumentation for everything the fuzz targets reach.
  target_compile_options(folio_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_compile_definitions(folio_sanitize INTERFACE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  target_link_options(folio_sanitize INTERFACE -fsanitize=address,undefined)
endif()
