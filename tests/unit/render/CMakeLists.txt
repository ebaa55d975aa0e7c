# Renderer pieces: the environment light (CPU), the page texture cache (on the headless display),
# and the frame path's allocations (counted by tests/support/alloc_counter*.cpp), decodes included.
folio_unit_tests(render folio_render folio_headless)
if(TARGET test_render)
  target_sources(test_render PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp
    ${FOLIO_TESTS_DIR}/support/alloc_counter_wrap.cpp)
  # malloc wrapped as in folio-bench: C allocations of the linked code count too.
  target_link_options(test_render PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
endif()
