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

import contextlib
import ctypes
import os
import sys

import numpy as np
import scipy.linalg as sla
from numba import njit

from ..errors import SceneError, SolverError

__all__ = ["RESIDUAL_TOL", "SAFE_DENSE_N", "TILE", "spd_inverse", "partitioned_solve", "PartitionedSolver",
           "DenseOperator", "cholesky_upper", "tiled_for",
           "check_memory", "available_memory", "retain_freed_memory",
           "blas_threads", "SMALL_BLAS_N"]

#: The guess an SPD failure's message makes when the caller has no better advice.
UNPHYSICAL = "the configuration is probably unphysical (overlapping or touching spheres)"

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


#: Dense problems below this many unknowns run their BLAS calls on one thread (`blas_threads`).
SMALL_BLAS_N = 1000
_BLAS = None


def blas_threads(n: int):
    """A context in which the BLAS runs on one thread when a problem has fewer than
    `SMALL_BLAS_N` unknowns (otherwise it changes nothing).

    Why: the calls of a small problem are short, and a second BLAS thread only competes with
    numba's threads and with the Python around them (measured 2026-12-18 on this 2-core machine:
    the classic 49-sphere cell ran 21 % faster with one BLAS thread, its far-field inverse 3
    times faster; at 1,200 unknowns the two are even, above that the threads win)."""
    global _BLAS
    if int(n) >= SMALL_BLAS_N:
        return contextlib.nullcontext()
    if _BLAS is None:
        from threadpoolctl import ThreadpoolController

        _BLAS = ThreadpoolController().select(user_api="blas")
    return _BLAS.limit(limits=1)


_RETAINED = None


def retain_freed_memory() -> bool:
    """Ask glibc's malloc to keep freed memory for reuse: no ``mmap`` for large blocks (M_MMAP_MAX
    = 0) and no trimming of the heap top below 2 GiB (M_TRIM_THRESHOLD). Process-wide, once;
    called by `wallsd.Model`. Returns whether it is in effect.

    Why: every solve allocates and frees dense blocks of tens to hundreds of MB. glibc serves
    each with a fresh ``mmap`` and returns it on free, so every block is faulted in anew; on
    this project's virtual machines a first touch costs about 10 us per 4 KiB page (a 72 MB
    block 0.7 s, measured 2026-12-18: np.abs of a 3000 x 3000 array 0.94 s fresh, 0.02 s in
    reused memory), a third of an N = 1000 step. Reused heap memory is faulted once. The cost:
    the process keeps its peak memory until it exits. ``WALLSD_MALLOC=default`` (or off, 0)
    leaves malloc as it is; a platform without glibc's mallopt is left as it is.
    """
    global _RETAINED
    if _RETAINED is None:
        _RETAINED = False
        if os.environ.get("WALLSD_MALLOC", "").strip().lower() not in ("default", "off", "0", "no") \
                and sys.platform.startswith("linux"):
            try:
                libc = ctypes.CDLL("libc.so.6")
                _RETAINED = bool(libc.mallopt(-4, 0) == 1 and libc.mallopt(-1, 2**31 - 1) == 1)
            except (OSError, AttributeError):
                _RETAINED = False
    return _RETAINED


def check_memory(nbytes: float, what: str, advice: str, *, fraction: float = 0.8) -> None:
    """Raise SceneError when ``nbytes`` exceeds ``fraction`` of the available memory (before the
    work starts: a refusal, not a crash or a swap storm)."""
    avail = available_memory()
    if avail is not None and nbytes > fraction * avail:
        raise SceneError(f"{what} needs about {nbytes / 2**30:.1f} GiB of memory, {avail / 2**30:.1f} GiB are "
                         f"available; {advice}")


def _factor_spd(A: np.ndarray, what: str, *, overwrite: bool = False):
    """``(U, False)`` (the `scipy.linalg.cho_solve` layout) of SPD A, or a SolverError.
    ``overwrite``: A (symmetric, owned by the caller) may be destroyed and U is then only
    meaningful in its upper triangle (all that potrs and pocon read); saves a copy."""
    if not np.all(np.isfinite(A)):
        raise SolverError(f"{what} contains NaN or inf (array must not contain infs or NaNs); check the "
                          "configuration")
    try:
        if overwrite and not tiled_for(A.shape[0]):
            c, info = sla.lapack.dpotrf(A.T if A.flags.c_contiguous else A, lower=False, clean=False,
                                        overwrite_a=True)
            if info != 0:
                raise np.linalg.LinAlgError(f"matrix not positive definite (row {info})")
            return c, False
        return cholesky_upper(A), False
    except np.linalg.LinAlgError:
        raise SolverError(f"{what} is not positive definite (Cholesky failed, size {A.shape[0]}); {UNPHYSICAL}") from None


