#!/usr/bin/env bash
# Kill test: a replayed session that turns several leaves is killed with SIGKILL at 20 moments
# (fixed seed); after each kill the state file must read back as a valid position no older than
# the last turn folio reported saved ("folio: position saved: left_leaves N" on stderr) before
# the kill. The position is read back by `folio --input-replay EMPTY --json` (a recording with a
# description and no events: folio opens, draws once and ends), whose "left_leaves_before" is the
# restored position. Real power cuts (the page cache lost too) are the ARM-guest system test's.
# Opt out (exit 77) only with FOLIO_SKIP_KILL_STATE=1.
source "$(dirname "$0")/common.bash"
[ "${FOLIO_SKIP_KILL_STATE:-0}" = 1 ] && { echo "skip: FOLIO_SKIP_KILL_STATE=1"; exit 77; }

# ---- knobs ------------------------------------------------------------------------------------
recording=${FOLIO_KILL_RECORDING:-$FOLIO_SOURCE_DIR/tests/data/replay/forward3.events}
# 20 kills on the host (~45 s). Under qemu-user one session takes ~50 s of wall time instead of
# ~1.5 s, so 20 kills would take ~15 min: cross builds default to 5 (FOLIO_KILL_COUNT overrides).
if [ -n "${FOLIO_EMULATOR:-}" ]; then kills=${FOLIO_KILL_COUNT:-5}; else kills=${FOLIO_KILL_COUNT:-20}; fi
seed=20261217
size=64x48
# At 64x48 px and the default 300 dpi the screen is 5 mm wide and a drag across it stays under
# the gestures' millimetre thresholds; at 50 dpi it is 33 mm wide.
dpi=50
# evemu: the contract (--input-replay). gesture: the same session as a gesture script
# (--gesture), to check this script's logic on a folio without evemu replay.
input_kind=${FOLIO_KILL_INPUT:-evemu}

if [ -z "${FOLIO:-}" ] || [ ! -x "$FOLIO" ]; then
  echo "FAIL folio binary missing (FOLIO='${FOLIO:-}'): build the folio target"; exit 1
fi
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
src=$FOLIO_SOURCE_DIR
book=$src/assets/sample
# The drags' points (0.85 -> 0.12 across) lie on the pages of the whole flat spread: the reading
# camera, named here as in reader_replay.sh (the spread camera leaves room above the book for a
# page standing up, so its pages are smaller and one of the three drags missed).
run() { ${FOLIO_EMULATOR:-} "$FOLIO" "$@" --camera reading; }
now_ms() { echo $(($(date +%s%N) / 1000000)); }

# ---- the session: three right-to-left drags over a single-touch panel ------------------------
# drags FORMAT: three turns forward (press near the right page's fore-edge, swipe left over
# 0.8 s, release; 2.8 s apart so each page lands and merges before the next).
drags() {
  awk -v fmt="$1" 'BEGIN {
    xmax = 1871; ymax = 1403
    for (d = 0; d < 3; d++) {
      t0 = d * 2800
      for (k = 0; k <= 41; k++) {
        t = t0 + 20 * k; x = (k <= 40) ? 0.85 - 0.73 * k / 40 : 0.12; y = 0.5
        if (fmt == "gesture") {
          printf "%d %s 0 %.4f %.4f\n", t, (k == 0 ? "down" : (k == 41 ? "up" : "move")), x, y
          continue
        }
        ts = sprintf("%d.%06d", int(t / 1000), (t % 1000) * 1000)
        if (k == 0) {
          printf "E: %s 0001 014a 1\n", ts
          printf "E: %s 0003 0000 %d\n", ts, int(x * xmax + 0.5)
          printf "E: %s 0003 0001 %d\n", ts, int(y * ymax + 0.5)
        } else if (k == 41) {
          printf "E: %s 0001 014a 0\n", ts
        } else {
          printf "E: %s 0003 0000 %d\n", ts, int(x * xmax + 0.5)
        }
        printf "E: %s 0000 0000 0\n", ts
      }
    }
  }'
}
# The description of a single-touch panel (ABS_X 0..1871, ABS_Y 0..1403, BTN_TOUCH), evemu 1.3.
evemu_description() {
  echo "# EVEMU 1.3"
  echo "# folio kill_state.sh: a single-touch panel, written by hand"
  echo "N: folio test single-touch panel"
  echo "I: 0018 0000 0000 0000"
  echo "P: 00 00 00 00 00 00 00 00"
  echo "B: 00 0b 00 00 00 00 00 00 00"           # EV_SYN, EV_KEY, EV_ABS
  local i
  for i in $(seq 0 11); do                      # EV_KEY: 96 bytes; BTN_TOUCH (0x14a) = byte 41 bit 2
    if [ "$i" = 5 ]; then echo "B: 01 00 04 00 00 00 00 00 00"; else echo "B: 01 00 00 00 00 00 00 00 00"; fi
  done
  echo "B: 02 00 00 00 00 00 00 00 00"
  echo "B: 03 03 00 00 00 00 00 00 00"           # ABS_X, ABS_Y
  echo "B: 04 00 00 00 00 00 00 00 00"
  echo "B: 05 00 00 00 00 00 00 00 00"
  echo "B: 11 00 00 00 00 00 00 00 00"
  echo "B: 12 00 00 00 00 00 00 00 00"
  echo "B: 14 00 00 00 00 00 00 00 00"
  echo "B: 15 00 00 00 00 00 00 00 00"
  echo "B: 17 00 00 00 00 00 00 00 00"
  echo "A: 00 0 1871 0 0 0"
  echo "A: 01 0 1403 0 0 0"
}

