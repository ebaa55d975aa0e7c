# The reader (src/reader): reading progress, the turn lifecycle, the grip, when to save; the
# saved position's record format; the frame loop behind a touch source and a display.
folio_library(folio_reader .)
target_link_libraries(folio_reader PUBLIC folio_render folio_mesh folio_input folio_eink folio_book
  folio_core)
