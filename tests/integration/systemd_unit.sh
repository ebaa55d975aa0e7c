#!/usr/bin/env bash
# The kiosk unit (platform/linux/folio.service): `systemd-analyze verify` passes with no warning
# at all, the sandbox the issue asks for is there (and `systemd-analyze security` rates it OK),
# and copies broken on purpose (a misspelt key, a bad value, no ExecStart, a missing binary)
# are rejected by the same check -- so the check can fail. The ExecStart binary must exist for
# verify: a copy of the unit with /usr/bin/folio pointed at a stub (the only change) is checked.
# Opt out (exit 77) only with FOLIO_SKIP_SYSTEMD=1.
source "$(dirname "$0")/common.bash"
[ "${FOLIO_SKIP_SYSTEMD:-0}" = 1 ] && { echo "skip: FOLIO_SKIP_SYSTEMD=1"; exit 77; }
unit=$FOLIO_SOURCE_DIR/platform/linux/folio.service
w=${FOLIO_WORK_DIR:-$(mktemp -d)}

if ! command -v systemd-analyze >/dev/null; then
  echo "FAIL systemd-analyze not found (Debian package systemd: scripts/install-deps.sh host)"; exit 1
fi
[ -f "$unit" ] || { echo "FAIL no unit at $unit"; exit 1; }
systemd-analyze --version | head -n 1

rm -rf "$w/units" "$w/stub" && mkdir -p "$w/units" "$w/stub"
stub=$w/stub/folio
printf '#!/bin/sh\nexit 0\n' > "$stub" && chmod +x "$stub"

# verify_clean FILE: verify exits 0 and says nothing. Prints what it said.
verify_clean() {
  local said rc
  said=$(systemd-analyze verify --man=no "$1" 2>&1); rc=$?
  [ -n "$said" ] && printf '%s\n' "$said" | sed 's/^/    | /'
  [ "$rc" -eq 0 ] && [ -z "$said" ]
}
# variant NAME SED-SCRIPT: a copy of the unit (ExecStart on the stub) edited by SED-SCRIPT.
variant() {
  local f=$w/units/$1.service
  sed -e "s|^ExecStart=/usr/bin/folio |ExecStart=$stub |" -e "$2" "$unit" > "$f"
  echo "$f"
}

# The check works here at all: a minimal unit is clean.
printf '[Service]\nExecStart=%s\n' "$stub" > "$w/units/minimal.service"
if ! verify_clean "$w/units/minimal.service"; then
  echo "FAIL systemd-analyze verify does not work on this machine (a minimal unit is not clean)"; exit 1
fi

good=$(variant folio '')
check "the unit differs from its checked copy only in the ExecStart binary" \
  "$(diff "$unit" "$good" | grep -c '^[<>]') == 2"
if verify_clean "$good"; then ok=1; else ok=0; fi
check "systemd-analyze verify: clean" "$ok == 1"

# What the issue asks of the unit, line by line.
need() {  # need REGEX DESCRIPTION
  check "unit: $2" "$(grep -cE "$1" "$unit") >= 1"
}
need '^ExecStart=/usr/bin/folio --book ' "ExecStart=/usr/bin/folio --book ..."
need '^Environment=.*FOLIO_BOOK=/usr/share/folio/sample' "the sample book by default"
need '^(DynamicUser=yes|User=[a-z])' "an unprivileged user"
need '^SupplementaryGroups=.*\bvideo\b' "group video (DRM)"
need '^SupplementaryGroups=.*\binput\b' "group input (evdev)"
need '^DevicePolicy=closed$' "DevicePolicy=closed"
need '^DeviceAllow=char-drm rw$' "DeviceAllow=char-drm rw"
need '^DeviceAllow=char-input r$' "DeviceAllow=char-input r"
need '^PrivateNetwork=yes$' "PrivateNetwork=yes"
need '^ProtectSystem=strict$' "ProtectSystem=strict"
need '^StateDirectory=folio$' "StateDirectory=folio"
need '^NoNewPrivileges=yes$' "NoNewPrivileges=yes"
need '^RestrictAddressFamilies=AF_UNIX$' "RestrictAddressFamilies=AF_UNIX"
need '^Restart=always$' "Restart=always"
need '^WantedBy=' "an [Install] section"
check "unit: no watchdog (it would wake the device at rest)" "$(grep -c '^WatchdogSec=' "$unit") == 0"
check "unit: no PrivateDevices=yes (it would hide /dev/dri and /dev/input)" \
  "$(grep -c '^PrivateDevices=yes' "$unit") == 0"

# systemd's own rating of the sandbox (0 = locked down .. 10 = exposed): "OK" or better.
if systemd-analyze security --help 2>/dev/null | grep -q -- '--offline'; then
  rating=$(systemd-analyze security --offline=true "$good" 2>&1 | grep -o 'Overall exposure level for [^:]*: [0-9.]*' | grep -o '[0-9.]*$')
  echo "systemd-analyze security: exposure ${rating:-?}"
  check "exposure level at most 4.0 (${rating:-none})" "${rating:-99} <= 4.0"
fi

# Broken on purpose: each one must fail the same check.
expect_rejected() {  # expect_rejected NAME FILE
  if verify_clean "$2"; then ok=0; else ok=1; fi
  check "broken copy rejected: $1" "$ok == 1"
}
expect_rejected "misspelt key" "$(variant typo 's/^DevicePolicy=closed/DevicePolcy=closed/')"
expect_rejected "bad device rights" "$(variant rights 's/^DeviceAllow=char-drm rw$/DeviceAllow=char-drm rwz/')"
expect_rejected "bad Restart= value" "$(variant restart 's/^Restart=always/Restart=sometimes/')"
expect_rejected "no ExecStart" "$(variant noexec '/^ExecStart=/d')"
expect_rejected "missing binary" "$(variant nobin "s|^ExecStart=$stub |ExecStart=$w/stub/nonexistent |")"
finish
