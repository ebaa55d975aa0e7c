#!/usr/bin/env python3
"""folio's system test on an emulated arm64 device (see tests/system/run.sh, which builds the
guest first). Every step is checked on the screen (QMP screendump) as well as on the console, and
prints one line "system: STEP PASS|FAIL figure"; the last line is "system: N passed, N failed".

  device_test.py GUEST_DIR WORK_DIR                 the whole scenario (ext4, then vfat)
  device_test.py GUEST_DIR WORK_DIR --interactive [ext4|vfat]
                                                    boots, starts folio, leaves the device up
  device_test.py --attach WORK_DIR screendump FILE.png | tap U V | drag U0 V0 U1 V1 SECONDS |
                 sh 'COMMAND'                       talks to an interactive device

Environment: FOLIO_SYSTEM_CUTS (power cuts per file system, default 3), FOLIO_SYSTEM_SEED (the
cut moments' random seed, default from the clock; printed), FOLIO_SYSTEM_SIZE (the display,
default 320x240), FOLIO_SYSTEM_DRAG_SECONDS (a drag across the book, default 2),
FOLIO_SYSTEM_HOLD_SECONDS (how long the finger stays at the far side before it lifts,
default 30), FOLIO_SYSTEM_CARRY_SLOWDOWN (the finger-bookmark recording's carry slowed, default
2)."""
import os
import random
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from guest import Guest, GuestError  # noqa: E402

BOOK = "/test/marker-book"       # 24 leaves, opens at leaf 8 (build-guest.sh)
BOOK_LEAVES, BOOK_START = 24, 8
BACKGROUND = (33, 36, 41)        # the renderer's clear colour, sRGB (0.13, 0.14, 0.16)
LEFT_PAGE, RIGHT_PAGE = (0.30, 0.45), (0.70, 0.45)  # inside the open pages, default camera, 4:3

results = []


def report(step, ok, figure):
    results.append(ok)
    print(f"system: {step:<34} {'PASS' if ok else 'FAIL'}  {figure}", flush=True)
    return ok


def expected_markers(leaves):
    """Left page: the verso of leaf leaves-1 (image 2L-1); right page: the recto of leaf L."""
    return ((2 * leaves - 1) % 6 if leaves > 0 else -1, (2 * leaves) % 6 if leaves < BOOK_LEAVES else -1)


def check_screen(g, leaves, step, shot):
    s = g.screendump(save_as=shot)
    cover = s.coverage(BACKGROUND)
    got = (s.marker(*LEFT_PAGE), s.marker(*RIGHT_PAGE))
    want = expected_markers(leaves)
    return report(step, cover > 0.25 and got == want,
                  f"screen {s.w}x{s.h}: {100 * cover:.0f}% book, markers {got[0]}/{got[1]} "
                  f"(leaf {leaves}: {want[0]}/{want[1]}), {shot}")


class Device:
    """One boot of the device and folio in it."""

    def __init__(self, args, fs, disk, name):
        self.g = Guest(args.work, args.kernel, args.initrd, disk, fs, size=args.size, name=name)
        self.args, self.fs = args, fs
        self.saved = None  # the last "position saved" this boot printed

    def boot(self):
        t = self.g.boot()
        w, h = self.args.size
        dpi = 300.0 * w / 1872.0  # the thresholds' millimetres of a 1872-pixel, 300 dpi panel
        # --trace: a line per frame on the console (frame times, touch events, steps: the log
        # says what the device did when a step fails)
        rc, _ = self.g.sh(f"printf 'FOLIO_BOOK={BOOK}\\nFOLIO_OPTIONS=\"--dpi {dpi:.1f} --trace\"\\n' >/etc/default/folio")
        if rc:
            raise GuestError("cannot write /etc/default/folio")
        return t

    def start(self, timeout=240):
        """folio_start; returns (leaf it opened at, 'saved' or 'start', seconds to the first rest)."""
        since = self.g.mark()
        t0 = time.time()
        self.g.sh("folio_start")
        m = self.g.wait_for(r"folio: display (\d+)x(\d+), (\d+) leaves, open at leaf (\d+) \((saved|the book)", timeout, since)
        self.g.wait_for(r"folio: at rest", timeout, m.end())
        return int(m.group(4)), m.group(5), time.time() - t0, f"{m.group(1)}x{m.group(2)}"

    def wait_saved(self, leaves, timeout=240, since=0):
        m = self.g.wait_for(rf"folio: position saved: left_leaves {leaves}\n", timeout, since)
        self.g.wait_for(r"folio: at rest", timeout, m.end())
        self.saved = leaves
        return m

    def cpu_ticks(self):
        rc, out = self.g.sh("folio_cpu")
        m = re.search(r"cpu_ticks (\d+)", out)
        if rc or not m:
            raise GuestError(f"folio_cpu: {out.strip()}")
        return int(m.group(1))


