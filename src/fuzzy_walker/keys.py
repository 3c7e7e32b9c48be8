"""The experimenter's keys during a session: single keys from the terminal, with the walker's status line redrawn
while the tool waits, or the same choices from a file (tests, demonstrations).

choose(prompt, options) returns one of the option keys; text(prompt) a line of text. A script may also say
`wait_idle`: it waits until the walker has moved and come to rest again (the scripted experimenter watching
the participant finish a course).
"""
import select
import sys
import termios
import tty

from fuzzy_walker.runfolder import RecordingFailed


class Quit(Exception):
    """The experimenter ends the session between trials (resume later)."""


class TerminalKeys:
    """Single keys from the terminal, with the status line redrawn while waiting."""
    scripted = False

    def __init__(self, status):
        self.status = status

    def choose(self, prompt, options, live=True):
        print(prompt, flush=True)
        fd = sys.stdin.fileno()
        old = termios.tcgetattr(fd)
        try:
            tty.setcbreak(fd)
            while True:
                if live:
                    sys.stdout.write("\r\033[K" + self.status())
                    sys.stdout.flush()
                ready, _, _ = select.select([sys.stdin], [], [], 0.5)
                if ready:
                    key = sys.stdin.read(1).lower()
                    if key in options:
                        sys.stdout.write("\r\033[K")
                        return key
        finally:
            termios.tcsetattr(fd, termios.TCSADRAIN, old)

    def text(self, prompt):
        return input(prompt + " ").strip()


class ScriptKeys:
    """The same choices from a file: one key or text per line (# comments), and `wait_idle`, which waits until the
    walker has moved and come to rest again (the scripted experimenter watching the participant finish)."""
    scripted = True  # no eyes on the walker: the session asks preflight again a few times, as a person would

    def __init__(self, path, status, idle):
        with open(path) as f:
            self.lines = [l.strip() for l in f if l.strip() and not l.lstrip().startswith("#")]
        self.pos, self.status, self.idle = 0, status, idle

    def _next(self):
        if self.pos >= len(self.lines):
            raise Quit("the script ended")
        line = self.lines[self.pos]
        self.pos += 1
        return line

    def choose(self, prompt, options, live=True):
        print(prompt, flush=True)
        while True:
            line = self._next()
            if line == "wait_idle":
                if not self.idle():
                    raise RecordingFailed("script: the walker did not come to rest within the wait")
                continue
            if line.lower() in options:
                print("  %s  [script: %s]" % (self.status(), line), flush=True)
                return line.lower()
            raise SystemExit("session: script line %d: %r is not one of %s" % (self.pos, line, "/".join(options)))

    def text(self, prompt):
        line = self._next()
        print("%s %s  [script]" % (prompt, line), flush=True)
        return "" if line == "-" else line
