"""How many threads a run computes with: chosen once, from the cores other processes leave free.

Why (issue 26, measured 2026-12-22 on this project's 2-core machines): the numba kernels and
OpenBLAS each start one thread per core. When another process keeps a core busy, every parallel
region and every threaded BLAS call waits for the thread that is not running, and the run
collapses (the default run 45 s quiet, 112-152 s beside one other CPU-bound job; the dense wall
route's inverse of 330 unknowns 6 ms on one thread, 200-400 ms on two under load). A run
therefore uses as many threads as there are cores left free by the other processes when it
starts (`choose`), never fewer than one, and keeps that number for the whole run: OpenBLAS's
results depend at round-off on its thread count, so a resumed run takes the count its run file
recorded (`wallsd.io.hdf5`), and repeats the arithmetic of an uninterrupted run bit for bit.
The numba kernels give the same result on any number of threads.

``WALLSD_THREADS`` (a positive integer, or ``auto``, the default) overrides the choice for a
whole process: a number is applied when wallsd is imported (library use too: a `Simulation` in a
script computes with it); from Python, `apply` sets a count (`wallsd run` calls it before
building the model).

During a run the load may change (a job starts beside it, or ends): `Follower` looks every few
seconds, from the run's own loop, at how many cores the other processes kept busy since its last
look, and sets numba's threads to the cores they leave free, never more than the run's count
(issue 30: a run that started on two idle cores and then shares them with one CPU-bound process
would otherwise wait in every parallel region for the thread that is not running). Only numba's
threads follow: its kernels give the same numbers on any count (tested), so a run's arithmetic
does not depend on the load history; the BLAS keeps the run's count (its round-off depends on
it), and problems under `wallsd.hydro.linalg.SMALL_BLAS_N` unknowns run the BLAS on one thread
anyway. ``WALLSD_THREADS`` set to a number fixes the count: nothing follows.
"""

from __future__ import annotations

import os
import time

__all__ = ["cores", "other_busy_cores", "choose", "apply", "current", "from_environment", "Follower"]

_CURRENT: int | None = None
_LIMITER = None


def cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _stat_jiffies():
    """(busy, total) jiffies of all CPUs from /proc/stat, or None. Time of niced processes
    (field 2) counts as idle for a process that is not niced itself: they yield to it."""
    try:
        with open("/proc/stat") as fh:
            f = [int(v) for v in fh.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    idle = f[3] + (f[4] if len(f) > 4 else 0)  # idle + iowait
    if os.getpriority(os.PRIO_PROCESS, 0) <= 0:
        idle += f[1]
    total = sum(f[:8])  # (guest time is already in user and nice)
    return total - idle, total


def other_busy_cores(window: float = 0.3) -> float | None:
    """How many cores other processes kept busy during the last ``window`` seconds (this process
    sleeps meanwhile, so what is busy is someone else's; niced processes do not count, they give
    way); None where /proc/stat is not readable."""
    a = _sample()
    time.sleep(window)
    return _others_busy(a, _sample())


def _sample():
    """(/proc/stat's (busy, total) jiffies, this process's CPU seconds, a monotonic time), or None."""
    st = _stat_jiffies()
    t = os.times()
    return None if st is None else (st, t.user + t.system, time.monotonic())


def _others_busy(a, b) -> float | None:
    """Cores the other processes kept busy between the samples ``a`` and ``b`` (`_sample`): the
    machine's busy cores less this process's own CPU rate."""
    if a is None or b is None:
        return None
    (busy0, tot0), own0, w0 = a
    (busy1, tot1), own1, w1 = b
    if tot1 <= tot0 or w1 <= w0:
        return None
    n_all = os.cpu_count() or 1
    return max(0.0, (busy1 - busy0) / (tot1 - tot0) * n_all - (own1 - own0) / (w1 - w0))


def from_environment() -> int | None:
    """``WALLSD_THREADS`` as a thread count, None for ``auto`` or unset; SceneError otherwise."""
    from .errors import SceneError

    env = os.environ.get("WALLSD_THREADS", "").strip().lower()
    if env in ("", "auto"):
        return None
    try:
        n = int(env)
    except ValueError:
        n = 0
    if n < 1:
        raise SceneError(f"WALLSD_THREADS: expected a positive number of threads or 'auto', got {env!r}; fix or "
                         "unset the variable")
    return n


def choose(window: float = 0.3) -> tuple[int, str]:
    """(threads, why): ``WALLSD_THREADS`` if set, else the cores the other processes leave free
    (at least 1, at most `cores`)."""
    fixed = from_environment()
    if fixed is not None:
        return fixed, "WALLSD_THREADS"
    n = cores()
    busy = other_busy_cores(window)
    if busy is None:
        return n, "all cores (the load is unknown here)"
    free = max(1, min(n, int(round(n - min(busy, n)))))
    return free, f"{busy:.1f} of {n} cores busy with other processes"


def apply(n: int) -> int:
    """Compute with ``n`` threads from now on, in this process: numba's parallel kernels and every
    loaded BLAS (threadpoolctl). Returns the number in effect for numba (at most the size of its
    pool). Small problems still drop to one BLAS thread inside (`wallsd.hydro.linalg.blas_threads`)."""
    global _CURRENT, _LIMITER
    import numba
    from threadpoolctl import ThreadpoolController

    n = max(1, int(n))
    k = min(n, int(numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(k)
    _LIMITER = ThreadpoolController().limit(limits=n, user_api="blas")
    _CURRENT = n
    return k


def current() -> int | None:
    """The thread count set by `apply`, None before."""
    return _CURRENT


def _numba_threads(n: int) -> None:
    import numba

    numba.set_num_threads(max(1, min(int(n), int(numba.config.NUMBA_NUM_THREADS))))


class Follower:
    """numba's thread count following the load during a run (module docstring).

    ``poll()`` is called once per step by the run's loop; every ``interval`` seconds it compares
    /proc/stat and this process's CPU time with those of its last look (no sleep, no thread of
    its own), and sets numba's threads to the cores left free by the other processes, between 1
    and ``ceiling`` (the run's count, `current`). Returns the new count when it changed, else
    None. Inactive (``active`` False) when the count is fixed by ``WALLSD_THREADS``, when no count
    was set by `apply` (a library caller's own numba settings are left alone) or when it is 1.
    """

    def __init__(self, ceiling: int | None = None, interval: float = 2.0):
        self.ceiling = current() if ceiling is None else int(ceiling)
        self.interval = float(interval)
        self.active = bool(self.ceiling and self.ceiling > 1 and from_environment() is None)
        self.threads = self.ceiling
        self.changes = 0
        self._last = self._sample() if self.active else None
        self._next = time.monotonic() + self.interval

    _sample = staticmethod(_sample)

    def poll(self) -> int | None:
        if not self.active or self._last is None or time.monotonic() < self._next:
            return None
        self._next = time.monotonic() + self.interval
        now = self._sample()
        if now is None:
            self.active = False
            return None
        busy = _others_busy(self._last, now)
        self._last = now
        if busy is None:
            return None
        free = max(1, min(self.ceiling, int(round(cores() - min(busy, cores())))))
        if free == self.threads:
            return None
        self.threads = free
        self.changes += 1
        _numba_threads(free)
        return free

    def restore(self) -> None:
        """numba's threads back to the run's count (at the end of a run)."""
        if self.active and self.threads != self.ceiling:
            _numba_threads(self.ceiling)
            self.threads = self.ceiling