def turn_forward(d, args):
    """A drag across the book, held at the far side until the page has come over: this device
    simulates slower than real time (a few frames a second), so a page let go in motion would
    still lie far behind the finger, as on a slow e-reader."""
    d.g.drag(0.85, 0.5, 0.15, 0.5, args.drag_seconds, hold=args.hold_seconds)


def drag_turn(d, args, leaves, step):
    """A forward drag that must turn one leaf (saved, at rest); returns the leaves and how long
    the turn took (30 s when it failed: the power cuts' time scale)."""
    since = d.g.mark()
    t0 = time.time()
    turn_forward(d, args)
    try:
        d.wait_saved(leaves + 1, since=since)
    except GuestError as e:
        report(step, False, str(e).splitlines()[0])
        return leaves, 30.0
    turn_s = time.time() - t0
    report(step, True, f"left leaves {leaves} -> {leaves + 1} in {turn_s:.1f} s (console)")
    return leaves + 1, turn_s


def new_disk(work, fs):
    path = os.path.join(work, f"state-{fs}.img")
    if os.path.exists(path):
        os.unlink(path)
    with open(path, "wb") as f:
        f.truncate(64 << 20)
    cmd = ["mkfs.ext4", "-q", "-F", path] if fs == "ext4" else ["mkfs.vfat", path]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return path


def reader_steps(d, args):
    """ext4's first boot: the reader driven by touch, rest, SIGTERM, restart."""
    g = d.g
    leaves = BOOK_START
    # A drag across the book turns one leaf forward.
    leaves, turn_s = drag_turn(d, args, leaves, "drag turns a leaf")
    check_screen(d.g, leaves, "  its screen", "drag.png")
    # A tap in the left third turns one leaf back.
    since = g.mark()
    t0 = time.time()
    g.tap(0.12, 0.5)
    try:
        d.wait_saved(leaves - 1, since=since)
        leaves -= 1
        report("tap turns a leaf back", True, f"left leaves {leaves + 1} -> {leaves} in {time.time() - t0:.1f} s")
    except GuestError as e:
        report("tap turns a leaf back", False, str(e).splitlines()[0])
    check_screen(d.g, leaves, "  its screen", "tap.png")
    # Finger bookmarking through the kernel's multitouch path: a recording folio-touch synth
    # makes of the gesture, played by evemu into a uinput device (protocol B, 10 slots).
    since = g.mark()
    # The recording's last part, the hand carrying the grip over the binding, slowed down
    # (FOLIO_SYSTEM_CARRY_SLOWDOWN) and held before the lift as turn_forward does: a finger
    # follows the page it carries, and this device draws a few frames a second. The swipes keep
    # their timing.
    hold_ms = int(1000 * args.hold_seconds)
    rc, out = g.sh(f"awk -v T=2400 -v F={args.carry_slowdown} -v H={hold_ms} '/^[0-9]/ {{ if ($1 > T) $1 = int(T + ($1 - T) * F);"
                   " if ($0 ~ / up 0 /) $1 += H } { print }'"
                   " /test/bookmark.gesture >/tmp/bookmark.gesture"
                   " && folio-touch synth /tmp/bookmark.gesture --range 4095x4095 --protocol b >/tmp/bookmark.events"
                   " && (evemu-device /tmp/bookmark.events >/tmp/evemu-device.out 2>&1 &) && sleep 3"
                   " && node=$(grep -o '/dev/input/event[0-9]*' /tmp/evemu-device.out) && echo node $node"
                   " && evemu-play $node </tmp/bookmark.events", timeout=120)
    node = re.search(r"node (/dev/input/event\d+)", out)
    t0 = time.time()
    try:
        if rc or not node:
            raise GuestError(f"evemu: status {rc}: {out.strip()[-200:]}")
        d.wait_saved(leaves + 6, since=since)
        leaves += 6
        report("finger bookmark turns a stack", True, f"left leaves {leaves - 6} -> {leaves} ({node.group(1)}, "
               f"{time.time() - t0:.1f} s after the recording ended)")
    except GuestError as e:
        report("finger bookmark turns a stack", False, str(e).splitlines()[0])
    g.sh("killall evemu-device 2>/dev/null; true")
    check_screen(d.g, leaves, "  its screen", "bookmark.png")
    # At rest folio sleeps: its CPU time does not grow. (Each step above waited for the rest
    # after its turn; a failed one may leave a page falling: give it time.)
    time.sleep(1.0 if results[-1] else 30.0)
    a = d.cpu_ticks()
    time.sleep(5.0)
    b = d.cpu_ticks()
    report("at rest: no CPU time", b == a, f"{b - a} ticks of CPU in 5 s (guest /proc, 100 per s)")
    # SIGTERM ends folio, the console comes back.
    t0 = time.time()
    rc, out = g.sh("folio_stop", timeout=60)
    m = re.search(r"folio exited status (\d+) after ([0-9.]+) s", out)
    rc2, echo = g.sh("echo console-back")
    report("SIGTERM ends folio", rc == 0 and m is not None and m.group(1) == "0" and "console-back" in echo,
           f"exit status {m.group(1) if m else '?'} after {m.group(2) if m else '?'} s, console answers")
    # A restart opens where the reader was.
    at, how, secs, _ = d.start()
    report("restart resumes", at == leaves and how == "saved", f"open at leaf {at} ({how}), expected {leaves}")
    return leaves, turn_s


