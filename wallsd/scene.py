"""What to simulate: frozen dataclasses and a strict loader for TOML files and dicts.

A scene is data only. Optional physics is ``None`` (off) unless the scene asks for it;
unknown keys are errors with a "did you mean" hint; every array is checked for shape and
finiteness, radii for positivity, spheres for overlap.

Reduced units throughout (see ARCHITECTURE.md): reference radius a = 1, viscosity mu = 1.

TOML layout (all tables except ``[spheres]`` optional)::

    name = "two spheres"

    [spheres]
    positions = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]   # (N, 3) [length]
    radii = [1.0, 1.0]            # (N,) [length]; or `radius = 1.0` for all
    forces = [[0, 0, 0], ...]     # (N, 3) external force on each sphere [force]; default 0
    torques = [[0, 0, 0], ...]    # (N, 3) external torque [force length]; default 0
    fixed = [1]                   # indices of spheres whose motion is prescribed
    velocities = [[...], ...]     # (N, 3) prescribed velocity, used for fixed spheres only
    angular_velocities = [...]    # (N, 3) prescribed rotation, fixed spheres only

    [flow]                        # imposed linear flow u(x) = G . x; give ONE of:
    shear_rate = 1.0              #   simple shear u = shear_rate * y e_x  [1/time]
    gradient = [[0,1,0],[0,0,0],[0,0,0]]   # G_ij = du_i/dx_j, trace-free
    strain = [[...]]              #   or E (symmetric, trace-free) and ...
    vorticity = [0, 0, -1]        #   ... vorticity w = curl u (Omega_inf = w/2)

    [interparticle]               # off unless present
    kind = "repulsion"            # F = F0 tau exp(-tau xi) / (1 - exp(-tau xi)), xi = gap / a_mean
    F0 = 1.0
    tau = 227.0

    [lubrication]                 # off unless present
    cutoff = 2.0                  # pairs with gap / a_mean < cutoff get near-field corrections

    [numerics]
    level = "FTS"                 # or "FT" (a lower-accuracy SD level: no stresslets)
    symmetry = "auto"             # "auto" | "none" | "monolayer"

    [run]
    dt = 0.05                     # [time]
    steps = 100
    output = "run.h5"
    output_every = 1
"""

from __future__ import annotations

import tomllib
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from ._validate import array, check_keys, choice, number
from .errors import OverlapError, SceneError

__all__ = [
    "Spheres",
    "Flow",
    "Repulsion",
    "Lubrication",
    "Numerics",
    "Run",
    "Scene",
    "load_scene",
]

#: Relative tolerance used to decide that a coordinate is exactly on the symmetry plane.
PLANE_TOL = 1e-12


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------
def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a




def check_overlaps(positions: np.ndarray, radii: np.ndarray, *, what="spheres") -> None:
    """Raise SceneError naming the first pair of spheres that overlap or touch (gap <= 0)."""
    n = len(radii)
    if n < 2:
        return
    from scipy.spatial import cKDTree

    tree = cKDTree(positions)
    pairs = tree.query_pairs(2.0 * float(radii.max()), output_type="ndarray")
    if len(pairs) == 0:
        return
    i, j = pairs[:, 0], pairs[:, 1]
    gap = np.linalg.norm(positions[i] - positions[j], axis=1) - radii[i] - radii[j]
    bad = np.nonzero(gap <= 0.0)[0]
    if len(bad):
        k = bad[np.argmin(gap[bad])]
        a, b = sorted((int(i[k]), int(j[k])))
        raise SceneError(
            f"{what} {a} and {b} overlap: centre distance "
            f"{gap[k] + radii[a] + radii[b]:.6g} <= sum of radii {radii[a] + radii[b]:.6g} "
            f"(gap {gap[k]:.3g}); move them apart ({len(bad)} overlapping pair(s) in all)"
        )


