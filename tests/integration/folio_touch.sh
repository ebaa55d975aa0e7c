#!/usr/bin/env bash
# folio-touch end to end: decode(synth(G)) gives G back within one axis unit for protocols b, a
# and single (with page keys, a palm cancel and a rotated panel), on a --range panel and on a real
# panel's description; public recordings decode to gesture scripts folio-sim replays; bad files
# exit 2 with one line naming file:line.
source "$(dirname "$0")/common.bash"
[ -n "${FOLIO_TOUCH:-}" ] || { echo "folio-touch not built: skipped"; exit 77; }
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
data=$FOLIO_SOURCE_DIR/tests/data/evemu
ft() { ${FOLIO_EMULATOR:-} "$FOLIO_TOUCH" "$@"; }

cat >"$w/two.gesture" <<'G'
# two fingers, a page key, a palm, another touch
0 down 0 0.2 0.3
16 move 0 0.25 0.35
16 down 1 0.7 0.7
33 move 0 0.3 0.4
33 move 1 0.65 0.72
50 up 1 0.65 0.72
50 move 0 0.35 0.45
66 key forward
70 up 0 0.35 0.45
80 down 2 0.5 0.5
90 cancel 2 0.5 0.5
100 down 2 0.61 0.62
110.5 up 2 0.61 0.62
120 key back
G
cat >"$w/one.gesture" <<'G'
100 down 0 0.2 0.3
120 move 0 0.4 0.5
140 up 0 0.45 0.55
160 key forward
200 down 0 0.9 0.1
220 up 0 0.9 0.1
G

# same EXPECTED DECODED TOLERANCE: the event lines agree (times to 1 us, X/Y within TOLERANCE).
same() {
  awk -v tol="$3" '
    FNR == 1 { file++ }
    /^#/ || NF == 0 { next }
    file == 1 { want[++n] = $0; next }
    { got[++m] = $0 }
    END {
      if (n != m) { printf "%d events expected, %d decoded\n", n, m; exit 1 }
      for (i = 1; i <= n; i++) {
        split(want[i], a); split(got[i], b)
        d = a[1] - b[1]; if (d < 0) d = -d
        if (a[2] != b[2] || d > 0.001) { print "line " i ": " want[i] " <> " got[i]; exit 1 }
        if (a[2] == "key") continue
        dx = a[4] - b[4]; dy = a[5] - b[5]; if (dx < 0) dx = -dx; if (dy < 0) dy = -dy
        if (a[3] != b[3] || dx > tol || dy > tol) { print "line " i ": " want[i] " <> " got[i]; exit 1 }
      }
    }' "$1" "$2"
}

round_trip() {  # round_trip NAME GESTURE TOLERANCE SYNTH_ARGS... -- DECODE_ARGS...
  local name=$1 g=$2 tol=$3; shift 3
  local synth_args=() decode_args=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do synth_args+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  decode_args=("$@")
  if ! ft synth "$g" "${synth_args[@]}" >"$w/$name.evemu"; then
    echo "FAIL $name: synth failed"; fails=$((fails + 1)); return
  fi
  if ! ft decode "$w/$name.evemu" "${decode_args[@]}" >"$w/$name.out"; then
    echo "FAIL $name: decode failed"; fails=$((fails + 1)); return
  fi
  local diff
  if diff=$(same "$g" "$w/$name.out" "$tol"); then
    echo "ok   $name: $(grep -vc '^#' "$w/$name.out") events back"
  else
    echo "FAIL $name: $diff"; fails=$((fails + 1))
  fi
}

round_trip "protocol b" "$w/two.gesture" 0.000834 --range 1600x1200 --protocol b
round_trip "protocol a" "$w/two.gesture" 0.000834 --range 1600x1200 --protocol a
round_trip "protocol single" "$w/one.gesture" 0.000834 --range 1600x1200 --protocol single
round_trip "rotated panel" "$w/two.gesture" 0.000834 --range 1600x1200 --swap-xy --invert-y -- --swap-xy --invert-y
grep -v -e key -e cancel "$w/two.gesture" | sed 's/^100 down 2/100 down 3/; s/^110.5 up 2/110.5 up 3/' >"$w/plain.gesture"
round_trip "real panel (Atmel maXTouch)" "$w/plain.gesture" 0.00209 --panel "$data/atmel-maxtouch.2-fingers-touch-release.evemu"

