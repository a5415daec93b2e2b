"""Parameter sweeps: many ordinary runs, one viscosity curve.

A rheology study is a curve, not a run: the relative viscosity and N1 against phi_A, a/H or the
repulsion strength, averaged over seeds. A sweep file (TOML) names a base scene (a scene file or
a generated Couette cell), a grid (or a list) of overrides and the seeds; every member (one point
of the grid, one seed) runs as an ordinary run writing its own HDF5 file (`Simulation` +
`H5Writer` with the scene's ``[run]`` settings, as ``wallsd run`` does, only the output path
is the sweep's). At the end a summary (``summary.md``, ``summary.json``: block-averaged mean and
error per member, mean and error bars over seeds per point) and plots (``eta_r.png``,
``N1.png`` against the first swept parameter) are written.

Sweep file::

    name = "phi sweep"                 # default: the file's stem
    output_dir = "sweep_phi"           # relative to the sweep file's folder (default: its stem)
    seeds = [1, 2, 3]                  # [cell] only (couette_cell's seed); default [0]
    base = "scene.toml"                # EITHER a scene file (relative to the sweep file) ...
    [cell]                             # ... OR wallsd.experiments.couette.couette_cell keyword arguments
    n = 25
    phi_area = 0.4
    duration = 20.0
    set = ["numerics.far_field_refresh=0.1"]   # (top level, before [cell]) fixed overrides, all members
    [grid]                             # full factorial, in the order written
    "cell.phi_area" = [0.3, 0.4]       # "cell.KEY": a couette_cell argument
    "interparticle.F0" = [0.01, 0.1]   # "TABLE.KEY": a scene entry (as `wallsd run --set`)
    # or, instead of [grid], an explicit list: [[points]] tables with the same keys each
    [execution]
    processes = 2                      # local worker processes (default: the usable cores; 0: in this process)
    scheduler = "tcp://host:8786"      # run on this Dask scheduler instead
    skip = 5.0                         # frames with t < skip are left out of the averages

With ``base`` the positions are those of the scene file, so seeds would only repeat the same run:
``seeds`` must then be omitted (or ``[0]``). Members are run in the order points x seeds.

Files: ``OUTPUT_DIR/members/NAME.h5`` per member, NAME from the parameter values and the seed
(e.g. ``phi_area=0.3_F0=0.01_seed=1``; it does not depend on the member's position in the grid,
so an extended grid reuses the runs it already has), ``members.json`` (index -> name, file,
parameters, seed; written before anything runs), ``summary.json``, ``summary.md``,
``eta_r.png``, ``N1.png``.

Resume (a member's file already there):

* finished (its checkpoint reached the scene's ``[run]`` end: ``duration`` or ``steps``, and the
  last frame is written) -> skipped; its numbers are read back from the file (so a new ``skip``
  applies to old runs too);
* unfinished, written by the same scene (up to the name, ``[run] steps``/``duration`` and the
  output path, the rule of ``wallsd run --resume``) -> continued exactly from its checkpoint,
  the same machinery as ``wallsd run --resume``; a longer ``duration`` therefore extends
  finished members;
* unreadable, or written by a different scene -> deleted and run again from the start.

Execution: local worker processes (``spawn`` start; ``OMP/OPENBLAS/MKL/NUMBA_NUM_THREADS=1`` in the
workers, so that they do not oversubscribe the cores and compute bit for bit what a Dask worker
computes, whose nanny sets the same; the rest of the environment, e.g. ``NUMBA_CACHE_DIR``, is
inherited); ``processes = 0`` runs the members one after another in this process (no isolation;
the calling process's BLAS threads apply, which changes results at round-off level, ~1e-15).
With a scheduler address the same member function is mapped over a Dask distributed cluster
(``pip install 'wallsd[sweep]'``); the workers must see the output folder at the same path (a
shared file system). A member that raises is recorded with its error type and message and does
not stop the others. Scripts that call `run_sweep` with local processes need the
``if __name__ == "__main__":`` guard (spawned workers import the main module).
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import hashlib
import inspect
import itertools
import json
import math
import os
import re
import sys
import time as _time
import tomllib
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import SceneError, WallsdError

__all__ = [
    "Sweep",
    "Member",
    "SweepResult",
    "load_sweep",
    "run_sweep",
    "run_member",
    "member_scene",
    "member_stats",
    "file_status",
    "summarize",
    "write_summary",
    "plot_sweep",
    "add_sweep_arguments",
    "cli_sweep",
    "QUANTITIES",
]

#: Per-frame rheology averaged per member (datasets of `wallsd.io.hdf5`).
QUANTITIES = ("eta_wall", "eta_stresslet", "N1", "N2")

#: Exit code of ``wallsd sweep`` when at least one member failed (the others finished).
EXIT_MEMBER_FAILED = 1

_TOP_KEYS = ("name", "output_dir", "seeds", "base", "cell", "grid", "points", "set", "execution")
_EXECUTION_KEYS = ("processes", "scheduler", "skip")
#: couette_cell arguments the sweep sets itself.
_CELL_RESERVED = ("seed", "output", "name")
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


# --------------------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------------------
def _unknown(key: str, allowed, where: str) -> SceneError:
    hint = difflib.get_close_matches(str(key), list(allowed), n=1, cutoff=0.5)
    msg = f"{where} unknown key {key!r}"
    msg += f"; did you mean {hint[0]!r}?" if hint else f"; allowed keys: {', '.join(sorted(allowed))}"
    return SceneError(msg)


def _check_keys(table, allowed, where: str) -> None:
    if not isinstance(table, dict):
        raise SceneError(f"{where} expected a table, got {type(table).__name__}")
    for key in table:
        if key not in allowed:
            raise _unknown(key, allowed, where)


def _scene_keys() -> dict[str, tuple[str, ...]]:
    """Keys a "TABLE.KEY" override may name, per scene table (as `Scene.from_dict` reads them)."""
    from .scene import _SPHERE_KEYS, Lubrication, Numerics, Repulsion, Run, Walls

    def names(cls):
        return tuple(f.name for f in dataclasses.fields(cls) if not f.name.startswith("_"))

    return {
        "spheres": tuple(_SPHERE_KEYS),
        "flow": ("shear_rate", "gradient", "strain", "vorticity"),
        "interparticle": ("kind",) + names(Repulsion),
        "lubrication": ("enabled",) + names(Lubrication),
        "walls": names(Walls),
        "numerics": names(Numerics),
        "run": tuple(k for k in names(Run) if k != "output"),
    }


def _cell_keys() -> tuple[str, ...]:
    from .experiments.couette import couette_cell

    return tuple(k for k in inspect.signature(couette_cell).parameters if k not in _CELL_RESERVED)


def _check_param_key(key, *, has_cell: bool, where: str) -> None:
    """A swept or fixed override key: "cell.KEY" (couette_cell argument) or "TABLE.KEY"."""
    if not isinstance(key, str) or key.count(".") != 1 or not all(key.split(".")):
        raise SceneError(f"{where} {key!r}: expected 'table.key' (a scene entry, e.g. 'interparticle.F0') "
                         "or 'cell.key' (a couette_cell argument, e.g. 'cell.phi_area')")
    table, name = key.split(".")
    if table == "cell":
        if not has_cell:
            raise SceneError(f"{where} {key!r}: 'cell.*' keys set couette_cell arguments and need a [cell] "
                             "table instead of base")
        if name in _CELL_RESERVED:
            raise SceneError(f"{where} {key!r}: the sweep sets couette_cell's {name!r} itself"
                             + ("; list the seeds in `seeds`" if name == "seed" else ""))
        allowed = _cell_keys()
        if name not in allowed:
            raise _unknown(name, allowed, f"{where} {key!r}: couette_cell has no argument {name!r};")
        return
    tables = _scene_keys()
    if table == "run" and name == "output":
        raise SceneError(f"{where} {key!r}: the sweep chooses each member's output file; use output_dir")
    if table not in tables:
        raise _unknown(table, list(tables) + ["cell"], f"{where} {key!r}: scene table")
    if name not in tables[table]:
        raise _unknown(name, tables[table], f"{where} {key!r}: [{table}]")


def _check_value(value, where: str):
    if isinstance(value, dict) or not isinstance(value, (int, float, str, bool, list)):
        raise SceneError(f"{where}: expected a number, string, boolean or array, got {value!r:.80}")
    if isinstance(value, float) and not math.isfinite(value):
        raise SceneError(f"{where}: expected a finite number, got {value!r}")
    if isinstance(value, list):
        for v in value:
            _check_value(v, where)
    return value


def _canon(v) -> str:
    return json.dumps(v, sort_keys=True)


def _label_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list):
        return ",".join(_label_value(x) for x in v)
    return str(v)


def _show(v) -> str:
    """A parameter value as text for tables and legends."""
    return _label_value(v) if not isinstance(v, list) else "[" + _label_value(v) + "]"


def _parse_set(item, where: str) -> tuple[str, Any]:
    if not isinstance(item, str) or "=" not in item:
        raise SceneError(f"{where}: expected 'table.key=value', got {item!r}")
    key, raw = item.split("=", 1)
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key.strip(), value


def _cpu_count() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


# --------------------------------------------------------------------------------------
# the sweep
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Member:
    """One run of a sweep: a point of the grid and a seed.

    Attributes
    ----------
    index : position in the sweep (points x seeds, seeds innermost)
    point : index of its grid point
    name : file stem, from the parameter values and the seed
    params : {key: value} of the swept parameters
    seed : couette_cell seed, or None for a base scene file
    """

    index: int
    point: int
    name: str
    params: dict
    seed: int | None

    @property
    def file(self) -> str:
        """Path of the member's run file relative to the output folder."""
        return f"members/{self.name}.h5"

    def to_dict(self) -> dict:
        return {"index": self.index, "point": self.point, "name": self.name, "file": self.file,
                "params": self.params, "seed": self.seed}


