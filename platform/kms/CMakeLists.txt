# folio_kms: the DRM/KMS display backend (libdrm + GBM + EGL + GLES2), its thin DRM call layer
# (drm_device.h, so tests substitute a fake device) and the SIGTERM/SIGINT stop flag.
find_package(PkgConfig REQUIRED)
pkg_check_modules(DRM REQUIRED IMPORTED_TARGET libdrm)
pkg_check_modules(GBM REQUIRED IMPORTED_TARGET gbm)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)

file(GLOB folio_kms_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER folio_kms_srcs EXCLUDE REGEX "_main\\.cpp$")
add_library(folio_kms STATIC ${folio_kms_srcs})
# Callers include "kms/kms_display.h" (and the headers include "display.h", "core/rect.h").
target_include_directories(folio_kms PUBLIC ${PROJECT_SOURCE_DIR}/platform ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_kms PUBLIC PkgConfig::DRM PRIVATE PkgConfig::GBM PkgConfig::EGL
  PkgConfig::GLESV2 folio_warnings)

# folio-kms-probe: the backend on its own (list cards/connectors/modes; sweep a bar; restore).
add_executable(folio-kms-probe kms_probe_main.cpp)
target_link_libraries(folio-kms-probe PRIVATE folio_kms folio_eink PkgConfig::GLESV2 folio_warnings)
set_target_properties(folio-kms-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS folio-kms-probe)
