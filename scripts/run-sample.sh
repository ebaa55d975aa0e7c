#!/usr/bin/env bash
# The main job: build folio on the host and render the bundled page-turn tour of the sample book
# (assets/sample, gesture assets/sample/tour.gesture: a turn forward, a peek, a turn back) headless
# through the reader -> sim -> mesh -> render -> display, to PNG frames and a contact sheet under
# build/host/sample-frames/, plus small portrait and landscape contact sheets (page and spread
# cameras). Extra arguments go to the main run's folio (e.g. --size 1404x1872 --eink gray16).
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
mkdir -p "$out"
# The tour starts where the book opens (a state file of its own, new each run), not where an
# earlier run left the reading position.
# Contact sheets of the two screen shapes at a sixth of 1404x1872 (small, so they are quick),
# made beside the main run (their output in $out/sheets.log): portrait (the default camera there
# is the page view; its own tour turns back with a tap) and landscape (the spread). No frames.
(
  "$folio" --book "$book" --headless --gesture "$book/tour-portrait.gesture" --size 234x312 \
    --contact-sheet "$out/contact-sheet-portrait.png" --state "$out/portrait.pos" --quiet &&
  "$folio" --book "$book" --headless --gesture "$gesture" --size 312x234 \
    --contact-sheet "$out/contact-sheet-landscape.png" --state "$out/landscape.pos" --quiet
) </dev/null >"$out/sheets.log" 2>&1 &
sheets=$!
rc=0
"$folio" --book "$book" --headless --gesture "$gesture" --frames-out "$out" --size 936x702 \
  --contact-sheet "$out/contact-sheet.png" --state "$out/tour.pos" "$@" </dev/null || rc=$?
if wait "$sheets"; then
  echo "run-sample: contact sheets $out/contact-sheet-portrait.png (234x312, page camera)," \
    "$out/contact-sheet-landscape.png (312x234, spread camera)"
else
  cat "$out/sheets.log" >&2
  echo "run-sample: the portrait and landscape contact sheets failed" >&2
  [ "$rc" -ne 0 ] || rc=1
fi
exit "$rc"