@dataclass(frozen=True, eq=False)
class Sweep:
    """A parameter sweep (build with `load_sweep` or `Sweep.from_dict`).

    Attributes
    ----------
    name : str
    output_dir : Path, where the member files and the summary go
    seeds : tuple of int, or (None,) for a base scene file
    base : dict or None, the base scene (`Scene.to_dict`) when a scene file is given
    cell : dict or None, couette_cell keyword arguments otherwise
    parameters : tuple of str, the swept keys in order (the first is the plots' abscissa)
    points : tuple of dict, {key: value} per grid point
    fixed : tuple of (key, value), overrides applied to every member before the point's
    processes : int or None, local worker processes (None: the usable cores; 0: in this process)
    scheduler : str or None, Dask scheduler address
    skip : float, frames with t < skip are left out of the averages
    """

    name: str
    output_dir: Path
    seeds: tuple
    base: dict | None = None
    cell: dict | None = None
    parameters: tuple = ()
    points: tuple = ({},)
    fixed: tuple = ()
    processes: int | None = None
    scheduler: str | None = None
    skip: float = 0.0
    source: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_dict(cls, d: dict, root: str | Path = ".", *, default_name: str = "sweep") -> "Sweep":
        """Validate a sweep dict (the TOML layout of this module's docstring); relative paths are
        resolved against ``root`` (the sweep file's folder)."""
        root = Path(root)
        _check_keys(d, _TOP_KEYS, "sweep:")
        name = d.get("name", default_name)
        if not isinstance(name, str) or not name:
            raise SceneError(f"sweep: name must be a non-empty string, got {name!r}")
        out = d.get("output_dir", default_name)
        if not isinstance(out, str) or not out:
            raise SceneError(f"sweep: output_dir must be a folder path (string), got {out!r}")
        output_dir = (root / out).resolve()

        if ("base" in d) == ("cell" in d):
            raise SceneError("sweep: give exactly one of base = 'scene.toml' (a scene file) and a [cell] table "
                             "(wallsd.experiments.couette.couette_cell arguments)")
        base = cell = None
        if "base" in d:
            if not isinstance(d["base"], str):
                raise SceneError(f"sweep: base must be a scene file path, got {d['base']!r}")
            from .scene import load_scene

            sc = load_scene(root / d["base"])
            base = sc.to_dict()
            base["name"] = sc.name
        else:
            _check_keys(d["cell"], _cell_keys() + _CELL_RESERVED, "[cell]")
            for k in _CELL_RESERVED:
                if k in d["cell"]:
                    raise SceneError(f"[cell] {k}: the sweep sets couette_cell's {k!r} itself"
                                     + ("; list the seeds in `seeds`" if k == "seed" else ""))
            cell = {k: _check_value(v, f"[cell] {k}") for k, v in d["cell"].items()}

        if "seeds" in d:
            seeds = d["seeds"]
            if (not isinstance(seeds, list) or not seeds
                    or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds)):
                raise SceneError(f"sweep: seeds must be a non-empty list of integers, got {seeds!r}")
            if len(set(seeds)) != len(seeds):
                raise SceneError(f"sweep: repeated seed in {seeds}")
            if base is not None and seeds != [0]:
                raise SceneError("sweep: seeds need a [cell] table (they seed couette_cell's random start); a base "
                                 "scene file has fixed positions, so every seed would repeat the same run: "
                                 "remove seeds or use [cell]")
        else:
            seeds = [0]
        seeds = (None,) if base is not None else tuple(seeds)

        fixed = []
        sets = d.get("set", [])
        if not isinstance(sets, list):
            raise SceneError(f"sweep: set must be a list of 'table.key=value' strings, got {sets!r}")
        for item in sets:
            key, value = _parse_set(item, "sweep: set")
            _check_param_key(key, has_cell=cell is not None, where="sweep: set")
            fixed.append((key, _check_value(value, f"sweep: set {key!r}")))

        if "grid" in d and "points" in d:
            raise SceneError("sweep: give either [grid] (full factorial) or [[points]] (an explicit list), not both")
        if "grid" in d:
            grid = d["grid"]
            if not isinstance(grid, dict) or not grid:
                raise SceneError("[grid]: expected a table of 'key' = [values, ...]")
            for key, values in grid.items():
                _check_param_key(key, has_cell=cell is not None, where="[grid]")
                if not isinstance(values, list) or not values:
                    raise SceneError(f"[grid] {key!r}: expected a non-empty list of values, got {values!r:.80}")
                for v in values:
                    _check_value(v, f"[grid] {key!r}")
                canon = [_canon(v) for v in values]
                if len(set(canon)) != len(canon):
                    raise SceneError(f"[grid] {key!r}: repeated value in {values!r:.80}")
            parameters = tuple(grid)
            points = tuple(dict(zip(parameters, combo)) for combo in itertools.product(*grid.values()))
        elif "points" in d:
            pts = d["points"]
            if not isinstance(pts, list) or not pts or not all(isinstance(p, dict) for p in pts):
                raise SceneError("[[points]]: expected a list of tables, each {key = value, ...}")
            parameters = tuple(pts[0])
            for i, p in enumerate(pts):
                if set(p) != set(parameters):
                    raise SceneError(f"[[points]] {i}: keys {sorted(p)} differ from the first point's "
                                     f"{sorted(parameters)}; every point must set the same keys")
                for key, v in p.items():
                    _check_param_key(key, has_cell=cell is not None, where=f"[[points]] {i}")
                    _check_value(v, f"[[points]] {i} {key!r}")
            points = tuple({k: p[k] for k in parameters} for p in pts)
            canon = [_canon(p) for p in points]
            dup = next((i for i, c in enumerate(canon) if c in canon[:i]), None)
            if dup is not None:
                raise SceneError(f"[[points]] {dup}: repeats point {canon.index(canon[dup])}")
        else:
            parameters, points = (), ({},)

        ex = d.get("execution", {})
        _check_keys(ex, _EXECUTION_KEYS, "[execution]")
        processes = ex.get("processes")
        if processes is not None and (isinstance(processes, bool) or not isinstance(processes, int) or processes < 0):
            raise SceneError(f"[execution] processes: expected an integer >= 0 (0: in this process), got {processes!r}")
        scheduler = ex.get("scheduler")
        if scheduler is not None and (not isinstance(scheduler, str) or not scheduler):
            raise SceneError(f"[execution] scheduler: expected an address such as 'tcp://host:8786', got {scheduler!r}")
        skip = ex.get("skip", 0.0)
        if isinstance(skip, bool) or not isinstance(skip, (int, float)) or not math.isfinite(skip) or skip < 0:
            raise SceneError(f"[execution] skip: expected a time >= 0, got {skip!r}")

        sw = cls(name=name, output_dir=output_dir, seeds=seeds, base=base, cell=cell, parameters=parameters,
                 points=points, fixed=tuple(fixed), processes=processes, scheduler=scheduler, skip=float(skip),
                 source=copy.deepcopy(d))
        sw.members()  # name collisions are input errors
        if cell is not None:
            sw._check_cell()
        return sw

    def _check_cell(self) -> None:
        """Build the base cell (no grid values) once here, so that a bad [cell] is one clear error
        rather than a failure of every member."""
        from .experiments.couette import couette_cell

        kw = dict(self.cell)
        kw.update({k[5:]: v for k, v in self.fixed if k.startswith("cell.")})
        try:
            couette_cell(**kw, seed=self.seeds[0], output="check.h5")
        except SceneError as exc:
            raise SceneError(f"[cell]: {exc}") from None
        except (TypeError, ValueError) as exc:
            raise SceneError(f"[cell]: couette_cell({', '.join(f'{k}={v!r}' for k, v in kw.items())}) failed: "
                             f"{exc}") from None

    def replace(self, **changes) -> "Sweep":
        """A copy with some fields changed (e.g. ``processes``, ``scheduler``, ``skip``)."""
        return dataclasses.replace(self, **changes)

    def _short(self) -> dict[str, str]:
        tails = [k.split(".", 1)[1] for k in self.parameters]
        return {k: (t if tails.count(t) == 1 else k) for k, t in zip(self.parameters, tails)}

    def members(self) -> list[Member]:
        """All members, points x seeds (seeds innermost)."""
        short = self._short()
        out, names = [], {}
        for ip, p in enumerate(self.points):
            for seed in self.seeds:
                parts = [f"{short[k]}={_label_value(v)}" for k, v in p.items()]
                if seed is not None:
                    parts.append(f"seed={seed}")
                name = re.sub(r"[^A-Za-z0-9._+,=-]", "_", "_".join(parts) or "base")
                if len(name) > 150:
                    digest = hashlib.sha1(_canon([p, seed]).encode()).hexdigest()[:10]
                    name = f"{name[:138]}_{digest}"
                if name in names:
                    raise SceneError(f"sweep: points {names[name]} and {ip} both name their file {name!r}; "
                                     "make the values distinct")
                names[name] = ip
                out.append(Member(len(out), ip, name, dict(p), seed))
        return out

    def spec(self, member: Member) -> dict:
        """What a worker needs to run ``member`` (plain, picklable data)."""
        return {
            "index": member.index,
            "point": member.point,
            "name": member.name,
            "file": member.file,
            "params": member.params,
            "seed": member.seed,
            "path": str(self.output_dir / member.file),
            "scene_name": f"{self.name}: {member.name}",
            "base": self.base,
            "cell": self.cell,
            "overrides": [list(kv) for kv in self.fixed] + [[k, v] for k, v in member.params.items()],
            "skip": self.skip,
        }

    def to_dict(self) -> dict:
        """The sweep as read (for the provenance in summary.json)."""
        return copy.deepcopy(self.source)


