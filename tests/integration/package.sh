#!/usr/bin/env bash
# Packaging: `cpack` in the build directory this test belongs to makes folio_<version>_<arch>.deb;
# dpkg-deb shows the architecture of the binaries in it, Depends covering every library they
# link (derived again here: NEEDED -> owning Debian package), and the files where Debian expects
# them. `cmake --install` to another prefix rewrites the unit's paths, and that unit verifies.
# Opt out (exit 77) only with FOLIO_SKIP_PACKAGE=1.
source "$(dirname "$0")/common.bash"
[ "${FOLIO_SKIP_PACKAGE:-0}" = 1 ] && { echo "skip: FOLIO_SKIP_PACKAGE=1"; exit 77; }
build=${FOLIO_BUILD_DIR:-${FOLIO_BINARY_DIR:-}}
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
src=$FOLIO_SOURCE_DIR

for tool in cpack dpkg-deb dpkg readelf; do
  command -v "$tool" >/dev/null || { echo "FAIL $tool not found"; exit 1; }
done
[ -f "$build/CPackConfig.cmake" ] || { echo "FAIL no CPackConfig.cmake in the build directory '$build'"; exit 1; }
if [ -z "${FOLIO:-}" ] || [ ! -x "$FOLIO" ]; then
  echo "FAIL folio binary missing (FOLIO='${FOLIO:-}'): build the folio target"; exit 1
fi

# The Debian architecture and multiarch triplet of what was built, from folio's ELF header.
machine=$(readelf -h "$FOLIO" | sed -n 's/^ *Machine: *//p')
case "$machine" in
  AArch64) arch=arm64 triplet=aarch64-linux-gnu ;;
  ARM) arch=armhf triplet=arm-linux-gnueabihf ;;
  *X86-64*) arch=amd64 triplet=x86_64-linux-gnu ;;
  *) echo "FAIL unknown machine '$machine' of $FOLIO"; exit 1 ;;
esac
echo "folio is $machine: expecting a $arch package"

rm -rf "$w/pkg" "$w/x" "$w/ctl" "$w/prefix" "$w/destdir"
if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$w/pkg" > "$w/cpack.log" 2>&1; then
  echo "FAIL cpack:"; cat "$w/cpack.log"; exit 1
fi
debs=("$w"/pkg/folio_*_"$arch".deb)
check "cpack made folio_<version>_$arch.deb ($(cd "$w/pkg" && ls ./*.deb 2>/dev/null | tr '\n' ' '))" \
  "$([ -f "${debs[0]}" ] && echo 1 || echo 0) == 1"
[ -f "${debs[0]}" ] || finish
deb=${debs[0]}
field() { dpkg-deb -f "$deb" "$1"; }
echo "$(field Package) $(field Version) $(field Architecture): Depends: $(field Depends)"
check "Package: folio" "$([ "$(field Package)" = folio ] && echo 1 || echo 0) == 1"
check "Architecture: $arch ($(field Architecture))" "$([ "$(field Architecture)" = "$arch" ] && echo 1 || echo 0) == 1"
check "Maintainer set" "$(field Maintainer | grep -c '<.*@.*>') == 1"

# Files where Debian expects them.
dpkg-deb -c "$deb" | awk '{ print $1, $6 }' > "$w/contents"
has() { grep -c " \./$1\$" "$w/contents"; }
exe() { grep -cE "^-..x.* \./$1\$" "$w/contents"; }
check "usr/bin/folio, executable" "$(exe usr/bin/folio) == 1"
if [ -n "${FOLIO_TOUCH:-}" ]; then
  check "usr/bin/folio-touch, executable (built here)" "$(exe usr/bin/folio-touch) == 1"
fi
check "usr/lib/systemd/system/folio.service" "$(has usr/lib/systemd/system/folio.service) == 1"
check "usr/share/folio/sample/book.ini" "$(has usr/share/folio/sample/book.ini) == 1"
src_pages=$(find "$src/assets/sample/pages" -type f | wc -l)
deb_pages=$(grep -cE ' \./usr/share/folio/sample/pages/[^/]+$' "$w/contents")
check "the sample's $src_pages page images in usr/share/folio/sample/pages ($deb_pages)" "$deb_pages == $src_pages && $src_pages > 0"
check "only book.ini and pages/ of the sample (no src/, no scripts)" \
  "$(grep ' \./usr/share/folio/sample/' "$w/contents" | grep -vcE 'sample/(|book\.ini|pages/.*)$') == 0"
check "usr/share/doc/folio/README.md" "$(has usr/share/doc/folio/README.md) == 1"
check "nothing outside /usr" "$(grep -vc ' \./usr' "$w/contents") == $(grep -c ' \./$' "$w/contents")"

# The unit in the package is the source's (prefix /usr: nothing rewritten).
dpkg-deb -x "$deb" "$w/x"
check "packaged unit = platform/linux/folio.service" \
  "$(cmp -s "$w/x/usr/lib/systemd/system/folio.service" "$src/platform/linux/folio.service" && echo 1 || echo 0) == 1"

