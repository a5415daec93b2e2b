"""Block-sparse sums of m x m sphere blocks (the near field of the resistance, `wallsd.hydro.
resistance.NearField`): products with a vector and scatters into a dense principal block.

Blocks ``B[k]`` sit at rows ``bi[k] * m + r`` and columns ``bj[k] * m + c``; blocks at the same
place add. The numpy reference is the dense matrix these blocks sum to (tests/unit)."""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def block_matvec(bi, bj, B, x, out):
    """``out += N x`` (out, x: (n,))."""
    m = B.shape[1]
    for k in range(B.shape[0]):
        r0 = bi[k] * m
        c0 = bj[k] * m
        for r in range(m):
            s = 0.0
            for c in range(m):
                s += B[k, r, c] * x[c0 + c]
            out[r0 + r] += s


@njit(cache=True)
def block_scatter(bi, bj, B, where, A):
    """``A[where[i], where[j]] += N[i, j]`` for the entries with ``where >= 0`` on both sides
    (``where``: (n,) the position of each global entry in A, or -1)."""
    m = B.shape[1]
    for k in range(B.shape[0]):
        r0 = bi[k] * m
        c0 = bj[k] * m
        for r in range(m):
            p = where[r0 + r]
            if p < 0:
                continue
            for c in range(m):
                q = where[c0 + c]
                if q >= 0:
                    A[p, q] += B[k, r, c]