def load_sweep(path: str | Path, overrides: list[str] | None = None) -> Sweep:
    """Read a sweep file (layout in this module's docstring); ``overrides`` adds ``"table.key=value"``
    entries for every member (after the file's own ``set``; "cell.key=value" too).

    Raises
    ------
    SceneError
        file missing or not valid TOML, unknown keys (with a "did you mean"), bad values, a bad
        [cell] or base scene.
    """
    from .scene import read_toml

    p = Path(path)
    d = read_toml(p, "sweep")
    if overrides:
        if not isinstance(d.get("set", []), list):
            raise SceneError(f"sweep: set must be a list of 'table.key=value' strings, got {d['set']!r}")
        d["set"] = list(d.get("set", [])) + list(overrides)
    return Sweep.from_dict(d, p.parent, default_name=p.stem)


# --------------------------------------------------------------------------------------
# one member (runs in a worker process, locally or on a Dask worker)
# --------------------------------------------------------------------------------------
def member_scene(spec: dict):
    """The member's `Scene`: the base (scene file dict or couette_cell with the seed), the fixed
    and the point's overrides, ``[run] output`` = the member's file."""
    from .scene import Scene

    overrides = [(k, v) for k, v in spec["overrides"]]
    cell_over = {k[5:]: copy.deepcopy(v) for k, v in overrides if k.startswith("cell.")}
    scene_over = [(k, v) for k, v in overrides if not k.startswith("cell.")]
    if spec["cell"] is not None:
        from .experiments.couette import couette_cell

        kw = copy.deepcopy(spec["cell"])
        kw.update(cell_over)
        try:
            sc = couette_cell(**kw, seed=spec["seed"], output=spec["path"], name=spec["scene_name"])
        except TypeError as exc:
            raise SceneError(f"couette_cell: {exc}") from None
        if not scene_over:
            return sc
        d = sc.to_dict()
    else:
        d = copy.deepcopy(spec["base"])
    for key, value in scene_over:
        table, name = key.split(".")
        t = d.setdefault(table, {})
        if not isinstance(t, dict):
            raise SceneError(f"override {key!r}: [{table}] is not a table in this scene")
        t[name] = copy.deepcopy(value)
    d.setdefault("run", {})["output"] = spec["path"]
    d["name"] = spec["scene_name"]
    return Scene.from_dict(d)


