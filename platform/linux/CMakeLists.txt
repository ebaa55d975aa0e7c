# The `folio` binary: sim -> mesh -> render -> display (headless EGL, or KMS when that backend is
# built). Lands at the top of the build tree like folio-sim.
add_executable(folio folio_main.cpp)
target_link_libraries(folio PRIVATE folio_headless folio_render folio_input folio_book folio_eink
  folio_warnings)
if(TARGET folio_kms)
  target_compile_definitions(folio PRIVATE FOLIO_HAVE_KMS=1)
  target_link_libraries(folio PRIVATE folio_kms)
endif()
set_target_properties(folio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS folio)
