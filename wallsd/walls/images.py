"""Exact x-periodic image sums: the minimum image explicitly, all the others by a Gauss rule for
the discrete measure of the images (issue 16, item 1).

Every entry between a target and a source in the x-periodic cell (period L) is a sum over the
source's images, ``sum_t f(x0 - t L)`` with x0 the minimum-image separation. The Stokeslet sum
diverges like sum 1/|t|; its divergent part is a constant tensor J(t L e_x) per image, which
force neutrality removes (the slit takes up every force locally), so the kernels sum the
regularised series

    G(r) = f(r0) + sum_{t != 0} [f(r0 - t L e_x) - J(t L e_x)]       (J only in the U-F part)

which is exactly periodic (the symmetric partial sums converge to a function of r mod L). With
``M`` further images on each side summed explicitly, the rest pairs +t and -t:

    g(s) = f(r0 + s L) + f(r0 - s L) - 2 J(s L e_x) = s^-3 h(1/s^2),

h analytic in 1/s^2 for s L > |r0| (a Taylor series in r0/(sL) whose odd orders cancel between
+s and -s, and whose zeroth order is the subtracted constant). So ``sum_{s > M} g(s)`` is a
Gauss rule for the discrete measure with points v = 1/s^2 and weights s^-3, s = M+1, M+2, ...
(nodes and weights by the Stieltjes procedure on that measure, `tail_rule`). K nodes integrate
polynomials of degree 2K-1 in v exactly; the error falls like q^(4K) with q = |r0|/((M+1) L),
and it stays small even for q > 1 because h is smooth on the whole support.

Measured against brute-force sums (2e5 images, Richardson-extrapolated) of the Stokeslet, the
relative error of a pair entry is below 1e-11 when K >= 4 + 1.75 q (q <= 4); beyond q = 4 the
explicit window is widened. `plan_terms` picks M and K per pair that way. [derived here; the
tests compare every kernel with brute-force sums to 1e-10]

A gauge constant ``c8 (2/L) H_N diag(2, 1, 1)`` (H_N the harmonic number) is added to the U-F
part of every pair: neutrality removes it from everything physical, and it keeps the patch block
positive definite (it plays the role of the images |n| <= N of a truncated sum).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .._kernels.plane import PLANE_LOCAL, plane_sphere_sphere
from .._kernels.slit import KMAX, QMAX, assemble_sphere_sphere, node_count, window_size

#: Gauss nodes used at most per pair and the largest q before the window widens (the rules
#: themselves are the kernels', `wallsd._kernels.slit.node_count` and `window_size`).
K_MAX = KMAX
Q_MAX = QMAX
#: Points of the discrete measure summed exactly when building a rule; the rest (weight
#: sum n^-3 ~ 1/(2 N^2)) is lumped into one point at v = 1/(N + 1/2)^2.
_MEASURE_POINTS = 100_000


@lru_cache(maxsize=None)
def _recurrence(M: int, K: int, power: int) -> tuple[np.ndarray, np.ndarray, float]:
    """(a (K,), b (K,), mass): the first K three-term recurrence coefficients and the total mass
    of the measure sum_{n > M} n^-power delta(v - 1/n^2) (power 3 or 2), by the Stieltjes
    procedure (stable on a discrete measure) on `_MEASURE_POINTS` points, the rest lumped into
    one point at v = 1/(N + 1/2)^2 with the sum's tail as weight. The first k coefficients do
    not depend on K, so all the rules of up to K nodes after M images come from one pass."""
    N = _MEASURE_POINTS + M
    n = np.arange(M + 1, N + 1, dtype=float)
    v = np.r_[1.0 / n**2, 1.0 / (N + 0.5) ** 2]
    # sum_{n > N} n^-3 = 1/(2 N^2) + O(N^-3), n^-2: 1/(N + 1/2) + O(N^-3)
    w = np.r_[n**-3.0, 0.5 / (N + 0.5) ** 2] if power == 3 else np.r_[n**-2.0, 1.0 / (N + 0.5)]
    a = np.zeros(K)
    b = np.zeros(K)
    p_prev = np.zeros_like(v)
    p = np.ones_like(v)
    norm_prev = 1.0
    for k in range(K):
        norm = float(np.dot(w, p * p))
        a[k] = float(np.dot(w, v * p * p)) / norm
        if k:
            b[k] = norm / norm_prev
        p, p_prev = (v - a[k]) * p - b[k] * p_prev, p
        norm_prev = norm
    a.flags.writeable = b.flags.writeable = False
    return a, b, float(w.sum())


def gauss_rule(M: int, K: int, power: int, kmax: int, name: str = "tail_rule") -> tuple[np.ndarray, np.ndarray]:
    """(s (K,), w (K,)) with ``sum_{n > M} g(n) ~ sum_k w_k g(s_k)`` for g(s) = s^-power h(1/s^2),
    h smooth: the K-point Gauss rule of the measure sum_{n > M} n^-power delta(v - 1/n^2) (power
    3: the x-images, 2: the lattice sums' z-images), nodes and weights from its Jacobi matrix
    (the recurrence shared by all K <= kmax)."""
    if K < 1 or M < 0:
        raise ValueError(f"{name} needs M >= 0 and K >= 1, got M = {M}, K = {K}")
    a, b, mass = _recurrence(int(M), max(int(K), int(kmax)), int(power))
    off = np.sqrt(b[1:K])
    nodes, vecs = np.linalg.eigh(np.diag(a[:K]) + np.diag(off, 1) + np.diag(off, -1))
    weights = vecs[0] ** 2 * mass
    s = nodes**-0.5
    return s, weights * (s**3 if power == 3 else s**2)


@lru_cache(maxsize=None)
def tail_rule(M: int, K: int) -> tuple[np.ndarray, np.ndarray]:
    """(s (K,), w (K,)) with ``sum_{n > M} g(n) ~ sum_k w_k g(s_k)`` for g(s) = s^-3 h(1/s^2), h
    smooth: the K-point Gauss rule of the measure sum_{n>M} n^-3 delta(v - 1/n^2) (`gauss_rule`)."""
    return gauss_rule(M, K, 3, K_MAX)


def k_for(q: float) -> int:
    """Gauss nodes needed for relative error < 1e-11 at q = |r0| / ((M + 1) L) (measured)."""
    return int(node_count(float(q), 1.0, 0, K_MAX))


def window_for(reach: float, period: float, images: int) -> int:
    """Explicit images per side for a pair whose separation (plus source extent) is ``reach``."""
    return int(window_size(float(reach), float(period), int(images)))


@dataclass(frozen=True)
class ImageRules:
    """Everything the kernels need to sum images exactly, as arrays (numba-friendly).

    Attributes
    ----------
    period : L
    images : explicit images on each side of the minimum image at least (more where a pair
        needs them); results do not depend on it beyond the rule's error
    nodes, weights : (M_max + 1, K_MAX + 1, K_MAX): ``nodes[M, K, :K]`` the K-point rule after M
        explicit images per side (`tail_rule`); unused entries are 0
    gauge : the gauge constant's scalar, c8 (2/L) H_N (added as gauge * diag(2, 1, 1))
    """

    period: float
    images: int
    nodes: np.ndarray
    weights: np.ndarray
    gauge: float

    @property
    def max_window(self) -> int:
        return self.nodes.shape[0] - 1


def image_rules(period: float, reach: float, images: int = 0) -> ImageRules:
    """The rules for a cell of period L in which no pair's separation plus source extent exceeds
    ``reach`` [a]; the gauge uses N = max(2, ceil(reach / L)) images."""
    L = float(period)
    m_max = window_for(reach, L, images)
    nodes = np.zeros((m_max + 1, K_MAX + 1, K_MAX))
    weights = np.zeros_like(nodes)
    for M in range(int(images), m_max + 1):
        for K in range(1, K_MAX + 1):
            s, w = tail_rule(M, K)
            nodes[M, K, :K], weights[M, K, :K] = s, w
    n_gauge = max(2, int(math.ceil(reach / L)))
    gauge = 2.0 * sum(1.0 / j for j in range(1, n_gauge + 1)) / L / (8.0 * math.pi)
    return ImageRules(L, int(images), nodes, weights, gauge)


def periodic_sphere_blocks(positions, radii, local, ir: ImageRules, out: np.ndarray) -> np.ndarray:
    """``out`` (n m, n m) = the spheres' x-periodic DBB87 blocks by the image rules ``ir``
    (`wallsd._kernels.slit.assemble_sphere_sphere`), in the full local components ``local`` (m);
    for a monolayer (every centre at one z, the components among `PLANE_LOCAL`) each image's block
    in its pair's frame (`wallsd._kernels.plane.plane_sphere_sphere`: the same numbers to round-off,
    about a quarter of the work)."""
    pos = np.ascontiguousarray(positions, float)
    rad = np.ascontiguousarray(radii, float)
    loc = np.asarray(local, np.int64)
    if len(pos) and np.all(pos[:, 2] == pos[0, 2]) and np.isin(loc, PLANE_LOCAL).all():
        kept = np.searchsorted(PLANE_LOCAL, loc).astype(np.int64)
        plane_sphere_sphere(pos, rad, kept, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, out)
    else:
        assemble_sphere_sphere(pos, rad, loc, ir.period, ir.images, ir.nodes, ir.weights, ir.gauge, out)
    return out
