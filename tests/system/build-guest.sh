#!/usr/bin/env bash
# Assembles the emulated arm64 device's kernel and initramfs from Debian packages alone:
#   tests/system/build-guest.sh DEB OUTDIR
# DEB is folio's arm64 package (cpack in build/aarch64). OUTDIR receives vmlinuz, initramfs.cpio
# and guest.env (the kernel version and the key). The guest holds:
#   - Debian's arm64 kernel (linux-image-*-arm64-unsigned) and the 22 modules the device needs,
#     loaded by /init in the order modprobe gives (etc/modules.order);
#   - busybox-static (the shell, uevent as a udev stand-in, su, mount);
#   - folio, unpacked from DEB with dpkg-deb -x, and its Depends resolved on this host with
#     apt-cache depends --recurse and apt-get download of the arm64 packages, plus what Mesa needs
#     to draw on virtio-gpu without a GPU (libegl-mesa0, libgl1-mesa-dri: kms_swrast/llvmpipe) and
#     evemu-tools (evemu-play replays multitouch through /dev/uinput);
#   - /init (tests/system/init.sh), users, the marker test book, the gesture scripts.
# Cache: downloaded .deb files in $FOLIO_SYSTEM_CACHE/debs (named by version, never fetched
# twice); the assembled guest in $FOLIO_SYSTEM_CACHE/guest-KEY, KEY a hash of the package
# versions, the content of folio's package and the harness files that go into the guest. A fresh
# machine builds all of it; a second run with the same inputs only copies.
set -euo pipefail
deb=$1 out=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../.." && pwd)
cache=${FOLIO_SYSTEM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/folio-system}
mkdir -p "$cache/debs" "$out"
say() { echo "build-guest: $*"; }
die() { echo "build-guest: ERROR: $*" >&2; exit 1; }
[ -f "$deb" ] || die "folio's package $deb does not exist (cpack in build/aarch64 makes it)"
for c in apt-cache apt-get dpkg-deb depmod modprobe cpio python3 sha256sum; do
  command -v "$c" >/dev/null || die "$c is missing (scripts/install-deps.sh system installs it)"
done
[[ " $(dpkg --print-foreign-architectures | tr "\n" " ") " == *" arm64 "* ]] || die "dpkg has no arm64 architecture (scripts/install-deps.sh cross adds it)"

