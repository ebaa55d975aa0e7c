# Cross toolchain: Debian 12 multiarch, 64-bit ARM (aarch64-linux-gnu). No sysroot: the cross libc and
# libstdc++ live in /usr/aarch64-linux-gnu, target libraries (libgtest-dev:arm64, ...) in
# /usr/lib/aarch64-linux-gnu, arch-independent headers (Eigen at /usr/include/eigen3) in /usr/include.
# Packages: scripts/install-deps.sh cross.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(FOLIO_TRIPLET aarch64-linux-gnu)

set(CMAKE_C_COMPILER ${FOLIO_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${FOLIO_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${FOLIO_TRIPLET})

# Look in the cross prefix first, then in the host's /usr (which on multiarch only holds the
# target's libraries under lib/<triplet>, plus arch-independent headers and CMake packages).
# Programs (bash, python, ...) always come from the host.
set(CMAKE_FIND_ROOT_PATH /usr/${FOLIO_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config must only see the target's .pc files (and arch-independent ones).
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${FOLIO_TRIPLET}/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# Run target binaries (gtest discovery, ctest) with qemu-user; no binfmt_misc needed. -L / (no
# prefix): the loader is the multiarch /lib/ld-linux-aarch64.so.1 (libc6:arm64), the same build as
# the libc.so.6 that ld.so.cache gives. With -L /usr/aarch64-linux-gnu qemu loaded the cross ld.so
# (libc6-arm64-cross, 2.36-8) next to that libc (2.36-9+deb12uN): they disagree on ld.so's private
# data (_rtld_global is 0x11a0 bytes in one, 0x11a8 in the other), and the first pthread_create
# spins forever walking a wrong list (issue 11 part 4). The cross libc is only for linking.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/)
