"""HDF5 run files: provenance, frames appended and flushed as the run goes (at most every
`FLUSH_SECONDS`), a checkpoint.

Layout::

    /                     attrs: wallsd_version, versions (JSON: numpy, scipy, numba, h5py),
                          git_commit, created, scene (JSON), scene_toml (the non-default
                          entries as TOML, loadable with wallsd.load_scene), plan (JSON)
    /frames/time          (T,)          [time]
    /frames/step          (T,)          int
    /frames/positions     (T, N, 3)     [length]
    /frames/velocities    (T, N, 3)     [velocity]
    /frames/angular_velocities (T, N, 3) [1/time]
    /frames/forces, torques (T, N, 3) [force], [force length]  exerted by each sphere on the fluid
    /frames/wall_patch_forces (T, P, 3) [force]  patch deviation forces, bottom then top
                          ([run] wall_tractions = true only)
    /frames/stresslets    (T, N, 3, 3)  [force length]   (FTS level only)
    /frames/wall_forces   (T, 2, 3)     [force]  excess per period, bottom/top (walls only), by
                          the reciprocal theorem (normal component: the squeeze flow)
    /frames/wall_velocities (T, 2, 3)   [velocity] bottom/top (walls only)
    /frames/shear_rate, sigma_xy, eta_wall, wall_normal_stress, plug_shear_rate, slip_bottom,
                          slip_top, eta_stresslet, N1, N2  (T,)
                          rheology per frame (walls only; `wallsd.rheology`, `wallsd.analysis.plug`;
                          the last three at FTS level; wall_normal_stress and the plug measures
                          since 2026-12-18: files written before lack them, and their
                          wall_forces[..., 1] are NaN)
    attrs run_stats       JSON: the integrator's counters summed over the run's sessions
                          (steps, solves, rejected_error, rejected_overlap, far_field_builds)
    /program              with a wall program (`wallsd.scene.program`), written at close:
                          strain (T,), and by kind cycle_times, stroboscopic_msd (datasets) and
                          attrs eta1, eta2, cycles, t0, strain_at_off, recovered, reversal_time
                          (`wallsd.analysis.protocols.program_summary`)
    /checkpoint           dataset state (3 + 6N,): time, step, dt (next adaptive step, NaN for
                          Euler), positions (N, 3), far_ref (N, 3; NaN without multiple time
                          stepping), rewritten with every flush in one write, after the frames --
                          what resume reads, so a run killed at any point resumes from a consistent
                          state no later than the frames on disk; mirrored for
                          readers as attrs time, step, dt and datasets positions, far_ref

The checkpoint lets `wallsd run --resume` continue exactly where an interrupted run stopped.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import subprocess
import time as _time
from pathlib import Path

import h5py
import numpy as np

from .._version import __version__
from ..errors import SceneError


#: Per-frame rheology written between walls (`wallsd.analysis.rheology.observables`); the last three
#: need stresslets (FTS level).
OBSERVABLES = ("shear_rate", "sigma_xy", "eta_wall", "wall_normal_stress", "plug_shear_rate", "slip_bottom",
               "slip_top", "eta_stresslet", "N1", "N2")
STRESSLET_OBSERVABLES = ("eta_stresslet", "N1", "N2")


def _plain(v):
    """Scene-dict values as the built-in types tomli-w writes (numpy scalars and arrays to
    Python numbers and lists; None entries dropped, TOML has no null)."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items() if x is not None}
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, str):
        return v
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def to_toml(d: dict) -> str:
    """A scene dict (`Scene.to_dict`) as TOML text (written by tomli-w) that `wallsd.load_scene`
    reads back."""
    import tomli_w

    return tomli_w.dumps(_plain(d))


def versions() -> str:
    """Versions of wallsd and of the libraries that compute (JSON)."""
    import numba
    import scipy

    return json.dumps({"wallsd": __version__, "numpy": np.__version__, "scipy": scipy.__version__,
                       "numba": numba.__version__, "h5py": h5py.__version__})


def git_commit() -> str:
    """The git commit of the wallsd source tree, or "unknown"."""
    try:
        here = Path(__file__).resolve().parent
        out = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5
        )
        return out.stdout.strip() or "unknown"
    except Exception:
        return "unknown"


#: Seconds between flushes of a run file (`H5Writer`): one flush per step cost 5 ms of the
#: classic cell's 30 ms per step (19 small dataset writes and an HDF5 flush).
FLUSH_SECONDS = 1.0


def flush_interval() -> float:
    """`FLUSH_SECONDS`, or ``$WALLSD_FLUSH_SECONDS`` when it is a number >= 0."""
    env = os.environ.get("WALLSD_FLUSH_SECONDS", "").strip()
    try:
        v = float(env)
    except ValueError:
        return FLUSH_SECONDS
    return v if v >= 0 and np.isfinite(v) else FLUSH_SECONDS


