"""Reading run files: every frame into memory (`read_run` -> `RunFrames`), the stored scene
(`scene_of_run`), and the block averages of the per-frame rheology (`series_averages`), which
``wallsd report``, the end of ``wallsd run`` and sweep summaries all use.

File layout: `wallsd.io.hdf5`.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from ..analysis.observables import block_average
from ..errors import MeshError, SceneError
from .hdf5 import OBSERVABLES

__all__ = ["RunFrames", "read_run", "scene_of_run", "run_walls", "series_averages"]


@dataclass(frozen=True, eq=False)
class RunFrames:
    """The frames of a run file, loaded into memory.

    Attributes
    ----------
    path : Path
    scene_dict : dict, the scene stored in the file (root attribute ``scene``)
    radii : (N,) [length]
    time : (T,) [time]; step : (T,) int
    positions, velocities, angular_velocities : (T, N, 3)
    stresslets : (T, N, 3, 3) or None
    wall_forces, wall_velocities : (T, 2, 3) or None (bottom, top)
    observables : dict of (T,) arrays or None: the per-frame rheology (`wallsd.io.hdf5.OBSERVABLES`)
    attrs : dict, the file's provenance attributes (version, git commit, created, scene, plan)
    """

    path: Path
    scene_dict: dict
    radii: np.ndarray
    time: np.ndarray
    step: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    angular_velocities: np.ndarray
    stresslets: np.ndarray | None
    wall_forces: np.ndarray | None
    wall_velocities: np.ndarray | None
    observables: dict | None = None
    attrs: dict | None = None
    forces: np.ndarray | None = None
    torques: np.ndarray | None = None
    wall_patch_forces: np.ndarray | None = None

    @property
    def scene(self):
        """The `wallsd.scene.Scene` of the run (see `scene_of_run`)."""
        return scene_of_run(self)

    @property
    def n_frames(self) -> int:
        return len(self.time)

    @property
    def n_spheres(self) -> int:
        return self.positions.shape[1]

    @property
    def height(self) -> float | None:
        w = self.scene_dict.get("walls")
        return None if w is None else float(w["height"])

    @property
    def period(self) -> float | None:
        w = self.scene_dict.get("walls")
        return None if w is None else float(w["period"])


def _radii_from_dict(d: dict, n: int) -> np.ndarray:
    sph = d.get("spheres", {})
    if "radii" in sph:
        r = np.asarray(sph["radii"], float)
    elif "radius" in sph:
        r = np.full(n, float(sph["radius"]))
    else:
        r = np.ones(n)
    if r.shape != (n,):
        raise SceneError(f"run file: the stored scene has {r.shape[0]} radii but the frames have {n} spheres")
    return r


def read_run(run_path) -> RunFrames:
    """Load every frame of an HDF5 run file written by `wallsd.io.hdf5.H5Writer` (also
    `wallsd.read_run`).

    Raises SceneError when the file is missing, unreadable or not a wallsd run file, or has no
    frames yet."""
    p = Path(run_path)
    if not p.is_file():
        raise SceneError(f"run file {str(p)!r} not found; write one with `wallsd run`")
    try:
        f = h5py.File(p, "r", locking=False)
    except OSError as exc:
        raise SceneError(f"{str(p)!r} is not a readable HDF5 run file ({exc})") from None
    with f:
        if "scene" not in f.attrs or "frames" not in f:
            raise SceneError(f"{str(p)!r} has no scene attribute or /frames group; it was not written by `wallsd run`")
        g = f["frames"]
        missing = [k for k in ("time", "positions", "velocities", "angular_velocities") if k not in g]
        if missing:
            raise SceneError(f"{str(p)!r}: /frames lacks {', '.join(missing)}")
        t = np.array(g["time"], float)
        if len(t) == 0:
            raise SceneError(f"{str(p)!r} has no frames yet (the run stopped before its first solve)")
        d = json.loads(f.attrs["scene"])
        pos = np.array(g["positions"], float)

        def opt(name):
            return np.array(g[name], float) if name in g else None

        return RunFrames(
            path=p,
            scene_dict=d,
            radii=_radii_from_dict(d, pos.shape[1]),
            time=t,
            step=np.array(g["step"], np.int64) if "step" in g else np.arange(len(t), dtype=np.int64),
            positions=pos,
            velocities=np.array(g["velocities"], float),
            angular_velocities=np.array(g["angular_velocities"], float),
            stresslets=opt("stresslets"),
            wall_forces=opt("wall_forces"),
            wall_velocities=opt("wall_velocities"),
            observables={k: np.array(g[k], float) for k in OBSERVABLES if k in g} or None,
            forces=opt("forces"),
            torques=opt("torques"),
            wall_patch_forces=opt("wall_patch_forces"),
            attrs={k: (v if isinstance(v, (int, float)) else str(v)) for k, v in f.attrs.items()},
        )


def scene_of_run(run: RunFrames):
    """The `wallsd.scene.Scene` stored in a run file. Relative wall mesh paths that do not
    resolve from the working directory are tried against the run file's folder."""
    from ..scene import Scene

    d = run.scene_dict
    try:
        return Scene.from_dict(d)
    except (SceneError, MeshError) as first:
        w = d.get("walls", {})
        if not w.get("bottom_mesh"):
            raise
        d2 = json.loads(json.dumps(d))
        base = run.path.resolve().parent
        for k in ("bottom_mesh", "top_mesh"):
            if not os.path.isabs(w[k]):
                d2["walls"][k] = str(base / w[k])
        try:
            return Scene.from_dict(d2)
        except (SceneError, MeshError):
            raise first from None


def run_walls(run: RunFrames):
    """(bottom, top) `wallsd.walls.mesh.PatchMesh` of the run's scene, or None without walls."""
    if run.scene_dict.get("walls") is None:
        return None
    from ..model.build import build_walls

    sw = build_walls(scene_of_run(run).walls)  # cheap: the patch system is built lazily
    return sw.bottom, sw.top


def series_averages(path, names=OBSERVABLES, skip: float = 0.0) -> dict:
    """Block averages (`wallsd.analysis.observables.block_average`) of a run file's per-frame
    series ``names`` over the frames with t >= ``skip`` (non-finite values left out).

    Returns a dict: ``frames`` (all), ``frames_used``, ``t_first``, ``t_last`` (of those used, or
    None), ``present`` (the names the file has), ``samples`` (finite values used, per name),
    ``t_end`` (the last frame's time) and, per name, a
    `BlockAverage` or None when the file has no such series or fewer than two finite values."""
    p = Path(path)
    try:
        f = h5py.File(p, "r", locking=False)
    except OSError as exc:
        raise SceneError(f"{str(p)!r} is not a readable HDF5 run file ({exc})") from None
    with f:
        if "frames" not in f or "time" not in f["frames"]:
            raise SceneError(f"{str(p)!r} has no /frames/time; it was not written by `wallsd run`")
        g = f["frames"]
        t = np.array(g["time"])
        keep = t >= skip
        out = {"frames": int(len(t)), "frames_used": int(keep.sum()),
               "t_first": float(t[keep][0]) if keep.any() else None,
               "t_last": float(t[keep][-1]) if keep.any() else None,
               "t_end": float(t[-1]) if len(t) else None, "present": [q for q in names if q in g],
               "samples": {}}
        for q in names:
            if q not in g:
                out[q] = None
                continue
            v = np.array(g[q])[keep]
            v = v[np.isfinite(v)]
            out["samples"][q] = int(len(v))
            out[q] = block_average(v) if len(v) >= 2 else None
    return out
