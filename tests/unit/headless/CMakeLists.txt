# Headless display and screenshot tests (EGL surfaceless on Mesa; they skip only without it).
folio_unit_tests(headless folio_headless folio_render folio_input folio_turn folio_book)

# Not a test: the render bench (build with --target bench_render; prints medians).
add_executable(bench_render EXCLUDE_FROM_ALL ${FOLIO_TESTS_DIR}/bench/bench_render.cpp)
target_link_libraries(bench_render PRIVATE folio_headless folio_render folio_input folio_turn folio_book folio_eink
  folio_warnings)
target_compile_definitions(bench_render PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