class H5Writer:
    """Append frames to an HDF5 run file, flushing after each. It writes what it is handed (the
    `wallsd.dynamics.simulation.Frame`: state, solution, rheology) and computes nothing.

    Parameters
    ----------
    path : str or Path
    model : `wallsd.model.Model` of the run (its scene, plan and walls describe the file)
    every : int, write a frame every this many steps (default: the scene's ``[run] output_every``)
    resume : bool, append to an existing file (written by the same scene) instead of creating
    flush_seconds : float, write and flush the queued frames and the checkpoint at most this
        often (default `FLUSH_SECONDS`, or ``$WALLSD_FLUSH_SECONDS``; 0: after every step). A kill
        loses at most the frames of the last interval, and ``--resume`` recomputes them.
    """

    def __init__(self, path, model, *, every: int | None = None, resume: bool = False,
                 flush_seconds: float | None = None):
        scene, plan = model.scene, model.plan
        self.path = Path(path)
        self.every = scene.run.output_every if every is None else int(every)
        self.model = model
        self.scene = scene
        self.plan = plan
        self.resume = resume
        self.has_s = plan.dofs.has_stresslets
        self.f = None  # opened at the first frame, i.e. after the first successful solve
        self._frames = None  # the frame datasets by name, once the file is open
        self._pending: list = []  # frames queued since the last flush
        self._checkpoint = None  # the latest checkpoint, not yet written
        self._last_step = -1
        self._flushed = None  # monotonic time of the last flush of frames
        self.flush_seconds = flush_interval() if flush_seconds is None else float(flush_seconds)
        self.program = None if scene.walls is None else scene.walls.program  # its cycle ends are always written
        if not self.path.parent.exists():
            raise SceneError(
                f"[run] output: directory {str(self.path.parent)!r} does not exist; create it or "
                "choose another output path"
            )

    def _open(self) -> None:
        scene, plan, n = self.scene, self.plan, self.scene.n_spheres
        if self.resume:
            self.f = h5py.File(self.path, "a")
            return
        self.f = h5py.File(self.path, "w")
        a = self.f.attrs
        a["wallsd_version"] = __version__
        a["git_commit"] = git_commit()
        a["created"] = _dt.datetime.now(_dt.timezone.utc).isoformat()
        a["scene"] = json.dumps(scene.to_dict())
        d = scene.to_dict()
        d["name"] = scene.name
        a["scene_toml"] = to_toml(d)
        a["versions"] = versions()
        a["plan"] = json.dumps(plan.to_dict())
        g = self.f.create_group("frames")
        g.create_dataset("time", (0,), maxshape=(None,), dtype="f8", chunks=(256,))
        g.create_dataset("step", (0,), maxshape=(None,), dtype="i8", chunks=(256,))
        for name in ("positions", "velocities", "angular_velocities", "forces", "torques"):
            g.create_dataset(name, (0, n, 3), maxshape=(None, n, 3), dtype="f8", chunks=(1, n, 3))
        if scene.walls is not None and scene.run.wall_tractions:
            npch = self.model.walls.n_patches
            g.create_dataset("wall_patch_forces", (0, npch, 3), maxshape=(None, npch, 3), dtype="f8",
                             chunks=(1, npch, 3))
        if self.has_s:
            g.create_dataset("stresslets", (0, n, 3, 3), maxshape=(None, n, 3, 3), dtype="f8", chunks=(1, n, 3, 3))
        if scene.walls is not None:
            for name in ("wall_forces", "wall_velocities"):
                g.create_dataset(name, (0, 2, 3), maxshape=(None, 2, 3), dtype="f8", chunks=(64, 2, 3))
            for name in OBSERVABLES if self.has_s else [o for o in OBSERVABLES if o not in STRESSLET_OBSERVABLES]:
                g.create_dataset(name, (0,), maxshape=(None,), dtype="f8", chunks=(256,))
        c = self.f.create_group("checkpoint")
        x0 = np.asarray(scene.spheres.positions, float)
        c.create_dataset("state", data=_pack_state(x0, 0.0, 0, None, None))
        c.create_dataset("positions", data=x0)
        c.attrs["time"] = 0.0
        c.attrs["step"] = 0
        self.f.flush()

    def frame(self, frame) -> None:
        """Queue one frame (the state, the solution at that state and its rheology) if it is due;
        written with the next checkpoint flush (`flush_seconds`)."""
        state, solution = frame.state, frame.solution
        if self.f is None:
            self._open()
        if state.step % self.every and not (self.program is not None and self.program.is_cycle_end(state.time)):
            return  # (a wall program's cycle ends are always written: the stroboscopic frames)
        if self._frames is None:  # dataset handles, looked up once
            self._frames = {name: self.f["frames"][name] for name in self.f["frames"]}
            t = self._frames["time"].shape[0]
            self._last_step = int(self._frames["step"][t - 1]) if t else -1
        if state.step <= self._last_step:  # already written (resumed run)
            return
        self._last_step = state.step
        rec = {"time": state.time, "step": state.step, "positions": state.positions,
               "velocities": solution.velocities, "angular_velocities": solution.angular_velocities,
               "forces": solution.forces, "torques": solution.torques}
        g = self._frames
        if "wall_patch_forces" in g:
            rec["wall_patch_forces"] = frame.wall_patch_forces
        if self.has_s:
            rec["stresslets"] = solution.stresslets
        if "wall_forces" in g:
            rec["wall_forces"] = solution.wall_forces
            rec["wall_velocities"] = solution.wall_velocities
            ob = frame.observables
            for name in OBSERVABLES:
                if name in g:
                    rec[name] = ob[name]
        self._pending.append({k: np.array(v, copy=True) for k, v in rec.items()})
        if self._flushed is None:  # the first frame at once: a run shows progress in its file
            self._write()

    def checkpoint(self, state, model_state: dict | None = None) -> None:
        """Record the state reached (every step) and the model's checkpoint data
        (`wallsd.model.Model.state_dict`: the far-field reference configuration) so that the run
        can be resumed exactly; the queued frames and this checkpoint are written and flushed
        together once `flush_seconds` have passed since the last flush (and on `close`)."""
        if self.f is None:
            self._open()
        far_ref = (model_state or {}).get("far_ref")
        self._checkpoint = (np.array(state.positions, copy=True), float(state.time), int(state.step), state.dt,
                            None if far_ref is None else np.array(far_ref, copy=True))
        if _time.monotonic() - (self._flushed or 0.0) >= self.flush_seconds:
            self._write()

    def _write(self) -> None:
        """Append the queued frames, then the latest checkpoint, then flush: a kill at any point
        leaves a checkpoint no later than the frames on disk (resume recomputes the rest)."""
        g = self._frames
        if self._pending and g is not None:
            t = g["time"].shape[0]
            k = len(self._pending)
            for name, d in g.items():
                d.resize(t + k, axis=0)
                d[t:t + k] = np.stack([r[name] for r in self._pending])
            self._pending = []
        if self._checkpoint is not None:
            x, time, step, dt, far_ref = self._checkpoint
            c = self.f["checkpoint"]
            # the packed record first, in one write: a kill before the flush below leaves either
            # the old or the new state there, never positions of one step with the step count of another
            c["state"][...] = _pack_state(x, time, step, dt, far_ref)
            c["positions"][...] = x
            c.attrs["time"] = time
            c.attrs["step"] = step
            c.attrs["dt"] = np.nan if dt is None else dt
            if far_ref is not None:
                if "far_ref" not in c:
                    c.create_dataset("far_ref", data=far_ref)
                else:
                    c["far_ref"][...] = far_ref
            self._checkpoint = None
        self.f.flush()
        self._flushed = _time.monotonic()

    def run_stats(self, counts: dict) -> None:
        """Add the integrator's counters of one `Simulation.run` (steps, solves, rejected_error,
        rejected_overlap, far_field_builds) to the file's ``run_stats`` attribute (JSON), summed
        over the sessions of a resumed run (a session killed before its end adds nothing)."""
        if self.f is None or not self.f.id.valid:
            return
        old = json.loads(self.f.attrs["run_stats"]) if "run_stats" in self.f.attrs else {}
        for k, v in counts.items():
            old[k] = int(old.get(k, 0)) + int(v)
        self.f.attrs["run_stats"] = json.dumps(old)

    def close(self) -> None:
        """Write what is queued (and, with a wall program, the ``/program`` group) and close the
        file (once; later calls do nothing)."""
        if self.f is not None and self.f.id.valid:
            try:
                self._write()
                self._write_program()
            finally:
                self.f.close()

    def _write_program(self) -> None:
        """``/program``: `wallsd.analysis.protocols.program_summary` of all the frames on disk
        (rewritten by every close, so a resumed run's group covers the whole run)."""
        if self.program is None or "sigma_xy" not in self.f["frames"]:
            return
        from ..analysis.protocols import program_summary

        w = self.model.scene.walls
        g = self.f["frames"]
        s = program_summary(self.program, g["time"][...], g["positions"][...], g["sigma_xy"][...],
                            g["wall_velocities"][:, 1, 0], float(w.height), float(w.period))
        if "program" in self.f:
            del self.f["program"]
        p = self.f.create_group("program")
        for k, v in s.items():
            if isinstance(v, np.ndarray):
                p.create_dataset(k, data=v)
            else:
                p.attrs[k] = v
        self.f.flush()


