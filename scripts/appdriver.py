"""Driving the real app under Xvfb with xdotool: for ``scripts/screenshots.py`` and the GUI tests.

:class:`VirtualDisplay` starts a private Xvfb (it picks a free display
number itself); :class:`RunningApp` starts ``python -m shapeinterp`` on it with
the test hooks of :mod:`app.gui_testhooks` switched on, and offers key
presses, clicks, commands, screenshots, the state file and the log, each
bounded in time.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

__all__ = ["missing_tools", "wait_for", "VirtualDisplay", "RunningApp", "HarnessError", "XTestPointer"]

ROOT = Path(__file__).resolve().parents[1]
TOOLS = ("Xvfb", "xdotool")


class HarnessError(RuntimeError):
    """The app or the display did not do what was waited for in time."""


def missing_tools():
    """str or None : what is missing to run GUI tests here."""
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    return f"not installed: {', '.join(missing)}" if missing else None


def wait_for(predicate, timeout, what, interval=0.02):
    """Poll ``predicate`` until it returns a true value; raise after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value is not None and value is not False:
            return value
        if time.monotonic() > deadline:
            raise HarnessError(f"timed out after {timeout:g} s waiting for {what}")
        time.sleep(interval)


class VirtualDisplay:
    """A private Xvfb server, as a context manager yielding itself.

    Parameters
    ----------
    width, height : int
        Screen size.
    """

    def __init__(self, width=1600, height=1000):
        self.size = (int(width), int(height))
        self.proc = None
        self.name = None

    def __enter__(self):
        read, write = os.pipe()
        self.proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write), "-screen", "0", f"{self.size[0]}x{self.size[1]}x24",
             "-nolisten", "tcp", "-noreset"],
            pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write)
        try:
            number = self._read_number(read)
        finally:
            os.close(read)
        self.name = f":{number}"
        return self

    def _read_number(self, fd, timeout=10.0):
        import select

        data = b""
        deadline = time.monotonic() + timeout
        while not data.endswith(b"\n"):
            left = deadline - time.monotonic()
            if left <= 0 or self.proc.poll() is not None:
                self.__exit__(None, None, None)
                raise HarnessError("Xvfb did not start")
            ready, _, _ = select.select([fd], [], [], left)
            if ready:
                chunk = os.read(fd, 64)
                if not chunk:
                    break
                data += chunk
        return int(data.strip())

    def env(self):
        """dict : os.environ with DISPLAY set to this server."""
        env = dict(os.environ)
        env["DISPLAY"] = self.name
        return env

    def __exit__(self, *exc):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        return False


class XTestPointer:
    """The pointer of a :class:`VirtualDisplay` moved through the XTest extension, without a process per move.

    ``xdotool`` starts a process for each event (a few milliseconds before
    the event is sent); benchmarks timing the app's answer to an event send
    it here instead and take the clock just before it leaves.

    Parameters
    ----------
    display : VirtualDisplay
    """

    def __init__(self, display):
        import ctypes
        import ctypes.util

        self._x11 = ctypes.CDLL(ctypes.util.find_library("X11") or "libX11.so.6")
        self._xtst = ctypes.CDLL(ctypes.util.find_library("Xtst") or "libXtst.so.6")
        self._x11.XOpenDisplay.restype = ctypes.c_void_p
        self._x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        self._x11.XFlush.argtypes = self._x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
        self._xtst.XTestFakeMotionEvent.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                                    ctypes.c_ulong]
        self._xtst.XTestFakeButtonEvent.argtypes = [ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_ulong]
        self._dpy = self._x11.XOpenDisplay(display.name.encode())
        if not self._dpy:
            raise HarnessError(f"cannot open display {display.name}")
        self.origin = (0, 0)

    def follow(self, app):
        """Move in window pixels of ``app`` (a :class:`RunningApp`) from now on."""
        out = app._xdotool("getwindowgeometry", "--shell", app.window).stdout
        values = dict(line.split("=", 1) for line in out.split() if "=" in line)
        self.origin = (int(values["X"]), int(values["Y"]))

    def move(self, x, y):
        """Move to window pixel (x, y); returns :func:`time.monotonic` just before the event left."""
        self._xtst.XTestFakeMotionEvent(self._dpy, -1, int(round(x)) + self.origin[0],
                                        int(round(y)) + self.origin[1], 0)
        now = time.monotonic()
        self._x11.XFlush(self._dpy)
        return now

    def button(self, down, button=1):
        """Press (``down``) or release a button; returns the clock as :meth:`move` does."""
        self._xtst.XTestFakeButtonEvent(self._dpy, int(button), int(bool(down)), 0)
        now = time.monotonic()
        self._x11.XFlush(self._dpy)
        return now

    def close(self):
        if self._dpy:
            self._x11.XCloseDisplay(self._dpy)
            self._dpy = None