# ---- which packages, at which versions -------------------------------------------------------
kernel=$(apt-cache depends linux-image-arm64:arm64 2>/dev/null | sed -n 's/.*Depends: \(linux-image-[0-9].*-arm64\):arm64$/\1/p' | head -n1 || true)
[ -n "$kernel" ] || die "apt knows no linux-image-arm64:arm64 (apt-get update?)"
kver=${kernel#linux-image-}
depends=$(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed -E 's/\(.*\)//; s/\|.*//; s/[[:space:]]//g' | grep -v '^$')
roots=()
for p in $depends libegl-mesa0 libgl1-mesa-dri evemu-tools busybox-static; do roots+=("$p:arm64"); done
# The recursive Depends (and Pre-Depends) of those, as real package names; :all ones print bare.
mapfile -t closure < <(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances "${roots[@]}" 2>/dev/null | grep -v '^[[:space:]<]' | sort -u)
[ ${#closure[@]} -gt 10 ] || die "could not resolve the arm64 dependencies of ${roots[*]}"
closure+=("$kernel-unsigned:arm64")
# One apt-cache call for every candidate version (a call costs about a second).
mapfile -t pins < <(apt-cache policy "${closure[@]}" | awk '
  /^[^ ].*:$/ { name = substr($0, 1, length($0) - 1) }
  /^  Candidate: / { print name "=" $2 }')
[ ${#pins[@]} -eq ${#closure[@]} ] || die "apt-cache policy gave ${#pins[@]} versions for ${#closure[@]} packages"
for p in "${pins[@]}"; do
  case "$p" in *"=(none)") die "no candidate version for ${p%=*}" ;; esac
done

# ---- the key: package versions + folio's files + the harness files in the guest ---------------
folio_sum=$(dpkg-deb --fsys-tarfile "$deb" | sha256sum | cut -c1-64)
harness_sum=$(cat "$here/build-guest.sh" "$here/init.sh" "$src/tests/support/make_marker_book.py" \
  "$src/tests/data/replay/bookmark.gesture" | sha256sum | cut -c1-64)
key=$(printf '%s\n' "${pins[@]}" "$folio_sum" "$harness_sum" | sha256sum | cut -c1-16)
guest=$cache/guest-$key
if [ -f "$guest/initramfs.cpio" ] && [ -f "$guest/vmlinuz" ]; then
  say "cached guest $guest (kernel $kver, ${#pins[@]} packages)"
  cp "$guest/vmlinuz" "$guest/initramfs.cpio" "$guest/guest.env" "$out/"
  exit 0
fi

# ---- download what the cache lacks --------------------------------------------------------------
debfile() {  # the file apt-get download writes for NAME[:arm64]=VERSION (apt-cache depends
  # names arm64 packages with their architecture, Architecture: all ones without)
  local name=${1%%=*} ver=${1#*=} arch=all
  case "$name" in *:arm64) arch=arm64; name=${name%:arm64} ;; esac
  echo "${name}_${ver//:/%3a}_${arch}.deb"
}
want=() files=()
for p in "${pins[@]}"; do
  f=$(debfile "$p"); files+=("$f")
  [ -s "$cache/debs/$f" ] || want+=("$p")
done
if [ ${#want[@]} -gt 0 ]; then
  say "downloading ${#want[@]} arm64 packages into $cache/debs"
  (cd "$cache/debs" && apt-get download -q "${want[@]}" 2>&1 | grep -v '^W: Download is performed unsandboxed' | tail -n 2) ||
    die "apt-get download failed"
fi
for f in "${files[@]}"; do [ -s "$cache/debs/$f" ] || die "expected $cache/debs/$f after apt-get download"; done

# ---- unpack into a staging root --------------------------------------------------------------
stage=$(mktemp -d "$cache/stage.XXXXXX")
trap 'rm -rf "$stage"' EXIT
root=$stage/root
mkdir -p "$root"
say "unpacking ${#files[@]} packages and $(basename "$deb")"
for f in "${files[@]}"; do dpkg-deb -x "$cache/debs/$f" "$root"; done
dpkg-deb -x "$deb" "$root"

# Kernel and modules: the image goes beside the initramfs; of the modules only what the device
# needs, in dependency order (modprobe --show-depends on this host, over the guest's tree).
cp "$root/boot/vmlinuz-$kver" "$stage/vmlinuz"
modules=(virtio_pci virtio_gpu virtio_input evdev uinput virtio_blk ext4 vfat nls_cp437 nls_ascii)
depmod -b "$root" "$kver"
order=$stage/modules.order
for m in "${modules[@]}"; do
  modprobe -d "$root" -S "$kver" --show-depends "$m" || die "module $m not found in $kernel"
done | awk -v r="$root" '$1 == "insmod" && !seen[$2]++ { print substr($2, length(r) + 1) }' >"$order"
mkdir -p "$stage/keep"
while read -r ko; do
  mkdir -p "$stage/keep$(dirname "$ko")"; cp "$root$ko" "$stage/keep$ko"
done <"$order"
[ "$(wc -l <"$order")" -ge "${#modules[@]}" ] || die "modprobe listed too few modules ($order)"
rm -rf "$root/lib/modules" "$root/boot"
cp -a "$stage/keep/." "$root/"
# What nothing reads in the guest.
rm -rf "$root/usr/share/doc" "$root/usr/share/man" "$root/usr/share/info" "$root/usr/share/locale" \
       "$root/usr/share/lintian" "$root/usr/share/bug"

# Debian 12 keeps /bin, /lib in /usr for new packages but busybox-static installs to /bin.
mkdir -p "$root"/{proc,sys,dev,tmp,run,var/lib/folio,var/cache/folio,etc/default,root,test}
[ -e "$root/lib" ] || ln -s usr/lib "$root/lib"
[ -e "$root/usr/bin/busybox" ] || [ -e "$root/bin/busybox" ] || die "busybox is not in the guest"
[ -x "$root/usr/bin/folio" ] || die "folio is not in $deb"
# The dynamic loader where the ELF interpreter names it.
[ -e "$root/lib/ld-linux-aarch64.so.1" ] || die "no /lib/ld-linux-aarch64.so.1 in the guest"
cp "$order" "$root/etc/modules.order"
install -m 0755 "$here/init.sh" "$root/init"
cat >"$root/etc/passwd" <<'EOF'
root:x:0:0:root:/root:/bin/sh
folio:x:61000:61000:folio reader (the unit's DynamicUser stand-in):/nonexistent:/bin/false
EOF
cat >"$root/etc/group" <<'EOF'
root:x:0:
video:x:44:folio
input:x:101:folio
folio:x:61000:
EOF
python3 "$src/tests/support/make_marker_book.py" "$root/test/marker-book" 24 8 >/dev/null
cp "$src/tests/data/replay/bookmark.gesture" "$root/test/bookmark.gesture"

say "writing the initramfs ($(du -sh "$root" | cut -f1) unpacked)"
(cd "$root" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc --quiet) >"$stage/initramfs.cpio"
printf 'KERNEL_VERSION=%s\nGUEST_KEY=%s\nPACKAGES=%s\n' "$kver" "$key" "${#pins[@]}" >"$stage/guest.env"
printf '%s\n' "${pins[@]}" >"$stage/packages.txt"
rm -rf "$guest.partial" && mkdir -p "$guest.partial"
mv "$stage/vmlinuz" "$stage/initramfs.cpio" "$stage/guest.env" "$stage/packages.txt" "$guest.partial/"
rm -rf "$guest" && mv "$guest.partial" "$guest"
# Older guests of other keys: keep the newest three.
ls -dt "$cache"/guest-* 2>/dev/null | tail -n +4 | xargs -r rm -rf
cp "$guest/vmlinuz" "$guest/initramfs.cpio" "$guest/guest.env" "$out/"
say "guest $guest: kernel $kver, ${#pins[@]} packages, initramfs $(du -h "$guest/initramfs.cpio" | cut -f1)"
