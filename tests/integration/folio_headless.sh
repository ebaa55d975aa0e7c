#!/usr/bin/env bash
# folio --headless: the page-turn tour of the sample book renders to PNG frames and a contact sheet;
# bad input exits 2 with one line naming the thing; a missing page image warns once and runs on.
source "$(dirname "$0")/common.bash"
[ -n "${FOLIO:-}" ] || { echo "skip: folio is not built"; exit 77; }
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
src=$FOLIO_SOURCE_DIR
run() { ${FOLIO_EMULATOR:-} "$FOLIO" "$@"; }
# Reading positions go to the scratch directory, never the user's ~/.local/state.
# Fresh each run: the turns below advance the saved position, and a work directory reused by
# earlier runs would open at the book's end, where a forward turn turns nothing.
export STATE_DIRECTORY=$w/state
rm -rf "$STATE_DIRECTORY"

rm -rf "$w/frames" "$w/sheet.png"
out=$(run --book "$src/assets/sample" --headless --gesture "$src/assets/sample/tour.gesture" \
  --frames-out "$w/frames" --size 160x120 --contact-sheet "$w/sheet.png" 2>"$w/err"); rc=$?
echo "$out"
frames=$(ls "$w/frames" 2>/dev/null | grep -c '^frame_.*\.png$')
check "tour exits 0" "$rc == 0"
check "tour wrote its frames ($frames)" "$frames > 300"
check "tour settled" "$(printf '%s' "$out" | grep -c 'settled yes') == 1"
check "contact sheet written" "$( [ -s "$w/sheet.png" ] && echo 1 || echo 0) == 1"
check "no warnings for the sample" "$(grep -c 'warning' "$w/err") == 0"

# E-ink with and without animation: without it, a turn draws nothing while the page moves, only
# its result (so far fewer frames are drawn, but at least the first and the one at rest).
drawn() { printf '%s' "$1" | grep -o '([0-9]* drawn)' | grep -o '[0-9]*'; }
g=$src/assets/sample/turn.gesture
anim=$(run --book "$src/assets/sample" --headless --gesture "$g" --size 160x120 --eink mono 2>&1)
still=$(run --book "$src/assets/sample" --headless --gesture "$g" --size 160x120 \
  --eink mono --no-animation --refresh-every 2 2>&1); rc=$?
check "e-ink without animation exits 0" "$rc == 0"
check "e-ink without animation draws fewer frames ($(drawn "$still") vs $(drawn "$anim"))" \
  "$(drawn "$still") >= 2 && $(drawn "$still") * 4 < $(drawn "$anim")"

expect_error() {  # expect_error DESCRIPTION PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  local err rc
  err=$(run "$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" -eq 2 ] && printf '%s' "$err" | head -n 1 | grep -Eq -- "$pattern" && \
     [ "$(printf '%s\n' "$err" | grep -c .)" -le 2 ]; then
    echo "ok   $what: $(printf '%s' "$err" | head -n 1)"
  else
    echo "FAIL $what: exit $rc, stderr: $err"; fails=$((fails + 1))
  fi
}
g=$src/assets/sample/turn.gesture
expect_error "no such book" "no-such-book" --book "$w/no-such-book" --headless --gesture "$g" --frames-out "$w/x"
expect_error "missing gesture" "nope.gesture" --book "$src/assets/sample" --headless --gesture "$w/nope.gesture" --frames-out "$w/x"
expect_error "bad size" "--size" --book "$src/assets/sample" --headless --gesture "$g" --frames-out "$w/x" --size 12x
expect_error "bad camera" "--camera" --book "$src/assets/sample" --camera top
expect_error "two inputs" "exclude" --book "$src/assets/sample" --headless --gesture "$g" --input-replay "$g"
expect_error "bad dpi" "--dpi" --book "$src/assets/sample" --headless --dpi 0

# Headless without --frames-out replays and ends; with no input at all it stays at rest, like the
# kiosk, until SIGTERM (then exit 0).
run --book "$src/assets/sample" --headless --gesture "$g" --size 64x48 --quiet; rc=$?
check "replay without --frames-out exits 0" "$rc == 0"
# The work directory is kept between runs: a rest.err left by the last one read "at rest" before
# the new process had truncated it (the poll below broke at once, then counted 0 lines).
rm -f "$w/rest.err"
${FOLIO_EMULATOR:-} "$FOLIO" --book "$src/assets/sample" --headless --size 64x48 --state "$w/rest.pos" 2>"$w/rest.err" &
pid=$!
for _ in $(seq 600); do grep -q '^folio: at rest' "$w/rest.err" && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done
check "no input: comes to rest and says so" "$(grep -c '^folio: at rest' "$w/rest.err") == 1"
check "no input: still running at rest" "$(kill -0 $pid 2>/dev/null && echo 1 || echo 0) == 1"
kill -TERM $pid; wait $pid; rc=$?
check "no input: SIGTERM ends it with status 0" "$rc == 0"
expect_error "bad refresh count" "--refresh-every" --book "$src/assets/sample" --refresh-every -1

# No display: EGL without a vendor library (headless) and no DRM card (KMS, none on this machine).
err=$(__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json run --book "$src/assets/sample" --headless \
  --gesture "$g" --frames-out "$w/x" 2>&1 >/dev/null); rc=$?
check "no EGL display: exit 2 ($(printf '%s' "$err" | tail -n 1))" "$rc == 2"
if [ ! -d /dev/dri ]; then
  expect_error "no DRM card" "DRM|KMS" --book "$src/assets/sample"
fi

# A page image gone: one warning naming it, the run goes on. The same run has the book marked
# right to left (shown mirrored, binding on the right): a tap on the right third turns back.
rm -rf "$w/book" && cp -r "$src/assets/sample" "$w/book" && rm "$w/book/pages/025.png"
sed -i 's/^\[book\]$/[book]\ndirection = rtl/' "$w/book/book.ini"
printf '0 down 0 0.85 0.5\n300 up 0 0.85 0.5\n' > "$w/press.gesture"
out2=$(run --book "$w/book" --headless --gesture "$w/press.gesture" --frames-out "$w/frames2" --size 160x120 \
  2>"$w/err2"); rc=$?
check "missing page: runs on" "$rc == 0"
check "missing page: one warning naming 025.png" "$(grep -c '025.png' "$w/err2") == 1"
check "rtl: no other warning" "$(grep -c 'warning' "$w/err2") == 1"
check "rtl: the tap on the right third turned one leaf back" "$(printf '%s' "$out2" | grep -c '(0 forward, 1 back)') == 1"
finish
