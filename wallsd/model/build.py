"""The walls a scene's ``[walls]`` table describes, built once per distinct table and shared
by the models of that cell (their patch systems are factored lazily, on the first solve)."""

from __future__ import annotations

from functools import lru_cache

from ..errors import SceneError
from ..geometry import SlitCell
from ..walls.slit import SlitWalls, graded_walls

__all__ = ["MAX_PATCHES", "MAX_STRUCTURED_PATCHES", "build_walls"]

#: Largest number of patches (both walls) of a mesh that is not uniform columns in x (the dense
#: patch system); meshes of uniform columns are factored per Fourier mode and only the memory
#: check of the plan limits them.
MAX_PATCHES = 8000
#: Largest number of patches of generated meshes (uniform columns, factored per Fourier mode):
#: checked from the edge counts before anything is meshed.
MAX_STRUCTURED_PATCHES = 200_000

_FROM_FILES: dict = {}


@lru_cache(maxsize=8)
def _graded(height, period, half_width, patch_size, patch_growth, images) -> SlitWalls:
    return graded_walls(height, period, half_width, patch_size, patch_growth, images=images)


def build_walls(w) -> SlitWalls:
    """The patch walls a scene's ``[walls]`` table describes. Kept per distinct table (mesh files
    keyed on path and modification time), so models of the same cell share one factored patch
    system; the patch system itself is factored lazily, on the first solve."""
    if w.meshes is not None:
        import os

        key = tuple((os.path.abspath(p), os.path.getmtime(p)) for p in (w.bottom_mesh, w.top_mesh))
        key += (float(w.height), float(w.period), int(w.images))
        if key not in _FROM_FILES:
            if len(_FROM_FILES) > 8:
                _FROM_FILES.clear()
            _FROM_FILES[key] = SlitWalls(SlitCell(float(w.height), float(w.period)), w.meshes[0], w.meshes[1],
                                         int(w.images))
        return _FROM_FILES[key]
    from ..walls.mesh import graded_edges

    nz = len(graded_edges(float(w.near_half_width), float(w.patch_size), float(w.patch_growth))) - 1
    count = 2 * max(1, int(round(float(w.period) / float(w.patch_size)))) * nz
    if count > MAX_STRUCTURED_PATCHES:
        raise SceneError(f"[walls]: the patch mesh would have {count} patches; at most {MAX_STRUCTURED_PATCHES}: raise "
                         "patch_size or patch_growth, or reduce half_width")
    sw = _graded(float(w.height), float(w.period), float(w.near_half_width), float(w.patch_size),
                 float(w.patch_growth), int(w.images))
    if sw.n_patches > MAX_PATCHES and sw.columns is None:
        raise SceneError(f"[walls]: the patch mesh has {sw.n_patches} patches (dense patch system of "
                         f"{(3 * sw.n_patches) ** 2 * 8 / 2**30:.1f} GiB); at most {MAX_PATCHES}: raise patch_size "
                         "or patch_growth, or reduce half_width")
    return sw
