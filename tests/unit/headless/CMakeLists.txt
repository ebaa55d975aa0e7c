# Headless display and screenshot tests (EGL surfaceless on Mesa; they skip only without it).
folio_unit_tests(headless folio_headless folio_render folio_input folio_book)
