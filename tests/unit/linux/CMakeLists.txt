# platform/linux without a display: the reading-position file (power-loss-safe writes through an
# injectable system-call seam) and its path.
folio_unit_tests(linux folio_linux)
