# platform/linux: what folio's main needs of Linux besides the display: the evdev touch input
# (evdev/: decoder, evemu recordings, live devices, folio-touch) and the reading-position file.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/evdev/CMakeLists.txt)
  add_subdirectory(evdev)
endif()
file(GLOB folio_linux_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER folio_linux_srcs EXCLUDE REGEX "_main\\.cpp$")
if(NOT folio_linux_srcs)  # nothing but main yet: an empty stub keeps it a normal STATIC library
  set(folio_linux_srcs ${CMAKE_CURRENT_BINARY_DIR}/folio_linux_empty.cpp)
  file(CONFIGURE OUTPUT ${folio_linux_srcs} CONTENT "// platform/linux has no library source yet\n")
endif()
add_library(folio_linux STATIC ${folio_linux_srcs})
target_include_directories(folio_linux PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_linux PUBLIC folio_reader folio_core PRIVATE folio_warnings)

# The `folio` binary: touch -> reader -> sim -> mesh -> render -> display (headless EGL, or KMS
# when that backend is built). Lands at the top of the build tree like folio-sim.
add_executable(folio folio_main.cpp)
target_link_libraries(folio PRIVATE folio_linux folio_headless folio_reader folio_render folio_input
  folio_book folio_eink folio_warnings)
if(TARGET folio_evdev)
  target_link_libraries(folio PRIVATE folio_evdev)
endif()
if(TARGET folio_kms)
  target_compile_definitions(folio PRIVATE FOLIO_HAVE_KMS=1)
  target_link_libraries(folio PRIVATE folio_kms)
endif()
set_target_properties(folio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS folio)
# folio-touch (decode, synth, record evemu recordings) is installed with folio when it is built.
if(TARGET folio-touch)
  install(TARGETS folio-touch)
endif()