def file_status(scene, path) -> tuple[str, Any, str]:
    """What to do with a member's file: ("new" | "done" | "resume" | "restart", (State,
    model_state) or None, why); the resume decision is `wallsd.io.hdf5.resume_point`'s."""
    import h5py

    from .dynamics.simulation import finished
    from .errors import SceneError
    from .io.hdf5 import resume_point

    path = Path(path)
    if not path.exists():
        return "new", None, ""
    try:
        state = resume_point(path, scene)
        with h5py.File(path, "r", locking=False) as f:
            steps = f["frames/step"]
            last = int(steps[steps.shape[0] - 1]) if steps.shape[0] else -1
    except SceneError as exc:
        why = ("the file was written by a different scene" if "different scene" in str(exc)
               else f"unreadable run file ({exc})")
        return "restart", None, why
    except Exception as exc:  # unreadable, truncated or foreign file: run again
        return "restart", None, f"unreadable run file ({type(exc).__name__})"
    st = state[0]
    if finished(scene.run, st.time, st.step) and (last == st.step or st.step % scene.run.output_every):
        return "done", state, ""
    return "resume", state, ""


def member_stats(path, skip: float = 0.0) -> dict:
    """Block averages of a run file's per-frame rheology over the frames with t >= skip
    (`wallsd.io.runfile.series_averages`): {quantity: {mean, stderr, converged, samples} or
    None}, plus the frame count and the time range used."""
    from .io.runfile import series_averages

    av = series_averages(path, QUANTITIES, skip)
    out = {k: av[k] for k in ("frames", "frames_used", "t_first", "t_last")}
    for q in QUANTITIES:
        b = av[q]
        out[q] = None if b is None else {"mean": float(b.mean), "stderr": float(b.stderr),
                                         "converged": bool(b.converged), "samples": av["samples"][q]}
    return out