# --------------------------------------------------------------------------------------
# dataclasses
# --------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Spheres:
    """Rigid spheres.

    Attributes
    ----------
    positions : (N, 3) float [length]
    radii : (N,) float [length]
    forces : (N, 3) float [force], external (non-hydrodynamic) force on each sphere
    torques : (N, 3) float [force length], external torque on each sphere
    fixed : (N,) bool, True where the sphere's velocity is prescribed (a fixed sphere's force
        and torque are outputs)
    velocities : (N, 3) float [velocity], prescribed velocity of fixed spheres (0 elsewhere)
    angular_velocities : (N, 3) float [1/time], prescribed rotation of fixed spheres

    Prescribed motion is absolute (lab frame), also between walls: a sphere held at rest has
    velocity 0 whatever the walls do; one riding on the top wall has ``top_velocity``. It is kept
    for the whole run (a y component eventually carries the sphere into a wall: the run stops
    there with an OverlapError naming it).
    """

    positions: np.ndarray
    radii: np.ndarray
    forces: np.ndarray = None
    torques: np.ndarray = None
    fixed: np.ndarray = None
    velocities: np.ndarray = None
    angular_velocities: np.ndarray = None

    def __post_init__(self):
        pos = array(self.positions, (-1, 3), "[spheres] positions")
        n = len(pos)
        if n == 0:
            raise SceneError("[spheres] positions: the scene has no spheres; give at least one")
        radii = array(self.radii, (n,), "[spheres] radii")
        if (radii <= 0).any():
            i = int(np.argmin(radii))
            raise SceneError(f"[spheres] radii: sphere {i} has radius {radii[i]}; radii must be > 0")
        object.__setattr__(self, "positions", _frozen(pos))
        object.__setattr__(self, "radii", _frozen(radii))
        for name in ("forces", "torques", "velocities", "angular_velocities"):
            val = getattr(self, name)
            val = np.zeros((n, 3)) if val is None else array(val, (n, 3), f"[spheres] {name}")
            object.__setattr__(self, name, _frozen(val))
        fixed = self.fixed
        if fixed is None:
            fixed = np.zeros(n, dtype=bool)
        else:
            fixed = np.asarray(fixed)
            if fixed.dtype != bool or fixed.shape != (n,):
                raise SceneError(
                    f"[spheres] fixed: expected a boolean mask of shape ({n},) "
                    f"(the TOML loader takes a list of sphere indices), got {fixed.dtype} {fixed.shape}"
                )
        fixed = np.array(fixed, dtype=bool)
        fixed.setflags(write=False)
        object.__setattr__(self, "fixed", fixed)
        free = ~fixed
        for name in ("velocities", "angular_velocities"):
            val = getattr(self, name)
            bad = np.nonzero(free & (np.abs(val).sum(axis=1) > 0))[0]
            if len(bad):
                raise SceneError(
                    f"[spheres] {name}: sphere {int(bad[0])} is not fixed but has a prescribed "
                    f"{name[:-3]}y {val[bad[0]].tolist()}; list it in `fixed` or remove the value"
                )
        for name in ("forces", "torques"):
            val = getattr(self, name)
            bad = np.nonzero(fixed & (np.abs(val).sum(axis=1) > 0))[0]
            if len(bad):
                raise SceneError(
                    f"[spheres] {name}: sphere {int(bad[0])} is fixed (its motion is prescribed, "
                    f"so its {name[:-1]} is an output) but has an external {name[:-1]} "
                    f"{val[bad[0]].tolist()}; remove one of the two"
                )
        check_overlaps(self.positions, self.radii)

    @property
    def n(self) -> int:
        return len(self.radii)


@dataclass(frozen=True, eq=False)
class Flow:
    """Imposed linear flow ``u_inf(x) = gradient . x``.

    Attributes
    ----------
    gradient : (3, 3) float [1/time], ``G_ij = du_i/dx_j``, trace-free
    """

    gradient: np.ndarray = None

    def __post_init__(self):
        g = np.zeros((3, 3)) if self.gradient is None else array(self.gradient, (3, 3), "[flow] gradient")
        scale = max(np.abs(g).max(), 1e-300)
        if abs(np.trace(g)) > 1e-12 * scale:
            raise SceneError(
                f"[flow] gradient: trace is {np.trace(g):.3g}; an incompressible flow needs a "
                f"trace-free velocity gradient"
            )
        object.__setattr__(self, "gradient", _frozen(g))

    @classmethod
    def simple_shear(cls, shear_rate: float) -> "Flow":
        """``u = shear_rate * y e_x`` (x flow, y gradient, z vorticity)."""
        g = np.zeros((3, 3))
        g[0, 1] = shear_rate
        return cls(gradient=g)

    @property
    def strain(self) -> np.ndarray:
        """Rate of strain E = (G + G^T)/2, (3, 3) [1/time]."""
        return 0.5 * (self.gradient + self.gradient.T)

    @property
    def rotation(self) -> np.ndarray:
        """Angular velocity of the ambient fluid Omega_inf = curl(u)/2, (3,) [1/time]."""
        g = self.gradient
        return 0.5 * np.array([g[2, 1] - g[1, 2], g[0, 2] - g[2, 0], g[1, 0] - g[0, 1]])

    def velocity(self, x: np.ndarray) -> np.ndarray:
        """Ambient velocity at points x (..., 3) [velocity]."""
        return np.asarray(x) @ self.gradient.T

    @property
    def is_zero(self) -> bool:
        return not np.any(self.gradient)


