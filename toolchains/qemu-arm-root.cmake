# The qemu-arm "root" the armhf tests run in: qemu-user 7.2 shows a guest the HOST's /proc/cpuinfo
# (x86 here), and Mesa's llvmpipe on 32-bit ARM asks LLVM for the host CPU and its features, which
# LLVM reads from /proc/cpuinfo. It finds no ARM CPU and no "Features" line, so the JIT targets
# Debian's default triple arm-linux-gnueabihf with no VFP: floats become soft-float helper calls and
# floorf/ceilf/truncf are called with the soft-float convention (argument and result in r0), while
# Debian's libm is hard-float (s0): the caller reads back its own argument, floor(x) == x.
# docs/armhf-llvmpipe.md has the reproduction (tests/gles_probe).
#
# The workaround lives here and only affects the emulated test runs: qemu -L PREFIX opens
# PREFIX/<path> instead of /<path> when that file exists, /proc/cpuinfo included. So the prefix
# holds only a proc/cpuinfo that describes the very core qemu emulates (-cpu), as its Linux kernel
# would. A real device has a real /proc/cpuinfo and needs nothing.
#
# Nothing else goes in the prefix, in particular not the cross libc (/usr/arm-linux-gnueabihf, as
# it once did): qemu would then load that ld-linux-armhf.so.3 (libc6-armhf-cross, 2.36-8) while
# ld.so.cache still gives the multiarch libc.so.6 (libc6:armhf, 2.36-9+deb12uN), and the two
# disagree on ld.so's private data (_rtld_global is 0x930 bytes in one, 0x938 in the other):
# pthread_create then walks a wrong list and crashes or spins forever (issue 11 part 4). Without
# the prefix's lib/ the loader is the multiarch one, from the same build as the libc.
#
# folio_qemu_arm_root(DIR CPU): creates DIR for CPU, qemu's -cpu argument: cortex-a9, cortex-a7 or
# cortex-a9,neon=off. Script mode (tests/gles_probe/matrix.sh):
#   cmake -DDIR=<dir> -DCPU=<cpu> -P toolchains/qemu-arm-root.cmake
function(folio_qemu_arm_root dir cpu)
  if(cpu STREQUAL "cortex-a9,neon=off")
    # A Cortex-A9 built without NEON (Tegra 2-class): what Mesa does when AT_HWCAP has no NEON.
    set(features "half thumb fastmult vfp edsp vfpv3 tls vfpd32")
    set(part 0xc09)
    set(variant 0x1)
    set(revision 0)
  elseif(cpu STREQUAL "cortex-a9")
    # Cortex-A9 (i.MX6-class): VFPv3 with 32 D registers and NEON; no VFPv4, no integer divide.
    set(features "half thumb fastmult vfp edsp neon vfpv3 tls vfpd32")
    set(part 0xc09)
    set(variant 0x2)
    set(revision 10)
  elseif(cpu STREQUAL "cortex-a7")
    # Cortex-A7 (i.MX6UL/i.MX7-class): VFPv4 (fused multiply-add), NEON, integer divide, LPAE.
    set(features "half thumb fastmult vfp edsp neon vfpv3 tls vfpv4 idiva idivt vfpd32 lpae evtstrm")
    set(part 0xc07)
    set(variant 0x0)
    set(revision 5)
  else()
    message(FATAL_ERROR "folio_qemu_arm_root: no /proc/cpuinfo written for CPU '${cpu}'")
  endif()
  file(MAKE_DIRECTORY ${dir}/proc)
  # A prefix made by an older configure linked the cross libc's directories: unlink them (the
  # links only, never what they point to).
  file(GLOB entries /usr/arm-linux-gnueabihf/*)
  foreach(entry IN LISTS entries)
    get_filename_component(name ${entry} NAME)
    if(IS_SYMLINK ${dir}/${name})
      file(REMOVE ${dir}/${name})
    endif()
  endforeach()
  file(CONFIGURE OUTPUT ${dir}/proc/cpuinfo CONTENT "processor\t: 0
model name\t: ARMv7 Processor rev ${revision} (v7l)
BogoMIPS\t: 48.00
Features\t: ${features}
CPU implementer\t: 0x41
CPU architecture: 7
CPU variant\t: ${variant}
CPU part\t: ${part}
CPU revision\t: ${revision}

Hardware\t: Generic DT based system
Revision\t: 0000
Serial\t\t: 0000000000000000
")
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND DIR AND CPU)
  folio_qemu_arm_root(${DIR} ${CPU})
endif()
