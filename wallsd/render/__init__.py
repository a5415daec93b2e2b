"""Pictures of runs: offscreen pyvista frames of the spheres between the walls (PNG files and
movies), matplotlib line plots (traces in time, profiles across the gap), and the ``wallsd
render`` / ``wallsd vtk`` command lines.

The subpackage owns everything drawn from a run file, in four modules:

* `wallsd.render.frames`: the pyvista drawing, `render_frames` (PNG) and `render_movie`, the
  periodic images, camera, colours and time label, and which frames are drawn by default;
* `wallsd.render.plots`: `plot_trace` and `plot_profile`;
* `wallsd.render.offscreen`: `offscreen_problem`, whether offscreen rendering works here;
* `wallsd.render.cli`: the argparse glue and the ``--frames`` / ``--size`` parsing.

It builds on `wallsd.io` (run files, VTK meshes) and `wallsd.errors` only; `wallsd.cli` wires
the command lines into ``wallsd``.

Rendering needs no display: on Linux without ``DISPLAY`` VTK's EGL render window is chosen
(``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow``, set before pyvista is imported, by
`wallsd.io.vtk.import_pyvista`, unless the variable is already set); any other offscreen VTK
build (OSMesa) works through the same variable. `offscreen_problem` tells, in a subprocess that
cannot crash the caller, whether it works.

The plot helpers import matplotlib lazily; it is the optional extra ``wallsd[plot]``. Movies
(`render_movie`, ``wallsd render --movie``) import imageio and imageio-ffmpeg lazily, the extra
``wallsd[movie]``.

Command-line entry points (wired into ``wallsd`` by `wallsd.cli`): `add_render_arguments` +
`cli_render`, `add_vtk_arguments` + `cli_vtk`, and the standalone `main_render` / `main_vtk`.
"""

from __future__ import annotations

from .cli import add_render_arguments, add_vtk_arguments, cli_render, cli_vtk, frame_list, main_render, main_vtk, parse_frames
from .frames import (COLOR_BY, SPHERE_COLOR, WALL_COLOR, default_frames, periodic_images, render_frames, render_movie,
                     world_to_pixel)
from .offscreen import offscreen_problem
from .plots import new_figure, plot_profile, plot_trace

__all__ = ["render_frames", "render_movie", "default_frames", "periodic_images", "offscreen_problem", "plot_trace",
           "plot_profile", "add_render_arguments", "cli_render", "main_render", "add_vtk_arguments", "cli_vtk",
           "main_vtk", "COLOR_BY", "SPHERE_COLOR", "WALL_COLOR", "world_to_pixel", "parse_frames", "frame_list",
           "new_figure"]
