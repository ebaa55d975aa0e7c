#!/bin/busybox sh
# /init of folio's emulated arm64 device (tests/system/). As PID 1 it does what the device's boot
# would before folio.service starts: mounts, loads the modules, gives the device nodes the
# groups Debian's udev rules give them (busybox's uevent runs this file per uevent), mounts the state disk (/dev/vda, the file system named by
# folio.fs= on the kernel command line) at /var/lib/folio, then runs a shell on the console that
# the harness types into. The shell knows (from /etc/folio-guest.sh, which is this file):
#   folio_start    starts folio as folio.service would: the unit's own ExecStart line, its
#                  Environment= and EnvironmentFile= (/etc/default/folio), as an unprivileged
#                  user in the groups video and input only, umask 077, a clean environment,
#                  STATE_DIRECTORY and CACHE_DIRECTORY set; output to the console
#   folio_stop     SIGTERM, then waits (the unit's TimeoutStopSec=5s) and prints the exit status
#   folio_cpu      prints "cpu_ticks N" (utime + stime of folio, from /proc/PID/stat)
#   folio_uid      prints folio's uid, gid and groups (from /proc/PID/status)
#   state_sync     sync; prints "synced"
if [ "$$" = 1 ]; then
  /bin/busybox mkdir -p /sbin /usr/sbin /usr/bin /bin
  /bin/busybox --install -s 2>/dev/null
  export PATH=/usr/sbin:/usr/bin:/sbin:/bin
  mount -t proc proc /proc
  mount -t sysfs sysfs /sys
  mount -t devtmpfs devtmpfs /dev 2>/dev/null
  mkdir -p /dev/pts /dev/shm && mount -t devpts devpts /dev/pts && mount -t tmpfs tmpfs /dev/shm
  mount -t tmpfs -o mode=0755 tmpfs /run
  mount -t tmpfs -o mode=1777 tmpfs /tmp
  echo "folio-guest: kernel $(uname -r) at $(cut -d' ' -f1 /proc/uptime) s"
  while read -r ko; do insmod "$ko" 2>/dev/null || echo "folio-guest: insmod $ko failed"; done </etc/modules.order
  # udev's stand-in: the groups Debian's rules give the nodes, now and for every node that
  # appears later (evemu-play's uinput device): `uevent` runs this file for each kernel uevent.
  for d in /dev/dri/* /dev/input/event*; do [ -e "$d" ] && DEVNAME=${d#/dev/} ACTION=add /init uevent; done
  uevent /init uevent &
  n=0
  while { [ ! -e /dev/dri/card0 ] || [ ! -e /dev/input/event0 ] || [ ! -e /dev/vda ]; } && [ $n -lt 100 ]; do
    sleep 0.2; n=$((n + 1))
  done
  for d in /dev/dri/card0 /dev/input/event0 /dev/vda /dev/uinput; do
    [ -e $d ] || echo "folio-guest: ERROR: $d did not appear"
  done
  fs=$(sed -n 's/.*folio\.fs=\([a-z0-9]*\).*/\1/p' /proc/cmdline)
  case "$fs" in
    ext4) mount -t ext4 /dev/vda /var/lib/folio && chown 61000:61000 /var/lib/folio && chmod 0700 /var/lib/folio ;;
    # vfat has no owners: the mount gives every file to the reader's user, 0700 like the unit's
    # StateDirectoryMode. Default options (no sync, no flush): as a device would mount a card.
    vfat) mount -t vfat -o uid=61000,gid=61000,umask=077 /dev/vda /var/lib/folio ;;
    *) echo "folio-guest: ERROR: folio.fs=$fs on the command line: ext4 or vfat" ;;
  esac || echo "folio-guest: ERROR: cannot mount /dev/vda ($fs) on /var/lib/folio"
  chown 61000:61000 /var/cache/folio && chmod 0700 /var/cache/folio
  ln -sf /init /etc/folio-guest.sh
  echo "folio-guest: ready at $(cut -d' ' -f1 /proc/uptime) s ($fs state on /dev/vda; $(ls -l /dev/dri/card0 | cut -c1-10,16-30))"
  export ENV=/etc/folio-guest.sh PS1='guest# '
  while :; do setsid cttyhack sh -i; sleep 1; done
