#!/usr/bin/env bash
# The main job: build folio on the host and render the bundled page-turn tour of the sample book
# (assets/sample, gesture assets/sample/tour.gesture: a turn forward, a peek, a turn back) headless
# through the reader -> sim -> mesh -> render -> display, to PNG frames and a contact sheet under
# build/host/sample-frames/. Extra arguments go to folio (e.g. --size 1404x1872 --eink gray16).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

book=assets/sample
gesture=assets/sample/tour.gesture
for f in "$book/book.ini" "$gesture"; do
  if [ ! -f "$f" ]; then
    echo "run-sample: missing $f (the sample book is not in this checkout)" >&2
    exit 1
  fi
done

bash scripts/install-deps.sh host
cmake --preset host </dev/null
cmake --build --preset host -j2 --target folio </dev/null

folio=build/host/folio
if [ ! -x "$folio" ]; then
  echo "run-sample: $folio was not built" >&2
  exit 1
fi
out=build/host/sample-frames
rm -rf "$out"
# The tour starts where the book opens (a state file of its own, new each run), not where an
# earlier run left the reading position.
exec "$folio" --book "$book" --headless --gesture "$gesture" --frames-out "$out" --size 936x702 \
  --contact-sheet "$out/contact-sheet.png" --state "$out/tour.pos" "$@" </dev/null