@dataclass(frozen=True)
class Repulsion:
    """Short-range repulsion ``F0 tau exp(-tau xi) / (1 - exp(-tau xi))`` along the line of
    centres, ``xi = gap / a_mean`` with ``a_mean = (a_i + a_j)/2`` (Brady & Bossis 1985).

    Between walls the same law acts between each sphere and each wall, with ``xi = wall gap / a``
    along the wall normal (``walls = true``, the default): without it a sphere pressed towards a
    wall approaches it exponentially in time (lubrication) and reaches round-off gaps.

    Attributes
    ----------
    F0 : float [force]
    tau : float [1], inverse range in units of a_mean
    walls : bool, also repel the spheres from the walls (between walls only)
    """

    F0: float = 1.0
    tau: float = 227.0
    walls: bool = True

    def __post_init__(self):
        number(self.F0, "[interparticle] F0", positive=True)
        number(self.tau, "[interparticle] tau", positive=True)
        if not isinstance(self.walls, bool):
            raise SceneError(f"[interparticle] walls: expected true or false, got {self.walls!r}")


@dataclass(frozen=True)
class Lubrication:
    """Pairwise near-field (lubrication) corrections ``R2B - R2B_inf``.

    Attributes
    ----------
    cutoff : float [1], pairs with ``gap / a_mean < cutoff`` are corrected. The default 2.0
        (r < 4a for equal spheres) leaves out corrections below 0.2 % of the pair resistance
        (benchmarks/lubrication.py).
    walls : bool, between walls also correct each sphere near a wall (exact sphere-plane
        resistance minus its far field; `wallsd.wall_lubrication`)
    wall_cutoff : float [1], spheres with ``wall gap / a < wall_cutoff`` get the wall correction
    """

    cutoff: float = 2.0
    walls: bool = True
    wall_cutoff: float = 2.0

    def __post_init__(self):
        number(self.cutoff, "[lubrication] cutoff", positive=True)
        if not isinstance(self.walls, bool):
            raise SceneError(f"[lubrication] walls: expected true or false, got {self.walls!r}")
        number(self.wall_cutoff, "[lubrication] wall_cutoff", positive=True)


@dataclass(frozen=True)
class Numerics:
    """Numerical choices.

    Attributes
    ----------
    level : {"FTS", "FT"}
        FTS (default) carries stresslets; FT is the lower-accuracy SD level without them.
    symmetry : {"auto", "none", "monolayer"}
        "auto" uses the monolayer reduction when the scene allows it (all centres at z = 0,
        in-plane forcing and flow); "monolayer" demands it (error otherwise); "none" never.
    far_field_refresh : float [length], multiple time stepping: the far-field grand mobility (the
        expensive, slowly varying part: M-infinity or the wall-corrected mobility, and its
        inverse) is rebuilt only when some sphere has moved more than this relative to the
        spheres' mean displacement since the last build; lubrication, interparticle forces and
        the particle-wall corrections are evaluated at every configuration. 0 (default) rebuilds
        it every time (exact).
    preset : {"fast", "default", "accurate"} or None
        Fill the numerical knobs a scene does not set itself from a measured preset (`PRESETS`;
        error and cost in the README, from benchmarks/report.py). Explicit keys win.
    """

    level: str = "FTS"
    symmetry: str = "auto"
    far_field_refresh: float = 0.0
    preset: str | None = None

    def __post_init__(self):
        if self.preset is not None:
            choice(self.preset, tuple(PRESETS), "[numerics] preset")
        choice(self.level, ("FTS", "FT"), "[numerics] level")
        choice(self.symmetry, ("auto", "none", "monolayer"), "[numerics] symmetry")
        number(self.far_field_refresh, "[numerics] far_field_refresh", nonneg=True)


