"""Solve one configuration: mobility, resistance and mixed problems.

Notation (documented once, used in this module): ``V`` is the velocity-like vector
(U - U_inf, Omega - Omega_inf, -E_inf) and ``P`` the force-like vector (F, L, S) exerted *on
the fluid* by each sphere, both laid out by `wallsd.dofs.DofMap`; ``V = M P`` and
``P = R V``. Known: P on the translation/rotation entries of free spheres (their external force
and torque), V on those of fixed spheres (prescribed motion) and V on every strain entry (the
spheres are rigid: their strain is 0, so V_E = -E_inf). The solve partitions the symmetric
positive definite ``A`` (M on the mobility route, R on the resistance route) into the known and
unknown sets and factors one principal block by Cholesky.

Public sign conventions (see ARCHITECTURE.md):

* ``forces``, ``torques``: the force and torque exerted by each sphere on the fluid. For a free
  sphere this is its external (applied + interparticle) force; for a fixed sphere it is the
  total non-hydrodynamic force that imposes its motion (= minus the hydrodynamic drag; the
  holder's part is this less the interparticle and wall repulsion on the sphere).

Between walls the ambient flow is the Couette flow of the walls, so a fixed sphere's known V is
``(U - u_c(x_c), Omega - Omega_c, -E_c)``: a sphere held at rest next to the bottom wall in shear
has ``V_U = -gamma y_c e_x``, one moving with the top wall ``V_U = (U_top - u_c(y_c))``.
* ``stresslets``: the particle stresslet in Batchelor's (1970) sense, whose sum over spheres
  per volume is the particle contribution to the bulk stress; a sphere in pure strain E has
  ``S = (20/3) pi mu a^3 E``. It equals minus the stresslet the sphere exerts on the fluid.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ..dofs import DofMap, components_to_tensor, tensor_to_components
from ..errors import SolverError
from ..forces import repulsion_forces, wall_repulsion_forces
from ..hydro.mobility import GrandMatrix, mobility_matrix
from .plan import Plan, make_plan
from ..scene import Scene

__all__ = ["Solution", "solve", "grand_resistance", "resistance_matrix"]

#: Relative residual above which a solve is rejected.
RESIDUAL_TOL = 1e-8


@dataclass(frozen=True, eq=False)
class Solution:
    """Result of one configuration solve.

    Attributes
    ----------
    velocities : (N, 3) float [velocity], absolute sphere velocities
    angular_velocities : (N, 3) float [1/time], absolute rotations
    stresslets : (N, 3, 3) float [force length] or None (FT level); Batchelor's particle stresslet
    forces : (N, 3) float [force], exerted by each sphere on the fluid
    torques : (N, 3) float [force length], exerted by each sphere on the fluid
    plan : Plan
    diagnostics : dict, ``residual`` (relative), ``rcond`` (LAPACK reciprocal condition estimate
        of the factored block), ``factored_size``
    wall_forces : (2, 3) float [force] or None; between walls: the excess force per period that the
        spheres add to the bottom (row 0) and top (row 1) wall (exerted by the wall on the fluid;
        x and z by the reciprocal theorem, the normal component NaN)
    wall_velocities : (2, 3) float [velocity] or None; bottom, top
    couette_shear_stress : (3,) float [force/length^2] or None; mu (U_top - U_bottom)/H, the
        particle-free shear stress the top wall exerts on the fluid
    """

    velocities: np.ndarray
    angular_velocities: np.ndarray
    stresslets: np.ndarray | None
    forces: np.ndarray
    torques: np.ndarray
    plan: Plan
    diagnostics: dict = field(default_factory=dict)
    wall_forces: np.ndarray | None = None
    wall_velocities: np.ndarray | None = None
    couette_shear_stress: np.ndarray | None = None


def _factor_spd(A: np.ndarray, what: str):
    try:
        c = sla.cho_factor(A, lower=False, check_finite=True)
    except np.linalg.LinAlgError:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        ) from None
    except ValueError as exc:
        raise SolverError(f"{what} contains NaN or inf ({exc}); check the configuration") from None
    return c


def spd_inverse(A: np.ndarray, what: str) -> np.ndarray:
    """Inverse of a symmetric positive definite matrix by LAPACK potrf + potri (n^3 flops),
    returned symmetric. Raises SolverError if A is not positive definite."""
    c, info = sla.lapack.dpotrf(A, lower=False, clean=False)
    if info != 0:
        raise SolverError(
            f"{what} is not positive definite (Cholesky failed at row {info}, size {A.shape[0]}); the "
            "configuration is probably unphysical (overlapping or touching spheres)"
        )
    inv, info = sla.lapack.dpotri(c, lower=False)
    if info != 0:
        raise SolverError(f"{what}: inversion failed (LAPACK dpotri info {info})")
    upper = np.triu(inv)
    return upper + np.triu(inv, 1).T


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


def _period(scene: Scene):
    return None if scene.walls is None else float(scene.walls.period)


def far_field_matrix(scene: Scene, dofs: DofMap) -> np.ndarray:
    """The far-field grand mobility of the spheres: M-infinity (unbounded), or between walls the
    wall-corrected mobility of `wallsd.slit` (patches and neutrality eliminated)."""
    s = scene.spheres
    if scene.walls is None:
        return mobility_matrix(s.positions, s.radii, dofs)
    from ..walls.slit import wall_corrected_mobility, walls_for_scene

    return wall_corrected_mobility(s.positions, s.radii, dofs, walls_for_scene(scene.walls))


#: Wall-clock seconds spent per phase since the last `reset_timings` (for the run diagnostics):
#: far_field (M-infinity or the wall-corrected mobility), inverse (M^-1), lubrication
#: (two-sphere), wall_lubrication, solve (partitioned Cholesky).
TIMINGS: dict = {}


def reset_timings() -> None:
    TIMINGS.clear()


class _timed:
    def __init__(self, key):
        self.key = key

    def __enter__(self):
        self.t0 = _time.perf_counter()

    def __exit__(self, *exc):
        TIMINGS[self.key] = TIMINGS.get(self.key, 0.0) + _time.perf_counter() - self.t0


class FarFieldCache:
    """Multiple time stepping: reuse the far-field grand mobility between nearby configurations.

    The far-field matrix (M-infinity, or between walls the wall-corrected mobility) and its
    inverse are rebuilt only when some sphere has moved more than ``refresh`` [length] relative
    to the mean displacement of all spheres since the last build (a common translation along the
    walls changes the far field only through the patch discretisation, which is uniform in x).
    ``refresh = 0`` rebuilds at every call. Lubrication and forces are never cached.

    Attributes
    ----------
    builds : int, number of far-field builds; calls : int, number of requests
    """

    def __init__(self, refresh: float = 0.0):
        self.refresh = float(refresh)
        self.builds = 0
        self.calls = 0
        self._key = None
        self._ref = None
        self._M = None
        self._Minv = None

    def _stale(self, scene: Scene, dofs: DofMap) -> bool:
        x = scene.spheres.positions
        if self._ref is None or self._key != (dofs.level, dofs.symmetry, x.shape) or self.refresh <= 0:
            return True
        d = x - self._ref
        if scene.walls is not None:
            L = float(scene.walls.period)
            d[:, 0] -= L * np.round(d[:, 0] / L)
        d -= d.mean(axis=0)
        return float(np.sqrt((d * d).sum(axis=1)).max()) > self.refresh

    def matrix(self, scene: Scene, dofs: DofMap) -> np.ndarray:
        """The far-field grand mobility (possibly from an earlier, nearby configuration)."""
        self.calls += 1
        if self._stale(scene, dofs):
            with _timed("far_field"):
                self._M = far_field_matrix(scene, dofs)
            self._Minv = None
            self._ref = np.array(scene.spheres.positions)
            self._key = (dofs.level, dofs.symmetry, self._ref.shape)
            self.builds += 1
        return self._M

    def inverse(self, scene: Scene, dofs: DofMap) -> np.ndarray:
        """Its inverse (SPD), computed once per build; for the matrix last returned by `matrix`
        (call that first for the same configuration)."""
        if self._M is None:
            self.matrix(scene, dofs)
        if self._Minv is None:
            with _timed("inverse"):
                self._Minv = spd_inverse(self._M, "the far-field grand mobility")
        return self._Minv


def _lubrication(scene: Scene, dofs: DofMap, out: np.ndarray) -> np.ndarray:
    from ..hydro.lubrication import lubrication_correction

    return lubrication_correction(scene.spheres.positions, scene.spheres.radii, dofs, scene.lubrication.cutoff,
                                  _period(scene), out=out)


def resistance_matrix(scene: Scene, plan: Plan | None = None, far: FarFieldCache | None = None) -> np.ndarray:
    """``R = (M-infinity)^-1 (+ sum over close pairs of R2B - R2B_inf when lubrication is on,
    + the particle-wall corrections between walls)``, laid out by the plan's DofMap; (n, n)
    symmetric. ``far`` reuses the far-field inverse (multiple time stepping)."""
    plan = plan or make_plan(scene, route="resistance")
    if far is None:
        with _timed("far_field"):
            M = far_field_matrix(scene, plan.dofs)
        with _timed("inverse"):
            R = spd_inverse(M, "the far-field grand mobility")
    else:
        M = far.matrix(scene, plan.dofs)
        R = far.inverse(scene, plan.dofs).copy()
    if scene.lubrication is not None:
        with _timed("lubrication"):
            _lubrication(scene, plan.dofs, out=R)
        if scene.walls is not None and scene.lubrication.walls:
            from ..walls.lubrication import wall_correction

            with _timed("wall_lubrication"):
                wall_correction(scene, plan.dofs, M, out=R)
    return R


def grand_resistance(scene: Scene) -> GrandMatrix:
    """The grand resistance matrix of a scene's configuration.

    Returns
    -------
    GrandMatrix with ``kind = "resistance"``: rows force-like labels (F, L, S on the fluid),
    columns velocity-like labels (U - U_inf, Omega - Omega_inf, -E_inf), so that
    ``P = R V`` in this module's notation.
    """
    plan = make_plan(scene, route="resistance")
    R = resistance_matrix(scene, plan)
    d = plan.dofs
    return GrandMatrix(R, d.force_labels(), d.velocity_labels(), d, "resistance")


def external_forces(scene: Scene) -> np.ndarray:
    """Applied plus interparticle forces on each sphere (and the walls' repulsion when
    ``[interparticle] walls``), (N, 3) [force]."""
    s = scene.spheres
    f = np.array(s.forces)
    if scene.interparticle is not None:
        ip = scene.interparticle
        f = f + repulsion_forces(s.positions, s.radii, ip.F0, ip.tau, _period(scene))
        if scene.walls is not None and ip.walls:
            f = f + wall_repulsion_forces(s.positions, s.radii, float(scene.walls.height), ip.F0, ip.tau)[0]
    return f


def _ambient(scene: Scene, U_top=None, U_bot=None):
    """Ambient velocity at the centres (N, 3), rotation (3,) and strain (3, 3): the imposed flow,
    or between walls the Couette flow of the wall velocities u_c = U_b + (U_t - U_b) y / H."""
    x = scene.spheres.positions
    if scene.walls is None:
        f = scene.flow
        return f.velocity(x), f.rotation, f.strain
    H = float(scene.walls.height)
    dU = (np.asarray(U_top, float) - np.asarray(U_bot, float)) / H
    G = np.outer(dU, [0.0, 1.0, 0.0])  # G_ij = dU_i/dy delta_jy
    u = np.asarray(U_bot, float)[None, :] + x @ G.T
    rot = 0.5 * np.cross([0.0, 1.0, 0.0], dU)
    return u, rot, 0.5 * (G + G.T)


def _core(scene: Scene, plan: Plan, A: np.ndarray, ambient):
    """The partitioned solve of one configuration with matrix A (M on the mobility route, R on
    the resistance route) in the ambient flow (u (N,3), Omega (3,), E (3,3))."""
    dofs = plan.dofs
    s = scene.spheres
    n = s.n
    u_inf, rot, strain = ambient
    om_inf = np.broadcast_to(rot, (n, 3))
    e_inf = np.broadcast_to(tensor_to_components(strain), (n, 5))
    f_ext = external_forces(scene)
    free = ~s.fixed
    V = dofs.pack(
        np.where(free[:, None], 0.0, s.velocities - u_inf),
        np.where(free[:, None], 0.0, s.angular_velocities - om_inf),
        -e_inf if dofs.has_stresslets else None,
    )
    P = dofs.pack(np.where(free[:, None], f_ext, 0.0), np.where(free[:, None], s.torques, 0.0), None)
    ft = dofs.mask([0, 1, 2, 3, 4, 5])
    free_g = np.repeat(free, dofs.per_sphere)
    known_V = ~(ft & free_g)  # V known on fixed FT entries and on all strain entries
    with _timed("solve"):
        if plan.route == "mobility":
            P, V, diag = partitioned_solve(A, ~known_V, P, V, "the grand mobility block")
        else:
            V, P, diag = partitioned_solve(A, known_V, V, P, "the grand resistance block")
    dU, dOm, _ = dofs.unpack(V)
    F, L, Sc = dofs.unpack(P)
    U = dU + u_inf
    Om = dOm + om_inf
    U[s.fixed] = s.velocities[s.fixed]
    Om[s.fixed] = s.angular_velocities[s.fixed]
    stress = -components_to_tensor(Sc) if dofs.has_stresslets else None
    return U, Om, stress, F, L, diag


def wall_forces_reciprocal(scene: Scene, F, L, S) -> np.ndarray:
    """Excess force per period that the spheres add to each wall, (2, 3) [bottom, top], by the
    reciprocal theorem with the particle-free Couette flows as auxiliary fields:

        top:    sum_a [ -(y_a/H) F_a,c - L_a . (e_y x e_c)/(2H) + S_a[c, y]/H ]
        bottom: sum_a [ -(1 - y_a/H) F_a,c + L_a . (e_y x e_c)/(2H) - S_a[c, y]/H ]

    for c = x, z (F, L exerted on the fluid, S Batchelor's stresslet; the force is the one each
    wall exerts on the fluid, i.e. the force needed to move it). The auxiliary field is linear,
    so only F, L and S of each sphere enter, whatever the sphere's motion: the formula holds
    for free, forced and fixed spheres alike (a held sphere's force reaches the walls by the
    lever rule y/H, 1 - y/H, exactly the split of the x-averaged flow of a periodic row of
    forces in the slit); top + bottom = -sum F (momentum balance). For force- and torque-free
    spheres the top force is sum S_xy / H. The wall-normal component is not defined this way
    (the walls do not move normally) and is NaN.
    """
    H = float(scene.walls.height)
    y = scene.spheres.positions[:, 1]
    out = np.full((2, 3), np.nan)
    ey = np.array([0.0, 1.0, 0.0])
    for c in (0, 2):
        ec = np.zeros(3)
        ec[c] = 1.0
        lev = np.cross(ey, ec)
        tors = (L @ lev) / (2 * H)
        sxy = (S[:, c, 1] / H) if S is not None else 0.0
        out[1, c] = np.sum(-(y / H) * F[:, c] - tors + sxy)
        out[0, c] = np.sum(-(1 - y / H) * F[:, c] + tors - sxy)
    return out


def solve(scene: Scene, *, route: str | None = None, far: FarFieldCache | None = None) -> Solution:
    """Solve the Stokes problem of one configuration.

    Free spheres (not listed in ``spheres.fixed``) carry their external force and torque
    (applied, plus interparticle forces when ``[interparticle]`` is on) and move; fixed spheres
    move as prescribed and their forces and torques are outputs. All spheres are rigid in the
    ambient flow: the imposed linear flow, or between walls the Couette flow of the walls.
    All free: the mobility problem; all fixed: the resistance problem; otherwise mixed.

    Between walls (``[walls]``), set velocity: the wall velocities are given; set force: the top
    wall's x-velocity U solves ``sigma L W = mu (U - U_b)/H L W + dF_top,x(U)`` (exactly, by
    linearity: two solves combined; the known V of fixed spheres, U - u_c(x_c; U_top), is affine
    in U_top too, so this stays exact with prescribed motion, whose velocities are absolute and
    do not follow the solved wall speed). ``Solution.wall_forces`` holds the excess force per period
    that the spheres add to each wall (reciprocal theorem, `wall_forces_reciprocal`).

    Parameters
    ----------
    scene : Scene
    route : {"mobility", "resistance"} or None
        Override the automatic route (mobility route = M directly, only without lubrication).
    far : FarFieldCache or None
        Reuse the far-field matrix of a nearby configuration (multiple time stepping; the
        `Simulation` passes one built from ``[numerics] far_field_refresh``).

    Returns
    -------
    Solution (sign conventions in this module's docstring)
    """
    plan = make_plan(scene, route=route)
    if plan.route == "mobility":
        if far is None:
            with _timed("far_field"):
                A = far_field_matrix(scene, plan.dofs)
        else:
            A = far.matrix(scene, plan.dofs)
    else:
        A = resistance_matrix(scene, plan, far)
    if scene.walls is None:
        U, Om, S, F, L, diag = _core(scene, plan, A, _ambient(scene))
        return Solution(U, Om, S, F, L, plan, diag)
    w = scene.walls
    Ub = np.array(w.bottom_velocity, float)

    def at(Ut):
        U, Om, S, F, L, diag = _core(scene, plan, A, _ambient(scene, Ut, Ub))
        return [U, Om, S, F, L, wall_forces_reciprocal(scene, F, L, S)], diag

    if not w.set_force:
        Ut = np.array(w.top_velocity, float)
        (U, Om, S, F, L, WF), diag = at(Ut)
    else:
        slab = w.slab if w.slab is not None else 2.0 * float(scene.spheres.radii.max())
        area = float(w.period) * slab
        base = np.zeros(3)
        r0, diag = at(base)
        unit = base.copy()
        unit[0] = 1.0
        r1, _ = at(unit)
        total0 = (0.0 - Ub[0]) / w.height * area + r0[5][1, 0]
        total1 = (1.0 - Ub[0]) / w.height * area + r1[5][1, 0]
        if not total1 != total0:
            raise SolverError("set force: the top-wall force does not depend on its velocity; cannot drive by force")
        u_star = (w.shear_stress * area - total0) / (total1 - total0)
        comb = [None if a is None else a + u_star * (b - a) for a, b in zip(r0, r1)]
        U, Om, S, F, L, WF = comb
        Ut = base + u_star * (unit - base)
    return Solution(U, Om, S, F, L, plan, diag, wall_forces=WF, wall_velocities=np.vstack([Ub, Ut]),
                    couette_shear_stress=(Ut - Ub) / w.height)
