"""Error bars of correlated time series: block averaging (`block_average`, `BlockAverage`).

Used for every mean over the frames of a run (the viscosities and normal stress differences of
run files, sweeps and the Couette experiment).
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import array, number
from ..errors import SceneError

__all__ = ["BlockAverage", "block_average"]


class BlockAverage:
    """Result of `block_average`; unpacks as ``mean, stderr = block_average(x)``.

    Attributes
    ----------
    mean : float
        Mean of the whole series.
    stderr : float
        Standard error of the mean.
    stderr_error : float
        Uncertainty of ``stderr``, stderr / sqrt(2 (n_blocks - 1)).
    block_size : int
        Samples per block used.
    n_blocks : int
        Number of blocks used.
    converged : bool
        True when the automatic choice found a plateau (always True with a fixed ``n_blocks``).
    levels : (K, 3) float array
        Every blocking level of the automatic method: block size, stderr, stderr_error (empty
        with a fixed ``n_blocks``).
    """

    __slots__ = ("mean", "stderr", "stderr_error", "block_size", "n_blocks", "converged", "levels")

    def __init__(self, mean, stderr, stderr_error, block_size, n_blocks, converged, levels):
        self.mean = float(mean)
        self.stderr = float(stderr)
        self.stderr_error = float(stderr_error)
        self.block_size = int(block_size)
        self.n_blocks = int(n_blocks)
        self.converged = bool(converged)
        self.levels = levels

    def __iter__(self):
        return iter((self.mean, self.stderr))

    def __repr__(self):
        return (f"BlockAverage(mean={self.mean!r}, stderr={self.stderr!r}, block_size={self.block_size}, "
                f"n_blocks={self.n_blocks}, converged={self.converged})")


def block_average(series, n_blocks=None) -> BlockAverage:
    """Mean and standard error of a correlated time series by block averaging.

    With ``n_blocks`` given: the series (its first ``n mod n_blocks`` samples dropped) is cut
    into ``n_blocks`` contiguous blocks of b samples and, with m_k the block means,

        stderr^2 = sum_k (m_k - mean(m))^2 / (n_blocks (n_blocks - 1)).

    Automatic (``n_blocks=None``, Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the
    series is blocked repeatedly, x'_k = (x_{2k} + x_{2k+1}) / 2 (a trailing odd sample dropped),
    giving at level l (block size B = 2^l, n_l blocks) the estimate

        stderr_l^2 = c0_l / (n_l - 1),   c0_l = (1/n_l) sum_k (x'_k - mean)^2,
        with its own uncertainty stderr_l / sqrt(2 (n_l - 1)).

    stderr_l grows with l while B is shorter than the correlation time and then plateaus at the
    true value; the level used is the first on the plateau by the criterion of Wolff (Comput.
    Phys. Commun. 156, 143 (2004), Eq. 47) and Lee, Conduit, Nemec, Lopez Rios and Drummond
    (Phys. Rev. E 83, 066706 (2011), Eq. 14), as used by pyblock: the smallest B with

        B^3 > 2 n (stderr_l / stderr_0)^4.

    When no level meets it (too short a series for its correlation time) the largest stderr_l
    over the levels with at least 4 blocks is returned and ``converged`` is False; treat it as a
    lower bound. For n uncorrelated samples stderr -> s / sqrt(n); for an AR(1) series with lag-1
    correlation rho, stderr^2 -> (var / n) (1 + rho) / (1 - rho) = 2 tau_int var / n.

    Parameters
    ----------
    series : (n,) array_like
        Samples in time order, equally spaced [any unit].
    n_blocks : int or None
        Fixed number of blocks (2 <= n_blocks <= n), or None for the automatic choice.

    Returns
    -------
    BlockAverage
        Unpacks as ``(mean, stderr)``; also ``stderr_error``, ``block_size``, ``n_blocks``,
        ``converged``, ``levels``.
    """
    what = "block_average"
    x = array(series, (-1,), f"{what}: series (1-d, the samples)", finite=False)
    n = len(x)
    if n < 2:
        raise SceneError(f"{what}: series: expected at least 2 samples, got {n}; run longer")
    if not np.all(np.isfinite(x)):
        raise SceneError(f"{what}: series contains NaN or inf; drop those samples")
    mean = float(x.mean())

    if n_blocks is not None:
        where = f"{what}: n_blocks"
        n_blocks = number(n_blocks, where, integer=True)
        if not 2 <= n_blocks <= n:
            raise SceneError(f"{where}: expected an integer in [2, {n}] (the series length), got {n_blocks!r}")
        b = n // n_blocks
        m = x[n - b * n_blocks:].reshape(n_blocks, b).mean(axis=1)
        err = float(np.std(m, ddof=1) / math.sqrt(n_blocks))
        return BlockAverage(mean, err, err / math.sqrt(2 * (n_blocks - 1)), b, n_blocks, True,
                            np.zeros((0, 3)))

    levels = []  # (block size, n blocks, stderr, stderr_error)
    y = x.copy()
    size = 1
    while len(y) >= 2:
        nl = len(y)
        c0 = float(np.mean((y - y.mean()) ** 2))
        err = math.sqrt(c0 / (nl - 1))
        levels.append((size, nl, err, err / math.sqrt(2 * (nl - 1))))
        y = 0.5 * (y[0:nl - 1:2] + y[1:nl:2])
        size *= 2
    lv = np.array(levels)
    err0 = lv[0, 2]
    chosen = None
    for k, (size, nl, err, _) in enumerate(levels):
        if err0 == 0.0 or size**3 > 2.0 * n * (err / err0) ** 4:
            chosen = k
            break
    converged = chosen is not None
    if not converged:
        usable = np.nonzero(lv[:, 1] >= 4)[0]
        if len(usable) == 0:
            usable = np.array([0])
        chosen = int(usable[np.argmax(lv[usable, 2])])
    size, nl, err, err_err = levels[chosen]
    return BlockAverage(mean, err, err_err, int(size), int(nl), converged, lv[:, [0, 2, 3]])
