# The reader: record format, turn lifecycle, gestures through the reader, the frame loop.
folio_unit_tests(reader folio_reader folio_headless)
if(TARGET test_reader)
  target_sources(test_reader PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp)
endif()
