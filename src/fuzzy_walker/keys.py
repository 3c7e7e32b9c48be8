"""The experimenter's keys during a session: single keys from the terminal (and a USB presenter, whose keys arrive
as the escape sequences below), commands from a second terminal or a ROS service (push()), or the same choices
from a file (tests, demonstrations).

choose(prompt, options) returns one of the option keys; text(prompt) a line of text. A stop key (STOP_KEYS, or
the presenter's stop codes) calls on_stop() before anything else, at every prompt, then counts as `a` where
abort is an option; at a text prompt, where letters and space are text, Esc and the presenter's Esc stop. A
script may also say `wait_idle` (until the walker has moved and come to rest again), `wait_moving` (until it
moves) or `remote` (the next choice comes from push(), e.g. `session --command e`).
"""
import os
import queue
import select
import shutil
import sys
import termios
import threading
import time
import tty

from fuzzy_walker.runfolder import RecordingFailed

STOP_KEYS = ("a", " ", "\x1b", "b", ".")  # abort, space, Esc, and the presenter's black-screen key (b or .)
# A USB presenter is a keyboard: its keys as a terminal delivers them, and the session keys each one stands for,
# the first that the prompt offers (Page Down: the next step, whatever it is)
PRESENTER = {
    "\x1b[6~": ("PageDown", "sekc"),   # start, end the trial, keep it, carry on after a rest
    "\x1b[5~": ("PageUp", "r"),        # redo the trial just recorded
    "\x1b[15~": ("F5", "s"),           # start the trial
    "\x1b[15;2~": ("Shift-F5", "s"),
    "\x1b[28~": ("Shift-F5", "s"),     # some terminals' Shift-F5
    "\x1b": ("Esc", "a"),              # stop
    "b": ("b", "a"),                   # the black-screen key: stop
    ".": (".", "a"),
    " ": ("space", "a"),
}
REMOTE_TIMEOUT = 300.0  # [s, wall] a script's `remote` waits this long for a pushed command
ESC_FOLLOW = 0.05  # [s] the rest of an escape sequence arrives within this; nothing more: the Esc key itself


class Quit(Exception):
    """The experimenter ends the session between trials (resume later)."""


def translate(key, options):
    """The option `key` (a key or a presenter code) stands for at a prompt offering `options`, or None."""
    if key in options:
        return key
    if key.lower() in options and len(key) == 1 and key.isalpha():
        return key.lower()
    for k in PRESENTER.get(key, ("", ""))[1]:
        if k in options:
            return k
    return None


def is_stop(key):
    return key in STOP_KEYS or (key in PRESENTER and "a" in PRESENTER[key][1])


class _Keys:
    """What both sources share: the stop callback and the commands pushed from elsewhere."""

    def __init__(self, status, on_stop=None):
        self.status = status
        self.on_stop = on_stop or (lambda source: None)
        self.pushed = queue.Queue()

    def push(self, key):
        """A key from a second terminal or the ROS service; a stop key stops the walker here, at once."""
        if is_stop(key):
            self.on_stop("remote")
        self.pushed.put(key)

    def _take(self, options):
        """A pushed key that fits `options` (others are dropped: they belonged to another prompt), or None."""
        while True:
            try:
                key = self.pushed.get_nowait()
            except queue.Empty:
                return None
            got = translate(key, options)
            if got:
                return got


