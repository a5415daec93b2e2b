import hashlib
import os
import pathlib

# numba's on-disk cache is keyed on each kernel's own source file, not on the kernels it calls
# in other modules; key the test cache on the content of all kernel sources so that an edited
# helper kernel can never run stale compiled code in a developer checkout.
_KERNELS = pathlib.Path(__file__).resolve().parents[1] / "wallsd" / "_kernels"
_HASH = hashlib.sha1(b"".join(p.read_bytes() for p in sorted(_KERNELS.glob("*.py")))).hexdigest()[:12]
os.environ.setdefault("NUMBA_CACHE_DIR", str(_KERNELS.parents[1] / ".numba_cache" / _HASH))
# OpenBLAS spin time (see wallsd/__init__.py), before numpy is imported here
os.environ.setdefault("OPENBLAS_THREAD_TIMEOUT", "20")
# the on-disk cache of factored patch systems: inside the checkout, not the user's ~/.cache
os.environ.setdefault("WALLSD_CACHE_DIR", str(_KERNELS.parents[1] / ".numba_cache" / "patch_systems"))

import numpy as np
import pytest


def random_spheres(n, rng, *, ratio=1.0, box=None, min_gap=0.05, monolayer=False, max_tries=100000):
    """Random non-overlapping spheres; radii log-uniform in [1, ratio]."""
    radii = np.exp(rng.uniform(0.0, np.log(ratio), n)) if ratio > 1 else np.ones(n)
    if box is None:
        box = 3.0 * (np.sum(radii**3) ** (1 / 3)) + 2 * radii.max()
    pos = np.zeros((n, 3))
    placed = 0
    tries = 0
    while placed < n:
        tries += 1
        if tries > max_tries:
            raise RuntimeError("could not place spheres")
        p = rng.uniform(-box / 2, box / 2, 3)
        if monolayer:
            p[2] = 0.0
        d = np.linalg.norm(pos[:placed] - p, axis=1) - radii[:placed] - radii[placed]
        if placed == 0 or d.min() > min_gap:
            pos[placed] = p
            placed += 1
    return pos, radii


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
