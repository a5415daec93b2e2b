"""Whether pyvista can render offscreen here, asked once per interpreter in a subprocess (a broken
OpenGL stack can abort the whole process, not just raise). The probe picks VTK's EGL render
window on Linux without a display, as `wallsd.io.vtk.import_pyvista` does.
"""

from __future__ import annotations

import os
import subprocess
import sys

#: the probe run by `offscreen_problem` in a fresh interpreter
_PROBE = r"""
import os, sys
if sys.platform.startswith("linux") and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
import numpy as np
import pyvista as pv
pv.OFF_SCREEN = True
p = pv.Plotter(off_screen=True, window_size=(64, 48))
p.set_background("white")
p.add_mesh(pv.Sphere(), color="red")
img = p.screenshot(return_img=True)
kind = type(p.render_window).__name__
p.close()
print("WALLSD_PROBE", kind, img.shape[1], img.shape[0], float(img.std()))
"""

_probe_result: dict = {}


def offscreen_problem(timeout: float = 120.0) -> str | None:
    """None when pyvista can render offscreen here, else a sentence saying what fails.

    The probe renders a tiny sphere in a subprocess (a broken OpenGL stack can abort the whole
    process), once per interpreter."""
    if "result" in _probe_result:
        return _probe_result["result"]
    try:
        out = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True, timeout=timeout,
                             env=dict(os.environ))
    except subprocess.TimeoutExpired:
        res = f"the offscreen rendering probe did not finish in {timeout:g} s"
    else:
        line = [ln for ln in out.stdout.splitlines() if ln.startswith("WALLSD_PROBE")]
        if out.returncode != 0 or not line:
            tail = (out.stderr or out.stdout).strip().splitlines()[-3:]
            res = (f"offscreen rendering with pyvista failed (exit code {out.returncode}): "
                   + " | ".join(tail) + "; VTK needs an EGL or OSMesa capable build and its libraries "
                   "(libEGL / libOSMesa), see VTK_DEFAULT_OPENGL_WINDOW")
        else:
            _, kind, w, h, std = line[0].split()
            if (int(w), int(h)) != (64, 48) or float(std) == 0.0:
                res = f"offscreen rendering with {kind} produced a blank or wrongly sized image ({w} x {h})"
            else:
                res = None
    _probe_result["result"] = res
    return res
