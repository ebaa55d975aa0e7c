# Headless display: EGL surfaceless (Mesa) + GLES2 FBO, frames read back for PNGs and tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
add_library(folio_headless STATIC headless_display.cpp contact_sheet.cpp)
target_include_directories(folio_headless PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_headless PUBLIC folio_core folio_image PkgConfig::EGL PkgConfig::GLESV2
  PRIVATE folio_warnings)

# folio-frame-bench: the tour's frame-time distribution on a 400-page book, page decodes in the
# frame against the decode worker (prints figures; not a test). Counts heap allocations with
# folio-bench's counter, wrapping malloc/calloc/realloc at link time.
if(TARGET folio_reader)
  add_executable(folio-frame-bench frame_bench_main.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter_wrap.cpp)
  target_include_directories(folio-frame-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(folio-frame-bench PRIVATE FOLIO_ALLOC_COUNTER_WRAPS_MALLOC)
  target_link_libraries(folio-frame-bench PRIVATE folio_headless folio_reader folio_render folio_input
    folio_book folio_warnings)
  target_compile_definitions(folio-frame-bench PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(folio-frame-bench PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
  set_target_properties(folio-frame-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
