# The reader: record format, turn lifecycle, grip, frame loop (headless GL for the loop tests).
folio_unit_tests(reader folio_reader folio_headless)
