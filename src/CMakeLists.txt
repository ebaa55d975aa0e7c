# One static library per folder of the portable core; each folder only links the ones below it
# (see docs/architecture.md). Sources are picked up per folder so a new file needs no edit here.
function(folio_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)  # header-only so far: an empty stub keeps it a normal STATIC library
    set(srcs ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
    file(CONFIGURE OUTPUT ${srcs} CONTENT "// ${dir}/ has no .cpp yet (generated)\n")
  endif()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC Eigen3::Eigen PRIVATE folio_warnings ${ARGN})
endfunction()

folio_library(folio_core core)
folio_library(folio_solver solver)
target_link_libraries(folio_solver PUBLIC folio_core)
# The factorization kernel is multiply-adds: let the compiler fuse them (ISO C++ mode turns
# contraction off), so -march=native on x86 and every aarch64 build use FMA instructions.
target_compile_options(folio_solver PRIVATE -ffp-contract=fast)
folio_library(folio_book book)
# Book folders probe their page images' headers (folio_image is defined further down).
target_link_libraries(folio_book PUBLIC folio_core PRIVATE folio_image)
folio_library(folio_sim sim)
target_link_libraries(folio_sim PUBLIC folio_solver folio_book folio_core)
folio_library(folio_view view)
target_link_libraries(folio_view PUBLIC folio_core)
# input/ is two libraries: the touch side (gesture scripts, picking, drag targets) knows nothing of
# the simulation, so parsers and their fuzzers build without the simulation's templates; the
# driver that applies gestures to a simulation links both.
file(GLOB touch_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/input/*.cpp)
list(FILTER touch_srcs EXCLUDE REGEX "gesture_driver\\.cpp$")
add_library(folio_touch STATIC ${touch_srcs})
target_include_directories(folio_touch PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_touch PUBLIC folio_view folio_core PRIVATE folio_warnings)
add_library(folio_input STATIC input/gesture_driver.cpp)
target_link_libraries(folio_input PUBLIC folio_touch folio_sim PRIVATE folio_warnings)

add_executable(folio-sim tools/folio_sim_main.cpp)
target_link_libraries(folio-sim PRIVATE folio_input folio_turn folio_sim folio_warnings)
# Tools land at the top of the build tree: build/<preset>/folio-sim.
set_target_properties(folio-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS folio-sim)

# Floors above the simulation (mesh, images, rendering, the reader): each folder with a
# CMakeLists.txt of its own defines its library (folio_<folder>).
foreach(dir mesh image eink render reader)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Book tools (they need folio_image): folio-pack turns a PDF or a folder of images into a book
# folder; folio-typeset (host only, FreeType) typesets the sample book's pages.
if(TARGET folio_image)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/folio_pack_main.cpp)
    file(GLOB pack_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/pack/*.cpp)
    add_executable(folio-pack tools/folio_pack_main.cpp ${pack_srcs})
    target_link_libraries(folio-pack PRIVATE folio_book folio_image folio_view folio_warnings)
    set_target_properties(folio-pack PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
    install(TARGETS folio-pack)
  endif()
  find_package(Freetype QUIET)
  if(NOT CMAKE_CROSSCOMPILING AND Freetype_FOUND)
    file(GLOB typeset_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/typeset/*.cpp)
    add_executable(folio-typeset tools/folio_typeset_main.cpp ${typeset_srcs})
    target_link_libraries(folio-typeset PRIVATE folio_image folio_core Freetype::Freetype folio_warnings)
    set_target_properties(folio-typeset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  endif()
endif()

# folio-bench: the error-against-run-time report (scripts/report.sh). It counts heap allocations
# with the tests' counter, wrapping malloc/calloc/realloc at link time. FOLIO_BUILD_BENCH=OFF (the
# cross presets: bench_smoke runs on the host only, see scripts/test.sh) leaves it out.
option(FOLIO_BUILD_BENCH "Build folio-bench" ON)
if(FOLIO_BUILD_BENCH)
  file(GLOB folio_bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/*.cpp)
  add_executable(folio-bench tools/folio_bench_main.cpp ${folio_bench_srcs})
  target_link_libraries(folio-bench PRIVATE folio_input folio_turn folio_sim folio_warnings)
  target_compile_definitions(folio-bench PRIVATE FOLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_sources(folio-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter_wrap.cpp)
  target_include_directories(folio-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(folio-bench PRIVATE FOLIO_ALLOC_COUNTER_WRAPS_MALLOC)
  target_link_options(folio-bench PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
  set_target_properties(folio-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
