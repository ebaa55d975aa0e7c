# The reader (src/reader): reading progress, the turn lifecycle, the grip, when to save; the
# saved position's record format; the frame loop behind a touch source and a display.
# folio_turn is the turn lifecycle alone (it needs only the simulation), so folio-sim,
# folio-bench and the simulation's tests step books the way the reader does without GL.
add_library(folio_turn STATIC turn_lifecycle.cpp)
target_include_directories(folio_turn PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_turn PUBLIC folio_sim PRIVATE folio_warnings)

file(GLOB reader_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER reader_srcs EXCLUDE REGEX "turn_lifecycle\\.cpp$")
if(NOT reader_srcs)
  set(reader_srcs ${CMAKE_CURRENT_BINARY_DIR}/folio_reader_empty.cpp)
  file(CONFIGURE OUTPUT ${reader_srcs} CONTENT "// src/reader has no source but the lifecycle yet\n")
endif()
add_library(folio_reader STATIC ${reader_srcs})
target_include_directories(folio_reader PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_reader PUBLIC folio_turn folio_render folio_mesh folio_input folio_eink
  folio_book folio_core PRIVATE folio_warnings)