@dataclass(frozen=True)
class Run:
    """Time integration settings for ``wallsd run``.

    Attributes
    ----------
    dt : float [time], time step (the fixed step of "euler", the first and largest step of "rk2")
    steps : int, number of steps (accepted steps for "rk2")
    output : str, HDF5 file written (relative to the working directory)
    output_every : int, write a frame every this many steps
    integrator : {"rk2", "euler"}; "rk2" (default) is Heun's second-order method with the
        embedded Euler error estimate controlling the step, "euler" the fixed-step first-order
        method (`wallsd.integrate`)
    tolerance : float [length], "rk2": largest accepted local error of any sphere per step
    duration : float or None [time], stop at this time (the last step is shortened to land on it)
        instead of after ``steps`` steps
    wall_tractions : bool, also write the patch forces of both walls per frame (the direct route,
        one extra patch solve per frame; shown by ``wallsd vtk`` as the wall traction)
    """

    dt: float = 0.05
    steps: int = 100
    output: str = "wallsd_run.h5"
    output_every: int = 1
    integrator: str = "rk2"
    tolerance: float = 1e-3
    duration: float | None = None
    wall_tractions: bool = False

    def __post_init__(self):
        number(self.dt, "[run] dt", positive=True)
        if not isinstance(self.wall_tractions, bool):
            raise SceneError(f"[run] wall_tractions: expected true or false, got {self.wall_tractions!r}")
        choice(self.integrator, ("rk2", "euler"), "[run] integrator")
        number(self.tolerance, "[run] tolerance", positive=True)
        if self.duration is not None:
            number(self.duration, "[run] duration", positive=True)
        object.__setattr__(self, "steps", number(self.steps, "[run] steps", nonneg=True, integer=True))
        object.__setattr__(
            self, "output_every", number(self.output_every, "[run] output_every", positive=True, integer=True)
        )
        if not isinstance(self.output, str) or not self.output:
            raise SceneError(f"[run] output: expected a file name, got {self.output!r}")


