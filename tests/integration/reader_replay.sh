#!/usr/bin/env bash
# The whole reader headless, driven by evemu recordings: gestures (tests/data/replay/*.gesture)
# are turned into recordings of a panel by `folio-touch synth` (protocols single, A and B), then
# `folio --input-replay` runs them through decoder, gestures, reader, simulation, mesh and
# renderer. Each checks the leaves turned (--json), the saved reading position (read back by a
# second run from an empty recording) and the last frame: the pages shown carry the markers of
# the images a person should see (tests/support/make_marker_book.py).
source "$(dirname "$0")/common.bash"
[ -n "${FOLIO:-}" ] || { echo "FAIL: folio is not built in this tree"; exit 1; }
[ -n "${FOLIO_TOUCH:-}" ] || { echo "FAIL: folio-touch is not built in this tree"; exit 1; }
w=$FOLIO_WORK_DIR
src=$FOLIO_SOURCE_DIR
folio() { ${FOLIO_EMULATOR:-} "$FOLIO" "$@"; }
touch_tool() { ${FOLIO_EMULATOR:-} "$FOLIO_TOUCH" "$@"; }

book=$w/marker-book
rm -rf "$book" && python3 "$src/tests/support/make_marker_book.py" "$book" 16 8
size=192x144
# The gesture thresholds are millimetres on a 1872x1404 panel at 300 dpi: the same density for a
# 192-pixel-wide frame of the same screen.
dpi=$(awk 'BEGIN { printf "%.3f", 300 * 192 / 1872 }')
empty=$w/empty.events
: >"$w/empty.gesture"
touch_tool synth "$w/empty.gesture" --range 4095x4095 --protocol b >"$empty" || { echo "FAIL synth of an empty gesture"; exit 1; }

# The replays' points (tests/data/replay, scripts/make-replay-gestures.py: 0.85 and 0.15 across,
# 0.5 down) lie on the pages of the whole flat spread: the reading camera, named here (the spread
# camera leaves room above the book for a page standing up, so its pages are smaller).
camera=reading
# Screen points inside the left and right pages at rest (reading camera, 4:3).
left_pt="0.30 0.45"; right_pt="0.70 0.45"

replay() {  # replay NAME PROTOCOL FORWARD BACK GRIP_MAX
  local name=$1 proto=$2 fwd=$3 back=$4 grip=$5
  local rec=$w/$name.events state=$w/$name.pos frames=$w/frames-$name
  rm -rf "$state" "$frames"
  if ! touch_tool synth "$src/tests/data/replay/$name.gesture" --range 4095x4095 --protocol "$proto" >"$rec"; then
    echo "FAIL $name: folio-touch synth"; fails=$((fails + 1)); return
  fi
  out=$(folio --book "$book" --headless --input-replay "$rec" --state "$state" --size $size --dpi "$dpi" --camera $camera \
    --json --frames-out "$frames" 2>"$w/$name.err"); local rc=$?
  echo "$name ($proto): $(printf '%s\n' "$out" | tail -n 1)"
  check "$name: exit 0" "$rc == 0"
  [ "$rc" -eq 0 ] || { cat "$w/$name.err"; return; }
  local before after
  before=$(json left_leaves_before); after=$(json left_leaves_after)
  check "$name: turned $fwd forward ($(json turns_forward))" "$(json turns_forward) == $fwd"
  check "$name: turned $back back ($(json turns_back))" "$(json turns_back) == $back"
  check "$name: left leaves $before -> $after" "$after == $before + $fwd - $back"
  check "$name: grip max $(json grip_max) == $grip" "$(json grip_max) == $grip"
  check "$name: settled" "\"$(json settled)\" == \"true\""
  # The saved position: what the next start restores.
  out=$(folio --book "$book" --headless --input-replay "$empty" --state "$state" --size 64x48 --camera $camera --json 2>/dev/null)
  if [ "$after" -ne "$before" ]; then
    check "$name: the next start opens at the saved leaf $(json left_leaves_before)" "$(json left_leaves_before) == $after"
  else
    check "$name: nothing turned, nothing saved" "$( [ -e "$state" ] && echo 1 || echo 0) == 0"
  fi
  # The last frame shows the verso of leaf after-1 on the left and the recto of leaf after.
  local last l r
  last=$(ls "$frames" | grep '^frame_.*\.png$' | tail -n 1)
  l=$(python3 "$src/tests/support/marker_at.py" "$frames/$last" $left_pt)
  r=$(python3 "$src/tests/support/marker_at.py" "$frames/$last" $right_pt)
  check "$name: left page shows image $((2 * after - 1)) (marker $l)" "$l == $(( (2 * after - 1) % 6 ))"
  check "$name: right page shows image $((2 * after)) (marker $r)" "$r == $(( (2 * after) % 6 ))"
}

replay drags single 3 1 1
replay taps b 1 2 1
replay bounce a 1 0 1
replay peek single 0 0 1
replay bookmark b 6 0 6
replay swipe_away a 3 0 4
replay stack b 5 0 5
replay keys b 2 1 1
finish