def _open_run_file(path):
    try:
        f = h5py.File(path, "r", locking=False)
    except OSError as exc:
        raise SceneError(f"{str(path)!r} is not a readable HDF5 run file ({exc}); resume needs a file "
                         "written by `wallsd run`") from None
    if "checkpoint" not in f or "scene" not in f.attrs:
        f.close()
        raise SceneError(f"{str(path)!r} has no wallsd checkpoint/scene; it was not written by `wallsd run`")
    return f


def _pack_state(positions, time, step, dt, far_ref) -> np.ndarray:
    """The checkpoint record (3 + 6N,): time, step, dt, positions, far_ref (NaN where absent)."""
    x = np.asarray(positions, float)
    far = np.full(x.shape, np.nan) if far_ref is None else np.asarray(far_ref, float)
    return np.concatenate([[float(time), float(step), np.nan if dt is None else float(dt)], x.ravel(), far.ravel()])


def _checkpoint_fields(c):
    """(positions, time, step, dt or None, far_ref or None) of a checkpoint group; files from
    before the packed record are read from the attrs and datasets."""
    if "state" in c:
        v = np.array(c["state"])
        n = (len(v) - 3) // 6
        x, far = v[3:3 + 3 * n].reshape(n, 3), v[3 + 3 * n:].reshape(n, 3)
        dt = float(v[2])
        return (x, float(v[0]), int(round(v[1])), dt if np.isfinite(dt) else None,
                None if np.isnan(far).all() else far)
    dt = float(c.attrs.get("dt", np.nan))
    return (np.array(c["positions"]), float(c.attrs["time"]), int(c.attrs["step"]),
            dt if np.isfinite(dt) else None, np.array(c["far_ref"]) if "far_ref" in c else None)


