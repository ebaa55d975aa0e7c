# Renderer pieces: the environment light (CPU), the page texture cache (on the headless display),
# and the frame path's allocations (counted by the solver tests' operator new replacement).
folio_unit_tests(render folio_render folio_headless)
if(TARGET test_render)
  target_sources(test_render PRIVATE ${FOLIO_TESTS_DIR}/unit/solver/alloc_counter.cpp)
endif()