# Maintainer scripts: present, executable, and the unit is never enabled or started by them.
dpkg-deb -e "$deb" "$w/ctl"
for s in postinst prerm postrm; do
  check "$s present and executable" "$([ -x "$w/ctl/$s" ] && echo 1 || echo 0) == 1"
done
# (try-restart on upgrade only restarts a kiosk that was already running)
check "postinst does not enable or start folio.service" \
  "$(grep -v '^\s*#' "$w/ctl/postinst" | grep -v 'echo' | sed 's/try-restart//g' | grep -cE 'systemctl[^|;&]*\b(enable|start|restart|reenable)\b|deb-systemd-helper[^|;&]*enable') == 0"
check "postinst parses (sh -n)" "$(sh -n "$w/ctl/postinst" && echo 1 || echo 0) == 1"

# Depends covers every library any ELF file in the package links, by its Debian package name.
# NEEDED soname -> the file in the target's library directories -> the package owning it (cross
# toolchain copies such as libc6-arm64-cross stand for libc6 on the device).
depends=$(field Depends)
dep_names=$(printf '%s\n' "$depends" | tr ',' '\n' | sed 's/(.*//; s/|.*//; s/ //g' | grep .)
owner() {  # owner SONAME: the Debian package providing it for $triplet
  local so=$1 f p
  for f in /usr/lib/$triplet/$so /lib/$triplet/$so /usr/$triplet/lib/$so /usr/lib/$triplet/*/$so; do
    [ -e "$f" ] || continue
    p=$(dpkg -S "$f" 2>/dev/null | head -n 1 | cut -d: -f1)
    [ -z "$p" ] && p=$(dpkg -S "$(readlink -f "$f")" 2>/dev/null | head -n 1 | cut -d: -f1)
    [ -n "$p" ] && { printf '%s\n' "$p" | sed -E 's/-(arm64|armhf|amd64)-cross$//'; return; }
  done
  echo "?"
}
needed=$(find "$w/x" -type f -exec sh -c 'readelf -h "$1" >/dev/null 2>&1 && readelf -d "$1"' _ {} \; \
  | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort -u)
check "the package's binaries link shared libraries ($(echo $needed))" "$(printf '%s\n' "$needed" | grep -c .) >= 3"
for so in $needed; do
  p=$(owner "$so")
  check "Depends covers $so ($p)" "$(printf '%s\n' "$dep_names" | grep -cx -- "$p") == 1"
done
# The libc6 lower bound is at least the newest GLIBC_ symbol version the binaries use.
glibc_max=$(find "$w/x" -type f -exec sh -c 'readelf -h "$1" >/dev/null 2>&1 && readelf -V -W "$1"' _ {} \; \
  | grep -oE 'GLIBC_2\.[0-9]+' | sed 's/GLIBC_//' | sort -uV | tail -n 1)
libc_min=$(printf '%s\n' "$depends" | tr ',' '\n' | sed -n 's/^ *libc6 (>= \([^)]*\)).*/\1/p')
if dpkg --compare-versions "${libc_min:-0}" ge "${glibc_max:-99}"; then ok=1; else ok=0; fi
check "libc6 (>= ${libc_min:-none}) covers GLIBC_${glibc_max:-?}" "$ok == 1"

# cmake --install to another prefix: the unit's paths follow it, and that unit verifies against
# the installed binary. DESTDIR with prefix /usr: the unit is the source's.
if cmake --install "$build" --prefix "$w/prefix" > "$w/install.log" 2>&1; then ok=1; else ok=0; cat "$w/install.log"; fi
check "cmake --install --prefix $w/prefix" "$ok == 1"
u=$w/prefix/lib/systemd/system/folio.service
check "installed: bin/folio, the unit, the sample, the README" "$( [ -x "$w/prefix/bin/folio" ] && [ -f "$u" ] && \
  [ -f "$w/prefix/share/folio/sample/book.ini" ] && [ -f "$w/prefix/share/doc/folio/README.md" ] && echo 1 || echo 0) == 1"
check "installed unit starts $w/prefix/bin/folio" "$(grep -c "^ExecStart=$w/prefix/bin/folio --book " "$u") == 1"
check "installed unit's book is $w/prefix/share/folio/sample" "$(grep -c "FOLIO_BOOK=$w/prefix/share/folio/sample" "$u") == 1"
check "installed unit names no /usr path" "$(grep -v '^#' "$u" | grep -c '/usr/') == 0"
if command -v systemd-analyze >/dev/null; then
  said=$(systemd-analyze verify --man=no "$u" 2>&1); rc=$?
  [ -n "$said" ] && printf '%s\n' "$said" | sed 's/^/    | /'
  check "installed unit verifies clean against the installed binary" "$rc == 0 && $(printf '%s' "$said" | grep -c .) == 0"
fi
if DESTDIR=$w/destdir cmake --install "$build" --prefix /usr > "$w/install2.log" 2>&1; then ok=1; else ok=0; cat "$w/install2.log"; fi
check "DESTDIR install, prefix /usr: the unit is the source's" \
  "$ok == 1 && $(cmp -s "$w/destdir/usr/lib/systemd/system/folio.service" "$src/platform/linux/folio.service" && echo 1 || echo 0) == 1"
finish
