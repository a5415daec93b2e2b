"""wallsd: bounded-suspension Stokesian dynamics.

Public API (stable names):

* `load_scene`, `Scene`, `default_scene` -- what to simulate
* `Model` -- a scene built once (cell, walls, plan, caches); ``model.solve(positions)``
* `solve` -> `Solution` -- one configuration in one line: mobility, resistance and mixed problems
* `grand_mobility`, `grand_resistance` -> `GrandMatrix` -- the matrices with their labels
* `make_plan` -> `Plan` -- which terms a scene needs, unknowns, estimated memory and time per step
* `Simulation` -- time integration with writers
* `read_run` -- read an HDF5 run file (frames, per-frame rheology, provenance, the scene)
* `wallsd.experiments` -- Couette-cell experiments; `wallsd.analysis` -- rheology, profiles,
  clusters, block averages
* errors: `WallsdError`, `SceneError`, `OverlapError`, `MeshError`, `SolverError`

Reduced units: sphere radius a = 1, viscosity mu = 1 (see ARCHITECTURE.md).

Import wallsd before numpy (or export ``OPENBLAS_THREAD_TIMEOUT=20`` yourself): by default
OpenBLAS's worker threads spin for about 2^28 cycles (~0.1 s) after every call, which starves the
numba parallel assembly that follows (measured: the sphere-patch assembly twice as slow); wallsd
sets 2^20 cycles when it is imported first (classic cell to t = 20: 4.0 s with the default, 2.1 s
with 20, 2.3 s with 4, where waking the threads for every small factorisation costs). A value
you set wins. Likewise numba's compiled kernels are cached in ``$XDG_CACHE_HOME/wallsd/numba``
(default ``~/.cache/wallsd/numba``) unless ``NUMBA_CACHE_DIR`` is set.
"""

import os as _os

_os.environ.setdefault("OPENBLAS_THREAD_TIMEOUT", "20")
# numba's OpenMP threads sleep at once after a parallel region instead of spinning: a spinning
# thread starves the other threads' work when the cores are shared (wallsd/_threads.py; a value
# you set, or GOMP_SPINCOUNT, wins)
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
# numba's compiled kernels (cache=True) go to the user's cache folder, never into the source tree
# (numba's own default is a __pycache__ beside the kernel sources); a value you set wins
_os.environ.setdefault("NUMBA_CACHE_DIR", _os.path.join(
    _os.environ.get("XDG_CACHE_HOME") or _os.path.join(_os.path.expanduser("~"), ".cache"), "wallsd", "numba"))

from .errors import MeshError, OverlapError, SceneError, SolverError, WallsdError
from .hydro.mobility import GrandMatrix
from .model.model import Driving, Model, Solution
from .model.plan import Plan, make_plan
from .model.solve import grand_mobility, grand_resistance, solve
from .scene import Scene, load_scene

from ._version import __version__  # noqa: E402


def _threads_from_environment() -> None:
    """``WALLSD_THREADS=N`` holds for the whole process, library use included: applied here, at
    import (numba's kernels and the BLAS, `wallsd._threads.apply`); a malformed value is a warning
    here and the CLI's error (`wallsd._threads.from_environment`)."""
    from . import _threads

    try:
        n = _threads.from_environment()
    except SceneError as e:
        import warnings

        warnings.warn(str(e), stacklevel=3)
        return
    if n is not None:
        _threads.apply(n)


_threads_from_environment()

__all__ = [
    "Driving",
    "GrandMatrix",
    "MeshError",
    "Model",
    "OverlapError",
    "Plan",
    "Scene",
    "SceneError",
    "Solution",
    "SolverError",
    "WallsdError",
    "default_scene",
    "grand_mobility",
    "grand_resistance",
    "load_scene",
    "make_plan",
    "solve",
    "read_run",
    "Simulation",
    "__version__",
]


def __getattr__(name):  # lazy: the simulation pulls in h5py
    if name == "Simulation":
        from .dynamics.simulation import Simulation

        return Simulation
    if name == "default_scene":
        from .experiments.couette import default_scene

        return default_scene
    if name == "read_run":
        from .io.runfile import read_run

        return read_run
    raise AttributeError(f"module 'wallsd' has no attribute {name!r}")
