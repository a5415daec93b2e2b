"""The pair correlation g(r) of a monolayer in the x-periodic slit, normalised with the slit's own
ideal gas (`strip_pair_density`), so that the walls and the finite period do not show up as
structure; and g(r) of the unbounded monolayer of a ``[box] monolayer`` (`plane_pair_correlation`,
x and y periodic with the Lees-Edwards minimum image).

Conventions as everywhere in wallsd: x flow (periodic, period L), y wall normal (walls at y = 0
and y = H), monolayer centres at z = 0; reduced units a = 1, mu = 1.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._validate import array, number
from ..errors import SceneError
from ..forces import near_pairs
from ._inputs import edges, radii as check_radii

__all__ = ["PairCorrelation", "strip_pair_density", "pair_correlation", "plane_pair_correlation"]


class PairCorrelation(NamedTuple):
    """Radial distribution function of a monolayer in the slit (see `pair_correlation`)."""

    r: np.ndarray  #: (B,) bin centres [length]
    g: np.ndarray  #: (B,) g(r) [1]; NaN where no pair can occur
    pairs: np.ndarray  #: (B,) number of pairs counted in each bin (all frames)
    expected: np.ndarray  #: (B,) expected number for the uniform reference (all frames)


_N_THETA = 1024  # midpoint nodes in the angle for the reference ring measure
_N_R = 12  # Gauss-Legendre nodes per r bin


def strip_pair_density(r, strip_a, strip_b, period, n_theta=_N_THETA) -> np.ndarray:
    """Probability density S(r) of the distance between two independent uniform points in strips.

    Point 1 is uniform in ``[0, L) x [lo_a, hi_a]``, point 2 in ``[0, L) x [lo_b, hi_b]``, the
    separation taken as the minimum image in x (|dx| <= L/2). With p(dy) the density of
    dy = y_2 - y_1 (the overlap length of [lo_b, hi_b] and [lo_a + dy, hi_a + dy] over
    W_a W_b) and dx uniform on [-L/2, L/2]:

        S(r) = (r / L) int_0^{2 pi} p(r sin t) 1[|r cos t| <= L/2] dt
             = (2 r / L) int_{t_c}^{pi/2} [p(r sin t) + p(-r sin t)] dt,
        t_c = arccos(min(1, L / (2 r))),

    integrated by the midpoint rule with ``n_theta`` nodes. ``int_0^inf S dr = 1``. For equal
    strips of width W and r <= min(W, L/2) this is 2 pi r / (L W) (1 - 2 r / (pi W)).

    Parameters
    ----------
    r : (M,) array_like [length]
    strip_a, strip_b : (lo, hi) [length]
    period : float [length]
    n_theta : int

    Returns
    -------
    (M,) float [1/length]
    """
    r = np.asarray(r, dtype=float)
    lo_a, hi_a = map(float, strip_a)
    lo_b, hi_b = map(float, strip_b)
    L = float(period)
    wa, wb = hi_a - lo_a, hi_b - lo_b
    tc = np.arccos(np.clip(L / (2.0 * np.maximum(r, 1e-300)), 0.0, 1.0))
    u = (np.arange(n_theta) + 0.5) / n_theta
    theta = tc[:, None] + (0.5 * np.pi - tc[:, None]) * u[None, :]
    dy = r[:, None] * np.sin(theta)

    def p(d):
        return np.maximum(np.minimum(hi_b, hi_a + d) - np.maximum(lo_b, lo_a + d), 0.0) / (wa * wb)

    integral = (p(dy) + p(-dy)).mean(axis=1) * (0.5 * np.pi - tc)
    return 2.0 * r / L * integral


def pair_correlation(positions, radii, height, period, r_max, bins) -> PairCorrelation:
    """g(r) of a monolayer in the x-periodic slit, normalised with the slit's own ideal gas.

    Pairs i < j are counted by their in-plane minimum-image distance r_ij (x periodic, y
    bounded), in bins [r_b, r_{b+1}). The reference is the expected number of pairs in the bin
    for the same spheres placed independently and uniformly, sphere i in its centre-accessible
    strip ``0 <= x < L, a_i <= y <= H - a_i``:

        expected_b = T sum_{species s <= t} P_st int_{r_b}^{r_{b+1}} S_st(r) dr,
        g_b = pairs_b / expected_b,

    with P_ss = n_s (n_s - 1)/2 and P_st = n_s n_t the numbers of pairs of (equal-radius) species
    and S_st the exact pair-distance density of two uniform points in the two strips
    (`strip_pair_density`, Gauss-Legendre in r). This accounts for the walls (fewer partners
    exist at distances comparable with the strip width W: for one species and r <= min(W, L/2)
    S = 2 pi r / (L W) (1 - 2 r / (pi W)) instead of the bulk 2 pi r / (L W)), for the minimum
    image (the annulus cut at |dx| = L/2; r up to sqrt((L/2)^2 + W^2) is allowed) and for the
    finite number of spheres (N (N - 1) / 2 pairs), so an uncorrelated pattern gives g = 1 at
    every r on average.

    Parameters
    ----------
    positions : (N, 3) or (T, N, 3) array_like [length]
        Centres of a monolayer (z = 0), a_i <= y_i <= H - a_i.
    radii : float or (N,) array_like [length]
    height : float [length]
        H.
    period : float [length]
        L.
    r_max : float [length]
        Largest distance; with integer ``bins`` the bins are equal on [0, r_max].
    bins : int or (B+1,) array_like
        Number of bins, or increasing edges in [0, r_max] [length].

    Returns
    -------
    PairCorrelation
        ``(r, g, pairs, expected)``.
    """
    what = "pair_correlation"
    H = number(height, f"{what}: height", positive=True)
    L = number(period, f"{what}: period", positive=True)
    if np.ndim(positions) not in (2, 3) or np.shape(positions)[-1] != 3:
        raise SceneError(f"{what}: positions: expected shape (N, 3) or (T, N, 3), got {np.shape(positions)}")
    p = array(positions, (-1,) * (np.ndim(positions) - 1) + (3,), f"{what}: positions")
    if p.ndim == 2:
        p = p[None]
    T, n = p.shape[:2]
    if n < 2:
        raise SceneError(f"{what}: positions: expected at least 2 spheres, got {n}")
    a = check_radii(radii, n, what)
    if np.abs(p[..., 2]).max() > 1e-9 * max(H, L):
        raise SceneError(
            f"{what}: centres off the plane z = 0 (max |z| = {np.abs(p[..., 2]).max():.3g}); g(r) here is "
            f"for a monolayer"
        )
    tol = 1e-9 * H
    if np.any(p[..., 1] < a - tol) or np.any(p[..., 1] > H - a + tol):
        raise SceneError(
            f"{what}: a centre lies outside its accessible strip a_i <= y <= H - a_i (H = {H:g}); pass "
            f"spheres between the walls"
        )
    r_max = number(r_max, f"{what}: r_max", positive=True)
    e = edges(bins, 0.0, r_max, what)

    # pair counts: near_pairs with unit radii finds exactly the pairs with r < 2 + (r_max - 2)
    unit = np.ones(n)
    pairs = np.zeros(len(e) - 1, dtype=np.int64)
    for frame in p:
        _, _, _, r, _ = near_pairs(frame, unit, e[-1] - 2.0, L)
        pairs += np.histogram(r[r < e[-1]], bins=e)[0]

    # the uniform reference
    species, inverse = np.unique(a, return_inverse=True)
    counts = np.bincount(inverse)
    x, w = np.polynomial.legendre.leggauss(_N_R)
    half = 0.5 * np.diff(e)
    rq = (0.5 * (e[1:] + e[:-1]))[:, None] + half[:, None] * x[None, :]
    expected = np.zeros(len(e) - 1)
    for s in range(len(species)):
        for t in range(s, len(species)):
            npairs = counts[s] * (counts[s] - 1) / 2 if s == t else counts[s] * counts[t]
            if npairs == 0:
                continue
            dens = strip_pair_density(rq.ravel(), (species[s], H - species[s]), (species[t], H - species[t]), L)
            expected += npairs * (dens.reshape(rq.shape) @ w) * half
    expected *= T
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(expected > 0, pairs / expected, np.nan)
    return PairCorrelation(0.5 * (e[1:] + e[:-1]), g, pairs, expected)


def plane_pair_correlation(positions, cells, r_max, bins) -> PairCorrelation:
    """g(r) of a monolayer periodic in x and y (the plane z = z0 of a ``[box] monolayer``, each frame
    with its own Lees-Edwards lattice).

    Pairs i < j are counted by their minimum-image distance (`wallsd.geometry.PeriodicBox.
    minimum_image` of the frame's box) in bins [r_b, r_{b+1}); for r below half the shortest lattice
    vector of the plane (L_min / 2: the offset of the sheared lattice never shortens a lattice vector
    below min(Lx, Ly)) every pair has exactly one image at that distance, so the uniform reference is
    exact: expected_b = T N (N - 1) / 2 pi (r_{b+1}^2 - r_b^2) / (Lx Ly).

    Parameters
    ----------
    positions : (T, N, 3) or (N, 3) array_like [length], the centres (one z)
    cells : PeriodicBox or sequence of T PeriodicBox, the frames' boxes (`wallsd.io.runfile.Run.cell_at`)
    r_max : float [length], at most min(Lx, Ly) / 2
    bins : int or (B+1,) array_like, bins on [0, r_max] or their edges [length]
    """
    from ..geometry import PeriodicBox

    what = "plane_pair_correlation"
    p = np.asarray(positions, float)
    if p.ndim == 2:
        p = p[None]
    if p.ndim != 3 or p.shape[-1] != 3 or p.shape[1] < 2:
        raise SceneError(f"{what}: positions: expected shape (T, N, 3) or (N, 3) with N >= 2, got {np.shape(positions)}")
    cells = [cells] * len(p) if isinstance(cells, PeriodicBox) else list(cells)
    if len(cells) != len(p) or not all(isinstance(c, PeriodicBox) for c in cells):
        raise SceneError(f"{what}: cells: expected one PeriodicBox or {len(p)} (one per frame), got {len(cells)}")
    Lx, Ly, _ = cells[0].lengths
    r_max = number(r_max, f"{what}: r_max", positive=True)
    if r_max > 0.5 * min(Lx, Ly) * (1 + 1e-12):
        raise SceneError(f"{what}: r_max = {r_max:g} beyond min(Lx, Ly) / 2 = {0.5 * min(Lx, Ly):g}, where a pair can "
                         "have two images; lower r_max")
    z = p[..., 2]
    if np.ptp(z) > 1e-9 * cells[0].lengths[2]:
        raise SceneError(f"{what}: the centres' z spread over {np.ptp(z):.3g}: expected one plane (a monolayer)")
    e = edges(bins, 0.0, r_max, what)
    T, n = p.shape[:2]
    i, j = np.triu_indices(n, 1)
    pairs = np.zeros(len(e) - 1, dtype=np.int64)
    for frame, cell in zip(p, cells):
        d = cell.minimum_image(frame[j] - frame[i])
        pairs += np.histogram(np.sqrt(np.einsum("ij,ij->i", d, d)), bins=e)[0]
    expected = T * n * (n - 1) / 2 * np.pi * np.diff(e**2) / (Lx * Ly)
    return PairCorrelation(0.5 * (e[1:] + e[:-1]), pairs / expected, pairs, expected)
