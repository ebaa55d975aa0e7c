# Renderer pieces: the environment light (CPU), the page texture cache (on the headless display),
# and the frame path's allocations (counted by tests/support/alloc_counter.cpp).
folio_unit_tests(render folio_render folio_headless)
if(TARGET test_render)
  target_sources(test_render PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp)
endif()
