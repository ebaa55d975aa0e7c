folio_unit_tests(mesh folio_mesh folio_sim folio_turn)
if(TARGET test_mesh)
  target_sources(test_mesh PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp)
endif()

# Not a test: prints BookMesh::update() timings (build with --target bench_mesh).
add_executable(bench_mesh EXCLUDE_FROM_ALL ${FOLIO_TESTS_DIR}/bench/bench_mesh.cpp)
target_include_directories(bench_mesh PRIVATE ${FOLIO_TESTS_DIR})
target_link_libraries(bench_mesh PRIVATE folio_mesh folio_sim folio_turn folio_input folio_warnings)
target_compile_definitions(bench_mesh PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
