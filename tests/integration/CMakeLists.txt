# Integration tests: shell scripts that drive the built folio-sim end to end.
#
# Every tests/integration/<stem>.sh becomes one CTest test named <stem> (label integration), run as
# `bash <script>` in a scratch directory <build>/tests/integration/work/<stem> (created, not emptied)
# with these environment variables:
#   FOLIO_SIM         absolute path of the built folio-sim
#   FOLIO, FOLIO_BENCH, FOLIO_PACK   folio (the reader), folio-bench and folio-pack, when built
#   FOLIO_TOUCH       folio-touch (evemu recordings: decode, synth, record), when built
#   FOLIO_TYPESET     folio-typeset (host builds with FreeType)
#   FOLIO_SOURCE_DIR  the source tree (assets/, tests/data/)
#   FOLIO_BINARY_DIR  the build tree (FOLIO_BUILD_DIR: the same; package.sh runs cpack there)
#   FOLIO_WORK_DIR    the scratch directory (= working directory)
#   FOLIO_EMULATOR    command prefix to run target binaries: empty on a host build,
#                     "qemu-aarch64-static -L /" (etc.) on a cross build.
#                     Run the tool as:   $FOLIO_EMULATOR "$FOLIO_SIM" args...   (prefix unquoted)
# Cross builds also get LP_NUM_THREADS=0 and MESA_SHADER_CACHE_DISABLE=true (Mesa under qemu-user).
# Exit status 0 = pass, 77 = skipped (scripts/test.sh counts a skip as a failure), anything else =
# fail. Time limit 600 s per test; a script can be
# registered by hand with another limit: folio_integration_test(<name> <script> TIMEOUT <seconds>)
# from tests/integration/extra.cmake (optional), but then it must not end in .sh or it is added twice.

find_program(FOLIO_BASH bash REQUIRED)

if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " FOLIO_EMULATOR_CMD)
else()
  set(FOLIO_EMULATOR_CMD "")
endif()

function(folio_integration_test name script)
  cmake_parse_arguments(arg "" "TIMEOUT" "" ${ARGN})
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif()
  if(NOT TARGET folio-sim)
    message(WARNING "folio_integration_test(${name}): no folio-sim target; skipped")
    return()
  endif()
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name}
    COMMAND ${FOLIO_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
    WORKING_DIRECTORY ${work})
  set(env
    "FOLIO_SIM=$<TARGET_FILE:folio-sim>"
    "FOLIO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "FOLIO_BINARY_DIR=${PROJECT_BINARY_DIR}"
    "FOLIO_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "FOLIO_WORK_DIR=${work}"
    "FOLIO_EMULATOR=${FOLIO_EMULATOR_CMD}")
  foreach(pair folio-bench:FOLIO_BENCH folio-pack:FOLIO_PACK folio:FOLIO folio-typeset:FOLIO_TYPESET
             folio-touch:FOLIO_TOUCH)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 tool)
    list(GET pair 1 var)
    if(TARGET ${tool})
      list(APPEND env "${var}=$<TARGET_FILE:${tool}>")
    endif()
  endforeach()
  if(FOLIO_EMULATOR_CMD)
    list(APPEND env LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true)
  endif()
  # COST: ctest -j starts the highest cost first. A fresh build tree has no timing data yet, and
  # the scripts (registered last, many seconds each, minutes under qemu) would otherwise start at
  # the end and leave the other job idle while the last one runs.
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${env}"
    LABELS integration
    TIMEOUT ${arg_TIMEOUT}
    COST 100
    SKIP_RETURN_CODE 77)
endfunction()

# One test per script, picked up automatically (the glob is re-checked at build time).
file(GLOB folio_integration_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.sh)
list(SORT folio_integration_scripts)
# sample_book.sh regenerates the sample book with folio-typeset, a host tool (FreeType): it is not
# registered where that tool is not built (cross builds), rather than registered and skipped (the
# test command counts a skip as a failure).
foreach(script IN LISTS folio_integration_scripts)
  get_filename_component(stem ${script} NAME_WLE)
  get_filename_component(file ${script} NAME)
  if(stem STREQUAL "sample_book" AND NOT TARGET folio-typeset)
    continue()
  endif()
  # Likewise bench_smoke where folio-bench is not built (FOLIO_BUILD_BENCH=OFF).
  if(stem STREQUAL "bench_smoke" AND NOT TARGET folio-bench)
    continue()
  endif()
  folio_integration_test(${stem} ${file})
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake OPTIONAL)