def spd_inverse(A: np.ndarray, what: str, advice: str | None = None) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by LAPACK potrf + potri (n^3 flops),
    returned symmetric. Raises SolverError if A is not positive definite (with ``advice``, or the
    guess that the configuration is unphysical)."""
    n = A.shape[0]
    advice = advice or UNPHYSICAL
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


def _one_norm(A: np.ndarray) -> float:
    return float(np.abs(A).sum(axis=0).max())


def _rcond(c, anorm: float) -> float:
    """LAPACK's reciprocal condition estimate from the factor ``c`` and the 1-norm of A."""
    rcond, info = sla.lapack.dpocon(c[0], anorm, uplo="L" if c[1] else "U")
    return float(rcond)


class DenseOperator:
    """A dense symmetric matrix for `PartitionedSolver`: its principal block and products."""

    def __init__(self, A: np.ndarray):
        self.A = A
        self.shape = A.shape

    def principal(self, Q: np.ndarray) -> np.ndarray:
        return self.A[np.ix_(Q, Q)]

    def matvec(self, x: np.ndarray) -> np.ndarray:
        return self.A @ x


class PartitionedSolver:
    """Solves ``y = A x`` for a symmetric positive definite A, x known where ``known_x`` and y
    known elsewhere; the unknowns' principal block ``A_QQ`` is factored once (on the first solve)
    and reused by later right-hand sides (two ambient flows of a set-force step).

    ``A`` is a dense array or an operator with ``principal(Q)`` (dense ``A[Q, Q]``), ``matvec(x)``
    and ``shape`` (e.g. `wallsd.hydro.resistance.ResistanceOperator`, which never forms A).
    """

    def __init__(self, A, known_x: np.ndarray, what: str):
        self.op = DenseOperator(A) if isinstance(A, np.ndarray) else A
        self.known = np.asarray(known_x, dtype=bool)
        self.Q = np.nonzero(~self.known)[0]
        self.what = what
        self._factor = None

    def _factored(self):
        if self._factor is None:
            AQQ = self.op.principal(self.Q)  # a fresh array: factored in place
            anorm = _one_norm(AQQ)
            c = _factor_spd(AQQ, self.what, overwrite=True)
            self._factor = (c, _rcond(c, anorm))
        return self._factor

    def solve(self, x: np.ndarray, y: np.ndarray):
        """The completed (x, y) and diagnostics (``factored_size``, ``residual``, ``rcond``);
        ``x`` and ``y`` are not modified."""
        Q = self.Q
        x = np.array(x, dtype=float)
        y = np.array(y, dtype=float)
        diag = {"factored_size": len(Q), "residual": 0.0, "rcond": 1.0}
        if len(Q):
            x[Q] = 0.0
            known_image = self.op.matvec(x)
            rhs = y[Q] - known_image[Q]
            c, diag["rcond"] = self._factored()
            x[Q] = sla.cho_solve(c, rhs, check_finite=False)
        Ax = self.op.matvec(x)
        if len(Q):  # the residual of the whole system, A x against the known y
            res = np.linalg.norm(Ax[Q] - y[Q])
            # relative to the right-hand side, or, where that vanishes by symmetry (a symmetric
            # array in a strain: no force on any sphere), to A's image of the known entries
            scale = max(np.linalg.norm(rhs), 1e-6 * np.linalg.norm(known_image))
            diag["residual"] = float(res / scale) if scale > 0 else float(res)
            if not np.all(np.isfinite(x[Q])) or not diag["residual"] <= RESIDUAL_TOL:
                raise SolverError(
                    f"{self.what}: solve residual {diag['residual']:.3g} exceeds {RESIDUAL_TOL:g} "
                    f"(reciprocal condition {diag['rcond']:.3g}); the configuration is too stiff "
                    "to solve reliably"
                )
        P = np.nonzero(self.known)[0]
        y[P] = Ax[P]
        return x, y, diag


def partitioned_solve(A, known_x: np.ndarray, x: np.ndarray, y: np.ndarray, what: str):
    """Solve ``y = A x`` once (`PartitionedSolver`). Returns the completed (x, y) and
    diagnostics. ``x`` and ``y`` are not modified."""
    return PartitionedSolver(A, known_x, what).solve(x, y)