fi

if [ "$1" = uevent ]; then
  [ "$ACTION" = add ] || exit 0
  case "$DEVNAME" in
    dri/card*|dri/renderD*) chgrp 44 "/dev/$DEVNAME" && chmod 0660 "/dev/$DEVNAME" ;;
    input/event*) chgrp 101 "/dev/$DEVNAME" && chmod 0660 "/dev/$DEVNAME" ;;
  esac
  exit 0
fi

# ---- the console shell's commands ------------------------------------------------------------
FOLIO_UNIT=/usr/lib/systemd/system/folio.service

# The unit's key, every line of it (Environment= may repeat).
unit_values() { sed -n "s/^$1=//p" "$FOLIO_UNIT"; }

# The service's environment and command line, as systemd would make them: Environment= lines
# (%C, %S: the cache and state roots), then EnvironmentFile= (a leading - means optional), then
# ExecStart= with ${VAR} and $VAR expanded. Run in a subshell; prints the variable named $1, or
# the command line when $1 is empty. The shell splits ${VAR} where systemd keeps one word: the
# same for values without spaces (the test book's path has none).
unit_expand() (
  set -a
  for a in $(unit_values Environment | sed 's/%C/\/var\/cache/g; s/%S/\/var\/lib/g'); do eval "$a"; done
  for f in $(unit_values EnvironmentFile); do f=${f#-}; [ -f "$f" ] && . "$f"; done
  if [ -n "$1" ]; then eval "echo \${$1:-}"; else eval "set -- $(unit_values ExecStart)"; echo "$*"; fi
)

folio_start() {
  [ -z "${FOLIO_PID:-}" ] || { echo "folio-guest: folio already runs ($FOLIO_PID)"; return 1; }
  local cmd xdg
  cmd=$(unit_expand "")
  xdg=$(unit_expand XDG_CACHE_HOME)
  echo "folio-guest: ExecStart: $cmd"
  su -s /bin/sh folio -c "umask 077; exec env -i PATH=/usr/bin:/bin HOME=/nonexistent \
    STATE_DIRECTORY=/var/lib/folio CACHE_DIRECTORY=/var/cache/folio XDG_CACHE_HOME=$xdg $cmd" \
    </dev/null >/dev/console 2>&1 &
  FOLIO_PID=$!
  echo "folio-guest: folio started pid $FOLIO_PID"
}

folio_stop() {
  [ -n "${FOLIO_PID:-}" ] || { echo "folio-guest: folio is not running"; return 1; }
  local t0 rc
  t0=$(cut -d' ' -f1 /proc/uptime)
  kill -TERM "$FOLIO_PID"
  ( sleep 5; kill -KILL "$FOLIO_PID" 2>/dev/null && echo "folio-guest: SIGKILL after TimeoutStopSec=5s" ) &
  local guard=$!
  wait "$FOLIO_PID"; rc=$?
  kill "$guard" 2>/dev/null
  echo "folio-guest: folio exited status $rc after $(awk -v a="$t0" '{ printf "%.2f", $1 - a }' /proc/uptime) s"
  FOLIO_PID=
}

folio_cpu() {
  [ -n "${FOLIO_PID:-}" ] && [ -r "/proc/$FOLIO_PID/stat" ] || { echo "cpu_ticks none"; return 1; }
  # Fields 14 and 15 (utime, stime) after the command name in parentheses.
  sed 's/^.*) //' "/proc/$FOLIO_PID/stat" | awk '{ print "cpu_ticks " $12 + $13 }'
}

folio_uid() {
  [ -n "${FOLIO_PID:-}" ] || { echo "uid none"; return 1; }
  grep -E '^(Uid|Gid|Groups):' "/proc/$FOLIO_PID/status" | tr '\t' ' ' | tr '\n' ' '; echo
}

state_sync() { sync; echo synced; }
