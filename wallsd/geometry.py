"""The cells: the slit cell, two parallel walls y = 0 and y = H, periodic in x with period Lx and,
for 3D suspensions, optionally also in z with period Lz (issue 28); and the triply periodic box
of an unbounded suspension (`PeriodicBox`, issue 29).

Geometry only (no hydrodynamics). The cell is the one object the rest of the code asks about
geometry: minimum images (`SlitCell.minimum_image`), wrapping into the cell (`SlitCell.wrap`),
sphere-wall gaps and the checks that reject spheres touching, crossing or outside the walls
(`SlitCell.wall_gaps`, `SlitCell.check_spheres`), the wall area per period over which wall
forces are counted (`SlitCell.area`, `SlitCell.wall_area`), and the one near-pair search
(`SlitCell.pairs`, `pair_search`) that the force laws, lubrication, the integrator's overlap
checks, the analysis and the packings all use.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from ._validate import number
from .errors import OverlapError, SceneError

__all__ = ["SlitCell", "PeriodicBox", "minimum_image", "pair_search", "periods_from", "counted_slab",
           "check_in_cell"]


def minimum_image(dx, period):
    """x separations dx [length] mapped to the nearest periodic image, ``dx - L round(dx / L)``
    (so |dx| <= L/2); a copy, unchanged when ``period`` is None."""
    dx = np.array(dx, dtype=float)
    if period is not None:
        dx -= period * np.round(dx / period)
    return dx


def _wrapped(c, period):
    """Coordinates ``c`` wrapped into [0, period) (a copy; unchanged when period is None)."""
    c = np.array(c, dtype=float)
    if period is not None:
        c = np.mod(c, period)
        c[c >= period] -= period  # np.mod(-1e-17, L) == L
    return c


def _check_lengths(named, radii, where: str) -> None:
    """SceneError when a period ``named`` [(name, L or None)] is not longer than a sphere diameter
    2 a_max (a sphere would overlap its own periodic image)."""
    amax = float(np.max(radii))
    for name, L in named:
        if L is not None and L <= 2 * amax:
            raise SceneError(f"{where}: {name} = {L:g} <= 2 x the largest radius {amax:g}: a sphere would "
                             f"overlap its own periodic image; enlarge {name} beyond {2 * amax:g}")


#: The smallest scaled gap a pair search covers (the default lubrication cutoff): one search per
#: configuration then serves the overlap checks, the repulsion and the lubrication (`pair_search`).
SEARCH_GAP = 2.0
#: Configurations whose pair search is kept (per thread): a Heun step meets three (its start, its
#: trial point and the step's end, which is the next step's start).
SEARCH_CACHE = 4
_SEARCHES = threading.local()
#: Searches done in this process (the cache's misses), for the benchmarks' "one search per configuration".
SEARCH_COUNT = [0]


def pair_search(positions, radii, max_gap: float, period: float | None = None, period_z: float | None = None,
                *, period_y: float | None = None):
    """Pairs (i < j) whose scaled gap ``(r - a_i - a_j) / a_mean`` is below ``max_gap``, with
    minimum-image distances in x (``period``), z (``period_z``) and y (``period_y``, the periodic
    box: only with both others) where they are given.

    A `scipy.spatial.cKDTree` with ``boxsize`` in the periodic directions (and a box wider than
    the spheres' spread plus the search reach in the others, so that nothing wraps there), out to
    the scaled gap max(``max_gap``, `SEARCH_GAP`); the result is kept for the last `SEARCH_CACHE`
    configurations (keyed by the positions', radii's and periods' exact values), so that the
    overlap checks, the repulsion and the lubrication of one configuration share one search and
    each takes its pairs below its own gap (issue 30). The arrays returned are fresh copies.

    Returns
    -------
    i, j : (P,) int arrays
    rvec : (P, 3) float, x_j - x_i (minimum image) [length]
    r : (P,) float [length]
    xi : (P,) float, scaled gap [1]
    """
    positions = np.ascontiguousarray(positions, dtype=float)
    radii = np.ascontiguousarray(radii, dtype=float)
    if period_y is not None and (period is None or period_z is None):
        raise SceneError("pair_search: a period in y (the periodic box) needs periods in x and z too")
    if period_z is not None and period is None:
        raise SceneError("pair_search: a period in z needs a period in x too (the cell is periodic in x, or in x and z)")
    # the search sees the positions wrapped into the cell (its pairs and minimum-image vectors
    # are the same for any periodic images of the spheres): a configuration and its wrapped copy
    # (the integrator's step end, the next solve's start) share one search, and the result does
    # not depend on which of them was searched first
    positions = _wrapped_all(positions, period, period_y, period_z)
    key = (positions.shape, positions.tobytes(), radii.tobytes(), period, period_z, period_y)
    cache = getattr(_SEARCHES, "entries", None)
    if cache is None:
        cache = _SEARCHES.entries = []
    max_gap = float(max_gap)
    for k, (kk, gap, found) in enumerate(cache):
        if kk == key and gap >= max_gap:
            if k:
                cache.insert(0, cache.pop(k))
            return _near(*found, max_gap)
    gap = max(max_gap, SEARCH_GAP)
    found = _search(positions, radii, gap, period, period_z, period_y)
    SEARCH_COUNT[0] += 1
    cache[:] = [c for c in cache if c[0] != key][:SEARCH_CACHE - 1]
    cache.insert(0, (key, gap, found))
    return _near(*found, max_gap)


def _wrapped_all(positions, period, period_y, period_z):
    """``positions`` wrapped into [0, L) in each periodic direction (x, y, z; None: not periodic)."""
    if period is None and period_y is None and period_z is None:
        return positions
    p = positions.copy()
    for k, L in enumerate((period, period_y, period_z)):
        if L is not None:
            p[:, k] = _wrapped(p[:, k], L)
    return p


def _near(i, j, rvec, r, xi, max_gap: float):
    """The pairs of a search (i, j, rvec, r, xi) whose scaled gap is below ``max_gap`` (copies)."""
    keep = xi < max_gap
    return i[keep], j[keep], rvec[keep], r[keep], xi[keep]


def _gapped(i, j, rvec, radii, max_gap: float):
    """(i, j, rvec, r, xi) of the pairs whose scaled gap xi = (r - a_i - a_j) / a_mean is below
    ``max_gap``, from candidate pairs (i, j) and their vectors ``rvec`` (P, 3) [length]."""
    r = np.linalg.norm(rvec, axis=1)
    return _near(i, j, rvec, r, (r - radii[i] - radii[j]) / (0.5 * (radii[i] + radii[j])), max_gap)


def _search(positions, radii, max_gap, period, period_z, period_y):
    """The cKDTree search of `pair_search` (no cache) of positions already wrapped into [0, L) in
    the periodic directions: (i, j, rvec, r, xi) below ``max_gap``."""
    from scipy.spatial import cKDTree

    amax = float(np.max(radii))
    reach = 2.0 * amax + max_gap * amax
    if period is None and period_z is None:
        tree = cKDTree(positions)
    elif period_z is None:
        p = positions - positions.min(axis=0) + 1.0
        p[:, 0] = positions[:, 0]
        span = float(p[:, 1:].max()) + 2.0 * reach + 1.0
        tree = cKDTree(p, boxsize=[period, span, span])
    else:
        p = positions - positions.min(axis=0) + 1.0
        box = [period, float(p[:, 1].max()) + 2.0 * reach + 1.0 if period_y is None else period_y, period_z]
        for k in ((0, 2) if period_y is None else (0, 1, 2)):
            p[:, k] = positions[:, k]
        tree = cKDTree(p, boxsize=box)
    pairs = tree.query_pairs(reach, output_type="ndarray")
    if len(pairs) == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e, np.zeros((0, 3)), np.zeros(0), np.zeros(0)
    i, j = pairs[:, 0], pairs[:, 1]
    rvec = positions[j] - positions[i]
    rvec[:, 0] = minimum_image(rvec[:, 0], period)
    if period_z is not None:
        rvec[:, 2] = minimum_image(rvec[:, 2], period_z)
    if period_y is not None:
        rvec[:, 1] = minimum_image(rvec[:, 1], period_y)
    return _gapped(i, j, rvec, radii, max_gap)


def counted_slab(positions, radii) -> float:
    """The slab thickness W [length] over which wall forces and stresses are counted when
    ``[walls] slab`` is not given: the extent in z of the spheres of the configuration, from the
    lowest sphere surface to the highest, max(z_i + a_i) - min(z_i - a_i). A monolayer (all centres
    at one z) gets 2 a_max, as before; a 3D slab of spheres its own thickness, so that eta_r - 1
    is the particle stress per suspension volume L H W, not per a monolayer's 2a (issue 26).
    (The cell periodic in x and z needs no slab: it counts over Lx Lz, `SlitCell.area`.)"""
    z = np.asarray(positions, float)[:, 2]
    a = np.asarray(radii, float)
    return float(np.max(z + a) - np.min(z - a))


def _positive(value) -> bool:
    return (isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
            and bool(np.isfinite(value)) and value > 0)


def periods_from(value, where: str):
    """A cell's period as given in a scene: a number L (the x-periodic cell; returned as given) or
    a list [Lx, Lz] (periodic in x and z; returned as a tuple of floats), each entry positive and
    finite; SceneError naming ``where`` otherwise."""
    if isinstance(value, (list, tuple, np.ndarray)):
        v = np.asarray(value, dtype=object).ravel().tolist() if isinstance(value, np.ndarray) else list(value)
        if len(v) != 2:
            raise SceneError(f"{where}: expected a number L (periodic in x) or a list [Lx, Lz] (periodic in x and z), "
                             f"got a list of {len(v)} entries {v!r}; give one number or two")
        for name, x in zip(("Lx", "Lz"), v):
            if not _positive(x):
                raise SceneError(f"{where}: {name} = {x!r} in {v!r}; expected a positive finite length [a]; give "
                                 "[Lx, Lz] with both > 0")
        return tuple(float(x) for x in v)
    number(value, where, positive=True)  # the scalar's checks and messages, as for any number
    return value


@dataclass(frozen=True)
class SlitCell:
    """Walls at ``y = 0`` and ``y = height``; periodic in x with ``period`` (None: not periodic)
    and, for the doubly periodic cell of 3D suspensions, in z with ``period_z`` (None: z is
    unbounded, the x-periodic cell of a monolayer or a finite slab of spheres).

    Attributes
    ----------
    height : float [length], H
    period : float or None [length], Lx
    period_z : float or None [length], Lz (only with a period in x)
    """

    height: float
    period: float | None = None
    period_z: float | None = None

    def __post_init__(self):
        if not (isinstance(self.height, (int, float)) and np.isfinite(self.height) and self.height > 0):
            raise SceneError(f"[walls] height: expected a positive number, got {self.height!r}")
        if self.period is not None and not (np.isfinite(self.period) and self.period > 0):
            raise SceneError(f"[walls] period: expected a positive number or none, got {self.period!r}")
        if self.period_z is not None:
            if not _positive(self.period_z):
                raise SceneError(f"[walls] period: the z period Lz: expected a positive finite number, got "
                                 f"{self.period_z!r}")
            if self.period is None:
                raise SceneError("[walls] period: a cell periodic in z needs a period in x too; give [Lx, Lz]")

    # -- what the cell is --------------------------------------------------------------------
    @property
    def periods(self) -> tuple:
        """(Lx, Lz) [length], each None where the cell is not periodic."""
        return (self.period, self.period_z)

    @property
    def axis_periods(self) -> tuple:
        """(Lx, Ly, Lz) [length] by axis, None where the cell is not periodic (y: the walls)."""
        return (self.period, None, self.period_z)

    def scaled(self, factor: float) -> "SlitCell":
        """The cell with every period multiplied by ``factor`` (the height kept)."""
        f = float(factor)
        return SlitCell(self.height, None if self.period is None else self.period * f,
                        None if self.period_z is None else self.period_z * f)

    @property
    def doubly_periodic(self) -> bool:
        """True for the cell periodic in x and z."""
        return self.period_z is not None

    @property
    def area(self) -> float | None:
        """The wall area per period [length^2] over which wall forces and wall-normal stress are
        counted: Lx Lz for the doubly periodic cell; None for the x-periodic cell, whose counted
        area L W needs the suspension's slab thickness W (`wall_area`)."""
        return None if self.period_z is None else float(self.period) * float(self.period_z)

    def wall_area(self, slab: float | None = None) -> float:
        """The counted wall area [length^2]: `area` (Lx Lz) for the doubly periodic cell, else
        L ``slab`` (the x-periodic cell counts over its slab of thickness W [length])."""
        if self.period_z is not None:
            return self.area
        if self.period is None or slab is None:
            raise SceneError("SlitCell.wall_area: the x-periodic cell counts over L W; give the slab thickness W")
        return float(self.period) * float(slab)

    def volume(self, slab: float | None = None) -> float:
        """The counted cell volume [length^3]: Lx H Lz for the doubly periodic cell, else L H
        ``slab`` (the x-periodic cell's suspension slab of thickness W [length])."""
        if self.period_z is not None:
            return float(self.period) * float(self.height) * float(self.period_z)
        if self.period is None or slab is None:
            raise SceneError("SlitCell.volume: the x-periodic cell counts over L H W; give the slab thickness W")
        return float(self.period) * float(self.height) * slab

    # -- geometry ----------------------------------------------------------------------------
    def minimum_image(self, d: np.ndarray) -> np.ndarray:
        """Separation vectors (..., 3) mapped to the nearest periodic image in x (and z)."""
        d = np.array(d, dtype=float)
        d[..., 0] = minimum_image(d[..., 0], self.period)
        if self.period_z is not None:
            d[..., 2] = minimum_image(d[..., 2], self.period_z)
        return d

    def wrap(self, positions: np.ndarray) -> np.ndarray:
        """Positions (N, 3) with x wrapped into [0, Lx) (and z into [0, Lz))."""
        p = np.array(positions, dtype=float)
        if self.period is not None:
            p[:, 0] = _wrapped(p[:, 0], self.period)
        if self.period_z is not None:
            p[:, 2] = _wrapped(p[:, 2], self.period_z)
        return p

    def pairs(self, positions, radii, max_gap: float):
        """The near pairs of `pair_search` in this cell: (i, j, rvec, r, xi), ``rvec`` the
        minimum-image vector from i to j [length], ``xi`` the scaled gap (below ``max_gap``)."""
        return pair_search(positions, radii, max_gap, self.period, self.period_z)

    def wall_gaps(self, positions: np.ndarray, radii: np.ndarray) -> np.ndarray:
        """(N, 2) gaps to the bottom and top walls, ``y - a`` and ``H - y - a`` [length]."""
        y = np.asarray(positions, float)[:, 1]
        a = np.asarray(radii, float)
        return np.column_stack([y - a, self.height - y - a])

    def check_spheres(self, positions: np.ndarray, radii: np.ndarray, *, error=SceneError) -> None:
        """Raise ``error`` naming the first sphere that touches, crosses or lies outside a wall."""
        g = self.wall_gaps(positions, radii)
        bad = np.nonzero((g <= 0).any(axis=1))[0]
        if len(bad):
            i = int(bad[0])
            which = "bottom (y = 0)" if g[i, 0] <= g[i, 1] else f"top (y = {self.height:g})"
            y = float(np.asarray(positions)[i, 1])
            a = float(np.asarray(radii)[i])
            raise error(
                f"sphere {i} (centre y = {y:.6g}, radius {a:.6g}) touches or crosses the {which} wall: "
                f"gap {min(g[i]):.3g}; sphere centres must satisfy a < y < H - a "
                f"({len(bad)} sphere(s) in all)"
            )

    def check_periods(self, radii, where: str = "[walls] period") -> None:
        """SceneError when a period is not longer than a sphere diameter 2 a_max (a sphere would
        overlap its own periodic image)."""
        _check_lengths((("Lx", self.period), ("Lz", self.period_z)), radii, where)


def check_in_cell(cell: SlitCell, positions, radii) -> None:
    """`SlitCell.check_spheres` raising OverlapError (for use during time stepping)."""
    cell.check_spheres(positions, radii, error=OverlapError)


def _box_lengths(lengths) -> tuple:
    """``lengths`` as a tuple (Lx, Ly, Lz) of positive finite floats, or SceneError."""
    v = np.asarray(lengths, dtype=object).ravel().tolist() if isinstance(lengths, np.ndarray) else lengths
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise SceneError(f"PeriodicBox: lengths = {lengths!r}; expected three box lengths (Lx, Ly, Lz) [a]; "
                         "give a list of three positive numbers")
    for name, x in zip(("Lx", "Ly", "Lz"), v):
        if not _positive(x):
            raise SceneError(f"PeriodicBox: {name} = {x!r} in {list(v)!r}; expected a positive finite length [a]; "
                             "give (Lx, Ly, Lz) with all three > 0")
    return tuple(float(x) for x in v)


@dataclass(frozen=True)
class PeriodicBox:
    """The triply periodic box of an unbounded suspension (issue 29): periodic in x, y and z with
    ``lengths`` (Lx, Ly, Lz), at the Lees-Edwards ``strain`` gamma_t (simple shear u = gamma y e_x
    after a time t = gamma_t / gamma). No walls. The same questions as `SlitCell` (periods, minimum
    image, wrap, the one pair search, volume, sphere checks), plus the lattice the Ewald sums need.

    The lattice (`lattice`, rows = the three lattice vectors; `reciprocal`) is a_x = (Lx, 0, 0),
    a_y = (delta, Ly, 0), a_z = (0, 0, Lz): the images across the y faces are shifted in x by the
    offset delta = gamma_t Ly reduced modulo Lx into [-Lx/2, Lx/2] (`offset`; the lattice repeats
    with period Lx / Ly in the strain). The hydrodynamics (`wallsd.hydro.ewald`) reads only
    `lattice` and `reciprocal`. ``strain = 0`` is the rectangular box.

    Attributes
    ----------
    lengths : (3,) tuple of float [length], (Lx, Ly, Lz)
    strain : float [1], the accumulated shear strain gamma_t (0: the rectangular lattice)
    """

    lengths: tuple
    strain: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "lengths", _box_lengths(self.lengths))
        object.__setattr__(self, "strain", number(self.strain, "PeriodicBox strain"))

    def at_strain(self, strain: float) -> "PeriodicBox":
        """The same box at the Lees-Edwards ``strain`` (self when unchanged)."""
        return self if float(strain) == self.strain else PeriodicBox(self.lengths, float(strain))

    # -- what the cell is --------------------------------------------------------------------
    @property
    def periods(self) -> tuple:
        """(Lx, Ly, Lz) [length]: periodic in every direction."""
        return self.lengths

    @property
    def axis_periods(self) -> tuple:
        """(Lx, Ly, Lz) [length] by axis: periodic in every direction (as `periods`)."""
        return self.lengths

    def scaled(self, factor: float) -> "PeriodicBox":
        """The box with every length multiplied by ``factor`` (at the same strain)."""
        return PeriodicBox(tuple(L * float(factor) for L in self.lengths), self.strain)

    @property
    def offset(self) -> float:
        """delta [length], the x shift of the images across the y faces: strain Ly reduced modulo
        Lx into [-Lx/2, Lx/2] (0 for the rectangular box)."""
        Lx, Ly = self.lengths[0], self.lengths[1]
        d = self.strain * Ly
        return float(d - Lx * np.round(d / Lx))

    @property
    def lattice(self) -> np.ndarray:
        """(3, 3) lattice vectors as rows [length]: the images of a point x are x + n @ lattice for
        integer triples n; the second row (delta, Ly, 0) carries the Lees-Edwards offset."""
        return self._lattice_with(self.offset)

    def _lattice_with(self, offset: float) -> np.ndarray:
        """The lattice rows with ``offset`` [length] in the y row (the reduced `offset`, or the
        unreduced strain Ly: the same lattice in another basis)."""
        A = np.diag(np.array(self.lengths, float))
        A[1, 0] = offset
        return A

    @property
    def reciprocal(self) -> np.ndarray:
        """(3, 3) reciprocal lattice vectors as rows [1/length], ``2 pi inv(lattice).T``, so that
        the wave vectors of the box's Fourier series are k = n @ reciprocal."""
        return 2.0 * np.pi * np.linalg.inv(self.lattice).T

    @property
    def volume(self) -> float:
        """Lx Ly Lz [length^3] (the shear does not change it)."""
        return float(np.prod(self.lengths))

    # -- geometry ----------------------------------------------------------------------------
    def minimum_image(self, d: np.ndarray) -> np.ndarray:
        """Separation vectors (..., 3) mapped to the Lees-Edwards minimum image: the y layer first
        (|dy| <= Ly/2, x shifted by the offset per layer), then z and x (|dz| <= Lz/2, |dx| <= Lx/2).
        Whenever an image is nearer than half the shortest length this is that image."""
        d = np.array(d, dtype=float)
        Lx, Ly, Lz = self.lengths
        ny = np.round(d[..., 1] / Ly)
        d[..., 1] -= ny * Ly
        d[..., 0] -= ny * self.offset
        d[..., 2] = minimum_image(d[..., 2], Lz)
        d[..., 0] = minimum_image(d[..., 0], Lx)
        return d

    def wrap(self, positions: np.ndarray) -> np.ndarray:
        """Positions (N, 3) wrapped into [0, Lx) x [0, Ly) x [0, Lz); a sphere taken across a y face
        moves in x by the offset (Lees-Edwards)."""
        p = np.array(positions, dtype=float)
        Lx, Ly, Lz = self.lengths
        ny = np.floor(p[:, 1] / Ly)
        p[:, 1] -= ny * Ly
        p[:, 0] -= ny * self.offset
        p[p[:, 1] >= Ly, 1] = 0.0  # round-off of a centre just below 0
        p[:, 2] = _wrapped(p[:, 2], Lz)
        p[:, 0] = _wrapped(p[:, 0], Lx)
        p[p[:, 0] >= Lx, 0] = 0.0
        p[p[:, 2] >= Lz, 2] = 0.0
        return p

    def same_image(self, d: np.ndarray, raw: np.ndarray, raw_new: np.ndarray, new: "PeriodicBox") -> np.ndarray:
        """The vectors of the same images in the box ``new`` (another strain): ``d`` (P, 3) are image
        vectors x_j - x_i + n @ lattice of raw differences ``raw`` (P, 3); returns raw_new plus the
        same translation carried with the shear to ``new``'s strain (used for the path of a pair over
        a step in which the lattice moves). The translations are taken on the unreduced lattice (the
        y row (gamma_t Ly, Ly, 0)), which moves continuously with the strain: the reduced `lattice`
        jumps by Lx when the offset wraps at gamma_t Ly = (k + 1/2) Lx, and its integers would then
        name another image."""
        n = np.round((np.asarray(d, float) - raw) @ np.linalg.inv(self._lattice_with(self.strain * self.lengths[1])))
        return np.asarray(raw_new, float) + n @ new._lattice_with(new.strain * new.lengths[1])

    def pairs(self, positions, radii, max_gap: float):
        """The near pairs of this box: (i, j, rvec, r, xi), ``rvec`` the vector from i to the image
        of j [length], ``xi`` the scaled gap (below ``max_gap``), i <= j.

        When every length is at least twice the search reach (2 a_max + max_gap a_max, enlarged by
        the factor 1 + |delta| / Ly of the shear), each pair has at most one image within reach and
        no sphere reaches its own: `pair_search` (cKDTree ``boxsize`` in all three directions, i < j)
        in the deformed coordinates x' = x - (delta / Ly) y, where the lattice is rectangular and a
        distance is at most 1 + |delta| / Ly times the true one; the true vectors are the minimum
        images. In a smaller box (a dense array of a few spheres per box) every image within reach
        is its own pair, ``rvec`` that image's vector: pairs (i, j, t) with i < j for all
        translations t, and a sphere with its own images (i = j) once per pair of translations +-t,
        so that a pair sum over the result is the sum over the distinct pairs of one box
        (`_image_pairs`)."""
        a = np.asarray(radii, float)
        amax = float(np.max(a))
        reach = (2.0 + max_gap) * amax
        tilt = self.offset / self.lengths[1]
        grow = 1.0 + abs(tilt)
        if min(self.lengths) < 2.0 * grow * reach:
            return self._image_pairs(np.asarray(positions, float), a, max_gap, reach)
        Lx, Ly, Lz = self.lengths
        if tilt == 0.0:
            return pair_search(positions, a, max_gap, Lx, Lz, period_y=Ly)
        p = self.wrap(positions)
        q = p.copy()
        q[:, 0] -= tilt * q[:, 1]
        i, j, _, _, _ = pair_search(q, a, grow * (2.0 + max_gap) - 2.0, Lx, Lz, period_y=Ly)
        return _gapped(i, j, self.minimum_image(p[j] - p[i]), a, max_gap)

    def _image_pairs(self, positions, radii, max_gap: float, reach: float):
        """All pairs (i, j, t) of sphere i and the image x_j + t of sphere j within ``reach``, i < j,
        or i = j with t in the half space of `pairs`; brute force over the translations (a small
        box, few spheres)."""
        p = self.wrap(positions)
        d = self.minimum_image(p[None, :, :] - p[:, None, :])  # x_j - x_i, |d| <= |(Lx, Ly, Lz)| / 2
        n = len(p)
        ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        far = reach + 0.5 * float(np.linalg.norm(self.lengths))  # n_k = (v - d) . b_k / (2 pi)
        rng = [np.arange(-k, k + 1) for k in
               (int(np.ceil(far * np.linalg.norm(b) / (2 * np.pi))) for b in self.reciprocal)]
        out = ([], [], [])
        for m in np.stack(np.meshgrid(*rng, indexing="ij"), axis=-1).reshape(-1, 3):
            first = next((int(c) for c in m if c != 0), 0)  # the half space: the first nonzero index > 0
            keep = (ii < jj) if first == 0 else ((ii < jj) | ((ii == jj) & (first > 0)))
            v = d + m @ self.lattice
            r = np.linalg.norm(v, axis=-1)
            sel = keep & (r <= reach)
            out[0].append(ii[sel])
            out[1].append(jj[sel])
            out[2].append(v[sel])
        i, j, rvec = (np.concatenate(x) for x in out)
        return _gapped(i.astype(np.int64), j.astype(np.int64), rvec.reshape(-1, 3), radii, max_gap)

    def wall_gaps(self, positions: np.ndarray, radii: np.ndarray) -> np.ndarray:
        """(N, 0): the box has no walls (so a check over the wall gaps of a cell finds none)."""
        return np.zeros((len(np.asarray(radii)), 0))

    def check_periods(self, radii, where: str = "PeriodicBox") -> None:
        """SceneError when a box length is not longer than a sphere diameter 2 a_max (a sphere
        would overlap its own periodic image)."""
        _check_lengths(zip(("Lx", "Ly", "Lz"), self.lengths), radii, where)

    def check_spheres(self, positions: np.ndarray, radii: np.ndarray, *, error=SceneError) -> None:
        """Raise ``error`` (SceneError for the input, OverlapError while stepping) for positions
        that are not (N, 3) finite numbers, radii that are not N positive finite numbers, a box
        not longer than a diameter, or two spheres that touch or overlap (minimum image)."""
        pos = np.asarray(positions, dtype=float)
        a = np.asarray(radii, dtype=float)
        if pos.ndim != 2 or pos.shape[1] != 3 or a.shape != (pos.shape[0],) or pos.shape[0] == 0:
            raise error(f"PeriodicBox: positions of shape {pos.shape} and radii of shape {a.shape}; expected "
                        "(N, 3) centres and (N,) radii, N >= 1")
        bad = np.nonzero(~np.isfinite(pos).all(axis=1))[0]
        if len(bad):
            raise error(f"sphere {int(bad[0])} has a non-finite centre {pos[bad[0]].tolist()} ({len(bad)} sphere(s) "
                        "in all); expected finite coordinates [a]: the configuration is broken")
        bad = np.nonzero(~(np.isfinite(a) & (a > 0)))[0]
        if len(bad):
            raise error(f"sphere {int(bad[0])} has radius {a[bad[0]]!r}; expected a positive finite radius [a]")
        self.check_periods(a)
        i, j, _, r, xi = self.pairs(pos, a, 1e-9)
        hit = np.nonzero(xi <= 0.0)[0]
        if len(hit):
            k = int(hit[0])
            raise error(f"spheres {i[k]} and {j[k]} touch or overlap: centre distance {r[k]:.6g} (minimum image) "
                        f"<= {a[i[k]] + a[j[k]]:.6g}, the sum of their radii ({len(hit)} pair(s) in all); move "
                        "them apart")
