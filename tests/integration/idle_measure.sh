#!/usr/bin/env bash
# The idle test's measuring logic (proc_stats.bash) against stand-ins whose costs are known: a
# sleeping process must read as idle, and a process that spins, one that wakes often, and one
# whose second thread spins while the first sleeps must not -- so idle.sh can fail.
source "$(dirname "$0")/common.bash"
source "$(dirname "$0")/proc_stats.bash"
w=${FOLIO_WORK_DIR:-$(mktemp -d)}
window_s=2
pids=()
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done' EXIT

start() { "$@" & pids+=($!); sleep 0.3; }   # let it reach its steady state
stop() { kill -KILL "${pids[-1]}" 2>/dev/null; wait "${pids[-1]}" 2>/dev/null; }  # the last one

start sleep 60
measure_rest "${pids[-1]}" "$window_s"
echo "sleep:    CPU $rest_cpu_ns ns ($rest_cpu_source), voluntary switches $rest_vcsw, threads $rest_threads"
check "sleep reads as idle: CPU below 1 ms" "$rest_cpu_ns < 1000000"
check "sleep reads as idle: at most 1 voluntary switch" "$rest_vcsw <= 1"
check "sleep: threads unchanged" "$([ "$rest_threads" = same ] && echo 1 || echo 0) == 1"
stop

start bash -c 'while :; do :; done'
measure_rest "${pids[-1]}" "$window_s"
echo "spinning: CPU $rest_cpu_ns ns, voluntary switches $rest_vcsw"
check "a spinning process uses more than 100 ms in ${window_s} s" "$rest_cpu_ns > 100000000"
stop

start bash -c 'while :; do read -r -t 0.02 <> <(:) || :; done'
measure_rest "${pids[-1]}" "$window_s"
echo "waking:   CPU $rest_cpu_ns ns, voluntary switches $rest_vcsw"
check "a process that wakes every 20 ms makes more than 10 voluntary switches" "$rest_vcsw > 10"
stop

# Sums run over threads: the main thread sleeps, a second thread spins, then sleeps in short
# naps (voluntary switches only on that thread).
cat > "$w/threads.cpp" <<'CPP'
#include <chrono>
#include <thread>
int main(int argc, char**) {
  std::thread t([argc] {
    if (argc > 1) for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (volatile unsigned long i = 0;; ++i) {}
  });
  std::this_thread::sleep_for(std::chrono::hours(1));
}
CPP
if ${CXX_FOR_TESTS:-g++} -O1 -pthread -o "$w/threads" "$w/threads.cpp"; then
  start "$w/threads"
  measure_rest "${pids[-1]}" "$window_s"
  echo "2nd thread spinning: CPU $rest_cpu_ns ns, tasks $(proc_tasks "${pids[-1]}")"
  check "a spinning second thread counts (CPU > 100 ms)" "$rest_cpu_ns > 100000000"
  stop
  start "$w/threads" naps
  measure_rest "${pids[-1]}" "$window_s"
  echo "2nd thread napping: voluntary switches $rest_vcsw"
  check "a napping second thread's switches count (> 10)" "$rest_vcsw > 10"
  stop
else
  echo "FAIL could not compile the two-thread stand-in with ${CXX_FOR_TESTS:-g++}"; fails=$((fails + 1))
fi
finish
