# Cross toolchain: Debian 12 multiarch, 32-bit ARM hard-float (arm-linux-gnueabihf). No sysroot: the
# cross libc and libstdc++ live in /usr/arm-linux-gnueabihf, target libraries (libgtest-dev:armhf, ...)
# in /usr/lib/arm-linux-gnueabihf, arch-independent headers (Eigen at /usr/include/eigen3) in
# /usr/include. Packages: scripts/install-deps.sh cross.
#
# Code generation is the Debian armhf default (-march=armv7-a+fp -mfloat-abi=hard -mthumb, i.e. VFPv3-D16,
# no NEON). FOLIO_ARMHF_FPU (e.g. neon, neon-vfpv4) opts in to a specific FPU for a known device; note
# that neon-vfpv4 needs a Cortex-A7/A15 or newer (a Cortex-A9 has NEON but only VFPv3).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(FOLIO_TRIPLET arm-linux-gnueabihf)

set(CMAKE_C_COMPILER ${FOLIO_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${FOLIO_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${FOLIO_TRIPLET})

# -Wno-psabi: silence GCC's "parameter passing for argument of type ... changed in GCC 7.1" notes
# (an ABI note about GCC 6 compatibility, irrelevant when everything is built with one compiler).
set(FOLIO_ARMHF_FPU "" CACHE STRING "Optional -mfpu= for armhf (empty: Debian default)")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES FOLIO_ARMHF_FPU)
set(CMAKE_C_FLAGS_INIT "-Wno-psabi")
set(CMAKE_CXX_FLAGS_INIT "-Wno-psabi")
if(FOLIO_ARMHF_FPU)
  string(APPEND CMAKE_C_FLAGS_INIT " -mfpu=${FOLIO_ARMHF_FPU}")
  string(APPEND CMAKE_CXX_FLAGS_INIT " -mfpu=${FOLIO_ARMHF_FPU}")
endif()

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

# Run target binaries (gtest discovery, ctest) with qemu-user; no binfmt_misc needed. The emulated
# core is a real one, so an instruction the build's FPU setting does not allow fails as on a device:
# Cortex-A9 for the Debian default (VFPv3-D16 code; the A9 has no VFPv4), Cortex-A7 for vfpv4 FPUs.
# -L points at a prefix that holds only a /proc/cpuinfo for that core (qemu-arm-root.cmake: without it
# Mesa's llvmpipe computes floor(x) == x under qemu-arm; and no cross libc in it, whose loader does
# not match the multiarch libc).
if(FOLIO_ARMHF_FPU MATCHES "vfpv4")
  set(FOLIO_QEMU_CPU cortex-a7)
else()
  set(FOLIO_QEMU_CPU cortex-a9)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/qemu-arm-root.cmake)
set(FOLIO_QEMU_ROOT ${CMAKE_BINARY_DIR}/qemu-arm-root)
folio_qemu_arm_root(${FOLIO_QEMU_ROOT} ${FOLIO_QEMU_CPU})
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm-static;-cpu;${FOLIO_QEMU_CPU};-L;${FOLIO_QEMU_ROOT})
