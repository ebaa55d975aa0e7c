# The KMS tests run against a fake DRM device (fake_drm.h) and a fake scanout surface: no /dev/dri,
# no GPU, so they also run under qemu-user in the cross builds.
folio_unit_tests(kms folio_kms)
