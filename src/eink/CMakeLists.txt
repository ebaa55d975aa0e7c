# folio_eink: the e-ink update policy, ordered dithering (GLSL snippet + CPU reference) and damage
# rectangles. Portable (Eigen only).
folio_library(folio_eink .)
target_link_libraries(folio_eink PUBLIC folio_core)
