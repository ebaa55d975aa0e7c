# libFuzzer targets (FOLIO_BUILD_FUZZ=ON with clang; see the "fuzz" preset). Added from the top-level
# CMakeLists.txt. All of our code is compiled with -fsanitize=fuzzer-no-link,address,undefined there,
# so a fuzzer gets coverage feedback from the libraries it links.
#
#   folio_fuzz_target(<name> <source> <libs>...)
# builds <name> from tests/fuzz/<source> with -fsanitize=fuzzer,address,undefined, linked to <libs>,
# and registers the CTest test fuzz.<name> (label fuzz) that fuzzes for a bounded time:
#   <name> -max_total_time=20 -rss_limit_mb=2048 [-dict=...] <build>/tests/fuzz/corpus/<name> [tests/fuzz/corpus/<name>]
# with the libFuzzer dictionary tests/fuzz/corpus/<name>.dict (or tests/fuzz/<name>.dict) if present.
# New inputs go to the build-tree corpus only; tests/fuzz/corpus/<name>/ (if present) is the read-only
# seed corpus. Crash/leak/timeout inputs are written to <build>/tests/fuzz/artifacts/<name>-*.
# Reproduce one:  build/fuzz/tests/fuzz/<name> <artifact file>
# The custom target folio_fuzz builds every fuzz target (the fuzz build preset builds only that).

if(NOT TARGET folio_fuzz)
  add_custom_target(folio_fuzz)
endif()

set(FOLIO_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest (-max_total_time)")

function(folio_fuzz_target name source)
  if(NOT FOLIO_FUZZ_ENABLED)
    return()
  endif()
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARGN} folio_warnings)
  target_compile_definitions(${name} PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(folio_fuzz ${name})

  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  file(MAKE_DIRECTORY ${corpus} ${artifacts})
  set(dirs ${corpus})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  set(dict "")
  foreach(d ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}.dict ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    if(EXISTS ${d})
      set(dict -dict=${d})
      break()
    endif()
  endforeach()
  math(EXPR ctest_timeout "${FOLIO_FUZZ_SECONDS} * 3 + 60")
  add_test(NAME fuzz.${name}
    COMMAND ${name} -max_total_time=${FOLIO_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
            -print_final_stats=1 -artifact_prefix=${artifacts}/${name}- ${dict} ${dirs}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${ctest_timeout}
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

# The fuzz sources are written by the people who own the parsers; build each once it exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_book_file.cpp)
  folio_fuzz_target(fuzz_book_file fuzz_book_file.cpp folio_book)
endif()
# fuzz_image decodes bytes as PNG/JPEG through folio_image (libpng, libjpeg-turbo).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_image.cpp AND TARGET folio_image)
  folio_fuzz_target(fuzz_image fuzz_image.cpp folio_image)
endif()
# fuzz_gesture exercises only the gesture-script parser. folio_input also pulls in folio_sim, and
# building the simulation's template instantiations once more with clang + ASan costs more CPU than
# the whole host build (~580 of ~2050 CPU s of scripts/test.sh, measured). So link the parser's own
# library (folio_touch) when src/ has it; otherwise compile the parser source into the fuzzer with
# folio_core. FOLIO_FUZZ_FULL_INPUT=ON links folio_input as a whole instead.
option(FOLIO_FUZZ_FULL_INPUT "fuzz_gesture links all of folio_input (and so builds folio_sim)" OFF)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_gesture.cpp)
  set(gesture_parser ${PROJECT_SOURCE_DIR}/src/input/gesture_script.cpp)
  if(FOLIO_FUZZ_FULL_INPUT)
    folio_fuzz_target(fuzz_gesture fuzz_gesture.cpp folio_input)
  elseif(TARGET folio_touch)
    folio_fuzz_target(fuzz_gesture fuzz_gesture.cpp folio_touch)
  elseif(EXISTS ${gesture_parser})
    folio_fuzz_target(fuzz_gesture fuzz_gesture.cpp folio_core)
    if(TARGET fuzz_gesture)
      target_sources(fuzz_gesture PRIVATE ${gesture_parser})
    endif()
  else()
    folio_fuzz_target(fuzz_gesture fuzz_gesture.cpp folio_input)
  endif()
endif()
# fuzz_evdev: the evemu reader and the evdev decoder (folio_evdev links only folio_touch and
# folio_core, so no simulation templates are built for it).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_evdev.cpp AND TARGET folio_evdev)
  folio_fuzz_target(fuzz_evdev fuzz_evdev.cpp folio_evdev)
endif()