def _record(spec: dict) -> dict:
    return {"index": spec["index"], "point": spec["point"], "name": spec["name"], "file": spec["file"],
            "params": spec["params"], "seed": spec["seed"], "status": None, "note": "", "error": None,
            "steps": None, "time": None, "stats": None, "wall_time": None}


def _error(exc: BaseException) -> dict:
    msg = " ".join(str(exc).split()) or repr(exc)
    err = {"type": type(exc).__name__, "message": msg}
    if not isinstance(exc, WallsdError):  # not an input or solver error: keep where it happened
        err["traceback"] = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))[-4000:]
    return err


def run_member(spec: dict) -> dict:
    """Run (or skip, or resume) one member and return its record (a plain dict): index, name,
    file, params, seed, status ("ran", "resumed", "skipped" or "failed"), note, error
    ({type, message} or None), steps, time, stats (`member_stats`), wall_time.

    Never raises for a failing member (the error is in the record), so that the others go on."""
    t0 = _time.perf_counter()
    rec = _record(spec)
    try:
        from .io.hdf5 import H5Writer
        from .dynamics.simulation import Simulation

        scene = member_scene(spec)
        path = Path(spec["path"])
        what, state, why = file_status(scene, path)
        if what == "done":
            rec["status"] = "skipped"
            rec["steps"], rec["time"] = int(state[0].step), float(state[0].time)
        else:
            if what == "restart":
                path.unlink()
                rec["note"] = f"run again from the start: {why}"
                state = None
            st, ms = state if state is not None else (None, None)
            sim = Simulation(scene, state=st, model_state=ms)
            sim.writers = [H5Writer(path, sim.model, resume=state is not None)]
            final = sim.run()
            rec["status"] = "resumed" if state is not None else "ran"
            if state is not None:
                rec["note"] = f"continued from t = {st.time:.6g} (step {st.step})"
            rec["steps"], rec["time"] = int(final.step), float(final.time)
        rec["stats"] = member_stats(path, spec["skip"])
    except Exception as exc:
        rec["status"] = "failed"
        rec["error"] = _error(exc)
    rec["wall_time"] = _time.perf_counter() - t0
    return rec


def _failed_record(spec: dict, exc: BaseException) -> dict:
    rec = _record(spec)
    rec["status"] = "failed"
    rec["error"] = _error(exc)
    return rec