def power_cuts(args, fs, disk, first, leaves, turn_s, rng, boot_no):
    """Cuts the power at random moments of a forward turn, `args.cuts` times; after each, a cold
    boot must open at a leaf no older than the last completed turn (and no newer than the turn
    the cut interrupted)."""
    d = first
    for k in range(1, args.cuts + 1):
        saved = leaves  # what the last completed turn (or the boot) left on the disk
        at_s = rng.uniform(0.0, 1.2 * turn_s)
        since = d.g.mark()
        t0 = time.time()
        turn_forward(d, args)
        time.sleep(max(0.0, t0 + at_s - time.time()))
        finished = re.search(rf"position saved: left_leaves {saved + 1}", d.g.text(since)) is not None
        d.g.power_cut()
        boot_no += 1
        d = Device(args, fs, disk, f"{fs}-boot{boot_no}")
        try:
            d.boot()
            at, how, secs, _ = d.start()
        except GuestError as e:
            report(f"power cut {k} ({fs})", False, f"after the cut: {str(e).splitlines()[0]}")
            d.g.power_cut()
            return None, boot_no
        ok = at in (saved, saved + 1) and (not finished or at == saved + 1)
        report(f"power cut {k} ({fs})", ok,
               f"cut {at_s:.2f} s into a turn from leaf {saved}{' (after its save)' if finished else ''}; "
               f"cold boot opens at leaf {at} ({how})")
        check_screen(d.g, at, "  its screen", f"{fs}-cut{k}.png")
        leaves = at
    return d, boot_no


def run_fs(args, fs, rng):
    disk = new_disk(args.work, fs)
    d = Device(args, fs, disk, f"{fs}-boot1")
    t = d.boot()
    report(f"boot ({fs})", True, f"{t:.1f} s to the console shell, state disk {fs}")
    at, how, secs, mode = d.start()
    rc, ids = d.g.sh("folio_uid")
    groups = set(re.search(r"Groups: ([0-9 ]*)", ids).group(1).split()) if "Groups:" in ids else set()
    uid_ok = "Uid: 61000 61000" in ids and groups <= {"44", "101", "61000"} and {"44", "101"} <= groups
    report(f"folio starts ({fs})", at == BOOK_START and how == "the book" and uid_ok,
           f"mode {mode}, at rest {secs:.1f} s after start, leaf {at}, uid 61000 groups {' '.join(sorted(groups))}")
    check_screen(d.g, at, "  its screen", f"{fs}-start.png")
    leaves, turn_s = at, 30.0
    if fs == "ext4":
        leaves, turn_s = reader_steps(d, args)
    else:
        # One completed turn first, so the cuts start from a saved position.
        leaves, turn_s = drag_turn(d, args, leaves, f"drag turns a leaf ({fs})")
    d, _ = power_cuts(args, fs, disk, d, leaves, turn_s, rng, 1)
    if d:
        rc, out = d.g.sh("folio_stop", timeout=60)
        d.g.quit()


class Args:
    pass