class TerminalKeys(_Keys):
    """Single keys (and presenter codes) from the terminal. The status line is kept on the terminal's last row
    (a scroll region above it), redrawn twice a second by a thread, so it stays during text prompts too."""
    scripted = False

    def __init__(self, status, on_stop=None):
        super().__init__(status, on_stop)
        self.rows = shutil.get_terminal_size((80, 24)).lines
        self.cols = shutil.get_terminal_size((80, 24)).columns
        os.write(1, ("\n\033[1;%dr\033[%d;1H" % (self.rows - 1, self.rows - 1)).encode())
        self.done = threading.Event()
        threading.Thread(target=self._bar, daemon=True).start()

    def _bar(self):
        while not self.done.is_set():
            line = self.status()[:self.cols - 1]
            try:
                os.write(1, ("\0337\033[%d;1H\033[2K\033[7m%s\033[0m\0338" % (self.rows, line)).encode())
            except OSError:  # the terminal is gone
                return
            self.done.wait(0.5)

    def close(self):
        """The status row and the scroll region given back to the terminal."""
        self.done.set()
        try:
            os.write(1, ("\0337\033[%d;1H\033[2K\0338\033[r\033[%d;1H\n" % (self.rows, self.rows - 1)).encode())
        except OSError:
            pass

    def _read(self, timeout):
        """One key or escape sequence from stdin, or None after `timeout` [s]."""
        if not select.select([sys.stdin], [], [], timeout)[0]:
            return None
        raw = os.read(sys.stdin.fileno(), 1)
        if raw and raw[0] >= 0xC0:  # a UTF-8 character's lead byte: its continuation bytes follow at once
            size = 2 if raw[0] < 0xE0 else 3 if raw[0] < 0xF0 else 4
            while len(raw) < size and select.select([sys.stdin], [], [], ESC_FOLLOW)[0]:
                raw += os.read(sys.stdin.fileno(), 1)
        key = raw.decode(errors="replace")
        if key == "\x1b":
            while select.select([sys.stdin], [], [], ESC_FOLLOW)[0]:
                key += os.read(sys.stdin.fileno(), 1).decode(errors="replace")
                if key[-1].isalpha() or key[-1] == "~":
                    break
        return key

    def choose(self, prompt, options, live=True):
        print(prompt, flush=True)
        fd = sys.stdin.fileno()
        old = termios.tcgetattr(fd)
        try:
            tty.setcbreak(fd)
            while True:
                got = self._take(options)
                if got:
                    return got
                key = self._read(0.2)
                if key is None:
                    continue
                if is_stop(key):
                    self.on_stop("key")
                got = translate(key, options)
                if got:
                    return got
        finally:
            try:
                termios.tcsetattr(fd, termios.TCSADRAIN, old)
            except (termios.error, OSError):  # the terminal is gone (SIGHUP): what interrupted goes on up
                pass

    def text(self, prompt):
        """A line typed at the prompt (echoed here, Backspace erases). Esc and the presenter's stop codes stop the
        walker here too, and the typing goes on; Ctrl-C interrupts as everywhere. The walker is disarmed during
        every text prompt already: this is the stop key kept where a lab would still press it."""
        sys.stdout.write(prompt + " ")
        sys.stdout.flush()
        fd = sys.stdin.fileno()
        old = termios.tcgetattr(fd)
        typed = []
        try:
            tty.setcbreak(fd)  # each key as it comes; ISIG stays, so Ctrl-C is still SIGINT
            while True:
                key = self._read(0.2)
                if key is None:
                    continue
                if key in ("\r", "\n"):
                    sys.stdout.write("\n")
                    sys.stdout.flush()
                    return "".join(typed).strip()
                if key.startswith("\x1b"):  # Esc or an escape sequence: a stop code stops, others are ignored
                    if is_stop(key):
                        self.on_stop("key")
                    continue
                if key in ("\x7f", "\b"):
                    if typed:
                        typed.pop()
                        sys.stdout.write("\b \b")
                elif key.isprintable():
                    typed.append(key)
                    sys.stdout.write(key)
                sys.stdout.flush()
        finally:
            try:
                termios.tcsetattr(fd, termios.TCSADRAIN, old)
            except (termios.error, OSError):
                pass


class ScriptKeys(_Keys):
    """The same choices from a file: one key or text per line (# comments), `wait_idle`, `wait_moving` and
    `remote` (see the module's docstring)."""
    scripted = True  # no eyes on the walker: the session asks preflight again a few times, as a person would

    def __init__(self, path, status, idle, moving, on_stop=None):
        super().__init__(status, on_stop)
        with open(path) as f:
            self.lines = [l.strip() for l in f if l.strip() and not l.lstrip().startswith("#")]
        self.pos, self.idle, self.moving = 0, idle, moving

    def close(self):
        pass

    def _next(self):
        if self.pos >= len(self.lines):
            raise Quit("the script ended")
        line = self.lines[self.pos]
        self.pos += 1
        return line

    def choose(self, prompt, options, live=True):
        print(prompt, flush=True)
        while True:
            got = self._take(options)
            if got:
                print("  %s  [remote: %s]" % (self.status(), got), flush=True)
                return got
            line = self._next()
            if line in ("wait_idle", "wait_moving"):
                if not (self.idle() if line == "wait_idle" else self.moving()):
                    raise RecordingFailed("script: %s: the walker did not do so within the wait" % line)
                continue
            if line == "remote":
                t0 = time.monotonic()
                while time.monotonic() - t0 < REMOTE_TIMEOUT:
                    got = self._take(options)
                    if got:
                        print("  %s  [remote: %s]" % (self.status(), got), flush=True)
                        return got
                    time.sleep(0.05)
                raise RecordingFailed("script: no remote command came within %.0f s" % REMOTE_TIMEOUT)
            if is_stop(line.lower()):
                self.on_stop("key")
            got = translate(line, options)
            if got:
                print("  %s  [script: %s]" % (self.status(), line), flush=True)
                return got
            raise SystemExit("session: script line %d: %r is not one of %s" % (self.pos, line, "/".join(options)))

    def text(self, prompt):
        line = self._next()
        print("%s %s  [script]" % (prompt, line), flush=True)
        return "" if line == "-" else line