# The synth recording is evemu: its description is the panel's.
out=$(grep -c '^A: ' "$w/protocol b.evemu")
check "synth writes A: lines for the panel's axes ($out)" "$out == 7"

# A public recording decodes to a gesture script folio-sim replays.
if ft decode "$data/n-trig.2-fingers-touch-release.evemu" >"$w/ntrig.gesture"; then
  downs=$(grep -c ' down ' "$w/ntrig.gesture")
  check "N-Trig recording: 2 contacts ($downs)" "$downs == 2"
  if sim --scene "$FOLIO_SOURCE_DIR/assets/sample/book.ini" --gesture "$w/ntrig.gesture" --frames 2 >/dev/null; then
    echo "ok   folio-sim replays decode's output"
  else
    echo "FAIL folio-sim rejects decode's output"; fails=$((fails + 1))
  fi
else
  echo "FAIL decode of the N-Trig recording"; fails=$((fails + 1))
fi

# evemu-describe output: a description, no events.
sed '/^E: /,$d' "$data/atmel-maxtouch.2-fingers-touch-release.evemu" >"$w/describe.txt"
out=$(ft decode "$w/describe.txt" | grep -vc '^#')
check "evemu-describe output decodes to nothing ($out events)" "$out == 0"

expect_error() {  # expect_error DESCRIPTION PATTERN ARGS...
  local what=$1 pattern=$2; shift 2
  local err rc
  err=$(ft "$@" 2>&1 >/dev/null); rc=$?
  local lines; lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -eq 2 ] && [ "$lines" -eq 1 ] && printf '%s' "$err" | grep -Eq -- "$pattern"; then
    echo "ok   $what: $err"
  else
    echo "FAIL $what: exit $rc, stderr: $err"; fails=$((fails + 1))
  fi
}

a36=$(grep -n '^A: 36' "$data/atmel-maxtouch.2-fingers-touch-release.evemu" | cut -d: -f1)
head -n "$((a36 - 1))" "$data/atmel-maxtouch.2-fingers-touch-release.evemu" >"$w/cut-description.evemu"
cut_at=$(grep -n '^E: ' "$data/atmel-maxtouch.2-fingers-touch-release.evemu" | sed -n 10p | cut -d: -f1)
head -n "$((cut_at - 1))" "$data/atmel-maxtouch.2-fingers-touch-release.evemu" >"$w/cut-frame.evemu"
sed -n "${cut_at}p" "$data/atmel-maxtouch.2-fingers-touch-release.evemu" | head -c 14 >>"$w/cut-frame.evemu"
{ head -n 90 "$data/atmel-maxtouch.2-fingers-touch-release.evemu"; printf 'E: 0.1 0003 0039 7\n'; } >"$w/bad-time.evemu"
printf '\x89PNG\r\n\x1a\n\x00\x00' >"$w/binary.evemu"
printf '0 down 0 0.5 0.5\n10 key sideways\n' >"$w/bad-key.gesture"
printf '0 down 0 0.5 0.5\n5 down 1 0.6 0.6\n' >"$w/two-at-once.gesture"
expect_error "truncated description" "cut-description.evemu:$((a36 - 1)): EV_ABS 0x36 .*no A: line" \
  decode "$w/cut-description.evemu"
expect_error "truncated mid-line" "cut-frame.evemu:$cut_at: expected 'E: " decode "$w/cut-frame.evemu"
expect_error "bad event time" "bad-time.evemu:91: .*6 digits" decode "$w/bad-time.evemu"
expect_error "binary garbage" "binary.evemu:1: " decode "$w/binary.evemu"
expect_error "missing recording" "no-such.evemu" decode "$w/no-such.evemu"
expect_error "bad key line" "bad-key.gesture:2: " synth "$w/bad-key.gesture" --range 100x100
expect_error "two contacts on a single-touch panel" "two-at-once.gesture:2: protocol single" \
  synth "$w/two-at-once.gesture" --range 100x100 --protocol single
expect_error "protocol b on a protocol-A panel" "n-trig.*protocol b needs" \
  synth "$w/one.gesture" --panel "$data/n-trig.2-fingers-touch-release.evemu" --protocol b
expect_error "unknown option" "unknown option" decode "$w/describe.txt" --bogus
finish
