import hashlib
import os
import pathlib

# numba's on-disk cache is keyed on each kernel's own source file, not on the kernels it calls
# in other modules; key the test cache on the content of all kernel sources so that an edited
# helper kernel can never run stale compiled code in a developer checkout. The caches live in the
# user's cache folder, never in the checkout; folders of other kernel versions unused for a day
# are removed (not at once: another test session may be using them).
import shutil
import time

_KERNELS = pathlib.Path(__file__).resolve().parents[1] / "wallsd" / "_kernels"
_HASH = hashlib.sha1(b"".join(p.read_bytes() for p in sorted(_KERNELS.glob("*.py")))).hexdigest()[:12]
_TEST_CACHE = pathlib.Path(os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache") / "wallsd-tests"
if "NUMBA_CACHE_DIR" not in os.environ:
    _numba = _TEST_CACHE / "numba"
    if _numba.is_dir():
        for _old in _numba.iterdir():
            try:
                stale = _old.name != _HASH and time.time() - _old.stat().st_mtime > 86400
            except OSError:
                continue
            if stale:
                shutil.rmtree(_old, ignore_errors=True)
    os.environ["NUMBA_CACHE_DIR"] = str(_numba / _HASH)
# OpenBLAS spin time (see wallsd/__init__.py), before numpy is imported here
os.environ.setdefault("OPENBLAS_THREAD_TIMEOUT", "20")
# the on-disk cache of factored patch systems: the tests' own folder, not the user's ~/.cache/wallsd
os.environ.setdefault("WALLSD_CACHE_DIR", str(_TEST_CACHE / "patch_systems"))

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


def assert_split_run_resumes_exactly(tmp_path, scene_text: str, output: str, first_steps: int = 5):
    """Write ``scene_text`` to s.toml in ``tmp_path`` (the working directory), run it whole into
    full.h5, then run it for ``first_steps`` steps into ``output`` and ``--resume`` it: the two
    files' frame times and positions must be equal bit for bit. Returns the two paths."""
    import h5py

    from wallsd.cli import main

    (tmp_path / "s.toml").write_text(scene_text)
    assert main(["run", "s.toml", "-q", "--output", "full.h5"]) == 0
    assert main(["run", "s.toml", "-q", "--steps", str(first_steps)]) == 0
    assert main(["run", "s.toml", "-q", "--resume"]) == 0
    with h5py.File("full.h5") as a, h5py.File(output) as b:
        assert np.array_equal(a["frames/time"][...], b["frames/time"][...])
        assert np.array_equal(a["frames/positions"][...], b["frames/positions"][...])
    return tmp_path / "full.h5", tmp_path / output


def pytest_configure(config):
    """In a parallel run (pytest-xdist, one worker process per core: the README's test command),
    each worker computes on one thread: numba's pool and the BLAS (`wallsd._threads.apply`), so
    that the workers do not fight over the cores (tests that compare thread counts set their own)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        from wallsd import _threads

        _threads.apply(1)
