"""Sweep throughput on this machine (issue 30): the same 4-member sweep (the classic cell,
seeds 1-4, each to t = ``--duration``) run with ``wallsd sweep -j 1`` and ``-j 2``, members per
hour, and the ratio; quiet, or with ``--load`` one CPU-bound process beside the sweep.

Each sweep is a fresh ``wallsd sweep`` process (its workers are spawned, one BLAS thread each,
numba's threads the cores / workers: `wallsd.sweep.run`); a one-member sweep first fills the
on-disk caches (the compiled kernels, the wall table), so that both timed sweeps start warm.

Usage: python benchmarks/sweep_throughput.py [--duration 100] [--load] [--json F]
"""

from __future__ import annotations

import argparse
import datetime
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import cpu_load

WALLSD = str(Path(sys.executable).with_name("wallsd"))

SWEEP = """name = "throughput"
output_dir = "{out}"
seeds = {seeds}

[cell]
n = 49
phi_area = 0.4
far_field = "tabulated"
far_field_refresh = 0.1
dt = 1.0
duration = {duration}
"""


def sweep(folder: Path, name: str, seeds, duration: float, jobs: int) -> float:
    """Wall seconds of one ``wallsd sweep`` of the classic cell over ``seeds``."""
    f = folder / f"{name}.toml"
    f.write_text(SWEEP.format(out=name, seeds=list(seeds), duration=duration))
    t0 = time.perf_counter()
    r = subprocess.run([WALLSD, "sweep", str(f), "-j", str(jobs), "-q"], capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"wallsd sweep failed ({r.returncode}): {r.stderr[-2000:]}")
    return dt


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=100.0)
    ap.add_argument("--load", action="store_true")
    ap.add_argument("--json", default=None, help="also write the times to this JSON file")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sweep(tmp, "warm", [1], 5.0, 1)
        with cpu_load(a.load):
            t1 = sweep(tmp, "j1", [1, 2, 3, 4], a.duration, 1)
            t2 = sweep(tmp, "j2", [1, 2, 3, 4], a.duration, 2)
    print(f"Conditions: {datetime.date.today()}, {os.cpu_count()} cores, "
          f"{'one CPU-bound process beside' if a.load else 'quiet'}; 4 members, the classic cell to t = {a.duration:g}")
    print()
    print("| jobs | wall s | members per hour | throughput / -j 1 |")
    print("|---|---|---|---|")
    for j, t in ((1, t1), (2, t2)):
        print(f"| {j} | {t:.1f} | {4 * 3600 / t:.0f} | {t1 / t:.2f} |")
    if a.json:
        import json

        Path(a.json).write_text(json.dumps({"j1": t1, "j2": t2, "duration": a.duration, "load": a.load}))


if __name__ == "__main__":
    main()
