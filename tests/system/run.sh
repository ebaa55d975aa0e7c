#!/usr/bin/env bash
# folio on an emulated arm64 device: the README test command's `system` stage.
#   tests/system/run.sh                     the whole scenario (ext4, then vfat)
#   tests/system/run.sh --interactive [ext4|vfat]   boots one device and leaves it up
# 1. installs what it needs (scripts/install-deps.sh system: qemu-system-arm, cpio, kmod, mkfs);
# 2. packages folio's aarch64 build (build/aarch64, built here when absent) with cpack;
# 3. assembles the guest from Debian's arm64 packages and that .deb (build-guest.sh; cached in
#    $FOLIO_SYSTEM_CACHE, default ~/.cache/folio-system, keyed by package versions and folio's
#    files);
# 4. boots it under qemu-system-aarch64 (TCG, Cortex-A53) and drives it (device_test.py).
# Prints one line per step ("system: STEP PASS|FAIL figure") and "system: N passed, N failed";
# exit status non-zero when any step failed or could not run. Work files (console logs,
# screendumps, disk images) in build/system/.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$root/build/system
fail() { echo "system: setup FAIL  $*"; echo "system: 0 passed, 1 failed"; exit 1; }
t0=$SECONDS
mkdir -p "$work"

bash "$root/scripts/install-deps.sh" system >"$work/deps.log" 2>&1 || { tail -5 "$work/deps.log"; fail "install-deps.sh system failed (log $work/deps.log)"; }

build=$root/build/aarch64
if [ ! -x "$build/folio" ] || [ ! -x "$build/folio-touch" ]; then
  echo "system: building the aarch64 preset (no build/aarch64/folio yet)"
  (cd "$root" && cmake --preset aarch64 >"$work/build.log" 2>&1 && cmake --build --preset aarch64 -j"${FOLIO_JOBS:-2}" >>"$work/build.log" 2>&1) ||
    { tail -20 "$work/build.log"; fail "the aarch64 build failed (log $work/build.log)"; }
fi
rm -f "$build"/folio_*_arm64.deb
(cd "$build" && cpack >"$work/cpack.log" 2>&1) || { tail -20 "$work/cpack.log"; fail "cpack failed in $build (log $work/cpack.log)"; }
deb=$(ls "$build"/folio_*_arm64.deb 2>/dev/null | head -n1)
[ -n "$deb" ] || fail "cpack made no arm64 .deb in $build"
echo "system: package $(basename "$deb") ($((SECONDS - t0)) s)"

t1=$SECONDS
bash "$here/build-guest.sh" "$deb" "$work/guest" || fail "could not assemble the guest (build-guest.sh)"
echo "system: guest ready in $((SECONDS - t1)) s"

exec python3 "$here/device_test.py" "$work/guest" "$work" "$@"
