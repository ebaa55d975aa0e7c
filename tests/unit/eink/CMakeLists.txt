folio_unit_tests(eink folio_eink)
