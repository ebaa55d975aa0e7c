#!/usr/bin/env bash
# Idle: `folio --headless` with no input draws once, prefetches, says "folio: at rest" and then
# blocks in poll() with no timeout. Over 5 s at rest the whole process (every thread) must use
# less than 1 ms of CPU and make at most 1 voluntary context switch; SIGTERM then ends it with
# status 0 within 5 s. Opt out (exit 77) only with FOLIO_SKIP_IDLE=1.
source "$(dirname "$0")/common.bash"
source "$(dirname "$0")/proc_stats.bash"
[ "${FOLIO_SKIP_IDLE:-0}" = 1 ] && { echo "skip: FOLIO_SKIP_IDLE=1"; exit 77; }

rest_wait_s=60        # until "at rest" (EGL start-up and the first frame under qemu-user are slow)
window_s=5            # the measured window at rest ...
settle_s=0.5          # ... from this long after the line: folio's last steps into poll() and
                      # Mesa's own threads finishing what the first frame queued are not "at rest"
cpu_limit_ns=1000000  # 1 ms
vcsw_limit=1
stop_limit_s=5

if [ -z "${FOLIO:-}" ] || [ ! -x "$FOLIO" ]; then
  echo "FAIL folio binary missing (FOLIO='${FOLIO:-}'): build the folio target"; exit 1
fi
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
src=$FOLIO_SOURCE_DIR
rm -rf "$w/state" && mkdir -p "$w/state"

# The position file goes to a scratch directory, never to $HOME.
STATE_DIRECTORY=$w/state ${FOLIO_EMULATOR:-} "$FOLIO" --book "$src/assets/sample" --headless \
  --size 64x48 >"$w/idle.out" 2>"$w/idle.err" &
pid=$!
cleanup() { kill -KILL "$pid" 2>/dev/null; }
trap cleanup EXIT

waited=0
until grep -q '^folio: at rest' "$w/idle.err"; do
  if ! kill -0 "$pid" 2>/dev/null; then
    wait "$pid"; rc=$?
    echo "FAIL folio ended (status $rc) before it was at rest; stderr:"; cat "$w/idle.err"; exit 1
  fi
  if [ "$waited" -ge $((rest_wait_s * 10)) ]; then
    echo "FAIL no 'folio: at rest' within ${rest_wait_s} s; stderr:"; cat "$w/idle.err"; exit 1
  fi
  sleep 0.1; waited=$((waited + 1))
done
echo "at rest after ~$((waited / 10)) s"
sleep "$settle_s"

if ! measure_rest "$pid" "$window_s"; then
  echo "FAIL folio ended while at rest; stderr:"; cat "$w/idle.err"; exit 1
fi
echo "over ${window_s} s at rest: CPU ${rest_cpu_ns} ns (${rest_cpu_source}; utime+stime ${rest_ticks} ticks)," \
  "voluntary context switches ${rest_vcsw}, threads $(proc_tasks "$pid" | wc -w) ($rest_threads)"
check "CPU at rest below 1 ms (${rest_cpu_ns} ns)" "$rest_cpu_ns < $cpu_limit_ns"
check "at most $vcsw_limit voluntary context switch ($rest_vcsw)" "$rest_vcsw <= $vcsw_limit"
check "no thread came or went at rest ($rest_threads)" "$([ "$rest_threads" = same ] && echo 1 || echo 0) == 1"
if [ "$fails" -gt 0 ]; then  # which thread did it, and what folio said
  thread_deltas "$rest_table_before" "$rest_table_after"
  echo "  folio's stderr so far:"; sed 's/^/    | /' "$w/idle.err"
fi

kill -TERM "$pid"
stopped=0
for _ in $(seq 1 $((stop_limit_s * 10))); do
  kill -0 "$pid" 2>/dev/null || { stopped=1; break; }
  sleep 0.1
done
if [ "$stopped" = 1 ]; then
  wait "$pid"; rc=$?
else
  rc=timeout
fi
trap - EXIT
cleanup
check "SIGTERM: exit 0 within ${stop_limit_s} s (status $rc)" "$([ "$rc" = 0 ] && echo 1 || echo 0) == 1"
# (stderr's two informational lines: the start-up line and "at rest")
check "no warnings ($(grep -v -e '^folio: at rest' -e '^folio: headless .* leaves, open at leaf' "$w/idle.err" | head -n 1))" \
  "$(grep -v -e '^folio: at rest' -e '^folio: headless .* leaves, open at leaf' "$w/idle.err" | grep -c .) == 0"
[ "$fails" -eq 0 ] || { echo "  folio's stderr:"; sed 's/^/    | /' "$w/idle.err"; }
finish
