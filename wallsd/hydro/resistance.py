"""The grand resistance ``R = M^-1 + N`` of one configuration without forming ``M^-1``.

``M`` is the far-field grand mobility (symmetric positive definite), ``N`` the sparse near field
(pair lubrication ``R2B - R2B_inf`` and the particle-wall corrections: blocks of nearby spheres).
Split M by its force-torque entries f and its stresslet entries s,

    M = [[A, B], [B^T, C]],   C = U_c^T U_c (Cholesky),   Y = U_c^-T B^T,   S = A - Y^T Y,

so that ``(M^-1)_ff = S^-1``, ``(M^-1)_fs = -S^-1 Y^T U_c^-T``, ``(M^-1)_sf = -U_c^-1 Y S^-1``
and ``(M^-1)_ss = U_c^-1 (I + Y S^-1 Y^T) U_c^-T`` (the block inverse through the Schur complement
S; e.g. Golub & Van Loan, Matrix Computations, 4th ed., sec. 3.2.11). A resistance solve needs
``R`` densely only on the unknown velocities, which are force-torque entries; every other product
with ``M^-1`` is a matrix-vector product through ``U_c``, ``Y`` and ``S^-1``. The cost of a
far-field inverse drops from n^3 flops (potrf + potri of the whole M) to about
``m_s^3/3 + m_s^2 m_f + m_f^2 m_s + m_f^3`` (0.42 n^3 for a monolayer, m_f = m_s = n/2), and a
solve factors only the force-torque block. Both Cholesky factorisations succeeding proves M
positive definite (C and its Schur complement S are).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .._kernels.blocks import block_matvec, block_scatter
from ..errors import SolverError
from .linalg import TILE, UNPHYSICAL, cholesky_upper, matmul, spd_inverse, tiled_for

__all__ = ["SchurInverse", "NearField", "ResistanceOperator"]

def _trsm(U: np.ndarray, B: np.ndarray, trans: str) -> np.ndarray:
    """``U^-1 B`` (trans "N") or ``U^-T B`` (trans "T") for upper triangular U; by column tiles of
    `TILE` when all dimensions are large (the BLAS guard of `wallsd.hydro.linalg`)."""
    if B.ndim == 1 or not (tiled_for(U.shape[0]) and tiled_for(B.shape[1])):
        return sla.solve_triangular(U, B, trans=trans, check_finite=False)
    out = np.empty_like(B, dtype=float)
    for j0 in range(0, B.shape[1], TILE):
        out[:, j0:j0 + TILE] = sla.solve_triangular(U, B[:, j0:j0 + TILE], trans=trans, check_finite=False)
    return out


class SchurInverse:
    """``M^-1`` of a symmetric positive definite grand mobility, in Schur form on the index sets
    ``f`` (force-torque entries) and ``s`` (stresslet entries; may be empty).

    Parameters
    ----------
    M : (n, n) symmetric positive definite
    f, s : int arrays partitioning 0..n-1 (each ascending)
    what, advice : for the error when M is not positive definite

    Attributes
    ----------
    ff : (len(f), len(f)) the explicit ``(M^-1)_ff`` (symmetric)
    """

    def __init__(self, M: np.ndarray, f: np.ndarray, s: np.ndarray, what: str, advice: str | None = None):
        self.n = M.shape[0]
        self.f = np.asarray(f, dtype=np.int64)
        self.s = np.asarray(s, dtype=np.int64)
        advice = advice or UNPHYSICAL
        if len(self.s) == 0:
            self.Uc = self.Y = None
            self.ff = spd_inverse(M if len(self.f) == self.n else M[np.ix_(self.f, self.f)], what, advice)
            return
        try:
            self.Uc = cholesky_upper(M[np.ix_(self.s, self.s)])
        except np.linalg.LinAlgError:
            raise SolverError(f"{what} is not positive definite (Cholesky of its stresslet block failed, size "
                              f"{len(self.s)}); {advice}") from None
        self.Y = _trsm(self.Uc, M[np.ix_(self.s, self.f)], "T")
        S = M[np.ix_(self.f, self.f)]
        S -= matmul(self.Y.T, self.Y)
        self.ff = spd_inverse(S, what + " (its force-torque Schur complement)", advice)

    def apply(self, x: np.ndarray) -> np.ndarray:
        """``M^-1 x`` for a vector x (n,), in O(n^2)."""
        x = np.asarray(x, dtype=float)
        out = np.empty(self.n)
        xf = x[self.f]
        if self.Y is None:
            out[self.f] = self.ff @ xf
            return out
        z = _trsm(self.Uc, x[self.s], "T")  # U_c^-T x_s
        uf = self.ff @ (xf - self.Y.T @ z)  # S^-1 (x_f - Y^T z)
        out[self.f] = uf
        out[self.s] = _trsm(self.Uc, z - self.Y @ uf, "N")
        return out

    def dense(self) -> np.ndarray:
        """The full ``M^-1`` (n, n), symmetric (for the public resistance matrix and checks)."""
        out = np.empty((self.n, self.n))
        out[np.ix_(self.f, self.f)] = self.ff
        if self.Y is not None:
            Z = _trsm(self.Uc, self.Y, "N")  # U_c^-1 Y = C^-1 B^T
            W = matmul(Z, self.ff)  # (M^-1)_sf = -W
            Cinv = _trsm(self.Uc, _trsm(self.Uc, np.eye(len(self.s)), "T"), "N")
            out[np.ix_(self.s, self.f)] = -W
            out[np.ix_(self.f, self.s)] = -W.T
            ss = Cinv + matmul(W, Z.T)
            out[np.ix_(self.s, self.s)] = 0.5 * (ss + ss.T)
        return out


class NearField:
    """The sparse near field ``N`` of one configuration: blocks of m x m between spheres (the
    sphere-major layout of a `wallsd.dofs.DofMap`), collected from pair and single-sphere
    corrections; blocks at the same place add.

    Parameters
    ----------
    n_spheres, m : number of spheres and unknowns per sphere
    """

    def __init__(self, n_spheres: int, m: int):
        self.n_spheres, self.m = int(n_spheres), int(m)
        self._parts = []
        self._blocks = None

    @property
    def size(self) -> int:
        return self.n_spheres * self.m

    def _add(self, bi, bj, blocks):
        self._parts.append((np.asarray(bi, np.int64), np.asarray(bj, np.int64),
                            np.ascontiguousarray(blocks, dtype=float)))
        self._blocks = None

    def add_pairs(self, i: np.ndarray, j: np.ndarray, D: np.ndarray) -> None:
        """Pair blocks D (P, 2m, 2m) of spheres i then j (``[[ii, ij], [ji, jj]]``)."""
        if len(i) == 0:
            return
        m = self.m
        for a, b, rs, cs in ((i, i, 0, 0), (i, j, 0, m), (j, i, m, 0), (j, j, m, m)):
            self._add(a, b, D[:, rs:rs + m, cs:cs + m])

    def add_diagonal(self, k: np.ndarray, B: np.ndarray) -> None:
        """Diagonal blocks B (K, m, m) of spheres k."""
        if len(k):
            self._add(k, k, B)

    def blocks(self):
        """``(bi, bj, B)``: block rows, block columns (K,) and the blocks (K, m, m)."""
        if self._blocks is None:
            if self._parts:
                self._blocks = tuple(np.concatenate(v) for v in zip(*self._parts))
            else:
                self._blocks = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, self.m, self.m)))
        return self._blocks

    def matvec(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """``N x`` (added into ``out`` when given)."""
        out = np.zeros(self.size) if out is None else out
        block_matvec(*self.blocks(), np.ascontiguousarray(x, dtype=float), out)
        return out

    def add_principal(self, A: np.ndarray, Q: np.ndarray) -> np.ndarray:
        """``A += N[Q, Q]`` in place (A: (len(Q), len(Q))) and return A."""
        where = np.full(self.size, -1, np.int64)
        where[np.asarray(Q)] = np.arange(len(Q))
        block_scatter(*self.blocks(), where, A)
        return A

    def dense(self) -> np.ndarray:
        """N as a dense (n, n) array."""
        return self.add_principal(np.zeros((self.size, self.size)), np.arange(self.size))


class ResistanceOperator:
    """``R = M^-1 + N`` for `wallsd.hydro.linalg.PartitionedSolver`: the dense principal block on
    force-torque entries and products with vectors, never the dense R.

    Parameters
    ----------
    inverse : SchurInverse of the far-field mobility
    near : NearField or None
    """

    def __init__(self, inverse: SchurInverse, near: NearField | None):
        self.inverse = inverse
        self.near = near
        self.shape = (inverse.n, inverse.n)
        self._pos_in_f = np.full(inverse.n, -1, np.int64)
        self._pos_in_f[inverse.f] = np.arange(len(inverse.f))

    def principal(self, Q: np.ndarray) -> np.ndarray:
        """``R[Q, Q]`` dense, for entries Q that are all force-torque entries."""
        q = self._pos_in_f[Q]
        if (q < 0).any():
            raise ValueError("ResistanceOperator.principal: the unknown entries must be force-torque entries")
        A = self.inverse.ff.copy() if len(q) == len(self.inverse.f) else self.inverse.ff[np.ix_(q, q)]
        if self.near is not None:
            self.near.add_principal(A, Q)
        return A

    def matvec(self, x: np.ndarray) -> np.ndarray:
        y = self.inverse.apply(x)
        if self.near is not None:
            self.near.matvec(x, out=y)
        return y

    def dense(self) -> np.ndarray:
        """The dense R (n, n)."""
        R = self.inverse.dense()
        if self.near is not None:
            self.near.add_principal(R, np.arange(R.shape[0]))
        return R
