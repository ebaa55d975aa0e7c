# folio_evdev: touch input from evdev -- the evemu reader/writer, the decoder, the live devices
# (over the EvdevSys call layer, so tests substitute a fake kernel) and openRecording. Linux
# headers only (linux/input.h, inotify); no library beyond folio's own.
file(GLOB folio_evdev_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER folio_evdev_srcs EXCLUDE REGEX "_main\\.cpp$")
add_library(folio_evdev STATIC ${folio_evdev_srcs})
# Callers include "platform/linux/evdev/touch_input.h" (or "evdev/touch_input.h").
target_include_directories(folio_evdev PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/platform/linux
  ${PROJECT_SOURCE_DIR}/src)
# folio_touch: the gesture-script parser (touch scripts extend it) and input/touch_event.h.
target_link_libraries(folio_evdev PUBLIC folio_touch folio_core PRIVATE folio_warnings)

# folio-touch: decode / synth / record (README "folio-touch"). Lands at the top of the build tree.
add_executable(folio-touch folio_touch_main.cpp)
target_link_libraries(folio-touch PRIVATE folio_evdev folio_warnings)
set_target_properties(folio-touch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS folio-touch)