@dataclass(frozen=True, eq=False)
class Walls:
    """Two parallel walls y = 0 and y = height, periodic in x with ``period``.

    Driving: **set velocity** (``top_velocity``, ``bottom_velocity`` given; wall forces are
    outputs) or **set force** (``shear_stress`` on the top wall along x, bottom wall at rest; the
    top wall's speed is an output). Forces are counted per period over the suspension slab of
    thickness ``slab`` (default: twice the largest radius, a monolayer).

    Attributes
    ----------
    height, period : float [length]
    top_velocity, bottom_velocity : (3,) float [velocity], y components must be 0
    shear_stress : float or None [force/length^2], set-force mode when given
    slab : float or None [length]
    patch_size : float [length], smallest patch edge (under the particle layer)
    patch_growth : float >= 1, growth of the patch edge away from z = 0
    half_width : float or None [length], near region |z| <= half_width (default 2 H)
    images : int, periodic images |n| <= images summed explicitly
    bottom_mesh, top_mesh : str or None, patch mesh files (meshio formats, e.g. the .vtu files in
        meshes/) used instead of the generated graded meshes; give both or neither. Relative
        paths are resolved against the scene file's folder (or the working directory)
    """

    height: float
    period: float
    top_velocity: np.ndarray = None
    bottom_velocity: np.ndarray = None
    shear_stress: float | None = None
    slab: float | None = None
    patch_size: float = 0.5
    patch_growth: float = 1.3
    half_width: float | None = None
    images: int = 2
    bottom_mesh: str | None = None
    top_mesh: str | None = None

    def __post_init__(self):
        number(self.height, "[walls] height", positive=True)
        number(self.period, "[walls] period", positive=True)
        if (self.bottom_mesh is None) != (self.top_mesh is None):
            raise SceneError("[walls]: give both bottom_mesh and top_mesh, or neither")
        if self.bottom_mesh is not None:
            for name in ("bottom_mesh", "top_mesh"):
                if not isinstance(getattr(self, name), str):
                    raise SceneError(f"[walls] {name}: expected a file path, got {getattr(self, name)!r}")
            if self.half_width is not None:
                raise SceneError("[walls]: half_width is taken from the mesh files; remove it")
            if self.patch_size != 0.5 or self.patch_growth != 1.3:
                raise SceneError("[walls]: patch_size / patch_growth describe generated meshes; remove them when "
                                 "bottom_mesh / top_mesh are given")
            from .walls.mesh import PatchMesh

            meshes = []
            for name, y in (("bottom_mesh", 0.0), ("top_mesh", float(self.height))):
                mesh = PatchMesh.read(Path(getattr(self, name)), y_wall=y, period=float(self.period))
                mesh.rectangles()  # the wall hydrodynamics needs axis-aligned rectangles: fail at load
                meshes.append(mesh)
            object.__setattr__(self, "_meshes", tuple(meshes))
        number(self.period, "[walls] period", positive=True)
        if self.shear_stress is not None:
            number(self.shear_stress, "[walls] shear_stress")
            if self.top_velocity is not None:
                raise SceneError("[walls]: give either top_velocity (set velocity) or shear_stress (set force), not both")
        for name in ("top_velocity", "bottom_velocity"):
            v = getattr(self, name)
            v = np.zeros(3) if v is None else array(v, (3,), f"[walls] {name}")
            if v[1] != 0:
                raise SceneError(f"[walls] {name}: the y (wall-normal) component is {v[1]}; rigid walls "
                                 "move only in their plane (x, z)")
            object.__setattr__(self, name, _frozen(v))
        if self.slab is not None:
            number(self.slab, "[walls] slab", positive=True)
        number(self.patch_size, "[walls] patch_size", positive=True)
        number(self.patch_growth, "[walls] patch_growth", positive=True)
        if self.patch_growth < 1:
            raise SceneError(f"[walls] patch_growth: expected >= 1, got {self.patch_growth}")
        if self.half_width is not None:
            number(self.half_width, "[walls] half_width", positive=True)
        object.__setattr__(self, "images", number(self.images, "[walls] images", nonneg=True, integer=True))

    @property
    def set_force(self) -> bool:
        return self.shear_stress is not None

    @property
    def near_half_width(self) -> float:
        if self.bottom_mesh is not None:
            return self._meshes[0].half_width
        return 2.0 * self.height if self.half_width is None else self.half_width

    @property
    def meshes(self):
        """(bottom, top) PatchMesh read from the mesh files, or None for generated meshes."""
        return getattr(self, "_meshes", None)


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything that defines one simulation. Build with `Scene.from_dict` or `load_scene`."""

    spheres: Spheres
    flow: Flow = field(default_factory=Flow)
    interparticle: Repulsion | None = None
    lubrication: Lubrication | None = None
    numerics: Numerics = field(default_factory=Numerics)
    run: Run = field(default_factory=Run)
    name: str = "unnamed"
    walls: Walls | None = None

    def __post_init__(self):
        if not isinstance(self.spheres, Spheres):
            raise SceneError("Scene.spheres must be a Spheres instance")
        if self.walls is not None:
            if self.numerics.level == "FT":
                raise SceneError("[numerics] level = 'FT' between walls: the FT level has no stresslets, so the "
                                 "spheres would not feel the Couette strain; use level = 'FTS'")
            amax = float(self.spheres.radii.max())
            if self.walls.period <= 2 * amax:
                raise SceneError(f"[walls] period {self.walls.period:g} <= 2 x the largest radius {amax:g}: a sphere "
                                 "would overlap its own periodic image; enlarge the period")
            zc = self.walls.near_half_width
            zr = np.abs(self.spheres.positions[:, 2]) + self.spheres.radii
            if (zr > zc - 1.0 * amax).any():
                i = int(np.argmax(zr))
                raise SceneError(f"sphere {i} reaches |z| + a = {zr[i]:.6g}, beyond the wall near region |z| <= "
                                 f"{zc:g} (less one radius); enlarge [walls] half_width or move the sphere")
            if not self.flow.is_zero:
                raise SceneError("[flow] and [walls] both given: between walls the flow is made by the "
                                 "moving walls (Couette); remove [flow]")
            from .geometry import SlitCell

            SlitCell(self.walls.height, self.walls.period).check_spheres(self.spheres.positions, self.spheres.radii,
                                                                         error=OverlapError)
            x = self.spheres.positions[:, 0]
            if (x < 0).any() or (x >= self.walls.period).any():
                i = int(np.nonzero((x < 0) | (x >= self.walls.period))[0][0])
                raise SceneError(f"[spheres] positions: sphere {i} has x = {x[i]:.6g}, outside the period "
                                 f"0 <= x < {self.walls.period:g}; wrap it into the cell")
            # fixed spheres (prescribed motion) are checked like the free ones above: inside the
            # walls, in the near region, in the period; a prescribed velocity with a y component
            # that would carry one into a wall is stopped by the integrator (wallsd.integrate)
            from .forces import near_pairs

            i, j, _, _, xi = near_pairs(self.spheres.positions, self.spheres.radii, 1e-300, self.walls.period)
            if len(i):
                k = int(np.argmin(xi))
                raise SceneError(f"spheres {i[k]} and {j[k]} overlap across the periodic boundary x = 0 / x = "
                                 f"{self.walls.period:g} (scaled gap {xi[k]:.3g}); move them apart")
        if self.lubrication is not None and self.spheres.n > 1:
            from .hydro.lubrication import RATIO_RANGE

            r = self.spheres.radii
            ratio = float(r.max() / r.min())
            if ratio > RATIO_RANGE[1] * (1 + 1e-12):
                raise SceneError(
                    f"[spheres] radii: radius ratio {ratio:.4g} (largest/smallest) with [lubrication] on; two-sphere "
                    f"lubrication is tabulated for size ratios {RATIO_RANGE[0]:g} to {RATIO_RANGE[1]:g} (any two "
                    "spheres may come close during a run); keep the radii within that ratio or remove [lubrication]")
        if self.numerics.symmetry == "monolayer" and not is_monolayer(self):
            raise SceneError(
                "[numerics] symmetry = 'monolayer' needs all centres at z = 0, no external force "
                "along z, no torque about x or y, no prescribed motion out of the plane and an "
                f"in-plane flow; {monolayer_violation(self)}. Use symmetry = 'auto' or 'none'"
            )

        if self.numerics.level == "FT" and np.any(self.flow.strain):
            raise SceneError(
                "[numerics] level = 'FT' with a straining flow: the FT level has no stresslets, so the "
                "spheres would not feel the imposed strain at all (each would just follow u_inf); use "
                "level = 'FTS' (the default), or FT only for flows without strain (e.g. sedimentation)"
            )

    @property
    def n_spheres(self) -> int:
        return self.spheres.n

    # -- construction --------------------------------------------------------------------
    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "Scene":
        """Build a scene from a nested dict with the TOML layout of this module's docstring."""
        check_keys(d, _TOP_KEYS, "scene:")
        if "spheres" not in d:
            raise SceneError("scene: missing required table [spheres] (positions and radii)")
        spheres = _spheres_from(d["spheres"])
        flow = _flow_from(d.get("flow", {}))
        inter = None
        if "interparticle" in d:
            check_keys(d["interparticle"], ("kind", "F0", "tau", "walls"), "[interparticle]")
            t = dict(d["interparticle"])
            kind = t.pop("kind", "repulsion")
            choice(kind, ("repulsion", "none"), "[interparticle] kind")
            inter = None if kind == "none" else Repulsion(**t)
            if kind == "none" and t:
                raise SceneError(f"[interparticle] kind = 'none' but parameters {sorted(t)} given; remove them")
        lub = None
        if "lubrication" in d:
            check_keys(d["lubrication"], ("enabled", "cutoff", "walls", "wall_cutoff"), "[lubrication]")
            t = dict(d["lubrication"])
            enabled = t.pop("enabled", True)
            if not isinstance(enabled, bool):
                raise SceneError(f"[lubrication] enabled: expected true or false, got {enabled!r}")
            if not enabled and t:
                raise SceneError(f"[lubrication] enabled = false but {sorted(t)} given; remove them or enable lubrication")
            lub = Lubrication(**t) if enabled else None
        walls = None
        if "walls" in d:
            check_keys(d["walls"], [f.name for f in fields(Walls)], "[walls]")
            for req in ("height", "period"):
                if req not in d["walls"]:
                    raise SceneError(f"[walls]: missing required key {req!r}")
            walls = Walls(**d["walls"])
        num = d.get("numerics", {})
        check_keys(num, [f.name for f in fields(Numerics)], "[numerics]")
        if num.get("preset") is not None:
            d = _apply_preset(d, num["preset"])
            num = d["numerics"]
            walls = Walls(**d["walls"]) if walls is not None else None
        run = d.get("run", {})
        check_keys(run, [f.name for f in fields(Run)], "[run]")
        name = d.get("name", "unnamed")
        if not isinstance(name, str):
            raise SceneError(f"scene: name must be a string, got {name!r}")
        return cls(
            spheres=spheres,
            flow=flow,
            interparticle=inter,
            lubrication=lub,
            numerics=Numerics(**num),
            run=Run(**run),
            name=name,
            walls=walls,
        )

    def to_dict(self) -> dict[str, Any]:
        """Inverse of `from_dict` (only non-default optional entries), JSON/TOML friendly."""
        s = self.spheres
        sph: dict[str, Any] = {"positions": s.positions.tolist(), "radii": s.radii.tolist()}
        for name in ("forces", "torques"):
            if np.any(getattr(s, name)):
                sph[name] = getattr(s, name).tolist()
        if s.fixed.any():
            sph["fixed"] = np.nonzero(s.fixed)[0].tolist()
            for name in ("velocities", "angular_velocities"):
                if np.any(getattr(s, name)):
                    sph[name] = getattr(s, name).tolist()
        d: dict[str, Any] = {"name": self.name, "spheres": sph}
        if not self.flow.is_zero:
            d["flow"] = {"gradient": self.flow.gradient.tolist()}
        if self.interparticle is not None:
            d["interparticle"] = {"kind": "repulsion", **asdict(self.interparticle)}
        if self.lubrication is not None:
            d["lubrication"] = asdict(self.lubrication)
        if self.walls is not None:
            w = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in
                 ((f.name, getattr(self.walls, f.name)) for f in fields(Walls) if not f.name.startswith("_"))}
            d["walls"] = {k: v for k, v in w.items() if v is not None}
        d["numerics"] = asdict(self.numerics)
        d["run"] = asdict(self.run)
        return d

    def with_positions(self, positions: np.ndarray) -> "Scene":
        """A copy with new sphere positions (validated: overlaps are rejected)."""
        return replace(self, spheres=replace(self.spheres, positions=positions))

    def replace(self, **changes) -> "Scene":
        """`dataclasses.replace` for scenes (validation runs again)."""
        return replace(self, **changes)


