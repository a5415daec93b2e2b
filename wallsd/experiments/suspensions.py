"""Start configurations of 3D suspensions between the walls y = 0 and y = H (issue 28) and in the
triply periodic box (issue 29).

The cell is periodic in x and z with periods (Lx, Lz) (the doubly periodic cell, ``[walls]
period = [Lx, Lz]``), or, for a slab of spheres in the x-periodic cell, periodic in x with the
centres in a slab |z| <= W/2 - a of stated thickness W (``[walls] period = Lx``, ``slab = W``).
The volume fraction is

    phi = sum_i (4/3) pi a_i^3 / (Lx H Lz)    (or / (Lx H W) for the slab)    [1].

`random_suspension` packs spheres at random with the machinery of the monolayer starts
(`wallsd.experiments.packings`, one place for each step): centres uniform in the box, the
soft-sphere overlap energy minimised by conjugate gradients with kicks (a direct quench, then, if
that jams, compressions from a dilute box shrunk in x and z alike in steps of at most 0.05 in
phi), then hard-sphere Monte Carlo sweeps. Random sequential addition jams near phi ~ 0.38; the
relaxation reaches 0.45 at H = 10 a in a few seconds (tests/unit/test_suspensions.py), well below
the random close packing of the confined spheres. `layered_suspension` stacks hexagonal layers
parallel to the walls, each shifted in its plane at random.

In the box (`wallsd.geometry.PeriodicBox`, no walls) the fraction is phi = sum_i (4/3) pi a_i^3 /
(Lx Ly Lz); `random_box_suspension` packs with the same machinery, asked of the box (its minimum
image, wrap and pairs; no bounded coordinate; compressions shrink x, y and z alike), and reaches
0.45 with 100 spheres in under a second (tests/unit/test_box_suspensions.py);
`box_suspension_scene` makes the scene of a ``[box]`` table in simple shear. The unbounded
monolayer (``[box] monolayer = true``, `wallsd.scene.box`) starts from `random_box_monolayer`: the
same machinery in the plane of shear (x and y periodic, z = 0), at an area fraction phi_A =
sum_i pi a_i^2 / (Lx Ly); `box_monolayer_scene` is its scene.

Everything is drawn from ``numpy.random.default_rng(seed)``: the result is a deterministic
function of the arguments.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import array, number
from ..errors import SceneError
from ..geometry import PeriodicBox, SlitCell
from ..scene import Scene
from .packings import HEX_PACKING, _MARGIN, _WALL_MARGIN, _embed, _hard_sphere_mc, _pack, _radii, _verify

__all__ = ["FCC_PACKING", "random_suspension", "layered_suspension", "suspension_scene", "random_box_suspension",
           "box_suspension_scene", "random_box_monolayer", "box_monolayer_scene"]

#: Densest packing of equal spheres, pi / (3 sqrt 2) = 0.7405 [1].
FCC_PACKING = math.pi / (3.0 * math.sqrt(2.0))


def _lengths(value, k: int, where: str) -> list:
    v = array(value, (k,), where)
    if not (np.isfinite(v).all() and (v > 0).all()):
        word = {2: "two", 3: "three"}[k]
        raise SceneError(f"{where}: expected {word} positive lengths [a], got {v.tolist()}; give {word} finite "
                         "numbers > 0")
    return [float(x) for x in v]


def _spheres(what, phi, named, fixed, n, radius, polydisperse, min_gap, dim=3):
    """The spheres and the cell of a random start: ``n`` (from ``phi`` and the requested lengths
    when None), the radii, and the lengths ``named`` [(name, L), ...] (the periodic ones and a slab
    thickness) scaled by one factor so that ``sum (4/3) pi a^3 / (prod L x fixed) = phi`` exactly
    (``fixed``: H between the walls, 1 in the box); with ``dim = 2`` the area fraction of a layer,
    ``sum pi a^2 / prod L``. SceneError for a fraction not below close packing (of spheres, or of
    disks in a layer; also with the spheres grown by min_gap / 2) or a scaled length shorter than
    2 (2 a_max + min_gap) (minimum-image pairs), naming the number of spheres that would do."""
    measure, limit, kind = ((lambda r: 4.0 / 3.0 * math.pi * r**3), FCC_PACKING, "spheres") if dim == 3 else \
        ((lambda r: math.pi * r**2), HEX_PACKING, "disks")
    phi = number(phi, f"{what}: phi", positive=True)
    min_gap = number(min_gap, f"{what}: min_gap", nonneg=True)
    if phi >= limit:
        raise SceneError(f"{what}: phi = {phi:g} is not below the close packing of {kind} {limit:.4f}; "
                         "request a lower phi")
    names = [k for k, _ in named]
    L = np.array([x for _, x in named], float)
    V0 = float(np.prod(L)) * fixed
    if n is None and np.ndim(radius) > 0:
        n = len(np.ravel(radius))
    elif n is None:
        v_mean = float(np.mean(measure(_radii(1000, radius, polydisperse, what))))
        n = max(1, int(round(phi * V0 / v_mean)))
    n = number(n, f"{what}: n", integer=True, positive=True)
    if np.ndim(radius) > 0 and np.size(radius) != n:
        raise SceneError(f"{what}: n = {n} disagrees with the {np.size(radius)} radii given; pass n=None (the count "
                         "follows from the radii) or one radius per sphere")
    radii = _radii(n, radius, polydisperse, what)
    vol = float(np.sum(measure(radii)))
    L = L * (vol / phi / V0) ** (1.0 / len(L))
    amax = float(radii.max())
    eff = float(np.sum(measure(radii + 0.5 * min_gap))) / (float(np.prod(L)) * fixed)
    if eff >= limit:
        raise SceneError(f"{what}: phi = {phi:g} with the spheres grown by min_gap / 2 = {0.5 * min_gap:g} is "
                         f"{eff:.6g}, not below the close packing of {kind} {limit:.4f}; lower phi or min_gap")
    need = 2.0 * (2.0 * amax + min_gap)
    k = int(np.argmin(L))
    if L[k] < need:
        more = math.ceil(n * (need / L[k]) ** len(L))
        raise SceneError(f"{what}: {names[k]} = {L[k]:.6g} (after scaling to phi = {phi:g} with n = {n}) is shorter "
                         f"than 2 (2 a_max + min_gap) = {need:.6g}, so a sphere could meet two images of another; "
                         f"use more spheres (n >= {more} at these length ratios) or longer requested lengths")
    return n, radii, [float(x) for x in L]


def random_suspension(phi, height, periods, *, n=None, radius=1.0, polydisperse=None, z_periodic=True,
                      min_gap=1e-2, wall_gap=1e-2, mc_sweeps=50, seed=0):
    """Random non-overlapping 3D suspension at volume fraction ``phi`` between the walls.

    Parameters
    ----------
    phi : float [1]
        Volume fraction ``sum (4/3) pi a_i^3 / (Lx H Lz)`` (Lz: the slab thickness W when
        ``z_periodic`` is False); reached to round-off.
    height : float [length]
        H (walls at y = 0 and y = H).
    periods : (Lx, Lz) [length]
        The requested periods (with ``z_periodic=False``: Lx and the slab thickness W). The
        number of spheres is ``round(phi Lx H Lz / v)`` (v the mean sphere volume) unless ``n`` is
        given, and both lengths are then scaled by one factor (their ratio kept) so that the
        fraction is exactly ``phi``: the returned periods are the cell's.
    n : int or None
        The number of spheres (None: from ``phi`` and ``periods``).
    radius, polydisperse : as for `wallsd.experiments.packings.random_monolayer`
    z_periodic : bool
        True: the cell periodic in x and z, centres 0 <= z < Lz. False: the x-periodic cell with
        the centres in the slab |z| <= W/2 - a_i (every sphere inside it; give ``[walls] slab = W``).
    min_gap : float [length]
        Smallest surface gap of any pair, minimum image in x (and z).
    wall_gap : float [length]
        Smallest sphere-wall gap.
    mc_sweeps : int
        Hard-sphere Monte Carlo sweeps (n trial moves each) after the relaxation; 0 skips them.
    seed : int

    Returns
    -------
    positions : (n, 3) float [length]
        x in [0, Lx), z in [0, Lz) (periodic) or |z| <= W/2 - a (slab).
    radii : (n,) float [length]
    periods : (Lx, Lz) tuple of float [length]
        The cell's periods ((Lx, W) for the slab).

    Raises
    ------
    SceneError
        Bad arguments; a fraction not below the close packing of spheres; a cell too narrow for
        the spheres or too short for minimum-image pairs (a period < 2 (2 a_max + min_gap)); a
        fraction the relaxation could not reach (jammed).
    """
    what = "random_suspension"
    H = number(height, f"{what}: height", positive=True)
    Lx, Lz = _lengths(periods, 2, f"{what}: periods (Lx, Lz)")
    wall_gap = number(wall_gap, f"{what}: wall_gap", nonneg=True)
    mc_sweeps = number(mc_sweeps, f"{what}: mc_sweeps", integer=True, nonneg=True)
    if not isinstance(z_periodic, bool):
        raise SceneError(f"{what}: z_periodic: expected true or false, got {z_periodic!r}")
    n, radii, (Lx, Lz) = _spheres(what, phi, (("Lx", Lx), ("Lz" if z_periodic else "W", Lz)), H, n, radius,
                                  polydisperse, min_gap)
    amax, amin = float(radii.max()), float(radii.min())
    if H <= 2.0 * (amax + wall_gap):
        raise SceneError(f"{what}: height {H:g} leaves no room for a sphere of radius {amax:g} with wall gap "
                         f"{wall_gap:g} (need H > {2 * (amax + wall_gap):g}); widen the cell")
    cell = SlitCell(H, Lx, Lz if z_periodic else None)
    bounds = [(1, radii + wall_gap + _WALL_MARGIN, H - radii - wall_gap - _WALL_MARGIN)]
    if not z_periodic:
        bounds.append((2, radii - 0.5 * Lz + _WALL_MARGIN, 0.5 * Lz - radii - _WALL_MARGIN))
    rng = np.random.default_rng(seed)
    v, ok, worst = _pack(rng, radii, cell, tuple(bounds), min_gap + _MARGIN * amin, float(phi), min_gap)
    if not ok:
        raise SceneError(f"{what}: could not reach phi = {phi:.6g} with n = {n}, H = {H:g}, periods ({Lx:.6g}, "
                         f"{Lz:.6g}), min_gap = {min_gap:g}, wall_gap = {wall_gap:g}: the relaxation jammed (best "
                         f"smallest gap {worst:.3g}, expected >= {min_gap:g}); lower phi or min_gap, or widen the cell")
    if mc_sweeps:
        v = _hard_sphere_mc(rng, v, radii, cell, tuple(bounds), min_gap, mc_sweeps)
    positions = cell.wrap(_embed(v))
    _verify(positions, radii, cell, min_gap, wall_gap, what)
    return positions, radii, (Lx, Lz)


def layered_suspension(layers, height, shape, *, spacing=None, radius=1.0, min_gap=1e-2, wall_gap=1e-2, seed=0):
    """Hexagonal layers of spheres parallel to the walls, in the cell periodic in x and z.

    Each layer is a triangular lattice of nearest-neighbour distance d in the plane y = y_k: ``nz``
    rows along z (row spacing d sqrt(3)/2, odd rows shifted by d/2 along x) of ``nx`` spheres
    (spacing d along x), so the periods are ``Lx = nx d`` and ``Lz = nz d sqrt(3) / 2`` (nz even).
    Every layer is shifted in its plane by its own uniform random vector (0 <= s_x < Lx,
    0 <= s_z < Lz).

    Parameters
    ----------
    layers : int or sequence of float [length]
        The number of layers K, placed at ``y_k = lo + (k + 1/2) (hi - lo) / K`` with ``lo = a +
        wall_gap``, ``hi = H - a - wall_gap`` (equal spacing, half a spacing from the extreme
        centre positions), or the layer heights y_k themselves.
    height : float [length]
        H.
    shape : (nx, nz) ints
        Spheres per row and rows per layer (nz even, nx >= 2, nz >= 2).
    spacing : float or None [length]
        d; None: 2.2 a. At least 2 a + min_gap.
    radius : float [length]
    min_gap, wall_gap : float [length]
        Smallest pair and wall gaps; neighbouring layers must be at least 2 a + min_gap apart (so
        that no shift can make them overlap).
    seed : int

    Returns
    -------
    positions : (K nx nz, 3) float [length], layer by layer, x in [0, Lx), z in [0, Lz)
    radii : (K nx nz,) float [length]
    periods : (Lx, Lz) tuple of float [length]
    """
    what = "layered_suspension"
    H = number(height, f"{what}: height", positive=True)
    a = number(radius, f"{what}: radius", positive=True)
    min_gap = number(min_gap, f"{what}: min_gap", nonneg=True)
    wall_gap = number(wall_gap, f"{what}: wall_gap", nonneg=True)
    sh = array(shape, (2,), f"{what}: shape (nx, nz)")
    nx, nz = (number(float(v), f"{what}: shape (nx, nz)", integer=True, positive=True) for v in sh)
    if nx < 2 or nz < 2 or nz % 2:
        raise SceneError(f"{what}: shape (nx, nz) = ({nx}, {nz}): expected nx >= 2 and an even nz >= 2 (a "
                         "triangular lattice is periodic over an even number of rows)")
    d = 2.2 * a if spacing is None else number(spacing, f"{what}: spacing", positive=True)
    if d < 2.0 * a + min_gap:
        raise SceneError(f"{what}: spacing {d:g} < 2 a + min_gap = {2 * a + min_gap:g}: neighbours in a layer would "
                         "overlap; enlarge the spacing")
    lo, hi = a + wall_gap, H - a - wall_gap
    if np.ndim(layers) == 0:
        K = number(layers, f"{what}: layers", integer=True, positive=True)
        y = lo + (np.arange(K) + 0.5) * (hi - lo) / K
    else:
        y = np.sort(array(layers, (-1,), f"{what}: layers (heights)"))
        if len(y) == 0:
            raise SceneError(f"{what}: layers: expected a number of layers or their heights, got an empty list")
    if y[0] < lo or y[-1] > hi:
        raise SceneError(f"{what}: layer heights {y.min():.6g} .. {y.max():.6g} leave the range a + wall_gap = "
                         f"{lo:g} .. H - a - wall_gap = {hi:g}; use fewer layers or a taller cell")
    if len(y) > 1 and np.diff(y).min() < 2.0 * a + min_gap:
        raise SceneError(f"{what}: neighbouring layers {np.diff(y).min():.6g} apart, less than 2 a + min_gap = "
                         f"{2 * a + min_gap:g}; use fewer layers or a taller cell")
    Lx, Lz = nx * d, nz * d * math.sqrt(3.0) / 2.0
    i, k = np.meshgrid(np.arange(nx), np.arange(nz), indexing="ij")
    site = np.column_stack([((i + 0.5 * (k % 2)) * d).ravel(), (k * d * math.sqrt(3.0) / 2.0).ravel()])
    rng = np.random.default_rng(seed)
    shift = rng.uniform(0.0, 1.0, (len(y), 2)) * [Lx, Lz]
    pos = np.concatenate([np.column_stack([site[:, 0] + sx, np.full(len(site), yk), site[:, 1] + sz])
                          for yk, (sx, sz) in zip(y, shift)])
    cell = SlitCell(H, Lx, Lz)
    pos = cell.wrap(pos)
    radii = np.full(len(pos), a)
    _verify(pos, radii, cell, min_gap, wall_gap, what)
    return pos, radii, (Lx, Lz)


def suspension_scene(phi, height, periods, *, start="random", wall_speed=1.0, lubrication=True, seed=0,
                     name=None, **start_options) -> Scene:
    """The scene of a 3D suspension in the cell periodic in x and z, sheared by the top wall.

    ``start = "random"``: `random_suspension` (``phi``, ``height``, ``periods`` and
    ``start_options`` passed on); ``"layered"``: `layered_suspension` (``start_options`` its
    ``layers``, ``shape`` and keywords; ``phi`` must be None, it follows from the lattice). The
    walls are ``[walls] period = [Lx, Lz]`` with ``top_velocity = (wall_speed, 0, 0)``. The scene
    is checked like any other; its model runs the dense route of the doubly periodic walls
    (`wallsd.walls.xzslit`, issue 28).
    """
    if start == "random":
        pos, radii, (Lx, Lz) = random_suspension(phi, height, periods, seed=seed, **start_options)
    elif start == "layered":
        if phi is not None or periods is not None:
            raise SceneError("suspension_scene: start = 'layered' takes its periods and phi from the lattice "
                             "(layers, shape, spacing); pass phi=None and periods=None")
        opts = dict(start_options)
        try:
            layers, shape = opts.pop("layers"), opts.pop("shape")
        except KeyError as exc:
            raise SceneError(f"suspension_scene: start = 'layered' needs {exc.args[0]!r} (see layered_suspension)") from None
        pos, radii, (Lx, Lz) = layered_suspension(layers, height, shape, seed=seed, **opts)
    else:
        raise SceneError(f"suspension_scene: start: expected 'random' or 'layered', got {start!r}")
    got = 4.0 / 3.0 * math.pi * float(np.sum(radii**3)) / (Lx * float(height) * Lz)
    d = {"name": name or f"suspension {start} phi={got:.4g} H={float(height):g} seed={seed}",
         "spheres": {"positions": pos.tolist(), "radii": radii.tolist()},
         "walls": {"height": float(height), "period": [Lx, Lz], "top_velocity": [float(wall_speed), 0.0, 0.0]}}
    if lubrication:
        d["lubrication"] = {"cutoff": 2.0}
    return Scene.from_dict(d)


def random_box_suspension(phi, lengths, *, n=None, radius=1.0, polydisperse=None, min_gap=1e-2, mc_sweeps=50,
                          seed=0):
    """Random non-overlapping suspension at volume fraction ``phi`` in the triply periodic box.

    The same machinery as `random_suspension` (`wallsd.experiments.packings`: a soft-sphere quench
    with kicks, compressions of x, y and z alike if it jams, hard-sphere Monte Carlo), asked of the
    cell `wallsd.geometry.PeriodicBox` (minimum image, wrap, pairs) with no bounded coordinate:
    there are no walls.

    Parameters
    ----------
    phi : float [1]
        Volume fraction ``sum (4/3) pi a_i^3 / (Lx Ly Lz)``; reached to round-off.
    lengths : (Lx, Ly, Lz) [length]
        The requested box. The number of spheres is ``round(phi Lx Ly Lz / v)`` (v the mean sphere
        volume) unless ``n`` is given; the three lengths are then scaled by one factor (their
        ratios kept) so that the fraction is exactly ``phi``: the returned lengths are the box's.
    n : int or None
        The number of spheres (None: from ``phi`` and ``lengths``).
    radius, polydisperse : as for `wallsd.experiments.packings.random_monolayer`
    min_gap : float [length]
        Smallest surface gap of any pair, minimum image (the returned gaps are also > 0).
    mc_sweeps : int
        Hard-sphere Monte Carlo sweeps (n trial moves each) after the relaxation; 0 skips them.
    seed : int
        Seed of ``numpy.random.default_rng``: the result is a deterministic function of the arguments.

    Returns
    -------
    positions : (n, 3) float [length], wrapped into [0, Lx) x [0, Ly) x [0, Lz)
    radii : (n,) float [length]
    lengths : (Lx, Ly, Lz) tuple of float [length]

    Raises
    ------
    SceneError
        Bad arguments; a fraction not below the close packing of spheres (also with the spheres
        grown by min_gap / 2); a box length, after scaling, shorter than 2 (2 a_max + min_gap) (a
        sphere could meet two images of another: use more spheres); a fraction the relaxation
        could not reach (jammed).

    Examples
    --------
    >>> pos, radii, L = random_box_suspension(0.3, (10.0, 10.0, 10.0), seed=1)   # 72 spheres
    """
    what = "random_box_suspension"
    L0 = _lengths(lengths, 3, f"{what}: lengths (Lx, Ly, Lz)")
    mc_sweeps = number(mc_sweeps, f"{what}: mc_sweeps", integer=True, nonneg=True)
    seed = number(seed, f"{what}: seed", integer=True, nonneg=True)
    n, radii, L = _spheres(what, phi, tuple(zip(("Lx", "Ly", "Lz"), L0)), 1.0, n, radius, polydisperse, min_gap)
    phi, min_gap = float(phi), float(min_gap)
    box = PeriodicBox(tuple(L))
    rng = np.random.default_rng(seed)
    v, ok, worst = _pack(rng, radii, box, (), min_gap + _MARGIN * float(radii.min()), phi, min_gap)
    if not ok:
        raise SceneError(f"{what}: could not reach phi = {phi:.6g} with n = {n} in the box ({L[0]:.6g}, {L[1]:.6g}, "
                         f"{L[2]:.6g}), min_gap = {min_gap:g}: the relaxation jammed (best smallest gap {worst:.3g}, "
                         f"expected >= {min_gap:g}); lower phi or min_gap")
    if mc_sweeps:
        v = _hard_sphere_mc(rng, v, radii, box, (), min_gap, mc_sweeps)
    positions = box.wrap(v)
    _verify(positions, radii, box, min_gap, 0.0, what)
    return positions, radii, box.lengths


def box_suspension_scene(phi, lengths, *, shear_rate=1.0, lubrication=True, seed=0, repulsion=None, name=None,
                         **start_options) -> Scene:
    """The scene of a random suspension in the triply periodic box, sheared at ``shear_rate``.

    The start is `random_box_suspension` (``phi``, ``lengths``, ``seed`` and ``start_options``:
    ``n``, ``radius``, ``polydisperse``, ``min_gap``, ``mc_sweeps``); the scene has ``[box]
    lengths`` (the scaled box) and ``shear_rate`` (u = shear_rate y e_x, the Lees-Edwards lattice
    of a run), pair lubrication with cutoff 2 when ``lubrication`` (there are no walls), and the
    short-range repulsion ``[interparticle]`` of ``repulsion = (F0, tau)`` (None or "none": no
    repulsion). Checked like any other scene.
    """
    pos, radii, L = random_box_suspension(phi, lengths, seed=seed, **start_options)
    got = 4.0 / 3.0 * math.pi * float(np.sum(radii**3)) / float(np.prod(L))
    d = _box_scene_dict(pos, radii, L, shear_rate, lubrication, repulsion, "box_suspension_scene")
    d["name"] = name or f"box suspension phi={got:.4g} N={len(radii)} seed={seed}"
    return Scene.from_dict(d)


def _box_scene_dict(pos, radii, L, shear_rate, lubrication, repulsion, what) -> dict:
    """The scene dict of a start in the box: spheres, ``[box]`` in simple shear, lubrication
    (cutoff 2) when ``lubrication``, the repulsion ``(F0, tau)`` (None or "none": without)."""
    if isinstance(repulsion, str):
        if repulsion != "none":
            raise SceneError(f"{what}: repulsion: expected (F0, tau), None or 'none', got {repulsion!r}")
        repulsion = None
    if not isinstance(lubrication, bool):
        raise SceneError(f"{what}: lubrication: expected true or false, got {lubrication!r}")
    d = {"spheres": {"positions": pos.tolist(), "radii": radii.tolist()},
         "box": {"lengths": list(L), "shear_rate": number(shear_rate, f"{what}: shear_rate")}}
    if lubrication:
        d["lubrication"] = {"cutoff": 2.0}
    if repulsion is not None:
        F0, tau = (float(x) for x in array(repulsion, (2,), f"{what}: repulsion (F0, tau)"))
        d["interparticle"] = {"kind": "repulsion", "F0": F0, "tau": tau, "walls": False}
    return d


class _Plane:
    """The x-y plane of a box (the cell the packing asks for a monolayer in it): x and y periodic
    with the box's Lees-Edwards minimum image, z neither periodic nor bounded (the centres share it)."""

    def __init__(self, box: PeriodicBox):
        self.box = box
        self.axis_periods = (box.lengths[0], box.lengths[1], None)

    def scaled(self, factor: float) -> "_Plane":
        Lx, Ly, Lz = self.box.lengths
        return _Plane(PeriodicBox((Lx * factor, Ly * factor, Lz), self.box.strain))

    def minimum_image(self, d):
        return self.box.minimum_image(d)

    def pairs(self, positions, radii, max_gap: float):
        return self.box.pairs(positions, radii, max_gap)

    def wall_gaps(self, positions, radii):
        return self.box.wall_gaps(positions, radii)


