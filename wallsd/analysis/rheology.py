"""Rheology of a Couette cell: relative viscosity by two routes, normal stress differences.

Cell: walls y = 0 and y = H, period L in x, suspension slab of thickness W (``[walls] slab``,
default 2 a_max: a monolayer), volume ``V = L H W``; shear rate ``gamma = (U_top,x -
U_bottom,x)/H`` (given for set velocity, solved for set force); mu = 1.

**Wall route.** The force per period the top wall exerts on the fluid along x is the
particle-free Couette force ``mu gamma L W`` plus the excess ``dF_x`` the spheres add
(`wallsd.model.solve.wall_forces_reciprocal`)::

    eta_r(wall) = 1 + dF_top,x / (mu gamma L W)

**Stresslet route.** The volume-averaged particle stress (Batchelor 1970; with the force dipoles
of the non-hydrodynamic forces and the antisymmetric part of the torques)::

    Pi_jk = (1/V) sum_i [ S_i,jk + (1/2) eps_jkl L_i,l ] - (1/V) [ sum_pairs f_j r_k + sum_i F^app_i,j y_i delta_ky ]

with S Batchelor's stresslet, L the torque on the fluid, ``f`` the repulsive force on the second
sphere of a pair and ``r`` the minimum-image vector to it (pair virial; periodic-safe), and
``F^app`` the applied (external) forces, whose dipole is taken about the bottom wall (the only
component a slit defines: the force is transmitted to the walls in proportion to height); the
walls' repulsion (normal) adds its dipole about the wall that exerts it, to Pi_yy only. Then::

    eta_r(stresslet) = 1 + Pi_xy / (mu gamma),   N1 = Pi_xx - Pi_yy,   N2 = Pi_yy - Pi_zz

(the solvent's 2 mu E has no normal-stress differences; the isotropic pressure cancels.)
The two shear routes are the same identity of a Stokes flow (the reciprocal theorem with the
Couette flow as the auxiliary field), evaluated by two independent codes; they agree to round-off
(tests/physics/test_rheology.py, 1e-12). The wall route is what a rheometer measures; the
stresslet route gives the full tensor.

**Fixed spheres** (prescribed motion, e.g. a rough wall of spheres or a dragged probe) are part
of the cell: both routes include the force that holds or drives them (its shear component reaches
the top wall by the lever rule ``y/H``: ``-F_x y/H`` in the wall force, the dipole ``F_x y`` about
the bottom wall in Pi), and they agree to round-off with fixed spheres too
(tests/physics/test_prescribed_motion_walls.py). ``eta_r`` is then the apparent viscosity of
the cell, ``sigma_xy / gamma`` with ``gamma`` from the wall velocities: it is not the viscosity of
a suspension of force-free spheres (a row of spheres held at rest next to a wall, for instance,
shrinks the effective gap; a probe dragged along x adds its drag).
"""

from __future__ import annotations

import numpy as np

from ..forces import repulsion_pairs, wall_repulsion_forces

_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


def slab_thickness(scene) -> float:
    """W [length]: ``[walls] slab`` or twice the largest radius (a monolayer)."""
    w = scene.walls
    return float(w.slab) if w.slab is not None else 2.0 * float(scene.spheres.radii.max())


def cell_volume(scene) -> float:
    """V = L H W [length^3]."""
    w = scene.walls
    return float(w.period) * float(w.height) * slab_thickness(scene)


def shear_rate(scene, solution) -> float:
    """gamma = (U_top,x - U_bottom,x)/H [1/time] of a solved configuration."""
    wv = solution.wall_velocities
    return float(wv[1, 0] - wv[0, 0]) / float(scene.walls.height)


