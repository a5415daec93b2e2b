"""Parameter sweeps: many ordinary runs, one viscosity curve.

A rheology study is a curve, not a run: the relative viscosity and N1 against phi_A, a/H or the
repulsion strength, averaged over seeds. A sweep file (TOML) names a base scene (a scene file or
a generated Couette cell), a grid (or a list) of overrides and the seeds; every member (one point
of the grid, one seed) runs as an ordinary run writing its own HDF5 file (`Simulation` +
`H5Writer` with the scene's ``[run]`` settings, as ``wallsd run`` does, only the output path
is the sweep's). At the end a summary (``summary.md``, ``summary.json``: block-averaged mean and
error per member, mean and error bars over seeds per point) and plots (``eta_r.png``,
``N1.png`` against the first swept parameter) are written.

This subpackage owns the sweep, from the file to the curve:

* `wallsd.sweep.params`: the keys an override may name ("cell.KEY", "TABLE.KEY"), its values,
  and how they read in file names and tables;
* `wallsd.sweep.spec`: the sweep file's schema (layout in its docstring) and validation,
  `load_sweep`, `Sweep` and its members (`Member`: the grid expanded, points x seeds);
* `wallsd.sweep.member`: one member: its scene, the resume decision for its file
  (`wallsd.io.hdf5.resume_point`'s) and `run_member`;
* `wallsd.sweep.run`: `run_sweep` over local worker processes or a Dask cluster;
* `wallsd.sweep.summary`: statistics per member (`wallsd.io.runfile.series_averages`) and per
  point, ``summary.json``, ``summary.md`` and the plots;
* `wallsd.sweep.cli`: ``wallsd sweep`` (`add_sweep_arguments`, `cli_sweep`).

Files: ``OUTPUT_DIR/members/NAME.h5`` per member, ``members.json``, ``summary.json``,
``summary.md``, ``eta_r.png``, ``N1.png``. The sweep uses wallsd's lower layers (scene,
experiments, dynamics, io, render) and nothing above them.
"""

from __future__ import annotations

from .cli import add_sweep_arguments, cli_sweep
from .member import file_status, member_scene, run_member
from .run import SweepResult, run_sweep
from .spec import Member, Sweep, load_sweep
from .summary import QUANTITIES, member_stats, plot_sweep, summarize, write_summary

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