def random_box_monolayer(phi_area, lengths, *, n=None, radius=1.0, polydisperse=None, min_gap=1e-2, mc_sweeps=50,
                         lz_factor=3.0, seed=0):
    """Random non-overlapping monolayer at area fraction ``phi_area`` in the plane of shear of a
    ``monolayer`` box (`wallsd.scene.box`): x and y periodic, all centres at z = 0 (so that the mirror
    reduction of ``[numerics] symmetry = "auto"`` applies: 6 unknowns per sphere instead of 11).

    The machinery of `wallsd.experiments.packings.random_monolayer` (a soft-disk quench with kicks,
    compressions of x and y alike if it jams, hard-disk Monte Carlo) asked of the box's plane.

    Parameters
    ----------
    phi_area : float [1]
        Area fraction ``sum pi a_i^2 / (Lx Ly)``; reached to round-off.
    lengths : (Lx, Ly) [length]
        The requested plane; n = round(phi_area Lx Ly / (pi a^2)) unless ``n`` is given; both
        lengths are then scaled by one factor (their ratio kept) so that the fraction is exact.
    n, radius, polydisperse, min_gap, mc_sweeps, seed : as for `random_box_suspension`
    lz_factor : float [1]
        Lz = lz_factor max(Lx, Ly), at least `wallsd.scene.box.MONOLAYER_LZ` (2).

    Returns
    -------
    positions : (n, 3) float [length], x in [0, Lx), y in [0, Ly), z = 0
    radii : (n,) float [length]
    lengths : (Lx, Ly, Lz) tuple of float [length], the box of the scene

    Examples
    --------
    >>> pos, radii, L = random_box_monolayer(0.4, (14.0, 14.0), seed=1)   # 25 spheres, L = 14.01, Lz = 42.04
    """
    from ..scene.box import MONOLAYER_LZ

    what = "random_box_monolayer"
    L0 = _lengths(lengths, 2, f"{what}: lengths (Lx, Ly)")
    mc_sweeps = number(mc_sweeps, f"{what}: mc_sweeps", integer=True, nonneg=True)
    seed = number(seed, f"{what}: seed", integer=True, nonneg=True)
    lz_factor = number(lz_factor, f"{what}: lz_factor", positive=True)
    if lz_factor < MONOLAYER_LZ:
        raise SceneError(f"{what}: lz_factor = {lz_factor:g}: expected >= {MONOLAYER_LZ:g} (the images of the layer "
                         "across z would couple; wallsd.scene.box)")
    n, radii, (Lx, Ly) = _spheres(what, phi_area, tuple(zip(("Lx", "Ly"), L0)), 1.0, n, radius, polydisperse, min_gap,
                                  dim=2)
    phi, min_gap = float(phi_area), float(min_gap)
    box = PeriodicBox((Lx, Ly, lz_factor * max(Lx, Ly)))
    plane = _Plane(box)
    rng = np.random.default_rng(seed)
    v, ok, worst = _pack(rng, radii, plane, (), min_gap + _MARGIN * float(radii.min()), phi, min_gap)
    if not ok:
        raise SceneError(f"{what}: could not reach phi_area = {phi:.6g} with n = {n} in the plane ({Lx:.6g}, {Ly:.6g}), "
                         f"min_gap = {min_gap:g}: the relaxation jammed (best smallest gap {worst:.3g}); lower phi_area "
                         "or min_gap")
    if mc_sweeps:
        v = _hard_sphere_mc(rng, v, radii, plane, (), min_gap, mc_sweeps)
    positions = box.wrap(_embed(v))
    positions[:, 2] = 0.0
    _verify(positions, radii, box, min_gap, 0.0, what)
    return positions, radii, box.lengths


def box_monolayer_scene(phi_area, lengths, *, shear_rate=1.0, lubrication=True, seed=0, repulsion=None, name=None,
                        **start_options) -> Scene:
    """The scene of the unbounded monolayer (``[box] monolayer = true``) sheared in its plane at
    ``shear_rate``: the start `random_box_monolayer` (``phi_area``, ``lengths`` (Lx, Ly), ``seed``,
    ``start_options``: ``n``, ``radius``, ``polydisperse``, ``min_gap``, ``mc_sweeps``,
    ``lz_factor``); lubrication and ``repulsion = (F0, tau)`` as `box_suspension_scene`."""
    pos, radii, L = random_box_monolayer(phi_area, lengths, seed=seed, **start_options)
    got = math.pi * float(np.sum(radii**2)) / (L[0] * L[1])
    d = _box_scene_dict(pos, radii, L, shear_rate, lubrication, repulsion, "box_monolayer_scene")
    d["box"]["monolayer"] = True
    d["name"] = name or f"box monolayer phi_A={got:.4g} N={len(radii)} seed={seed}"
    return Scene.from_dict(d)
