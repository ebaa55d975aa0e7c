# Headless display: EGL surfaceless (Mesa) + GLES2 FBO, frames read back for PNGs and tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
add_library(folio_headless STATIC headless_display.cpp contact_sheet.cpp)
target_include_directories(folio_headless PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(folio_headless PUBLIC folio_core folio_image PkgConfig::EGL PkgConfig::GLESV2
  PRIVATE folio_warnings)
