find_package(GTest REQUIRED)
include(GoogleTest)

# Under a cross build every target binary runs in qemu-user (CMAKE_CROSSCOMPILING_EMULATOR from the
# toolchain file). Mesa's llvmpipe spins forever under qemu-user unless both variables below are set,
# so the test binaries get them through their emulator command (gtest discovery included).
set(FOLIO_TEST_EMULATOR "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(FOLIO_TEST_EMULATOR env LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true
      ${CMAKE_CROSSCOMPILING_EMULATOR})
endif()

set(FOLIO_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# FOLIO_TESTS_ONLY: build and register only the tests of these tests/unit folders (no integration
# tests, no GL probe); empty: all tests. The armhf-neon preset runs "solver;sim" this way (its build
# preset builds only those test binaries).
set(FOLIO_TESTS_ONLY "" CACHE STRING "tests/unit folders whose tests alone are built (empty: all)")
function(folio_tests_wanted folder out)
  if(NOT FOLIO_TESTS_ONLY OR folder IN_LIST FOLIO_TESTS_ONLY)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# One GoogleTest binary per folder of src/ (tests/unit/<folder>/*.cpp), plus shared test support.
function(folio_unit_tests folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${FOLIO_TESTS_DIR}/unit/${folder}/*.cpp)
  folio_tests_wanted(${folder} wanted)
  if(NOT srcs OR NOT wanted)
    return()
  endif()
  set(exe test_${folder})
  add_executable(${exe} ${srcs})
  target_include_directories(${exe} PRIVATE ${FOLIO_TESTS_DIR})
  target_link_libraries(${exe} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main folio_warnings)
  target_compile_definitions(${exe} PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(FOLIO_TEST_EMULATOR)
    set_target_properties(${exe} PROPERTIES CROSSCOMPILING_EMULATOR "${FOLIO_TEST_EMULATOR}")
  endif()
  # Discovery runs the binary (under qemu for cross builds) right after it is linked; a hang there
  # is cut off by DISCOVERY_TIMEOUT, a hang in a test by TIMEOUT (CTest kills the process).
  # COST: ctest -j starts the costly first. A fresh build tree has no timing data, and under
  # qemu the simulation and GL suites (minutes each) would otherwise start in folder order and
  # leave one job running alone at the end. Integration scripts have 100.
  set(cost 0)
  if(folder MATCHES "^(sim|headless|render|reader)$")
    set(cost 50)
  elseif(folder MATCHES "^(solver|mesh|eink)$")
    set(cost 20)
  endif()
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 120
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit TIMEOUT 600 COST ${cost})
endfunction()

folio_unit_tests(core folio_core)
folio_unit_tests(book folio_book folio_image)
folio_unit_tests(solver folio_solver)
folio_unit_tests(sim folio_sim folio_turn)
folio_unit_tests(view folio_view)
folio_unit_tests(input folio_input folio_turn)
# The no-allocation tests count through one replaced operator new (tests/support/alloc_counter).
foreach(exe test_solver test_input)
  if(TARGET ${exe})
    target_sources(${exe} PRIVATE ${FOLIO_TESTS_DIR}/support/alloc_counter.cpp)
  endif()
endforeach()
# Folders whose tests need more than a library (GL, a fake DRM layer): tests/unit/<folder>/
# CMakeLists.txt calls folio_unit_tests(<folder> <libraries>) itself.
foreach(folder mesh image eink render headless kms reader evdev linux)
  folio_tests_wanted(${folder} wanted)
  if(wanted AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/CMakeLists.txt)
    add_subdirectory(unit/${folder})
  endif()
endforeach()
if(FOLIO_TESTS_ONLY)
  return()
endif()

# The instruction-counting TCG plugin of scripts/device-cost.sh, checked on a loop of known length.
add_subdirectory(device_cost)

# gles_probe: exact floor/fract/mod/conversions on this GLES2 (docs/armhf-llvmpipe.md).
add_subdirectory(gles_probe)

# Integration tests: every tests/integration/*.sh is one CTest test (label integration).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# Fuzz targets are added from the top level when FOLIO_BUILD_FUZZ is ON (tests/fuzz).
