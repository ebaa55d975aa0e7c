# The evdev decoder, the evemu reader/writer, synth and the live-device layer (against the fake
# kernel of fake_evdev.h: no /dev/input needed, so they also run under qemu-user), plus the
# public panel recordings of tests/data/evemu. The no-allocation test counts operator new.
folio_unit_tests(evdev folio_evdev)
if(TARGET test_evdev)
  target_sources(test_evdev PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp)
endif()
