#!/usr/bin/env bash
# Regenerates the sample book's page images (assets/sample/pages/*.png) from its text
# (assets/sample/src/manual.txt) with folio-typeset (FreeType, DejaVu fonts from
# fonts-dejavu-core), then checks the page count against assets/sample/book.ini.
#   scripts/make-sample-book.sh [BUILD_DIR]     (default build/host; builds folio-typeset there)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host}
size=990x1404   # the page aspect of book.ini's 148 x 210 mm; fits a 1404x1872 e-ink page
[ -f "$build/build.ninja" ] || [ -f "$build/Makefile" ] || cmake --preset host
cmake --build "$build" --target folio-typeset
leaves=$(sed -n 's/^leaves *= *\([0-9]*\).*/\1/p' assets/sample/book.ini)
pages=$((2 * leaves))

tmp=$(mktemp -d assets/sample/.pages.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$build/folio-typeset" --in assets/sample/src/manual.txt --out "$tmp" --size "$size" --pad-to "$pages"
count=$(find "$tmp" -name '*.png' | wc -l)
if [ "$count" -ne "$pages" ]; then
  echo "make-sample-book: $count pages typeset, book.ini's $leaves leaves need $pages" >&2
  exit 1
fi
rm -rf assets/sample/pages
mv "$tmp" assets/sample/pages
chmod 755 assets/sample/pages
trap - EXIT
echo "make-sample-book: $pages pages in assets/sample/pages ($(du -sh assets/sample/pages | cut -f1))"
