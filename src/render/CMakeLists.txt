# folio_render: the GLES2 renderer (GLSL ES 1.00), its environment light, shadow map and page
# texture cache. Links the system's libGLESv2 through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
folio_library(folio_render .)
target_link_libraries(folio_render PUBLIC folio_mesh folio_view folio_image folio_eink folio_core
  PkgConfig::GLESV2)
