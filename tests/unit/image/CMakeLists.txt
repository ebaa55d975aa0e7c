# The tests write their own JPEGs with libjpeg (folio itself only reads them).
find_package(JPEG REQUIRED)
folio_unit_tests(image folio_image JPEG::JPEG)
