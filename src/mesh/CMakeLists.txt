# The book mesh (seed Sec. 3.5): simulation nodes -> vertex and index buffers.
folio_library(folio_mesh .)
target_link_libraries(folio_mesh PUBLIC folio_sim)