class RunningApp:
    """The real app started on a :class:`VirtualDisplay`.

    Parameters
    ----------
    display : VirtualDisplay
    args : list of str
        Command-line arguments after ``python -m shapeinterp`` (e.g. MESH POSE).
    workdir : str or os.PathLike, optional
        Directory for the hook files and the log; a temporary one if None.
    startup_timeout : float
    environ : dict, optional
        More environment variables for the app (e.g. its own ``XDG_STATE_HOME`` to share autosaves between runs).
    """

    def __init__(self, display, args=(), workdir=None, startup_timeout=20.0, environ=None):
        self.display = display
        self.dir = Path(workdir or tempfile.mkdtemp(prefix="shapeinterp-gui-"))
        self.dir.mkdir(parents=True, exist_ok=True)
        self.hooks = self.dir / "hooks"
        self.log_path = self.dir / "app.log"
        env = display.env()
        env["SHAPEINTERP_TEST_DIR"] = str(self.hooks)
        env["XDG_CONFIG_HOME"] = str(self.dir / "config")  # recent files: never the user's own
        env["XDG_STATE_HOME"] = str(self.dir / "state")  # autosaves: never the user's own
        env.update(environ or {})
        self._log = open(self.log_path, "w")
        self._others = set(self._windows())  # of apps already on this display
        self.launched = time.monotonic()  # the app's time.perf_counter is the same clock (benchmarks compare them)
        self.proc = subprocess.Popen([sys.executable, "-m", "shapeinterp", "--log-level", "info", *map(str, args)],
                                     cwd=ROOT, env=env, stdin=subprocess.DEVNULL, stdout=self._log,
                                     stderr=subprocess.STDOUT)
        self._acked = 0
        try:
            self.window = self._find_window(startup_timeout)
            self.wait_state(lambda s: s["canvas_min"] != [0, 0] and not s.get("loading"), startup_timeout,
                            "the first frame (and the scene asked for, opened beside it)")
        except Exception:
            self.close()
            raise
        self.focus()

    # ------------------------------------------------------------------ X

    def _xdotool(self, *args, timeout=10.0):
        return subprocess.run(["xdotool", *map(str, args)], env=self.display.env(), capture_output=True,
                              text=True, timeout=timeout)

    def _windows(self):
        return self._xdotool("search", "--name", "^shapeinterp").stdout.split()

    def _find_window(self, timeout):
        def search():
            self._check_alive()
            new = [w for w in self._windows() if w not in self._others]
            return new[0] if new else None

        return wait_for(search, timeout, "the app window")

    def focus(self):
        """Raise the window, give it the keyboard focus and put the pointer in it."""
        self._xdotool("windowraise", self.window)
        self._xdotool("windowfocus", self.window)
        self._xdotool("mousemove", "--window", self.window, 5, 5)

    def key(self, *names):
        """Press and release keys (xdotool names: z, space, Left, F1, question ...)."""
        self._xdotool("key", "--delay", 60, *names)

    def chord(self, modifier, name):
        """Press ``name`` while ``modifier`` is held, as a person does: the modifier
        goes down a moment before (``xdotool key ctrl+p`` sends both at once, and
        the app may see the P before the Ctrl)."""
        self._xdotool("keydown", modifier)
        time.sleep(0.1)
        self._xdotool("key", name)
        time.sleep(0.05)
        self._xdotool("keyup", modifier)

    def hold(self, name, seconds):
        """Hold a key down for ``seconds`` (key repeat happens meanwhile)."""
        self._xdotool("keydown", name)
        time.sleep(seconds)
        self._xdotool("keyup", name)

    def click(self, x, y, button=1):
        """Click at window pixel (x, y)."""
        self._xdotool("mousemove", "--window", self.window, int(round(x)), int(round(y)))
        time.sleep(0.1)
        self._xdotool("click", button)

    def drag(self, path, button=1, step=None):
        """Press ``button`` at the first window pixel of ``path``, move through the rest, release at the last.

        ``step(i, x, y)``, if given, is called after each move (e.g. to wait until
        the app has followed it); the button is released even if it raises.
        """
        (x, y), *rest = path
        self._xdotool("mousemove", "--window", self.window, int(round(x)), int(round(y)))
        self._xdotool("mousedown", button)
        try:
            for i, (x, y) in enumerate(rest):
                self._xdotool("mousemove", "--window", self.window, int(round(x)), int(round(y)))
                if step is not None:
                    step(i, x, y)
        finally:
            self._xdotool("mouseup", button)

    def move(self, x, y):
        """Move the pointer to window pixel (x, y)."""
        self._xdotool("mousemove", "--window", self.window, int(round(x)), int(round(y)))

    # ------------------------------------------------------------------ hooks

    def state(self):
        """dict : the app's last state file (see app.gui_testhooks), or {}."""
        try:
            return json.loads((self.hooks / "state.json").read_text())
        except (OSError, ValueError):
            return {}

    def frames(self):
        """The frames the app has drawn so far (its ``frames.log``, see app.gui.testhooks).

        Returns
        -------
        list of (float, float, bool, bool, (float, float) or None)
            Per frame: the clock when it was on screen (``time.perf_counter`` of
            the app, the system's monotonic clock: :func:`time.monotonic` here),
            t, playing, whether it changed anything, the pointer in canvas
            pixels (None off the canvas).
        """
        try:
            text = (self.hooks / "frames.log").read_text()
        except OSError:
            return []
        rows = []
        for line in text.split("\n")[:-1]:  # the last is empty, or a line still being written
            words = line.split()
            mouse = None if words[4] == "-" else (float(words[4]), float(words[5]))
            rows.append((float(words[0]), float(words[1]), words[2] == "1", words[3] == "1", mouse))
        return rows

    def wait_state(self, predicate, timeout=5.0, what="a state"):
        """Wait until ``predicate(state)`` holds; returns the state."""
        def check():
            self._check_alive()
            s = self.state()
            return s if s and predicate(s) else None

        return wait_for(check, timeout, what)

    def wait_loaded(self, timeout=30.0):
        """Wait until no file is loading in the background (one opened through a dialog or a key); returns
        the state."""
        return self.wait_state(lambda s: s.get("loading") is None, timeout, "the file being opened")

    def command(self, *lines, timeout=10.0):
        """Run hook commands in the app and wait until they are done (a file opened: until it is shown)."""
        self._check_alive()
        tmp = self.hooks / "commands.tmp"
        tmp.write_text("\n".join(lines) + "\n")
        wait_for(lambda: not (self.hooks / "commands").exists(), timeout, "the previous commands")
        os.replace(tmp, self.hooks / "commands")
        self._acked += len(lines)

        def acked():
            self._check_alive()
            try:
                return int((self.hooks / "ack").read_text()) >= self._acked
            except (OSError, ValueError):
                return False

        wait_for(acked, timeout, f"commands {lines}")

    def screenshot(self, path, timeout=10.0):
        """Save the window as PNG at ``path`` and return it as an (h, w, 3) uint8 array."""
        from PIL import Image

        path = Path(path)
        if path.exists():
            path.unlink()
        time.sleep(0.15)  # let the last input be drawn
        self.command(f"screenshot {path}")

        def load():
            try:
                with Image.open(path) as image:
                    image.load()
                    return np.array(image.convert("RGB"))
            except (OSError, ValueError, SyntaxError):  # not there yet, or still being written
                return None

        return wait_for(load, timeout, f"screenshot {path}")

    def world_to_window(self, xy):
        """Window pixel of a world point, from the state's canvas transform."""
        s = self.state()
        tr = s["transform"]
        x = xy[0] * tr["scale"] + tr["offset"][0] + s["canvas_min"][0]
        y = -xy[1] * tr["scale"] + tr["offset"][1] + s["canvas_min"][1]
        return x, y

    # ------------------------------------------------------------------ log and process

    def log(self):
        """str : everything the app wrote to stdout and stderr so far."""
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def wait_log(self, pattern, timeout=5.0, count=1):
        """Wait until ``pattern`` (a regex) matched ``count`` log lines; returns the matches."""
        regex = re.compile(pattern, re.MULTILINE)

        def check():
            found = regex.findall(self.log())
            if len(found) >= count:
                return found
            self._check_alive()
            return None

        return wait_for(check, timeout, f"log line {pattern!r} (log so far:\n{self.log()[-2000:]})")

    def _check_alive(self):
        if self.proc.poll() is not None:
            raise HarnessError(f"the app exited with code {self.proc.returncode}:\n{self.log()[-3000:]}")

    def wait_exit(self, timeout=5.0):
        """Wait for the app to exit; returns its exit code."""
        return self.proc.wait(timeout)

    def close(self):
        """End the app if it still runs (terminate, then kill)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._log.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
