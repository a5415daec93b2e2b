"""Where a model's solves spend their time (`Timings`), phase by phase."""

from __future__ import annotations

import time as _time

__all__ = ["Timings"]


class Timings(dict):
    """Wall-clock seconds per phase of the solves of one model: far_field (M-infinity or the
    wall-corrected mobility), inverse (M^-1), lubrication (two-sphere), wall_lubrication, solve
    (partitioned Cholesky), forces (the external and interparticle forces), checks (the
    configuration's checks and its pair search), and in a run (`wallsd.dynamics.Simulation`) output
    (the writers). ``with timings("far_field"): ...`` adds to a phase."""

    def __call__(self, key: str):
        return _Timed(self, key)


class _Timed:
    def __init__(self, store, key):
        self.store, self.key = store, key

    def __enter__(self):
        self.t0 = _time.perf_counter()

    def __exit__(self, *exc):
        self.store[self.key] = self.store.get(self.key, 0.0) + _time.perf_counter() - self.t0