case "$input_kind" in
  evemu)
    input_opt=--input-replay
    if [ -f "$recording" ]; then
      session=$recording
    else
      session=$w/forward3.events
      { evemu_description; drags evemu; } > "$session"
      echo "note: $recording does not exist; using a recording written here ($session)"
    fi
    empty=$w/empty.events
    evemu_description > "$empty"
    ;;
  gesture)
    input_opt=--gesture
    session=$w/forward3.gesture
    drags gesture > "$session"
    empty=$w/empty.gesture
    : > "$empty"
    ;;
  *) echo "FAIL FOLIO_KILL_INPUT must be evemu or gesture, not '$input_kind'"; exit 1 ;;
esac
echo "session: $session ($input_opt), $kills kills, seed $seed"

session_run() {  # session_run STATE ERRFILE: the whole session, JSON on stdout
  run --book "$book" --headless "$input_opt" "$session" --state "$1" --size "$size" --dpi "$dpi" --json 2>"$2"
}
restored() {  # restored STATE: "LEAF STATE_FILE WARNINGS" as read back by folio
  local out err
  out=$(run --book "$book" --headless "$input_opt" "$empty" --state "$1" --size "$size" --json 2>"$w/restore.err")
  echo "$(printf '%s\n' "$out" | tail -n 1 | grep -o '"left_leaves_before": [-0-9]*' | grep -o '[-0-9]*$')" \
       "$(printf '%s\n' "$out" | tail -n 1 | grep -o '"state_file": "[^"]*"' | sed 's/.*: "//; s/"$//')" \
       "$(grep -c 'warning' "$w/restore.err")"
}
saves_in() { grep -o '^folio: position saved: left_leaves [0-9]*' "$1" | grep -o '[0-9]*$' | tr '\n' ' '; }

# ---- 1. the baseline: a state file holding the end of one whole session --------------------------
# Every killed run starts from a copy of it, so "nothing saved yet" reads as this position, which
# a destroyed or zeroed file would not.
rm -f "$w"/base.pos "$w"/ref.pos "$w"/kill_*.pos "$w"/kill_*.err
t0=$(now_ms)
out=$(session_run "$w/base.pos" "$w/base.err"); rc=$?
t_base=$(($(now_ms) - t0))
if [ "$rc" -ne 0 ] || [ ! -s "$w/base.pos" ]; then
  echo "FAIL the first whole session (exit $rc) left no state file; stderr:"; cat "$w/base.err"; exit 1
fi
read -r base_leaf _ _ <<<"$(restored "$w/base.pos")"

# ---- 2. the reference: the same session from the baseline, not killed -----------------------------
cp "$w/base.pos" "$w/ref.pos"
# Timed: its wall time, and when its first save appeared (start-up, EGL and the first frames,
# is most of a run under qemu-user: kills before that only test the baseline).
t0=$(now_ms)
session_run "$w/ref.pos" "$w/ref.err" > "$w/ref.out" &
pid=$!
t_first=
while kill -0 "$pid" 2>/dev/null; do
  [ -z "$t_first" ] && grep -q '^folio: position saved' "$w/ref.err" && t_first=$(($(now_ms) - t0))
  sleep 0.05
done
wait "$pid"; rc=$?
t_ref=$(($(now_ms) - t0))
[ -z "$t_first" ] && grep -q '^folio: position saved' "$w/ref.err" && t_first=$t_ref
out=$(cat "$w/ref.out")
echo "$out" | tail -n 1
turns=$(( $(json turns_forward) + $(json turns_back) ))
ref_after=$(json left_leaves_after)
ref_saves=($(saves_in "$w/ref.err"))
read -r ref_restored ref_file ref_warn <<<"$(restored "$w/ref.pos")"
positions=("$base_leaf" "${ref_saves[@]}")   # the session's positions, in order
echo "reference: ${t_ref} ms wall (the baseline run ${t_base} ms), first save after ${t_first:-?} ms, $turns leaves turned, positions ${positions[*]}"
check "reference session exits 0" "$rc == 0"
check "reference session turns several leaves ($turns)" "$turns >= 2"
check "reference session saved after each turn (${#ref_saves[@]} saves)" "${#ref_saves[@]} >= 2"
check "reference: the last save is where the book ended ($ref_after)" \
  "${ref_saves[${#ref_saves[@]}-1]:--1} == $ref_after"
check "reference: read back as the last save ($ref_restored)" "${ref_restored:--1} == $ref_after"
check "restore names the state file ($ref_file)" "$([ "$ref_file" = "$w/ref.pos" ] && echo 1 || echo 0) == 1"
check "restore gives no warning ($ref_warn)" "${ref_warn:-1} == 0"
[ "$fails" -eq 0 ] || finish

# ---- 3. the kills -------------------------------------------------------------------------------
# Kill i lands at a random point of the i-th of `kills` equal strata of the span from half the
# time to the reference's first save to 1.1 x its wall time (so some kills hit the start-up,
# most the turns, and the last may fall after the end: a finished run). The wall time is the
# shorter of the baseline's and the reference's: one run slowed by a loaded machine (CI once saw
# 2.5 s against 1.9 s) would otherwise push half the kills past the end of a quicker run.
RANDOM=$seed
t_span=$(( t_base < t_ref ? t_base : t_ref ))
lo=$(( ${t_first:-0} / 2 )) hi=$(( t_span * 11 / 10 ))
[ "$hi" -gt "$lo" ] || hi=$(( lo + 100 ))
alive_kills=0 mid_kills=0
# judge I AT_MS ALIVE STATE ERR: what a killed run left (after its process is gone).
judge() {
  local i=$1 at_ms=$2 alive=$3 state=$4 err=$5 seen k leaf file warn ok j
  seen=($(saves_in "$err"))
  k=${#seen[@]}
  read -r leaf file warn <<<"$(restored "$state")"
  printf '%-4s %8s %-6s %-12s %s\n' "$i" "$at_ms" "$alive" "${seen[*]:-none}" "${leaf:-?}"
  [ "$alive" = yes ] && [ "$k" -gt 0 ] && [ "$k" -lt "${#ref_saves[@]}" ] && mid_kills=$((mid_kills + 1))
  # The saves seen are the reference's first k (replays run in virtual time: deterministic).
  check "kill $i: saves seen (${seen[*]:-none}) are the reference's first $k" \
    "$([ "${seen[*]}" = "${ref_saves[*]:0:$k}" ] && echo 1 || echo 0) == 1"
  # Restored: one of the session's positions at or after the last one seen saved.
  ok=0
  for j in $(seq "$k" $((${#positions[@]} - 1))); do
    [ "${leaf:-x}" = "${positions[$j]}" ] && ok=1
  done
  check "kill $i: restored ${leaf:-nothing} is a position at or after ${positions[$k]}" "$ok == 1"
  check "kill $i: the state file reads without a warning" "${warn:-1} == 0"
}
printf '%-4s %8s %-6s %-12s %s\n' kill at_ms alive saves_seen restored
for i in $(seq 1 "$kills"); do
  at_ms=$(( lo + (hi - lo) * (i - 1) / kills + (hi - lo) * (RANDOM % 1000) / (1000 * kills) ))
  state=$w/kill_$i.pos err=$w/kill_$i.err
  cp "$w/base.pos" "$state"
  run --book "$book" --headless "$input_opt" "$session" --state "$state" --size "$size" --dpi "$dpi" \
    --json >/dev/null 2>"$err" &
  pid=$!
  # Wait for the kill moment, watching the run: one that ends first shows this machine is now
  # quicker than the timed runs, and the later kills' span shrinks to 1.1 x its length.
  t_start=$(now_ms)
  while [ $(($(now_ms) - t_start)) -lt "$at_ms" ] && kill -0 "$pid" 2>/dev/null; do sleep 0.01; done
  alive=no
  if kill -KILL "$pid" 2>/dev/null; then
    alive=yes; alive_kills=$((alive_kills + 1))
  else
    ended=$(($(now_ms) - t_start))
    [ $((ended * 11 / 10)) -lt "$hi" ] && [ $((ended * 11 / 10)) -gt "$lo" ] && hi=$((ended * 11 / 10))
  fi
  wait "$pid" 2>/dev/null
  judge "$i" "$at_ms" "$alive" "$state" "$err"
done
# One more kill, aimed between two saves: the moment the run reports its first save. On a
# loaded machine every timed kill can miss that window (the killed runs are slower or quicker
# than the timed ones: CI's host stage once saw 20 kills and none between two saves).
i=$((kills + 1)) state=$w/kill_$((kills + 1)).pos err=$w/kill_$((kills + 1)).err
cp "$w/base.pos" "$state"
run --book "$book" --headless "$input_opt" "$session" --state "$state" --size "$size" --dpi "$dpi" \
  --json >/dev/null 2>"$err" &
pid=$!
t_start=$(now_ms)
while kill -0 "$pid" 2>/dev/null && ! grep -q '^folio: position saved' "$err"; do sleep 0.005; done
at_ms=$(($(now_ms) - t_start)) alive=no
kill -KILL "$pid" 2>/dev/null && alive=yes
wait "$pid" 2>/dev/null
judge "$i" "$at_ms" "$alive" "$state" "$err"
echo "kills while running: $alive_kills, between two saves: $mid_kills"
check "at least half the kills hit a running folio ($alive_kills)" "$alive_kills * 2 >= $kills"
if [ "$kills" -ge 10 ]; then
  check "at least one kill fell between two saves ($mid_kills)" "$mid_kills >= 1"
fi
finish