_TOP_KEYS = ("name", "spheres", "flow", "interparticle", "lubrication", "numerics", "run", "walls")
_SPHERE_KEYS = ("positions", "radii", "radius", "forces", "torques", "fixed", "velocities", "angular_velocities")


def _spheres_from(t: dict) -> Spheres:
    check_keys(t, _SPHERE_KEYS, "[spheres]")
    if "positions" not in t:
        raise SceneError("[spheres]: missing required key 'positions' (a list of [x, y, z])")
    if isinstance(t["positions"], (list, tuple)) and len(t["positions"]) == 0:
        raise SceneError("[spheres] positions: the scene has no spheres; give at least one [x, y, z]")
    pos = array(t["positions"], (-1, 3), "[spheres] positions")
    n = len(pos)
    if "radii" in t and "radius" in t:
        raise SceneError("[spheres]: give either 'radii' (one per sphere) or 'radius' (all equal), not both")
    if "radius" in t:
        radii = np.full(n, number(t["radius"], "[spheres] radius", positive=True))
    elif "radii" in t:
        radii = t["radii"]
    else:
        radii = np.ones(n)
    fixed = None
    if "fixed" in t:
        idx = t["fixed"]
        if not isinstance(idx, (list, tuple)) or not all(isinstance(i, int) and not isinstance(i, bool) for i in idx):
            raise SceneError(f"[spheres] fixed: expected a list of sphere indices (integers), got {idx!r}")
        bad = [i for i in idx if not 0 <= i < n]
        if bad:
            raise SceneError(f"[spheres] fixed: index {bad[0]} out of range; there are {n} spheres (0..{n - 1})")
        if len(set(idx)) != len(idx):
            raise SceneError(f"[spheres] fixed: repeated sphere index in {idx}")
        fixed = np.zeros(n, dtype=bool)
        fixed[list(idx)] = True
    return Spheres(
        positions=pos,
        radii=radii,
        forces=t.get("forces"),
        torques=t.get("torques"),
        fixed=fixed,
        velocities=t.get("velocities"),
        angular_velocities=t.get("angular_velocities"),
    )