def particle_stress(scene, solution) -> np.ndarray:
    """The particle stress Pi (3, 3) [force/length^2] (module docstring). Needs stresslets
    (FTS level) and walls."""
    if solution.stresslets is None:
        raise ValueError("particle_stress needs stresslets: use [numerics] level = 'FTS'")
    V = cell_volume(scene)
    Pi = solution.stresslets.sum(axis=0) + 0.5 * np.einsum("jkl,l->jk", _EPS, solution.torques.sum(axis=0))
    x = scene.spheres.positions
    F_app = np.array(scene.spheres.forces, float)
    free = ~scene.spheres.fixed
    F_app[~free] = 0.0
    dip = np.zeros((3, 3))
    dip[:, 1] = (F_app * x[:, 1:2]).sum(axis=0)
    if scene.interparticle is not None:
        ip = scene.interparticle
        i, j, rvec, fj = repulsion_pairs(x, scene.spheres.radii, ip.F0, ip.tau, float(scene.walls.period))
        dip += np.einsum("pj,pk->jk", fj, rvec)
        if ip.walls:  # wall-sphere repulsion: a normal force dipole about the wall that exerts it
            _, fb, ft = wall_repulsion_forces(x, scene.spheres.radii, float(scene.walls.height), ip.F0, ip.tau)
            dip[1, 1] += float(np.sum(fb * x[:, 1]) + np.sum(ft * (x[:, 1] - float(scene.walls.height))))
    # fixed spheres: their forces on the fluid are outputs. The part the holder exerts (the force
    # on the fluid less the interparticle and wall repulsion on the sphere, whose dipoles are
    # already counted above) is a dipole about the bottom wall, like an applied force
    from ..model.solve import external_forces

    Ff = np.where(free[:, None], 0.0, solution.forces - external_forces(scene))
    dip[:, 1] += (Ff * x[:, 1:2]).sum(axis=0)
    return (Pi - dip) / V


def wall_patch_forces(scene, solution) -> np.ndarray:
    """Deviation forces (P, 3) [force] each wall patch exerts on the fluid (bottom patches first,
    then top), beyond the uniform particle-free Couette traction; their sums per wall are
    `wall_forces_direct`."""
    from ..dofs import tensor_to_components
    from ..model.plan import make_plan
    from ..scene import Numerics
    from ..walls.slit import patch_forces, walls_for_scene

    w = walls_for_scene(scene.walls)
    d = make_plan(scene.replace(numerics=Numerics(symmetry="none", level=scene.numerics.level))).dofs
    S = -tensor_to_components(solution.stresslets) if solution.stresslets is not None else None
    P = d.pack(solution.forces, solution.torques, S)
    return patch_forces(scene.spheres.positions, scene.spheres.radii, d, w, P).reshape(-1, 3)


def wall_forces_direct(scene, solution) -> np.ndarray:
    """Excess force per period on [bottom, top] wall (2, 3) [force] as the *direct* sum of the
    patch deviation forces (the momentum-balance route; exerted by each wall on the fluid). It is
    the only route to the wall-normal component (the reciprocal theorem needs a normal wall motion
    the slit does not have). Accuracy (tests/physics/test_walls_driving.py): the force-induced
    parts agree with the reciprocal theorem to 1 %, the shear-induced part to 5 % (the far, coarse
    patches); the sum over both walls balances the spheres' net force exactly. Costs one
    sphere-patch coupling and a solve with the full (not mirror-halved) patch system."""
    from ..walls.slit import walls_for_scene

    f = wall_patch_forces(scene, solution)
    nb = walls_for_scene(scene.walls).bottom.n_patches
    return np.stack([f[:nb].sum(axis=0), f[nb:].sum(axis=0)])


def observables(scene, solution) -> dict:
    """Per-configuration rheology of a Couette cell: ``shear_rate``, ``eta_wall``,
    ``eta_stresslet``, ``N1``, ``N2`` (particle normal stress differences, [force/length^2]),
    ``sigma_xy`` (top-wall shear stress [force/length^2]) and the top-wall excess force ``dF_top``
    (3,). Viscosities are NaN at zero shear rate."""
    if scene.walls is None:
        raise ValueError("observables: the Couette-cell rheology needs [walls]")
    g = shear_rate(scene, solution)
    L, W = float(scene.walls.period), slab_thickness(scene)
    dF = solution.wall_forces[1]
    sigma = g + dF[0] / (L * W)
    out = {"shear_rate": g, "sigma_xy": sigma, "dF_top": np.array(dF)}
    with np.errstate(divide="ignore", invalid="ignore"):
        out["eta_wall"] = sigma / g if g != 0 else np.nan
        if solution.stresslets is not None:
            Pi = particle_stress(scene, solution)
            out["eta_stresslet"] = 1.0 + Pi[0, 1] / g if g != 0 else np.nan
            out["N1"] = Pi[0, 0] - Pi[1, 1]
            out["N2"] = Pi[1, 1] - Pi[2, 2]
            out["particle_stress"] = Pi
    return out