def read_checkpoint(path):
    """(positions, time, step) stored in a run file's checkpoint."""
    with _open_run_file(path) as f:
        return _checkpoint_fields(f["checkpoint"])[:3]


def read_state(path):
    """(State, model_state) stored in a run file's checkpoint: the integrator's `State`
    (positions, time, step, the adaptive step proposed next) and the model's checkpoint data
    (``{"far_ref": ...}``, `wallsd.model.Model.load_state_dict`), for an exact resume."""
    from ..dynamics.integrate import State

    with _open_run_file(path) as f:
        x, t, step, dt, far = _checkpoint_fields(f["checkpoint"])
    return State(x, t, step, dt), {"far_ref": far}


class ResumeRefused(SceneError):
    """Why a run file cannot be continued: ``reason`` is "missing", "unreadable" or "other scene"."""

    def __init__(self, message: str, reason: str):
        super().__init__(message)
        self.reason = reason


def resume_point(path, scene):
    """The one resume rule (``wallsd run --resume`` and sweeps): the (State, model_state) from
    which ``scene``'s run in ``path`` continues exactly. Raises `ResumeRefused` saying why it
    cannot: no such file, not a readable run file, or a file written by a different scene (only
    the name, ``[run] steps``, ``duration`` and ``output`` may differ, `resume_key`)."""
    path = Path(path)
    if not path.is_file():
        raise ResumeRefused(f"--resume: output file {str(path)!r} does not exist; run without --resume first",
                            "missing")
    try:
        stored = read_scene_dict(path)
        state = read_state(path)
    except Exception as exc:  # truncated or foreign file
        msg = str(exc) if isinstance(exc, SceneError) else \
            f"{str(path)!r} is an unreadable run file ({type(exc).__name__}: {exc})"
        raise ResumeRefused(msg, "unreadable") from None
    if resume_key(stored) != resume_key(scene.to_dict()):
        raise ResumeRefused(
            f"--resume: {str(path)!r} was written by a different scene; resume with the same scene (only "
            "[run] steps, the output path and the name may change) or write to a new --output", "other scene")
    return state


def resume_key(scene_dict: dict) -> dict:
    """What must agree between a run file's stored scene and the scene that resumes it: all but
    the name, ``[run] steps``, ``duration`` and ``output`` (`wallsd run --resume`, sweeps)."""
    d = json.loads(json.dumps(scene_dict))
    d.pop("name", None)
    for k in ("steps", "duration", "output"):
        d.get("run", {}).pop(k, None)
    return d


def read_scene_dict(path) -> dict:
    """The scene stored in a run file, as a dict."""
    with _open_run_file(path) as f:
        return json.loads(f.attrs["scene"])
