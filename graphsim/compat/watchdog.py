"""Layer 7: the launch's wall-clock watchdog.

A launched program stuck in pure Python (`while True: pass`, a loop on
time.time() that never sleeps) never gives control back, so simulated time
stops for every program and the launch would hang. A real OS thread watches
the event loop's progress; when it has not moved for `timeout` wall seconds,
it names the program and its innermost frame of user code, and raises
LaunchStuck in the main thread (again every 0.1 s, should the program catch
it). A program that swallows it every time cannot be stopped from inside the
process: with `hard_exit` (the CLI), the watchdog then prints its line and ends
the process with status 124 after `grace` more seconds.
"""

from __future__ import annotations

import ctypes
import os
import sys
import threading
import time
from collections.abc import Sequence

from graphsim.kernel import Kernel

_GRAPHSIM_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Captured at import: inside a launch threading.Thread/Event and time.monotonic are simulated (from
# simulated threads); the watchdog is a real thread on the real clock.
_THREAD = threading.Thread
_EVENT = threading.Event
_MONOTONIC = time.monotonic


EXIT_STUCK = 124  # as timeout(1) exits when its command runs out of time


class LaunchStuck(BaseException):
    """Raised in a program that kept simulated time from moving for the launch's wall timeout.

    A BaseException, not an Exception, so that `except Exception:` in the program does not swallow it.
    """


class Watchdog:
    def __init__(self, kernel: Kernel, timeout: float, programs: Sequence[tuple[str, str]], *,
                 hard_exit: bool = False, grace: float = 5.0) -> None:
        self.kernel = kernel
        self.timeout = timeout
        self.hard_exit = hard_exit
        self.grace = grace
        self.programs = list(programs)  # (name, path)
        self.report: str | None = None
        self._main: int = threading.main_thread().ident or 0
        self._done = _EVENT()
        self._thread = _THREAD(target=self._watch, name="graphsim-watchdog", daemon=True)

    def __enter__(self) -> Watchdog:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._done.set()
        self._thread.join()

    def _watch(self) -> None:
        last = self.kernel.progress()
        since = first = _MONOTONIC()
        while not self._done.wait(0.05):
            now = _MONOTONIC()
            seen = self.kernel.progress()
            if seen != last:
                last, since = seen, now
                continue
            if now - since < self.timeout:
                continue
            if self.report is None:
                self.report = self._where()
                first = now
            elif self.hard_exit and now - first > self.grace:
                sys.stderr.write(f"graphsim: launch stopped: {self.report} (it ignored being stopped)\n")
                sys.stderr.flush()
                os._exit(EXIT_STUCK)
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self._main), ctypes.py_object(LaunchStuck))
            since = now - self.timeout + 0.1  # caught? raise it again soon

    def _where(self) -> str:
        """The stuck program and its innermost frame of user code, in one line."""
        frame = sys._current_frames().get(self._main)
        paths = {os.path.abspath(path): name for name, path in self.programs}
        user = None
        program = None
        while frame is not None:
            filename = os.path.abspath(frame.f_code.co_filename)
            if user is None and not filename.startswith(_GRAPHSIM_DIR) and not filename.startswith(sys.prefix):
                user = frame
            if program is None and filename in paths:
                program = paths[filename]
            frame = frame.f_back
        t = self.kernel.now
        what = f"program {program}" if program else "a program"
        at = (f" in {os.path.basename(user.f_code.co_filename)}:{user.f_lineno} ({user.f_code.co_name})"
              if user is not None else "")
        return (f"{what} kept simulated time from moving for {self.timeout:g} s of wall time at t={t / 1e9:.9f} s, "
                f"stuck{at}; a program must block (spin, sleep, wait) for simulated time to pass")
