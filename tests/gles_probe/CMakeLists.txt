# gles_probe (standalone, no folio code): floor, fract, mod, ceil and float->int conversions in
# highp and mediump on Mesa's llvmpipe, compared with the CPU. One CTest test (label unit): under
# qemu-arm without the toolchain's /proc/cpuinfo prefix it fails (docs/armhf-llvmpipe.md). Run it
# by hand with -v to see every wrong value.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PROBE_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(PROBE_GLES REQUIRED IMPORTED_TARGET glesv2)
add_executable(gles_probe gles_probe.cpp)
target_link_libraries(gles_probe PRIVATE PkgConfig::PROBE_EGL PkgConfig::PROBE_GLES folio_warnings)
set_target_properties(gles_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(FOLIO_TEST_EMULATOR)
  set_target_properties(gles_probe PROPERTIES CROSSCOMPILING_EMULATOR "${FOLIO_TEST_EMULATOR}")
endif()
add_test(NAME gles_probe COMMAND gles_probe)
set_tests_properties(gles_probe PROPERTIES LABELS unit TIMEOUT 300 SKIP_RETURN_CODE 77)