def _flow_from(t: dict) -> Flow:
    check_keys(t, ("shear_rate", "gradient", "strain", "vorticity"), "[flow]")
    styles = [k for k in ("shear_rate", "gradient") if k in t]
    if "strain" in t or "vorticity" in t:
        styles.append("strain/vorticity")
    if len(styles) > 1:
        raise SceneError(
            f"[flow]: contradictory settings {' and '.join(styles)}; give exactly one way of "
            "describing the imposed flow"
        )
    if "shear_rate" in t:
        return Flow.simple_shear(number(t["shear_rate"], "[flow] shear_rate"))
    if "gradient" in t:
        return Flow(gradient=array(t["gradient"], (3, 3), "[flow] gradient"))
    e = array(t.get("strain", np.zeros((3, 3))), (3, 3), "[flow] strain")
    w = array(t.get("vorticity", np.zeros(3)), (3,), "[flow] vorticity")
    if np.abs(e - e.T).max() > 1e-12 * max(np.abs(e).max(), 1e-300):
        raise SceneError("[flow] strain: the rate of strain must be symmetric")
    # G = E + W with W_ij = -(1/2) eps_ijk w_k
    W = 0.5 * np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    return Flow(gradient=e + W)


def monolayer_violation(scene: Scene) -> str | None:
    """Why the monolayer (z -> -z mirror) reduction does not apply, or None if it does."""
    s = scene.spheres
    scale = max(1.0, float(np.abs(s.positions).max()))
    z = np.abs(s.positions[:, 2])
    if (z > PLANE_TOL * scale).any():
        i = int(np.argmax(z))
        return f"sphere {i} has z = {s.positions[i, 2]:.6g}"
    for name, comps in (("forces", [2]), ("torques", [0, 1]), ("velocities", [2]), ("angular_velocities", [0, 1])):
        v = getattr(s, name)[:, comps]
        if np.any(v):
            i = int(np.nonzero(np.abs(v).sum(axis=1))[0][0])
            return f"sphere {i} has out-of-plane {name} {getattr(s, name)[i].tolist()}"
    g = scene.flow.gradient
    if np.any(g[2, :]) or np.any(g[:, 2]):
        return f"the flow gradient has out-of-plane entries {g.tolist()}"
    w = scene.walls
    if w is not None and (w.top_velocity[2] != 0 or w.bottom_velocity[2] != 0):
        return "a wall moves along z"
    return None


def is_monolayer(scene: Scene) -> bool:
    """True if the scene is symmetric under z -> -z (monolayer reduction applies)."""
    return monolayer_violation(scene) is None


