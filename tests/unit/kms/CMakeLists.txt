# The KMS tests run against a fake DRM device (fake_drm.h) and a fake scanout surface: no /dev/dri,
# no GPU, so they also run under qemu-user in the cross builds. The frame store test uses Mesa's
# llvmpipe through EGL surfaceless.
find_package(PkgConfig REQUIRED)
pkg_check_modules(KMS_TEST_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(KMS_TEST_GLES REQUIRED IMPORTED_TARGET glesv2)
folio_unit_tests(kms folio_kms PkgConfig::KMS_TEST_EGL PkgConfig::KMS_TEST_GLES)
# qemu-user 7.2 hangs when a forked child dies of a signal (tried: fork + kill(getpid(), SIGTERM)
# with SIG_DFL), so the one death test is not built there; it runs on the host and on a device.
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  target_compile_definitions(test_kms PRIVATE FOLIO_TEST_UNDER_QEMU_USER=1)
endif()
