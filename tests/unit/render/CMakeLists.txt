# Renderer pieces: the environment light (CPU), the page texture cache (on the headless display).
folio_unit_tests(render folio_render folio_headless)
