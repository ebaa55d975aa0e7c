"""The emulated arm64 device of folio's system test: one QEMU process (qemu-system-aarch64, TCG,
Cortex-A53), its QMP socket (touches, screendumps), its serial console (a shell the harness types
into, every byte also in the console log) and its disks. Standard library only."""
import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import zlib
import struct

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from marker_at import classify  # noqa: E402

TABLET_MAX = 32767  # QEMU's absolute axes: 0..0x7fff


class GuestError(Exception):
    pass


class Screen:
    """A screendump: width, height, RGB bytes (top-left origin)."""

    def __init__(self, w, h, rgb):
        self.w, self.h, self.rgb = w, h, rgb

    @staticmethod
    def from_ppm(path):
        data = open(path, "rb").read()
        m = re.match(rb"P6\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
        if not m:
            raise GuestError(f"{path}: not a binary PPM")
        w, h = int(m.group(1)), int(m.group(2))
        rgb = data[m.end():m.end() + 3 * w * h]
        if len(rgb) != 3 * w * h:
            raise GuestError(f"{path}: truncated ({len(rgb)} of {3 * w * h} bytes)")
        return Screen(w, h, rgb)

    def pixel(self, x, y):
        x, y = min(self.w - 1, max(0, x)), min(self.h - 1, max(0, y))
        i = 3 * (y * self.w + x)
        return tuple(self.rgb[i:i + 3])

    def marker(self, u, v):
        """The marker index (tests/support/make_marker_book.py) at normalized (u, v), by vote of
        a 5x5 neighbourhood; -1 when it is not a marker."""
        x, y = int(u * (self.w - 1)), int(v * (self.h - 1))
        votes = {}
        for dy in range(-2, 3):
            for dx in range(-2, 3):
                k = classify(self.pixel(x + dx, y + dy))
                votes[k] = votes.get(k, 0) + 1
        return max(votes, key=votes.get)

    def coverage(self, background, tol=12):
        """The fraction of pixels that differ from the background colour."""
        n = 0
        for i in range(0, len(self.rgb), 3 * 7):  # every 7th pixel is plenty
            p = self.rgb[i:i + 3]
            if max(abs(p[0] - background[0]), abs(p[1] - background[1]), abs(p[2] - background[2])) > tol:
                n += 1
        return n / max(1, len(self.rgb) // (3 * 7))

    def save_png(self, path):
        raw = b"".join(b"\x00" + self.rgb[y * 3 * self.w:(y + 1) * 3 * self.w] for y in range(self.h))

        def chunk(kind, body):
            return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0)) +
                    chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


