"""Progress of long work that has no steps to count (a model compile): the elapsed time, on stderr.

On a terminal a line that updates in place every second; in a log (stderr not a terminal) a line when the work has
taken ``quiet`` seconds, then one every :data:`LOG_EVERY` seconds, and one when it ends.  Work that ends within
``quiet`` seconds prints nothing, so short calls stay silent.  Standard library only (the layer of
:mod:`beamloco.versions`: any module may use it).
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Any, TextIO

LOG_EVERY = 30.0
"""Seconds between two progress lines in a log (stderr not a terminal)."""


class Working:
    """``with Working("compiling SandSwim's model (8691 bodies)"):`` shows that the block is alive (see the module
    docstring).  ``quiet`` (s): nothing is shown before; ``stream``: default ``sys.stderr`` (read at entry)."""

    def __init__(self, what: str, quiet: float = 2.0, stream: TextIO | None = None) -> None:
        if not quiet >= 0.0:
            raise ValueError(f"quiet={quiet!r} must be >= 0 s")
        self.what, self.quiet, self._stream = what, float(quiet), stream
        self._done = threading.Event()
        self._thread: threading.Thread | None = None
        self._shown = False
        self.seconds = 0.0
        """Wall time (s) the block took (set on exit)."""

    def __enter__(self) -> Working:
        self._out = self._stream or sys.stderr
        self._tty = bool(getattr(self._out, "isatty", lambda: False)())
        self._t0 = time.perf_counter()
        self._thread = threading.Thread(target=self._watch, name="beamloco-progress", daemon=True)
        self._thread.start()
        return self

    def _elapsed(self) -> float:
        return time.perf_counter() - self._t0

    def _write(self, text: str, end: str) -> None:
        try:
            self._out.write(text + end)
            self._out.flush()
        except (OSError, ValueError):  # a closed stream: progress is never worth an exception
            pass

    def _watch(self) -> None:
        if self._done.wait(self.quiet):
            return
        every = 1.0 if self._tty else LOG_EVERY
        while True:
            self._shown = True
            self._write(f"{self.what} ... {self._elapsed():.0f} s", "\r" if self._tty else "\n")
            if self._done.wait(every):
                return

    def __exit__(self, *exc: Any) -> None:
        self._done.set()
        if self._thread is not None:
            self._thread.join()
        self.seconds = self._elapsed()
        if self._shown:
            state = "failed" if exc[0] is not None else "done"
            self._write(f"{self.what}: {state} in {self.seconds:.1f} s", "\x1b[K\n" if self._tty else "\n")