#: Measured presets of the numerical knobs (benchmarks/report.py; README "Presets"): for each
#: table, the keys a scene gets when it does not set them itself.
PRESETS = {
    "fast": {"walls": {"patch_size": 1.0, "patch_growth": 1.4, "images": 1},
             "numerics": {"far_field_refresh": 0.25}, "run": {"tolerance": 1e-2}},
    "default": {"walls": {"patch_size": 0.5, "patch_growth": 1.3, "images": 2},
                "numerics": {"far_field_refresh": 0.1}, "run": {"tolerance": 1e-3}},
    "accurate": {"walls": {"patch_size": 0.35, "patch_growth": 1.2, "images": 4},
                 "numerics": {"far_field_refresh": 0.0}, "run": {"tolerance": 1e-4}},
}


#: What each preset claims (measured, benchmarks/report.py 2026-12-15; checked by
#: tests/validation/test_presets.py): relative error of the normal mobility of one sphere at
#: mid-channel (H = 10 a, Swan & Brady 2010), of a forced sphere's velocity in a short cell
#: (L = H = 10 a) against 8 images, and of the mean eta_r over two strain units of a phi_A = 0.4
#: cell against a converged run.
PRESET_CLAIMS = {
    "fast": {"mid_channel_normal": 1e-3, "images": 1e-2, "eta_r": 1e-2},
    "default": {"mid_channel_normal": 4e-4, "images": 1.5e-3, "eta_r": 3e-3},
    "accurate": {"mid_channel_normal": 2.5e-4, "images": 1.5e-4, "eta_r": 1e-3},
}


def _apply_preset(d: dict, name: str) -> dict:
    """A copy of the scene dict with the preset's knobs filled in where the scene is silent."""
    choice(name, tuple(PRESETS), "[numerics] preset")
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in d.items()}
    for table, knobs in PRESETS[name].items():
        if table == "walls" and ("walls" not in out or out["walls"].get("bottom_mesh")):
            continue  # no walls, or meshes from files: the patch knobs do not apply
        t = out.setdefault(table, {})
        for k, v in knobs.items():
            t.setdefault(k, v)
    return out


def apply_overrides(d: dict, overrides) -> dict:
    """Apply ``"table.key=value"`` overrides (the CLI's ``--set``) to a scene dict, in place.

    ``value`` is read as a TOML value (``2.5``, ``true``, ``[1.0, 0.0, 0.0]``, ``"x.h5"``); a bare
    word that is not valid TOML is taken as a string. ``key=value`` without a table sets a
    top-level key (e.g. ``name``). Unknown keys are caught by `Scene.from_dict` as usual.
    """
    for item in overrides or ():
        if not isinstance(item, str) or "=" not in item:
            raise SceneError(f"--set: expected table.key=value, got {item!r}")
        key, raw = item.split("=", 1)
        key = key.strip()
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        parts = key.split(".")
        if not all(parts) or len(parts) > 2:
            raise SceneError(f"--set: expected table.key=value (one dot), got {item!r}")
        if len(parts) == 1:
            d[parts[0]] = value
        else:
            t = d.setdefault(parts[0], {})
            if not isinstance(t, dict):
                raise SceneError(f"--set {item!r}: [{parts[0]}] is not a table in this scene")
            t[parts[1]] = value
    return d


def read_toml(path: str | Path, what: str) -> dict:
    """The TOML file ``path`` as a dict; SceneError naming the ``what`` file ("scene", "sweep")
    when it is missing or not valid UTF-8 TOML."""
    p = Path(path)
    if not p.is_file():
        raise SceneError(f"{what} file {str(p)!r} not found; give the path to a .toml {what} file")
    try:
        with p.open("rb") as fh:
            return tomllib.load(fh)
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SceneError(f"{what} file {str(p)!r} is not valid TOML (UTF-8 text): {exc}") from None


def load_scene(path: str | Path, overrides=None) -> Scene:
    """Read a scene from a TOML file (layout in this module's docstring), with optional
    ``"table.key=value"`` overrides (`apply_overrides`).

    Raises
    ------
    SceneError
        file missing or not valid TOML, unknown keys, bad values.
    """
    p = Path(path)
    d = read_toml(p, "scene")
    w = d.get("walls")
    if isinstance(w, dict):
        for key in ("bottom_mesh", "top_mesh"):
            if isinstance(w.get(key), str) and not Path(w[key]).is_absolute():
                w[key] = str((p.parent / w[key]).resolve())
    apply_overrides(d, overrides)
    sc = Scene.from_dict(d)
    if sc.name == "unnamed":
        sc = replace(sc, name=p.stem)
    return sc
