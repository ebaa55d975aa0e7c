# folio_image: PNG (libpng) and JPEG (libjpeg-turbo) page images, resampling.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
folio_library(folio_image .)
target_link_libraries(folio_image PUBLIC folio_core PRIVATE PNG::PNG JPEG::JPEG)