# --------------------------------------------------------------------------------------
# execution
# --------------------------------------------------------------------------------------
class _ThreadEnvironment:
    """Set the thread-count variables for worker processes started inside (restored after)."""

    def __init__(self, threads: int):
        self.threads = str(threads)
        self.saved = {}

    def __enter__(self):
        for k in _THREAD_VARS:
            self.saved[k] = os.environ.get(k)
            os.environ[k] = self.threads
        return self

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _pool_round(specs, processes: int, on_record, fn) -> list:
    """Run ``specs`` in a fresh pool; returns the (spec, exception) of the members whose worker
    died (the pool is then broken for every member still in it)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    broken = []
    # spawn: a fresh interpreter per worker (safe with numba's and BLAS's threads); the workers
    # are started during submit, so they inherit the thread settings (and NUMBA_CACHE_DIR etc.).
    # One thread each, as in a Dask worker (its nanny sets OMP/MKL/OPENBLAS_NUM_THREADS=1): the
    # BLAS thread count changes results at round-off level, and a sweep should not depend on where
    # it ran.
    with _ThreadEnvironment(1):
        ex = ProcessPoolExecutor(max_workers=processes, mp_context=multiprocessing.get_context("spawn"))
        try:
            futures = {ex.submit(fn, spec): spec for spec in specs}
        except BaseException:
            ex.shutdown(wait=True, cancel_futures=True)
            raise
    try:
        for fut in as_completed(futures):
            try:
                rec = fut.result()
            except BrokenProcessPool as exc:
                broken.append((futures[fut], exc))
                continue
            except Exception as exc:  # e.g. the spec did not pickle
                rec = _failed_record(futures[fut], exc)
            on_record(rec)
    finally:
        ex.shutdown(wait=True, cancel_futures=True)
    return broken


def _run_local(specs, processes: int, on_record, fn=None) -> None:
    """Run the members in local worker processes (0: in this process). A worker that dies (out of
    memory, a crash) breaks its pool for every member still in it: those are run again in a fresh
    pool, and when a round finishes none of them, each alone, so that only the member that kills
    its worker fails."""
    fn = fn or run_member
    if processes == 0:
        for spec in specs:
            on_record(fn(spec))
        return
    pending = list(specs)
    while pending:
        broken = _pool_round(pending, min(processes, len(pending)), on_record, fn)
        if len(broken) < len(pending):
            pending = [spec for spec, _ in broken]
            continue
        for spec in pending:  # no progress: isolate them
            for spec_, exc in _pool_round([spec], 1, on_record, fn):
                on_record(_failed_record(spec_, type(exc)(
                    f"{exc} (its worker process died: out of memory, a crash, or run_sweep called from a script "
                    "without the `if __name__ == '__main__':` guard that spawned processes need)")))
        return


def _run_dask(specs, scheduler, on_record) -> None:
    try:
        import distributed
    except ImportError:
        raise WallsdError("running a sweep on a Dask scheduler needs dask.distributed: "
                          "pip install 'wallsd[sweep]' (or pip install 'dask[distributed]')") from None
    own = isinstance(scheduler, str)
    if own:
        try:
            client = distributed.Client(scheduler, set_as_default=False)
        except Exception as exc:
            raise WallsdError(f"cannot connect to the Dask scheduler at {scheduler!r}: "
                              f"{' '.join(str(exc).split()) or type(exc).__name__}") from None
    else:
        client = scheduler
    try:
        futures = client.map(run_member, specs, pure=False)
        by_key = {f.key: spec for f, spec in zip(futures, specs)}
        for fut in distributed.as_completed(futures, loop=client.loop):
            try:
                rec = fut.result()
            except Exception as exc:  # the worker died or the task was lost
                rec = _failed_record(by_key[fut.key], exc)
            on_record(rec)
            fut.release()
    finally:
        if own:
            client.close()


@dataclass
class SweepResult:
    """What `run_sweep` did.

    Attributes
    ----------
    members : list of member records (`run_member`), in member order
    points : list of per-point aggregates (`summarize`)
    failed : the records of the members that failed
    executed : names of the members that ran or were resumed (not skipped)
    files : paths written (summary.json, summary.md, the plots)
    wall_time : seconds
    """

    members: list
    points: list
    failed: list
    executed: list
    files: list
    wall_time: float

    @property
    def ok(self) -> bool:
        return not self.failed


def _message(rec: dict, done: int, total: int) -> str:
    head = f"[{done}/{total}] {rec['name']}"
    if rec["status"] == "failed":
        e = rec["error"]
        return f"{head}: FAILED: {e['type']}: {e['message']}"
    st = rec["stats"] or {}
    eta = st.get("eta_wall")
    val = f"eta_r = {eta['mean']:.5g} +- {eta['stderr']:.2g}" if eta else "no eta_r"
    note = f" ({rec['note']})" if rec["note"] else ""
    return f"{head}: {rec['status']} in {rec['wall_time']:.3g} s, t = {rec['time']:.4g}, {val}{note}"


def run_sweep(sweep: Sweep, *, client=None, echo=None, write: bool = True) -> SweepResult:
    """Run every member of ``sweep`` (skipping finished ones, resuming unfinished ones) and write
    the summary and the plots.

    Parameters
    ----------
    sweep : Sweep; its ``processes``/``scheduler``/``skip`` choose how (use `Sweep.replace`)
    client : a ``distributed.Client`` to use instead of ``sweep.scheduler``
    echo : callable(str) for progress lines (e.g. ``print``), or None
    write : write members.json, summary.json, summary.md and the plots to ``sweep.output_dir``
    """
    t0 = _time.perf_counter()
    members = sweep.members()
    specs = [sweep.spec(m) for m in members]
    try:
        (sweep.output_dir / "members").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SceneError(f"sweep: output_dir {str(sweep.output_dir)!r} cannot be created ({exc.strerror or exc}); "
                         "choose another output_dir") from None
    if write:
        _write_json(sweep.output_dir / "members.json",
                    {"name": sweep.name, "members": [m.to_dict() for m in members]})
    records: dict[int, dict] = {}

    def on_record(rec):
        records[rec["index"]] = rec
        if echo is not None:
            echo(_message(rec, len(records), len(specs)))

    target = client if client is not None else sweep.scheduler
    if echo is not None:
        np_ = _processes(sweep, len(specs))
        where = (f"Dask scheduler {target}" if isinstance(target, str) else "a Dask client") if target is not None \
            else (f"{np_} local process(es)" if np_ else "this process")
        echo(f"wallsd sweep {sweep.name!r}: {len(specs)} member(s) on {where} -> {sweep.output_dir}")
    if target is not None:
        _run_dask(specs, target, on_record)
    else:
        _run_local(specs, _processes(sweep, len(specs)), on_record)
    recs = [records[i] for i in sorted(records)]
    summary = summarize(sweep, recs)
    files = write_summary(sweep, recs, summary, echo=echo) if write else []
    return SweepResult(members=recs, points=summary["points"], failed=[r for r in recs if r["status"] == "failed"],
                       executed=[r["name"] for r in recs if r["status"] in ("ran", "resumed")], files=files,
                       wall_time=_time.perf_counter() - t0)


def _processes(sweep: Sweep, n_members: int) -> int:
    """Local worker processes: as many as asked (default: the usable cores), at most one per member;
    0 = in this process."""
    p = sweep.processes if sweep.processes is not None else _cpu_count()
    return 0 if p == 0 else max(1, min(p, n_members))


# --------------------------------------------------------------------------------------
# summary
# --------------------------------------------------------------------------------------
def summarize(sweep: Sweep, records: list) -> dict:
    """Per point and quantity: ``mean`` over the seeds that succeeded, ``se_seeds`` (the standard
    error over seeds, std(ddof=1)/sqrt(n), None for one seed), ``se_runs`` (the pooled per-run
    block-average error, sqrt(sum stderr_i^2)/n) and ``error`` (se_seeds when n >= 2, else se_runs:
    the error bar of the tables and plots)."""
    import numpy as np

    points = []
    for ip, p in enumerate(sweep.points):
        mine = [r for r in records if r["point"] == ip]
        ok = [r for r in mine if r["status"] != "failed" and r["stats"] is not None]
        pt = {"point": ip, "params": p, "members": [r["name"] for r in mine], "seeds": [r["seed"] for r in ok],
              "failed": [r["name"] for r in mine if r["status"] == "failed"]}
        for q in QUANTITIES:
            vals = [r["stats"][q] for r in ok if r["stats"].get(q) is not None]
            if not vals:
                pt[q] = None
                continue
            m = np.array([v["mean"] for v in vals])
            e = np.array([v["stderr"] for v in vals])
            n = len(m)
            se_seeds = float(np.std(m, ddof=1) / math.sqrt(n)) if n >= 2 else None
            se_runs = float(math.sqrt(float(np.sum(e**2))) / n)
            pt[q] = {"mean": float(m.mean()), "se_seeds": se_seeds, "se_runs": se_runs,
                     "error": se_seeds if se_seeds is not None else se_runs, "n": n,
                     "converged": all(v["converged"] for v in vals)}
        points.append(pt)
    from . import __version__

    return {"name": sweep.name, "wallsd_version": __version__, "skip": sweep.skip,
            "parameters": list(sweep.parameters), "seeds": list(sweep.seeds), "sweep": sweep.to_dict(),
            "points": points, "members": records, "failed": [
                {"name": r["name"], "params": r["params"], "seed": r["seed"], **r["error"]}
                for r in records if r["status"] == "failed"]}


def _clean(x):
    """JSON without NaN/inf (as null)."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    return x


