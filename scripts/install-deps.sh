#!/usr/bin/env bash
# Installs what folio needs to build and test on a fresh Debian 12 machine, by package name.
#   scripts/install-deps.sh host    host build only (x86-64; includes clang for the fuzz preset)
#   scripts/install-deps.sh cross   host + aarch64/armhf cross compilers, multiarch libs, qemu-user
#   scripts/install-deps.sh system  cross + what the emulated device needs (tests/system/):
#                                   qemu-system-arm, cpio, kmod, mkfs.ext4, mkfs.vfat
#   scripts/install-deps.sh device  cross + what scripts/device-cost.sh needs: llvm (llvm-mca,
#                                   llvm-objdump, llvm-nm), valgrind, gcc (the TCG plugin), python3
# Idempotent: packages already present are skipped quickly. Needs root (or sudo) and Debian apt.
# Note: installing :arm64/:armhf library packages that depend on libc6 (Multi-Arch: same) makes apt
# upgrade the host's libc6 to the same version, if the installed one is older than the archive's.
set -euo pipefail
mode=${1:-cross}
case "$mode" in
  host|cross|system|device) ;;
  *) echo "usage: $0 host|cross|system|device" >&2; exit 2 ;;
esac

host_pkgs=(cmake ninja-build pkg-config g++ clang libclang-rt-14-dev libeigen3-dev libgtest-dev
           libbenchmark-dev ccache valgrind time
           # display, rendering (Mesa's llvmpipe for headless EGL), images, the sample book's fonts
           libdrm-dev libgbm-dev libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
           libpng-dev libjpeg62-turbo-dev libfreetype-dev fonts-dejavu-core poppler-utils
           # the kiosk unit's test (systemd-analyze verify); dpkg-deb for the .deb's test is in dpkg
           systemd)
cross_libs=(libgtest-dev libdrm-dev libgbm-dev libegl-dev libgles-dev libpng-dev libjpeg62-turbo-dev)
cross_pkgs=(g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user qemu-user-static
            "${cross_libs[@]/%/:arm64}" "${cross_libs[@]/%/:armhf}")
system_pkgs=(qemu-system-arm cpio kmod e2fsprogs dosfstools python3)
device_pkgs=(llvm valgrind gcc python3 binutils-aarch64-linux-gnu binutils-arm-linux-gnueabihf)
# Commands the build and test scripts call; checked after installing.
host_cmds=(cmake ninja pkg-config g++ clang++ timeout systemd-analyze cpack dpkg-deb)
# qemu-aarch64 / qemu-arm (qemu-user, dynamically linked) load TCG plugins; the -static ones cannot.
cross_cmds=(aarch64-linux-gnu-g++ arm-linux-gnueabihf-g++ qemu-aarch64-static qemu-arm-static qemu-aarch64
            qemu-arm aarch64-linux-gnu-as arm-linux-gnueabihf-as)
system_cmds=(qemu-system-aarch64 cpio depmod modprobe mkfs.ext4 mkfs.vfat python3)
device_cmds=(llvm-mca llvm-objdump llvm-nm valgrind gcc python3)

need=()
missing() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed' || need+=("$1"); }

check_cmds() {
  local bad=()
  for c in "${host_cmds[@]}"; do command -v "$c" >/dev/null || bad+=("$c"); done
  if [ "$mode" != host ]; then
    for c in "${cross_cmds[@]}"; do command -v "$c" >/dev/null || bad+=("$c"); done
  fi
  if [ "$mode" = system ]; then
    for c in "${system_cmds[@]}"; do command -v "$c" >/dev/null || PATH=$PATH:/usr/sbin:/sbin command -v "$c" >/dev/null || bad+=("$c"); done
  fi
  if [ "$mode" = device ]; then
    for c in "${device_cmds[@]}"; do command -v "$c" >/dev/null || bad+=("$c"); done
  fi
  if [ ${#bad[@]} -ne 0 ]; then
    echo "install-deps: ERROR: still missing after install: ${bad[*]}" >&2
    exit 1
  fi
}

if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
  echo "install-deps: ERROR: needs a Debian/Ubuntu system with apt (Debian 12 is what CI uses)" >&2
  exit 1
fi

for p in "${host_pkgs[@]}"; do missing "$p"; done
as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo "$@"
  else echo "install-deps: ERROR: must run as root (or with sudo) to: $*" >&2; exit 1
  fi
}
if [ "$mode" != host ]; then
  for a in arm64 armhf; do
    dpkg --print-foreign-architectures | grep -qx "$a" || { echo "install-deps: adding architecture $a"; as_root dpkg --add-architecture "$a"; }
  done
  for p in "${cross_pkgs[@]}"; do missing "$p"; done
fi
if [ "$mode" = system ]; then
  for p in "${system_pkgs[@]}"; do missing "$p"; done
fi
if [ "$mode" = device ]; then
  for p in "${device_pkgs[@]}"; do missing "$p"; done
fi

if [ ${#need[@]} -eq 0 ]; then
  check_cmds
  echo "install-deps: all packages present ($mode)"
  exit 0
fi
echo "install-deps: installing ${need[*]}"
as_root apt-get update -qq
as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" </dev/null
check_cmds
echo "install-deps: done"