def parse(argv):
    a = Args()
    a.cuts = int(os.environ.get("FOLIO_SYSTEM_CUTS", "3"))
    a.seed = int(os.environ.get("FOLIO_SYSTEM_SEED", str(int(time.time()))))
    w, h = os.environ.get("FOLIO_SYSTEM_SIZE", "320x240").split("x")
    a.size = (int(w), int(h))
    # A drag as slow as this device needs (it draws a few frames a second): FOLIO_SYSTEM_DRAG_SECONDS.
    a.drag_seconds = float(os.environ.get("FOLIO_SYSTEM_DRAG_SECONDS", "2.0"))
    a.carry_slowdown = float(os.environ.get("FOLIO_SYSTEM_CARRY_SLOWDOWN", "2"))
    # Long enough to outlast the first lift's stall (llvmpipe compiles the page's shaders on first
    # use: 6-10 s in this guest) and then pull the page over: this device simulates at a tenth to
    # a third of real time (50-130 ms a step under TCG), so ~1.5 s of simulated time takes 5-15 s
    # (16 s was once too short on vfat's first drag: 1.1 s simulated after a 9.5 s stall).
    a.hold_seconds = float(os.environ.get("FOLIO_SYSTEM_HOLD_SECONDS", "30.0"))
    a.guest, a.work = argv[0], argv[1]
    a.kernel, a.initrd = os.path.join(a.guest, "vmlinuz"), os.path.join(a.guest, "initramfs.cpio")
    a.interactive = argv[3] if len(argv) > 3 else ("ext4" if "--interactive" in argv else None)
    return a


def attach(work, cmd):
    g = Guest(work, "", "", "", "", name="interactive")
    import socket
    g.qmp_sock = socket.socket(socket.AF_UNIX)
    g.qmp_sock.connect(g.qmp_path)
    g.qmp_file = g.qmp_sock.makefile("rw")
    g._qmp_read()
    g.qmp("qmp_capabilities")
    g.proc = None
    if cmd[0] == "screendump":
        g.screendump().save_png(os.path.abspath(cmd[1]))
        print(f"wrote {cmd[1]}")
    elif cmd[0] == "tap":
        g.tap(float(cmd[1]), float(cmd[2]))
    elif cmd[0] == "drag":
        g.drag(*map(float, cmd[1:6]))
    elif cmd[0] == "sh":
        g.con = socket.socket(socket.AF_UNIX)
        g.con.connect(g.con_path)
        import threading
        threading.Thread(target=g._read_console, daemon=True).start()
        g.alive = lambda: True
        rc, out = g.sh(cmd[1])
        print(out, end="")
        sys.exit(rc)
    else:
        sys.exit(f"unknown command {cmd[0]}")


def interactive(args):
    fs = args.interactive
    d = Device(args, fs, new_disk(args.work, fs), "interactive")
    d.boot()
    at, how, secs, mode = d.start()
    d.g._close()  # one client each: the sockets are the user's now
    me = os.path.abspath(__file__)
    print(f"""system: the device is up (display {mode}, folio at leaf {at}, state on {fs}); console log {d.g.log_path}
  screendump:  python3 {me} --attach {args.work} screendump shot.png
  tap:         python3 {me} --attach {args.work} tap 0.85 0.5          (normalized screen point)
  drag:        python3 {me} --attach {args.work} drag 0.85 0.5 0.15 0.5 1.0
  guest shell: python3 {me} --attach {args.work} sh 'folio_cpu'      (folio_start, folio_stop, folio_uid)
  multitouch:  ... sh 'folio-touch synth /test/bookmark.gesture --range 4095x4095 --protocol b >/tmp/b.ev && evemu-device /tmp/b.ev'
  raw:         QMP {d.g.qmp_path}, console {d.g.con_path} (one client each, e.g. socat - UNIX-CONNECT:PATH)
Ctrl-C powers it off.""", flush=True)
    try:
        d.g.proc.wait()
    except KeyboardInterrupt:
        d.g.power_cut()


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--attach":
        attach(sys.argv[2], sys.argv[3:])
        return
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    args = parse(sys.argv[1:])
    args.work = os.path.abspath(args.work)
    os.makedirs(args.work, exist_ok=True)
    if args.interactive:
        interactive(args)
        return
    rng = random.Random(args.seed)
    print(f"system: device cortex-a53 x2 (TCG), display {args.size[0]}x{args.size[1]}, {args.cuts} power cuts per file "
          f"system, seed {args.seed} (FOLIO_SYSTEM_SEED={args.seed} repeats the cut moments)", flush=True)
    for fs in ("ext4", "vfat"):
        t0 = time.time()
        try:
            run_fs(args, fs, rng)
        except GuestError as e:
            report(f"{fs} scenario", False, str(e).replace("\n", " | ")[:300])
        except Exception as e:  # a harness bug must fail the stage, not hide
            report(f"{fs} scenario", False, f"harness error {type(e).__name__}: {e}")
        print(f"system: {fs} took {time.time() - t0:.0f} s", flush=True)
    # Whatever is still running goes (a failed step may leave a guest up).
    subprocess.run(["pkill", "-KILL", "-f", f"qemu-system-aarch64.*{re.escape(args.work)}"], check=False)
    passed, failed = results.count(True), results.count(False)
    print(f"system: {passed} passed, {failed} failed")
    sys.exit(1 if failed or not passed else 0)


if __name__ == "__main__":
    main()
