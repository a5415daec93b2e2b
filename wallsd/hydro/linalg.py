"""Checked dense linear algebra of the solve: SPD factorisations that raise a clear error
instead of returning garbage, and the partitioned solve of a mixed problem.

A symmetric positive definite ``A`` (a grand mobility or resistance) is split into known and
unknown entries; the principal block of the unknowns is factored by Cholesky; the residual and
LAPACK's reciprocal condition estimate are reported, and a solve whose residual exceeds
`RESIDUAL_TOL` is rejected (`SolverError`).

Two guards keep a large problem from crashing the process:

* `dense_guard`: the threaded OpenBLAS of the current numpy/scipy wheels segfaults in a dense
  Cholesky of about 16,500 unknowns or more on a 2-core machine (a bare
  ``numpy.linalg.cholesky`` of a random SPD 19,440 x 19,440 matrix kills the process; with one
  thread it works). Factorisations and triangular solves of `SAFE_DENSE_N` unknowns or more
  therefore run with the BLAS limited to one thread (threadpoolctl); below it, as fast as the
  BLAS goes. ``WALLSD_SAFE_DENSE_N`` overrides the size.
* `check_memory`: a problem whose dense matrices would not fit in the memory available is
  refused before any heavy work, with what it needs and what to change.
"""

from __future__ import annotations

import os
from contextlib import contextmanager

import numpy as np
import scipy.linalg as sla

from ..errors import SceneError, SolverError

__all__ = ["RESIDUAL_TOL", "SAFE_DENSE_N", "spd_inverse", "partitioned_solve", "dense_guard", "blas_threads_for",
           "check_memory", "available_memory"]

#: Relative residual above which a solve is rejected.
RESIDUAL_TOL = 1e-8

#: Dense factorisations of this many unknowns or more run with one BLAS thread (module
#: docstring; the crash was seen from about 16,500; this leaves a margin).
SAFE_DENSE_N = 12000


def blas_threads_for(n: int) -> int | None:
    """The BLAS thread limit for a dense factorisation of ``n`` unknowns: 1 at or above
    `SAFE_DENSE_N` (or ``$WALLSD_SAFE_DENSE_N``), None (no limit) below."""
    env = os.environ.get("WALLSD_SAFE_DENSE_N")
    limit = int(env) if env and env.strip().isdigit() else SAFE_DENSE_N
    return 1 if int(n) >= limit else None


@contextmanager
def dense_guard(n: int):
    """Run the block with the BLAS limited as `blas_threads_for` says for ``n`` unknowns."""
    threads = blas_threads_for(n)
    if threads is None:
        yield
        return
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=threads, user_api="blas"):
        yield


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux ``MemAvailable``), or None if unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(nbytes: float, what: str, advice: str, *, fraction: float = 0.8) -> None:
    """Raise SceneError when ``nbytes`` exceeds ``fraction`` of the available memory (before the
    work starts: a refusal, not a crash or a swap storm)."""
    avail = available_memory()
    if avail is not None and nbytes > fraction * avail:
        raise SceneError(f"{what} needs about {nbytes / 2**30:.1f} GiB of memory, {avail / 2**30:.1f} GiB are "
                         f"available; {advice}")


def _factor_spd(A: np.ndarray, what: str):
    try:
        with dense_guard(A.shape[0]):
            c = sla.cho_factor(A, lower=False, check_finite=True)
    except np.linalg.LinAlgError:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        ) from None
    except ValueError as exc:
        raise SolverError(f"{what} contains NaN or inf ({exc}); check the configuration") from None
    return c


def spd_inverse(A: np.ndarray, what: str) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by LAPACK potrf + potri (n^3 flops),
    returned symmetric. Raises SolverError if A is not positive definite."""
    with dense_guard(A.shape[0]):
        c, info = sla.lapack.dpotrf(A, lower=False, clean=False)
    if info != 0:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed at row {info}, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        )
    with dense_guard(A.shape[0]):
        inv, info = sla.lapack.dpotri(c, lower=False)
    if info != 0:
        raise SolverError(f"{what}: inversion failed (LAPACK dpotri info {info})")
    upper = np.triu(inv)
    return upper + np.triu(inv, 1).T


def _rcond(c, A) -> float:
    anorm = float(np.abs(A).sum(axis=0).max())
    rcond, info = sla.lapack.dpocon(c[0], anorm, uplo="L" if c[1] else "U")
    return float(rcond)


def partitioned_solve(A: np.ndarray, known_x: np.ndarray, x: np.ndarray, y: np.ndarray, what: str):
    """Solve ``y = A x`` for symmetric positive definite A, x known where ``known_x`` and y known
    elsewhere. Returns the completed (x, y) and diagnostics. ``x`` and ``y`` are not modified."""
    Pk = np.nonzero(known_x)[0]
    Qk = np.nonzero(~known_x)[0]
    x = np.array(x, dtype=float)
    y = np.array(y, dtype=float)
    diag = {"factored_size": len(Qk), "residual": 0.0, "rcond": 1.0}
    if len(Qk):
        AQQ = A[np.ix_(Qk, Qk)]
        rhs = y[Qk] - A[np.ix_(Qk, Pk)] @ x[Pk]
        c = _factor_spd(AQQ, what)
        xQ = sla.cho_solve(c, rhs)
        res = np.linalg.norm(AQQ @ xQ - rhs)
        scale = np.linalg.norm(rhs)
        diag["residual"] = float(res / scale) if scale > 0 else float(res)
        diag["rcond"] = _rcond(c, AQQ)
        if not np.all(np.isfinite(xQ)) or diag["residual"] > RESIDUAL_TOL:
            raise SolverError(
                f"{what}: solve residual {diag['residual']:.3g} exceeds {RESIDUAL_TOL:g} "
                f"(reciprocal condition {diag['rcond']:.3g}); the configuration is too stiff "
                "to solve reliably"
            )
        x[Qk] = xQ
    y[Pk] = A[np.ix_(Pk, Pk)] @ x[Pk] + (A[np.ix_(Pk, Qk)] @ x[Qk] if len(Qk) else 0.0)
    return x, y, diag
