# What a process costs while it should be doing nothing, read from /proc (sourced by idle.sh and
# idle_measure.sh; not .sh, so it is not a test itself). All sums run over every thread
# (/proc/PID/task/*), since a renderer's helper threads count as much as the main one.

# proc_cpu_ns PID: CPU time of all the process's live threads in ns, from schedstat (the time on
# CPU, ns resolution) when the kernel has it, else utime+stime in clock ticks * (1e9 / CLK_TCK).
# Prints "NS SOURCE" (SOURCE = schedstat or ticks).
proc_cpu_ns() {
  local pid=$1 t total=0 src=schedstat ns
  if [ ! -r "/proc/$pid/schedstat" ]; then src=ticks; fi
  if [ "$src" = schedstat ]; then
    for t in /proc/"$pid"/task/*; do
      read -r ns _ < "$t/schedstat" 2>/dev/null || continue
      total=$((total + ns))
    done
  else
    local tick_ns=$((1000000000 / $(getconf CLK_TCK))) stat rest
    for t in /proc/"$pid"/task/*; do
      stat=$(cat "$t/stat" 2>/dev/null) || continue
      rest=${stat##*) }            # fields from 3 on (comm may hold spaces and parentheses)
      # shellcheck disable=SC2086
      set -- $rest
      total=$((total + (${12} + ${13}) * tick_ns))
    done
  fi
  echo "$total $src"
}

# proc_ticks PID: utime+stime of the whole process (live and exited threads) in clock ticks.
proc_ticks() {
  local stat rest
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || { echo 0; return; }
  rest=${stat##*) }
  # shellcheck disable=SC2086
  set -- $rest
  echo $((${12} + ${13}))
}

# proc_vcsw PID: voluntary context switches summed over the live threads.
proc_vcsw() {
  local t total=0 n
  for t in /proc/"$1"/task/*; do
    n=$(awk '/^voluntary_ctxt_switches:/ { print $2 }' "$t/status" 2>/dev/null) || continue
    total=$((total + ${n:-0}))
  done
  echo "$total"
}

# proc_thread_table PID: one line a thread, "TID NAME CPU_NS VOLUNTARY_SWITCHES" (CPU from
# schedstat, 0 where the kernel has none).
proc_thread_table() {
  local t tid name ns vcsw
  for t in /proc/"$1"/task/*; do
    tid=${t##*/}
    name=$(tr ' ' '_' < "$t/comm" 2>/dev/null) || continue
    ns=0; read -r ns _ < "$t/schedstat" 2>/dev/null
    vcsw=$(awk '/^voluntary_ctxt_switches:/ { print $2 }' "$t/status" 2>/dev/null)
    echo "$tid $name ${ns:-0} ${vcsw:-0}"
  done
}
# thread_deltas BEFORE AFTER: per thread, what it used between two proc_thread_table outputs.
thread_deltas() {
  awk 'NR == FNR { ns[$1] = $3; v[$1] = $4; next }
       { printf "  thread %s %-16s CPU %d ns, voluntary switches %d%s\n", $1, $2, $3 - ns[$1], $4 - v[$1],
                ($1 in ns) ? "" : " (new)" }' <(printf '%s\n' "$1") <(printf '%s\n' "$2")
}

# proc_tasks PID: the thread ids, sorted, on one line.
proc_tasks() { ls "/proc/$1/task" 2>/dev/null | sort -n | tr '\n' ' '; }

# measure_rest PID SECONDS: samples the process before and after SECONDS and sets
#   rest_cpu_ns      CPU time used in between (ns, all threads)
#   rest_cpu_source  schedstat or ticks
#   rest_ticks       utime+stime ticks used in between (whole process, exited threads too)
#   rest_vcsw        voluntary context switches in between (all threads)
#   rest_threads     "same" or "changed: BEFORE -> AFTER" (threads came or went)
#   rest_table_before, rest_table_after   proc_thread_table at both ends (for thread_deltas)
# Returns 1 if the process is gone by the end.
measure_rest() {
  local pid=$1 secs=$2 c0 c1 v0 v1 k0 k1 t0 t1
  rest_table_before=$(proc_thread_table "$pid")
  t0=$(proc_tasks "$pid"); read -r c0 rest_cpu_source < <(proc_cpu_ns "$pid")
  v0=$(proc_vcsw "$pid"); k0=$(proc_ticks "$pid")
  sleep "$secs"
  [ -d "/proc/$pid" ] || return 1
  t1=$(proc_tasks "$pid"); read -r c1 _ < <(proc_cpu_ns "$pid")
  v1=$(proc_vcsw "$pid"); k1=$(proc_ticks "$pid")
  rest_table_after=$(proc_thread_table "$pid")
  rest_cpu_ns=$((c1 - c0)); rest_vcsw=$((v1 - v0)); rest_ticks=$((k1 - k0))
  if [ "$t0" = "$t1" ]; then rest_threads=same; else rest_threads="changed: $t0-> $t1"; fi
  [ -d "/proc/$pid" ]
}
