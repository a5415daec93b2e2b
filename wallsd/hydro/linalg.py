"""Checked dense linear algebra of the solve: SPD factorisations that raise a clear error
instead of returning garbage, and the partitioned solve of a mixed problem.

A symmetric positive definite ``A`` (a grand mobility or resistance) is split into known and
unknown entries; the principal block of the unknowns is factored by Cholesky; the residual and
LAPACK's reciprocal condition estimate are reported, and a solve whose residual exceeds
`RESIDUAL_TOL` is rejected (`SolverError`).

Two guards keep a large problem from crashing the process:

* `cholesky_upper`, `matmul`: the OpenBLAS of the current numpy/scipy wheels segfaults on this
  2-core machine in level-3 calls whose dimensions are all large: a Cholesky (potrf) or a
  product (gemm, m = n = k) of about 15,000 or more (measured 2026-12-18: 14,000 works, 15,250 and
  16,500 crash; products with one dimension <= 4,096 and triangular solves with 4,096 right-hand
  sides of 16,500 work; limiting the BLAS to one thread at run time does not help, only
  ``OPENBLAS_NUM_THREADS=1`` before the import does). Factorisations and products of
  `SAFE_DENSE_N` or more are therefore done in tiles of `TILE` (the same arithmetic; no call
  has all its dimensions larger than a tile). ``WALLSD_SAFE_DENSE_N`` overrides the size.
* `check_memory`: a problem whose dense matrices would not fit in the memory available is
  refused before any heavy work, with what it needs and what to change.
"""

from __future__ import annotations

import os

import numpy as np
import scipy.linalg as sla
from numba import njit

from ..errors import SceneError, SolverError

__all__ = ["RESIDUAL_TOL", "SAFE_DENSE_N", "TILE", "spd_inverse", "partitioned_solve", "cholesky_upper", "tiled_for",
           "check_memory", "available_memory"]

#: Relative residual above which a solve is rejected.
RESIDUAL_TOL = 1e-8

#: Dense factorisations of this many unknowns or more are tiled (module docstring; the crash
#: was seen from 15,250 unknowns; 14,000 worked).
SAFE_DENSE_N = 12000
#: Tile size of the tiled factorisation.
TILE = 4096


def tiled_for(n: int) -> bool:
    """Whether a dense factorisation of ``n`` unknowns is tiled: at or above `SAFE_DENSE_N` (or
    ``$WALLSD_SAFE_DENSE_N``)."""
    env = os.environ.get("WALLSD_SAFE_DENSE_N")
    limit = int(env) if env and env.strip().isdigit() else SAFE_DENSE_N
    return int(n) >= limit


def matmul(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``A @ B``, in row tiles of `TILE` when all three dimensions reach `SAFE_DENSE_N`."""
    m, k = A.shape
    n = B.shape[1]
    if not (tiled_for(m) and tiled_for(k) and tiled_for(n)):
        return A @ B
    out = np.empty((m, n))
    for i0 in range(0, m, TILE):
        out[i0:i0 + TILE] = A[i0:i0 + TILE] @ B
    return out


def cholesky_upper(A: np.ndarray, *, tile: int | None = None) -> np.ndarray:
    """The upper Cholesky factor U (``A = U^T U``) of a symmetric positive definite A, (n, n).
    Raises numpy.linalg.LinAlgError when A is not positive definite. Large matrices
    (`tiled_for`) are factored tile by tile so that no LAPACK call exceeds `TILE` unknowns."""
    n = A.shape[0]
    if not tiled_for(n) and tile is None:
        return sla.cholesky(A, lower=False, check_finite=False)
    nb = int(tile or TILE)
    U = np.array(A, dtype=float, order="F")
    for k0 in range(0, n, nb):
        k1 = min(k0 + nb, n)
        c, info = sla.lapack.dpotrf(U[k0:k1, k0:k1], lower=False, clean=True)
        if info != 0:
            raise np.linalg.LinAlgError(f"matrix not positive definite (tile at row {k0}, info {info})")
        U[k0:k1, k0:k1] = c
        U[k1:, k0:k1] = 0.0
        if k1 == n:
            break
        U[k0:k1, k1:] = sla.solve_triangular(c, U[k0:k1, k1:], trans="T", check_finite=False)
        for j0 in range(k1, n, nb):  # trailing update of the upper tiles: A_ij -= U_ki^T U_kj
            j1 = min(j0 + nb, n)
            Xj = U[k0:k1, j0:j1]
            for i0 in range(k1, j1, nb):
                i1 = min(i0 + nb, n)
                U[i0:i1, j0:j1] -= U[k0:k1, i0:i1].T @ Xj
    return U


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
    """``(U, False)`` (the `scipy.linalg.cho_solve` layout) of SPD A, or a SolverError."""
    if not np.all(np.isfinite(A)):
        raise SolverError(f"{what} contains NaN or inf (array must not contain infs or NaNs); check the "
                          "configuration")
    try:
        return cholesky_upper(A), False
    except np.linalg.LinAlgError:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        ) from None


def spd_inverse(A: np.ndarray, what: str, advice: str | None = None) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by LAPACK potrf + potri (n^3 flops),
    returned symmetric. Raises SolverError if A is not positive definite (with ``advice``, or the
    guess that the configuration is unphysical)."""
    n = A.shape[0]
    advice = advice or "the configuration is probably unphysical (overlapping or touching spheres)"
    if tiled_for(n):  # large: the tiled factor, then A^-1 by column tiles (no large potrf, potri, gemm)
        try:
            U = cholesky_upper(A)
        except np.linalg.LinAlgError:
            raise SolverError(f"{what} is not positive definite (Cholesky failed, size {n}); {advice}") from None
        inv = np.empty((n, n))
        for j0 in range(0, n, TILE):
            E = np.zeros((n, min(TILE, n - j0)))
            E[np.arange(j0, j0 + E.shape[1]), np.arange(E.shape[1])] = 1.0
            inv[:, j0:j0 + E.shape[1]] = sla.cho_solve((U, False), E, check_finite=False)
        return 0.5 * (inv + inv.T)
    c, info = sla.lapack.dpotrf(A, lower=False, clean=False)
    if info != 0:
        raise SolverError(f"{what} is not positive definite (Cholesky failed at row {info}, size {A.shape[0]}); "
                          f"{advice}")
    inv, info = sla.lapack.dpotri(c, lower=False)
    if info != 0:
        raise SolverError(f"{what}: inversion failed (LAPACK dpotri info {info})")
    return mirror_upper(inv)


@njit(cache=True)
def _mirror_blocks(A, block):
    n = A.shape[0]
    for i0 in range(0, n, block):
        i1 = min(n, i0 + block)
        for j0 in range(i0, n, block):
            j1 = min(n, j0 + block)
            for i in range(i0, i1):
                for j in range(max(j0, i + 1), j1):
                    A[j, i] = A[i, j]


def mirror_upper(A: np.ndarray, block: int = 64) -> np.ndarray:
    """A with its strict lower triangle replaced by the transpose of the upper one, in place, by
    square blocks (cache-friendly; np.triu(A) + np.triu(A, 1).T took 8 s at n = 6000 here, a
    Python loop over blocks 0.7 ms at n = 294, this 0.05 ms there)."""
    _mirror_blocks(A, block)
    return A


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
