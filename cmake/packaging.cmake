# Installing folio (`cmake --install`) and packaging it as a Debian package (`cpack` in the build
# directory: build/<preset>/folio_<version>_<arch>.deb). Included from the top CMakeLists.txt
# after every target is defined.
#
#   bin/                      folio, folio-touch (when built), and the tools that install
#                             themselves (folio-sim, folio-pack, folio-kms-probe)
#   lib/systemd/system/       folio.service (not enabled: `systemctl enable --now folio.service`)
#   share/folio/sample/       the sample book: book.ini + pages/ (not its sources)
#   share/doc/folio/          README.md
include(GNUInstallDirs)

# The kiosk unit names /usr/bin/folio, /usr/share/folio and /usr/share/doc/folio; an install to
# another prefix gets those paths rewritten. Done at install time, not configure time, because
# cpack installs with its own prefix (/usr), `cmake --install --prefix P` with P.
set(FOLIO_UNIT_SOURCE ${PROJECT_SOURCE_DIR}/platform/linux/folio.service)
set(FOLIO_UNIT_STAGED ${PROJECT_BINARY_DIR}/install/folio.service)
install(CODE "
  set(prefix \"\${CMAKE_INSTALL_PREFIX}\")
  file(READ \"${FOLIO_UNIT_SOURCE}\" unit)
  if(NOT prefix STREQUAL \"/usr\")
    string(REPLACE \"/usr/bin/folio\" \"\${prefix}/${CMAKE_INSTALL_BINDIR}/folio\" unit \"\${unit}\")
    string(REPLACE \"/usr/share/doc/folio\" \"\${prefix}/${CMAKE_INSTALL_DATADIR}/doc/folio\" unit \"\${unit}\")
    string(REPLACE \"/usr/share/folio\" \"\${prefix}/${CMAKE_INSTALL_DATADIR}/folio\" unit \"\${unit}\")
  endif()
  file(WRITE \"${FOLIO_UNIT_STAGED}\" \"\${unit}\")
")
install(FILES ${FOLIO_UNIT_STAGED} DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/assets/sample/book.ini DESTINATION ${CMAKE_INSTALL_DATADIR}/folio/sample)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/sample/pages DESTINATION ${CMAKE_INSTALL_DATADIR}/folio/sample)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/folio)

# ---- CPack: one .deb, architecture from the toolchain ------------------------------------------
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(FOLIO_DEB_ARCH arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(armv7.*|armhf|arm)$")
  set(FOLIO_DEB_ARCH armhf)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(FOLIO_DEB_ARCH amd64)
else()
  set(FOLIO_DEB_ARCH ${CMAKE_SYSTEM_PROCESSOR})
  message(WARNING "packaging: no Debian architecture known for ${CMAKE_SYSTEM_PROCESSOR}")
endif()

set(FOLIO_PACKAGE_MAINTAINER "folio maintainers <maintainers@folio.invalid>" CACHE STRING
    "Maintainer field of the .deb")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME folio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "physically simulated book reader for e-readers")
set(CPACK_PACKAGE_DESCRIPTION "folio shows a book whose pages bend like paper, turned by touch, on \
a DRM/KMS display (e-ink or LCD). Includes a systemd unit to run it as a kiosk (not enabled), \
the sample book and folio-pack to make books from PDFs or images.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${FOLIO_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${FOLIO_DEB_ARCH})
set(CPACK_DEBIAN_PACKAGE_SECTION text)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends by Debian 12 package name, from `readelf -d` of every ELF file in the package (NEEDED:
# libdrm.so.2 libgbm.so.1 libEGL.so.1 libGLESv2.so.2 libpng16.so.16 libjpeg.so.62 libstdc++.so.6
# libm.so.6 libgcc_s.so.1 libc.so.6) with the lower bounds dpkg-shlibdeps gives for the host
# build (the same sources and symbol files on every architecture; libc6 2.35 for hypotf@GLIBC_2.35,
# libdrm2 2.4.112 for drmModeGetConnectorTypeName; libstdc++6 12 = the GCC that built it).
# dpkg-shlibdeps is not run at package time: it does not work for cross builds without a target
# sysroot. tests/integration/package.sh derives the packages again from the binaries (NEEDED ->
# owning package, newest GLIBC_ symbol version) and fails when this list no longer covers them.
# Mesa's drivers are only recommended (libegl1 already pulls in the EGL vendor library): a board
# may bring its own GPU stack.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.35), libstdc++6 (>= 12), libgcc-s1 (>= 3.0), libdrm2 (>= 2.4.112), libgbm1 (>= 8.1~0), \
libegl1, libgles2, libpng16-16 (>= 1.6.2-1), libjpeg62-turbo (>= 1.3.1)")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/cmake/debian/postinst
    ${PROJECT_SOURCE_DIR}/cmake/debian/prerm
    ${PROJECT_SOURCE_DIR}/cmake/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# The .deb lands in the build directory (and cpack's scratch tree under it).
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR})
include(CPack)
