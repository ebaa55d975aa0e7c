cmake_minimum_required(VERSION 3.25)
project(folio VERSION 0.1.0 LANGUAGES CXX)

# folio: a physically simulated book reader. See README.md.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FOLIO_BUILD_TESTS "Build the unit and integration tests" ON)
option(FOLIO_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(FOLIO_NATIVE "Tune for the build machine (-march=native); never for cross builds" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ccache, when installed, caches compiles across build trees and clones (paths relative to the
# source tree, so two checkouts share hits). FOLIO_CCACHE=OFF turns it off.
option(FOLIO_CCACHE "Compile through ccache when it is installed" ON)
find_program(FOLIO_CCACHE_PROGRAM ccache)
if(FOLIO_CCACHE AND FOLIO_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
      CCACHE_NOHASHDIR=1 ${FOLIO_CCACHE_PROGRAM})
endif()

# Warnings are errors in our own code; third-party headers come in as SYSTEM.
add_library(folio_warnings INTERFACE)
# GCC only (clang rejects the names): maybe-uninitialized, and restrict, which GCC 12 raises falsely
# at -O3 for `"literal" + std::string&&` (GCC bug 105329); both stay visible as warnings.
target_compile_options(folio_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror -Wshadow
  $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized -Wno-error=restrict>)
if(FOLIO_NATIVE AND NOT CMAKE_CROSSCOMPILING)
  target_compile_options(folio_warnings INTERFACE -march=native)
endif()

# Fuzz builds (clang only): instrument all of our code for coverage + ASan/UBSan, so the fuzzers
# see the libraries they link; the fuzz binaries themselves add -fsanitize=fuzzer (tests/fuzz).
set(FOLIO_FUZZ_ENABLED OFF)
if(FOLIO_BUILD_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(FOLIO_FUZZ_ENABLED ON)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer -g)
    add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  else()
    message(WARNING "FOLIO_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++); fuzz targets skipped")
  endif()
endif()

enable_testing()
add_subdirectory(src)
add_subdirectory(platform)
if(FOLIO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FOLIO_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# cmake --install and the .deb (cpack): the binaries, the kiosk unit, the sample book, the README.
include(cmake/packaging.cmake)
