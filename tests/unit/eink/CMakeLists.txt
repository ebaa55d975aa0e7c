# The e-ink policy, dithering and damage tests (the camera comes from folio_view). One test runs the
# GLSL dither snippet on Mesa's llvmpipe (EGL surfaceless) against the CPU reference.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EINK_TEST_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(EINK_TEST_GLES REQUIRED IMPORTED_TARGET glesv2)
folio_unit_tests(eink folio_eink folio_view PkgConfig::EINK_TEST_EGL PkgConfig::EINK_TEST_GLES)
# Not a test: CPU costs of the policy, damage rects and the dither reference (prints medians).
add_executable(bench_eink EXCLUDE_FROM_ALL ${FOLIO_TESTS_DIR}/bench/bench_eink.cpp)
target_link_libraries(bench_eink PRIVATE folio_eink folio_view folio_warnings)
