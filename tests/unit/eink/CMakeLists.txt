# The e-ink policy, dithering and damage tests (portable; the camera comes from folio_view).
folio_unit_tests(eink folio_eink folio_view)