def _write_json(path: Path, data) -> Path:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(_clean(data), indent=1, allow_nan=False) + "\n")
    tmp.replace(path)
    return path


def _num(x, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def _markdown(summary: dict) -> str:
    params = summary["parameters"]
    lines = [f"# Sweep {summary['name']}", ""]
    nm = len(summary["members"])
    nf = len(summary["failed"])
    lines.append(f"{nm} member(s), {nf} failed; averages over frames with t >= {summary['skip']:g}; "
                 "`± seeds`: standard error over seeds, `± runs`: pooled block-average error of the runs "
                 "(wallsd.analysis.observables.block_average).")
    lines.append("")
    head = [*params, "seeds", "eta_r", "± seeds", "± runs", "N1", "± seeds", "± runs"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for pt in summary["points"]:
        row = [_show(pt["params"][k]) for k in params]
        total = len(pt["members"])
        row.append(f"{len(pt['seeds'])}/{total}")
        for q in ("eta_wall", "N1"):
            s = pt[q]
            row += ["-", "-", "-"] if s is None else [
                _num(s["mean"], ".6g") + ("" if s["converged"] else " *"), _num(s["se_seeds"], ".2g"),
                _num(s["se_runs"], ".2g")]
        lines.append("| " + " | ".join(row) + " |")
    if any(pt[q] is not None and not pt[q]["converged"] for pt in summary["points"] for q in ("eta_wall", "N1")):
        lines += ["", "\\* some run's block-average error bar has not converged (run longer)."]
    lines += ["", "## Members", "", "| member | status | t | frames used | eta_r | ± | N1 | ± | note |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in summary["members"]:
        st = r["stats"] or {}
        eta, n1 = st.get("eta_wall"), st.get("N1")
        note = f"{r['error']['type']}: {r['error']['message']}" if r["error"] else r["note"]
        note = note.replace("|", "\\|")
        lines.append(f"| {r['name']} | {r['status']} | {_num(r['time'], '.4g')} | "
                     f"{st.get('frames_used', '-')} | {_num(eta and eta['mean'], '.6g')} | "
                     f"{_num(eta and eta['stderr'], '.2g')} | {_num(n1 and n1['mean'], '.6g')} | "
                     f"{_num(n1 and n1['stderr'], '.2g')} | {note} |")
    if summary["failed"]:
        lines += ["", "## Failed members", ""]
        lines += [f"* {f['name']}: {f['type']}: {f['message']}" for f in summary["failed"]]
    return "\n".join(lines) + "\n"


def write_summary(sweep: Sweep, records: list, summary: dict | None = None, *, echo=None) -> list[Path]:
    """Write ``summary.json``, ``summary.md`` and (with matplotlib) ``eta_r.png``, ``N1.png`` to the
    sweep's output folder; returns the paths written."""
    summary = summary or summarize(sweep, records)
    out = sweep.output_dir
    out.mkdir(parents=True, exist_ok=True)
    files = [_write_json(out / "summary.json", summary)]
    (out / "summary.md").write_text(_markdown(summary))
    files.append(out / "summary.md")
    files += _plots(sweep, summary, echo)
    return files


def _plots(sweep: Sweep, summary: dict, echo) -> list[Path]:
    import importlib.util

    note = None
    if not sweep.parameters:
        note = "no swept parameter: no plots"
    elif importlib.util.find_spec("matplotlib") is None:
        note = "matplotlib is not installed: no plots (pip install 'wallsd[plot]')"
    if note:
        if echo is not None:
            echo(f"wallsd sweep: {note}")
        return []
    files = []
    for q, fname, label in (("eta_wall", "eta_r.png", "eta_r (wall force)"), ("N1", "N1.png", "N1")):
        if any(pt[q] is not None for pt in summary["points"]):
            try:
                files.append(plot_sweep(summary["points"], list(sweep.parameters), q, sweep.output_dir / fname,
                                        ylabel=label, title=sweep.name))
            except WallsdError as exc:
                if echo is not None:
                    echo(f"wallsd sweep: no plot {fname}: {exc}")
    return files


def plot_sweep(points: list, parameters: list, quantity: str, path, *, ylabel: str = "", title: str | None = None,
               figsize=(6.4, 4.2), dpi: int = 120) -> Path:
    """``quantity`` (mean with its error bar, `summarize`) against the first parameter, one line per
    combination of the other parameters, saved to ``path``."""
    import numpy as np

    from .render import _figure

    key, others = parameters[0], parameters[1:]
    xs_all = [pt["params"][key] for pt in points]
    numeric = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in xs_all)
    categories = list(dict.fromkeys(_show(x) for x in xs_all))
    groups: dict[str, list] = {}
    for pt in points:
        s = pt[quantity]
        if s is None:
            continue
        label = ", ".join(f"{k} = {_show(pt['params'][k])}" for k in others)
        x = pt["params"][key]
        xv = float(x) if numeric else float(categories.index(_show(x)))
        err = s["error"] if s["error"] is not None else np.nan
        groups.setdefault(label, []).append((xv, s["mean"], err))
    fig = _figure(figsize)
    ax = fig.add_subplot()
    for label, rows in groups.items():
        rows.sort()
        a = np.array(rows, float)
        ax.errorbar(a[:, 0], a[:, 1], yerr=a[:, 2], marker="o", capsize=3, label=label or None)
    if not numeric:
        ax.set_xticks(range(len(categories)), categories)
    ax.set_xlabel(key)
    ax.set_ylabel(ylabel or quantity)
    if title:
        ax.set_title(title)
    if others:
        ax.legend(fontsize="small")
    ax.grid(True, alpha=0.3)
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    return path


# --------------------------------------------------------------------------------------
# command line (wired into `wallsd` by cli.py)
# --------------------------------------------------------------------------------------
def add_sweep_arguments(parser):
    """Arguments of ``wallsd sweep``."""
    parser.add_argument("sweep", help="sweep TOML file (base scene or [cell], [grid] or [[points]], seeds)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="run the members on this Dask scheduler, e.g. tcp://host:8786 (overrides [execution])")
    parser.add_argument("--local", action="store_true",
                        help="run in local processes even if the sweep file names a scheduler")
    parser.add_argument("--processes", "-j", type=int, default=None,
                        help="local worker processes (default: [execution] processes, else the usable cores; "
                             "0 = one after another in this process)")
    parser.add_argument("--skip", type=float, default=None,
                        help="leave out frames before this time in the averages (overrides [execution] skip)")
    parser.add_argument("--set", action="append", default=[], metavar="TABLE.KEY=VALUE",
                        help="override an entry for every member, e.g. --set run.duration=50 or --set cell.n=36")
    parser.add_argument("--dry-run", action="store_true", help="list the members and their files, run nothing")
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress lines")
    return parser


def cli_sweep(args) -> int:
    """``wallsd sweep``: args from `add_sweep_arguments`. Returns 0 when every member finished,
    `EXIT_MEMBER_FAILED` (1) when some failed (the others finished and the summary is written);
    raises WallsdError (SceneError for a bad sweep file or arguments)."""
    if args.local and args.scheduler:
        raise SceneError("sweep: --local and --scheduler contradict each other; give one")
    if args.processes is not None and args.processes < 0:
        raise SceneError(f"sweep: --processes: expected an integer >= 0 (0: in this process), got {args.processes}")
    if args.skip is not None and not (math.isfinite(args.skip) and args.skip >= 0):
        raise SceneError(f"sweep: --skip: expected a time >= 0, got {args.skip}")
    sweep = load_sweep(args.sweep, args.set)
    changes = {}
    if args.processes is not None:
        changes["processes"] = args.processes
    if args.skip is not None:
        changes["skip"] = float(args.skip)
    if args.scheduler:
        changes["scheduler"] = args.scheduler
    if args.local:
        changes["scheduler"] = None
    sweep = sweep.replace(**changes)
    if args.dry_run:
        members = sweep.members()
        print(f"sweep {sweep.name!r}: {len(members)} member(s) -> {sweep.output_dir}")
        for m in members:
            there = "exists" if (sweep.output_dir / m.file).exists() else "new"
            print(f"  {m.index:4d}  {m.file}  ({there})")
        return 0

    def echo(line):
        print(line, file=sys.stderr, flush=True)

    res = run_sweep(sweep, echo=None if args.quiet else echo)
    md = (sweep.output_dir / "summary.md").read_text()
    print(md.split("\n## Members")[0].rstrip("\n"))  # the curve; the members are in summary.md
    if not args.quiet:
        echo(f"wallsd sweep: {len(res.members)} member(s), {len(res.executed)} run, "
             f"{len(res.members) - len(res.executed) - len(res.failed)} skipped (finished), {len(res.failed)} "
             f"failed, in {res.wall_time:.3g} s; wrote {', '.join(str(p.name) for p in res.files)} in "
             f"{sweep.output_dir}")
    for r in res.failed:
        print(f"wallsd sweep: member {r['name']} failed: {r['error']['type']}: {r['error']['message']}",
              file=sys.stderr)
    return EXIT_MEMBER_FAILED if res.failed else 0