class Guest:
    def __init__(self, work, kernel, initrd, disk, fs, size=(320, 240), name="boot", memory=2048):
        self.work, self.kernel, self.initrd, self.disk, self.fs = work, kernel, initrd, disk, fs
        self.size, self.name, self.memory = size, name, memory
        self.qmp_path = os.path.join(work, f"{name}.qmp")
        self.con_path = os.path.join(work, f"{name}.console")
        self.log_path = os.path.join(work, f"{name}.console.log")
        self.proc = None
        self.buf = ""
        self.lock = threading.Lock()
        self.n = 0
        self.t_start = 0.0

    # ---- the machine -----------------------------------------------------------------------
    def command(self):
        w, h = self.size
        return ["qemu-system-aarch64", "-M", "virt", "-cpu", "cortex-a53", "-smp", "2", "-m", str(self.memory),
                "-kernel", self.kernel, "-initrd", self.initrd,
                "-append", f"console=ttyAMA0 quiet folio.fs={self.fs}",
                "-device", f"virtio-gpu-pci,id=video0,xres={w},yres={h}",
                "-device", "virtio-tablet-pci,display=video0",
                "-drive", f"file={self.disk},format=raw,if=none,id=state,cache=writeback",
                "-device", "virtio-blk-pci,drive=state",
                "-display", "none", "-nodefaults", "-nic", "none", "-no-reboot",
                "-qmp", f"unix:{self.qmp_path},server=on,wait=off",
                "-chardev", f"socket,id=con,path={self.con_path},server=on,wait=off,logfile={self.log_path}",
                "-serial", "chardev:con"]

    def boot(self, timeout=120):
        for p in (self.qmp_path, self.con_path):
            if os.path.exists(p):
                os.unlink(p)
        self.t_start = time.time()
        self.proc = subprocess.Popen(self.command(), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.time() + 30
        while not (os.path.exists(self.qmp_path) and os.path.exists(self.con_path)):
            if self.proc.poll() is not None:
                raise GuestError("qemu-system-aarch64 exited at once: " + self.proc.stdout.read().decode(errors="replace"))
            if time.time() > deadline:
                raise GuestError("qemu-system-aarch64 made no sockets in 30 s")
            time.sleep(0.05)
        self.con = socket.socket(socket.AF_UNIX)
        self.con.connect(self.con_path)
        self.qmp_sock = socket.socket(socket.AF_UNIX)
        self.qmp_sock.connect(self.qmp_path)
        self.qmp_file = self.qmp_sock.makefile("rw")
        self._qmp_read()  # the greeting
        self.qmp("qmp_capabilities")
        threading.Thread(target=self._read_console, daemon=True).start()
        self.wait_for(r"folio-guest: ready at ([0-9.]+) s", timeout)
        return time.time() - self.t_start

    def _read_console(self):
        while True:
            try:
                d = self.con.recv(65536)
            except OSError:
                return
            if not d:
                return
            with self.lock:
                self.buf += d.decode("utf-8", errors="replace").replace("\r", "")

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def power_cut(self):
        """QEMU killed without warning: no flush, no shutdown; the disk image keeps what QEMU
        had written to it."""
        if self.alive():
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        self._close()

    def quit(self):
        if self.alive():
            try:
                self.qmp("quit")
            except (GuestError, OSError):
                pass
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self._close()

    def _close(self):
        for s in ("con", "qmp_sock"):
            if hasattr(self, s):
                # shutdown first: the console reader thread blocked in recv() would otherwise
                # keep the connection open after close()
                try:
                    getattr(self, s).shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                getattr(self, s).close()

    # ---- the console -------------------------------------------------------------------------
    def mark(self):
        with self.lock:
            return len(self.buf)

    def text(self, since=0):
        with self.lock:
            return self.buf[since:]

    def wait_for(self, pattern, timeout, since=0):
        """Waits for pattern in the console output after offset `since`; returns the match."""
        rx = re.compile(pattern)
        deadline = time.time() + timeout
        while True:
            with self.lock:
                m = rx.search(self.buf, since)
            if m:
                return m
            if not self.alive():
                raise GuestError(f"the guest stopped while waiting for {pattern!r}")
            if time.time() > deadline:
                raise GuestError(f"no {pattern!r} on the console in {timeout} s; last lines:\n" +
                                 "\n".join(self.text(since).splitlines()[-8:]))
            time.sleep(0.05)

    def sh(self, cmd, timeout=60):
        """Runs a command in the guest's console shell; returns (status, output). The output is
        what comes between two tags the command echoes (the terminal echoes the typed line too,
        wrapped at 80 columns, but never a tag alone on its line)."""
        self.n += 1
        start, end = f"__folio_s{self.n}", f"__folio_e{self.n}_"
        since = self.mark()
        # Typed in pieces: the emulated UART drops characters of a long line sent at once.
        line = f"echo {start}; {cmd}; echo {end}$?\n".encode()
        for i in range(0, len(line), 32):
            self.con.sendall(line[i:i + 32])
            time.sleep(0.02)
        m = self.wait_for(r"(?ms)^" + re.escape(start) + r"\n(.*?)" + re.escape(end) + r"(\d+)\n", timeout, since)
        return int(m.group(2)), m.group(1)

    # ---- QMP ---------------------------------------------------------------------------------
    def _qmp_read(self):
        while True:
            line = self.qmp_file.readline()
            if not line:
                raise GuestError("QMP closed")
            m = json.loads(line)
            if "event" not in m:
                return m

    def qmp(self, cmd, **args):
        msg = {"execute": cmd}
        if args:
            msg["arguments"] = args
        self.qmp_file.write(json.dumps(msg) + "\n")
        self.qmp_file.flush()
        r = self._qmp_read()
        if "error" in r:
            raise GuestError(f"QMP {cmd}: {r['error']}")
        return r.get("return")

    def screendump(self, save_as=None):
        path = os.path.join(self.work, "screen.ppm")
        self.qmp("screendump", filename=path)
        s = Screen.from_ppm(path)
        if save_as:
            s.save_png(os.path.join(self.work, save_as))
        return s

    def touch(self, u, v, down=None):
        """The virtio tablet at normalized (u, v); down True/False presses/releases BTN_LEFT."""
        ev = [{"type": "abs", "data": {"axis": "x", "value": int(round(u * TABLET_MAX))}},
              {"type": "abs", "data": {"axis": "y", "value": int(round(v * TABLET_MAX))}}]
        if down is not None:
            ev.append({"type": "btn", "data": {"down": bool(down), "button": "left"}})
        self.qmp("input-send-event", device="video0", events=ev)

    def drag(self, u0, v0, u1, v1, seconds, rate=60, hold=0.0):
        """A finger down at (u0, v0), moved in a straight line at `rate` events a second, held
        at (u1, v1) for `hold` seconds (0: lifted while still moving, a page let go in motion)."""
        n = max(2, int(seconds * rate))
        t0 = time.time()
        self.touch(u0, v0, True)
        for i in range(1, n + 1):
            f = i / n
            self.touch(u0 + (u1 - u0) * f, v0 + (v1 - v0) * f)
            time.sleep(max(0.0, t0 + i / rate - time.time()))
        time.sleep(hold)
        self.touch(u1, v1, False)

    def tap(self, u, v, hold=0.06):
        self.touch(u, v, True)
        time.sleep(hold)
        self.touch(u, v, False)
