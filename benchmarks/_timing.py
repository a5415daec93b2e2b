"""Shared timing helpers of the benchmark scripts (run as ``python benchmarks/<name>.py``, so this
module is importable as ``_timing``)."""

import time

import numpy as np
import scipy.linalg as sla


def best(f, repeat):
    """The shortest of ``repeat`` wall-clock timings of ``f()`` [s] (the machine is shared)."""
    t = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        t = min(t, time.perf_counter() - t0)
    return t


def cholesky_baseline(n, repeat):
    """The baseline of every ratio: one `scipy.linalg.cho_factor` of a random SPD (n, n) matrix,
    best of ``repeat`` [s]."""
    A = np.random.default_rng(0).normal(size=(n, n))
    A = A @ A.T + n * np.eye(n)
    return best(lambda: sla.cho_factor(A), repeat)


def start_load():
    """One CPU-bound process (``python -c "while True: pass"``) beside the measurement; stop it
    with `stop_load`."""
    import subprocess
    import sys

    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


def stop_load(proc) -> None:
    if proc is not None:
        proc.kill()
        proc.wait()


class cpu_load:
    """``with cpu_load(active):`` one CPU-bound process beside the block (none when not ``active``),
    started ``settle`` seconds before it."""

    def __init__(self, active: bool = True, settle: float = 1.0):
        self.active, self.settle, self.proc = bool(active), float(settle), None

    def __enter__(self):
        if self.active:
            self.proc = start_load()
            time.sleep(self.settle)
        return self

    def __exit__(self, *exc):
        stop_load(self.proc)
