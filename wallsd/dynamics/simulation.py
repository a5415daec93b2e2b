"""The loop: a state, the model (`wallsd.solve`), an integrator and writers on a cadence."""

from __future__ import annotations

import logging
import time as _time
from dataclasses import replace

import numpy as np

from ..errors import OverlapError
from .integrate import State, euler_step, heun_step
from ..model.plan import make_plan
from ..model.solve import FarFieldCache, solve
from ..scene import Scene

log = logging.getLogger(__name__)


#: A run whose adaptive steps stay below dt * STALL_FRACTION for STALL_STEPS steps in a row is
#: stopped with an OverlapError (it would otherwise crawl at the gap floor).
STALL_FRACTION = 1e-3
STALL_STEPS = 500


def finished(run, time: float, step: int, target: int | None = None) -> bool:
    """The stopping rule of a run's ``[run]`` settings: ``duration`` reached (to round-off), else
    ``target`` (default ``run.steps``) steps done."""
    if run.duration is not None:
        return time >= run.duration * (1 - 1e-12)
    return step >= (run.steps if target is None else target)


def preflight(scene: Scene):
    """Every check a run makes before its first step, without the heavy work: the scene is
    already validated on construction; here the plan is made and the walls are meshed (mesh
    files read and checked, the patch-count limit applied; nothing is factored). ``wallsd check``
    and `Simulation` both call this. Returns the Plan."""
    plan = make_plan(scene)
    if scene.walls is not None:
        from ..walls.slit import walls_for_scene

        walls_for_scene(scene.walls)
    return plan


class Simulation:
    """Integrate a scene in time.

    Free spheres move with the solved velocities; fixed spheres (``[spheres] fixed``) with their
    prescribed ones (the solve returns those for them), so they advance by exactly ``U t``;
    between walls every sphere is wrapped into 0 <= x < L after each step. A prescribed velocity
    that carries a fixed sphere into a wall stops the run with an OverlapError naming the sphere
    (`wallsd.integrate`); one that carries it out of the wall near region in z is the scene's
    SceneError at the first configuration beyond it.

    Parameters
    ----------
    scene : Scene
    writers : list of objects with ``frame(state, solution)``, ``checkpoint(state)`` and
        ``close()`` (e.g. `wallsd.io.hdf5.H5Writer`, `wallsd.io.progress.ProgressWriter`)
    state : State or None, start from here (resume) instead of the scene's positions
    """

    def __init__(self, scene: Scene, writers=(), state: State | None = None):
        self.scene = scene
        self.plan = preflight(scene)
        self.writers = list(writers)
        self.state = state or State(np.array(scene.spheres.positions), 0.0, 0)
        self.last_solution = None
        self.far = FarFieldCache(scene.numerics.far_field_refresh)
        if self.state.far_ref is not None:
            # resumed run: rebuild the cached far field where the interrupted run had built it
            self.far.matrix(scene.with_positions(self.state.far_ref), self.plan.dofs)
        self.stats = {"solves": 0, "rejected_error": 0, "rejected_overlap": 0}

    @property
    def _cell(self):
        if self.scene.walls is None:
            return None
        from ..geometry import SlitCell

        return SlitCell(self.scene.walls.height, self.scene.walls.period)

    @property
    def _advice(self) -> str:
        sc = self.scene
        if sc.lubrication is None and sc.interparticle is None:
            return ("reduce dt, or turn on [lubrication] or the [interparticle] repulsion, which keep "
                    "spheres apart")
        if sc.interparticle is None:
            return "reduce dt, or add the [interparticle] repulsion to keep a minimum gap"
        return "reduce dt (the repulsion range is 1/tau; steps must resolve it)"

    def _solve_at(self, positions):
        return solve(self.scene.with_positions(positions), far=self.far)

    def _done(self, target) -> bool:
        return finished(self.scene.run, self.state.time, self.state.step, target)

    def run(self, steps: int | None = None) -> State:
        """Advance ``steps`` steps (default: the scene's ``[run] steps`` minus those done, or up
        to ``[run] duration``)."""
        sc = self.scene
        run = sc.run
        target = run.steps if steps is None else self.state.step + steps
        radii = sc.spheres.radii

        def velocity(p):
            return self._solve_at(p).velocities

        from ..model import solve as _res

        _res.reset_timings()
        t_start = _time.perf_counter()
        short = 0
        try:
            while not self._done(target):
                sol = self._solve_at(self.state.positions)
                self.stats["solves"] += 1
                for w in self.writers:
                    w.frame(self.state, sol)
                h = run.dt
                if run.integrator == "euler":
                    if run.duration is not None:
                        h = min(h, run.duration - self.state.time)
                    new, _ = euler_step(velocity, self.state, radii, h, U0=sol.velocities,
                                        advice=self._advice, cell=self._cell, fixed=sc.spheres.fixed)
                else:
                    h = self.state.dt or run.dt
                    if run.duration is not None:
                        h = min(h, run.duration - self.state.time)
                    new, _, h_done, nxt = heun_step(velocity, self.state, radii, h, run.tolerance, U0=sol.velocities,
                                                    dt_max=run.dt, advice=self._advice, cell=self._cell,
                                                    stats=self.stats, fixed=sc.spheres.fixed)
                    new = replace(new, dt=nxt)
                    short = short + 1 if h_done < run.dt * STALL_FRACTION else 0
                    if short >= STALL_STEPS:
                        raise OverlapError(
                            f"the run stalled at t = {new.time:.6g}: {short} steps in a row shorter than "
                            f"dt x {STALL_FRACTION:g} (spheres pressed against each other or a wall down to the "
                            f"gap floor); {self._advice}")
                if self.far._ref is not None and self.far.refresh > 0:
                    new = replace(new, far_ref=np.array(self.far._ref))
                self.state = new
                for w in self.writers:
                    w.checkpoint(self.state)
            final = self._solve_at(self.state.positions)
            self.last_solution = final
            for w in self.writers:
                w.frame(self.state, final)
        finally:
            for w in self.writers:
                w.close()
        self.stats["far_field_builds"] = self.far.builds
        tim = dict(_res.TIMINGS)
        tim["total"] = _time.perf_counter() - t_start
        tim["other"] = tim["total"] - sum(v for k, v in tim.items() if k != "total")
        self.stats["timings"] = tim
        return self.state
