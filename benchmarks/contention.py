"""The default run quiet and beside one other CPU-bound process, with the thread policies a run
can have: a table of wall times, their ratio to the quiet run of the same policy and to the quiet
run of today's default, and one Cholesky of the particle block (294 unknowns) timed in the same
conditions.

    .venv/bin/python benchmarks/contention.py [--duration 1000] [--policies auto,spin2,2,1]

Policies (each run in a fresh process, the kernels and the wall table from the on-disk caches):
  auto   what `wallsd run` does: threads = the cores other processes leave free at the start
         (wallsd/_threads.py), numba's OpenMP threads passive (OMP_WAIT_POLICY=PASSIVE)
  2      two threads whatever the load (WALLSD_THREADS=2), passive OpenMP threads
  1      one thread (WALLSD_THREADS=1)
  spin2  two threads with libgomp's default spin-waiting (GOMP_SPINCOUNT=300000: the behaviour
         before 2026-12-22)
The load is one `python -c "while True: pass"` process, started before the run and killed after.
Other jobs on the machine spoil the quiet column: the load average at each start is printed.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import start_load, stop_load

ROOT = Path(__file__).resolve().parents[1]

POLICIES = {
    "auto": {"WALLSD_THREADS": "auto", "OMP_WAIT_POLICY": "PASSIVE"},
    "2": {"WALLSD_THREADS": "2", "OMP_WAIT_POLICY": "PASSIVE"},
    "1": {"WALLSD_THREADS": "1", "OMP_WAIT_POLICY": "PASSIVE"},
    "spin2": {"WALLSD_THREADS": "2", "GOMP_SPINCOUNT": "300000"},  # libgomp's own default spin count
}

_CHOLESKY = """
import time, numpy as np, scipy.linalg as sla
rng = np.random.default_rng(0); A = rng.standard_normal((294, 294)); S = A @ A.T + 294 * np.eye(294)
best = 1e9
for _ in range(50):
    t0 = time.perf_counter(); sla.cho_factor(S); best = min(best, time.perf_counter() - t0)
print(best)
"""


def _env(policy: str) -> dict:
    env = dict(os.environ)
    env.update(POLICIES[policy])
    return env


def run_once(policy: str, duration: float, loaded: bool) -> dict:
    burner = start_load() if loaded else None
    try:
        time.sleep(1.0 if loaded else 0.0)
        load = os.getloadavg()[0]
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            p = subprocess.run([sys.executable, "-m", "wallsd.cli", "run", "-o", str(Path(tmp) / "r.h5"),
                                "--set", f"run.duration={duration}"], cwd=tmp, env=_env(policy),
                               capture_output=True, text=True)
            seconds = time.perf_counter() - t0
        if p.returncode != 0:
            raise SystemExit(f"run failed ({policy}, loaded={loaded}): {p.stderr[-500:]}")
        threads = next((ln.split("computing with ")[1].split(" thread")[0] for ln in p.stderr.splitlines()
                        if "computing with " in ln), "?")
        cho = float(subprocess.run([sys.executable, "-c", _CHOLESKY], env=_env(policy), capture_output=True,
                                   text=True, check=True).stdout)
    finally:
        stop_load(burner)
    return {"seconds": seconds, "load": load, "threads": threads, "cholesky": cho}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1000.0, help="[run] duration of the default run")
    ap.add_argument("--policies", default="auto,spin2,2,1")
    args = ap.parse_args(argv)
    pols = [p.strip() for p in args.policies.split(",")]
    # warm-up: compiled kernels and the wall table on disk
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "wallsd.cli", "run", "-q", "-o", str(Path(tmp) / "w.h5"), "--set",
                        "run.duration=1"], check=True, capture_output=True)
    print(f"default run to t = {args.duration:g}, {time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores")
    print("| policy | load | threads | seconds | / quiet (same policy) | / quiet auto | Cholesky(294) ms |")
    print("|---|---|---|---|---|---|---|")
    quiet = {}
    for loaded in (False, True):
        for pol in pols:
            r = run_once(pol, args.duration, loaded)
            if not loaded:
                quiet[pol] = r["seconds"]
            base = quiet.get(pol, float("nan"))
            auto = quiet.get("auto", float("nan"))
            print(f"| {pol} {'loaded' if loaded else 'quiet'} | {r['load']:.1f} | {r['threads']} | {r['seconds']:.1f} | "
                  f"{r['seconds'] / base:.2f} | {r['seconds'] / auto:.2f} | {r['cholesky'] * 1e3:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
