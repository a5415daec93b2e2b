"""Issue 30's must-shows in one table from one run: the classic cell's run time (warm caches,
first run, one CPU-bound process arriving 5 s into the run), its mean eta_r, the Heun step as a
ratio to one Cholesky of the 6N block at N = 49, 200, 400, 1000 quiet and loaded (ratios in the
same conditions: `step_cost.py`), the sweep throughput of -j 2 against -j 1 (`sweep_throughput.py`)
and, with ``--suite``, the test suite's wall time; beside each, the same measured on a
``--baseline`` checkout (a git worktree of an earlier commit: its own package, today's
benchmark scripts) in the same run.

    git worktree add /tmp/before <commit>
    PYTHONPATH=. .venv/bin/python benchmarks/speed_mustshow.py [--baseline /tmp/before] [--suite] [--docs]
                                   [--save F.json | --replot F.json] [--base-from F.json]

``--base-from F.json`` takes the before column from a saved run's own before column instead of
measuring it again (then the column is from that run's date, on this machine; the ratios of
each row are still to a Cholesky in the same conditions as the row).

``--docs`` writes the tables into docs/accuracy-and-speed.md between ``<!-- speed_mustshow -->``
markers. Each measurement is a fresh process; the loaded ones run beside one
``python -c "while True: pass"``. Takes about 40 minutes with a baseline.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PY = sys.executable
WALLSD = str(Path(PY).with_name("wallsd"))
NS = (49, 200, 400, 1000)

sys.path.insert(0, str(HERE))
from _timing import start_load, stop_load  # noqa: E402


def _env(tree: Path, **extra) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), **extra)
    return env


def classic(tree: Path, tmp: Path, *, load_after: float | None = None, cache: str | None = None,
            sets: tuple = ()) -> dict:
    """The default run (`wallsd run`, the classic cell to t = 1000) of ``tree``, with ``sets``
    ("TABLE.KEY=VALUE" overrides, `wallsd run --set`): wall seconds, steps, eta_r and its error
    bar from its own summary lines, and its run file's counters (``stats``: solves, rejections,
    far-field builds)."""
    import h5py

    out = tmp / f"classic{time.monotonic_ns()}.h5"
    env = _env(tree, **({} if cache is None else {"WALLSD_CACHE_DIR": cache}))
    extra = [a for kv in sets for a in ("--set", kv)]
    t0 = time.perf_counter()
    p = subprocess.Popen([WALLSD, "run", "-o", str(out), "--overwrite", *extra], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, cwd=tmp)
    burner = None
    if load_after is not None:
        time.sleep(load_after)
        burner = start_load()
    text, _ = p.communicate()
    wall = time.perf_counter() - t0
    stop_load(burner)
    if p.returncode != 0:
        raise SystemExit(f"wallsd run failed:\n{text[-3000:]}")
    steps = int(re.search(r"done, (\d+) steps", text).group(1))
    m = re.search(r"eta_r = ([0-9.]+) \+- ([0-9.]+)", text)
    follow = len(re.findall(r"the load changed", text))
    with h5py.File(out, "r") as h:
        stats = json.loads(h.attrs["run_stats"])
    out.unlink(missing_ok=True)
    return {"wall": wall, "steps": steps, "eta": float(m.group(1)), "err": float(m.group(2)), "changes": follow,
            "stats": stats}


def steps(tree: Path, tmp: Path, *, load: bool) -> dict:
    """`step_cost.py` (today's script) on ``tree``'s package: its rows by N."""
    js = tmp / f"steps{time.monotonic_ns()}.json"
    cmd = [PY, str(HERE / "step_cost.py"), "--n", *map(str, NS), "--repeat", "3", "--json", str(js)]
    if load:
        cmd.append("--load")
    r = subprocess.run(cmd, env=_env(tree), cwd=HERE, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"step_cost.py failed:\n{r.stderr[-3000:]}")
    d = json.loads(js.read_text())
    return {"conditions": d["conditions"], "rows": {r["n"]: r for r in d["rows"]}, "table": r.stdout}


def sweep(tree: Path, tmp: Path, *, load: bool) -> dict:
    js = tmp / f"sweep{time.monotonic_ns()}.json"
    cmd = [PY, str(HERE / "sweep_throughput.py"), "--duration", "300", "--json", str(js)] + (["--load"] if load else [])
    r = subprocess.run(cmd, env=_env(tree), cwd=HERE, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"sweep_throughput.py failed:\n{r.stderr[-3000:]}")
    return json.loads(js.read_text())


def suite(tree: Path) -> float:
    """Wall seconds of the README's test command in ``tree`` (its own venv's pytest)."""
    t0 = time.perf_counter()
    r = subprocess.run([PY, "-m", "pytest", "-q", "-p", "no:cacheprovider"], cwd=tree, env=_env(tree),
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"the test suite failed:\n{r.stdout[-3000:]}")
    return time.perf_counter() - t0


def measure(tree: Path, with_suite: bool) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        res = {"steps_quiet": steps(tree, tmp, load=False), "steps_load": steps(tree, tmp, load=True)}
        classic(tree, tmp)  # the caches warm (kernels, the wall table)
        res["classic"] = classic(tree, tmp)
        res["classic_load"] = classic(tree, tmp, load_after=5.0)
        fresh = tmp / "cache"
        fresh.mkdir()
        res["classic_first"] = classic(tree, tmp, cache=str(fresh))
        res["sweep"] = sweep(tree, tmp, load=False)
        res["sweep_load"] = sweep(tree, tmp, load=True)
    if with_suite:
        res["suite"] = suite(tree)
    return res


def _row(steps_result, n):
    rows = steps_result["rows"]
    return rows[n] if n in rows else rows[str(n)]


def _cell(r, key):
    if r is None:
        return "-"
    return key(r)


def render(now: dict, base: dict | None, label: str, base_label: str) -> str:
    def both(key, fmt):
        return f"{_cell(base, lambda r: fmt(key(r)))} | {fmt(key(now))}"

    c = lambda r: r["classic"]  # noqa: E731
    lines = [f"| must show | target | {base_label} | {label} |", "|---|---|---|---|"]
    lines.append(f"| classic cell to t = 1000, warm caches, quiet | 15 s | "
                 + both(lambda r: c(r), lambda v: f"{v['wall']:.1f} s ({v['steps']} steps)") + " |")
    lines.append("| its mean eta_r (wall force, block-averaged error) | unchanged within the error bar | "
                 + both(lambda r: c(r), lambda v: f"{v['eta']:.3f} +- {v['err']:.3f}") + " |")
    lines.append("| the same, the wall table built (first run) | - | "
                 + both(lambda r: r["classic_first"], lambda v: f"{v['wall']:.1f} s") + " |")
    lines.append("| the same, one CPU-bound process from 5 s on: time (/ quiet) | 1.5 x quiet | "
                 + both(lambda r: r, lambda r: f"{r['classic_load']['wall']:.1f} s ({r['classic_load']['wall'] / r['classic']['wall']:.2f})")
                 + " |")
    for n in NS:
        tgt = "8" if n == 49 else "2.5"
        q = lambda r, n=n: _row(r["steps_quiet"], n)  # noqa: E731
        ld = lambda r, n=n: _row(r["steps_load"], n)  # noqa: E731
        lines.append(f"| Heun step / Cholesky(6N), N = {n}, quiet (ms) | {tgt} | "
                     + both(q, lambda v: f"{v['total'] / v['cho']:.1f} ({1e3 * v['total']:.3g})") + " |")
        lines.append(f"| the same, one CPU-bound process beside: ratio (/ quiet ratio) | 1.5 x quiet | "
                     + both(lambda r, q=q, ld=ld: (q(r), ld(r)),
                            lambda v: f"{v[1]['total'] / v[1]['cho']:.1f} ({(v[1]['total'] / v[1]['cho']) / (v[0]['total'] / v[0]['cho']):.2f})")
                     + " |")
    lines.append("| sweep of 4 members (t = 300 each): -j 2 throughput / -j 1, quiet | 1.5 | "
                 + both(lambda r: r["sweep"], lambda v: f"{v['j1'] / v['j2']:.2f} ({v['j1']:.0f} s, {v['j2']:.0f} s)") + " |")
    lines.append("| the same with one CPU-bound process beside | - | "
                 + both(lambda r: r["sweep_load"], lambda v: f"{v['j1'] / v['j2']:.2f} ({v['j1']:.0f} s, {v['j2']:.0f} s)") + " |")
    if "suite" in now:
        lines.append("| the test suite (`pytest -q`), quiet | 5 min | "
                     + both(lambda r: r, lambda r: f"{r['suite'] / 60:.1f} min" if "suite" in r else "-") + " |")
    out = "\n".join(lines)
    out += "\n\nThe per-part cost of a Heun step (`step_cost.py`), " + label + ":\n\n" + now["steps_quiet"]["table"].strip()
    out += "\n\n" + now["steps_load"]["table"].strip()
    if base is not None:
        out += f"\n\nThe same, {base_label} (its timers have no forces, checks or output: those are in integrator):\n\n"
        out += base["steps_quiet"]["table"].strip()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, default=None, help="a checkout of an earlier commit to measure beside")
    ap.add_argument("--suite", action="store_true", help="also time the test suite (both trees)")
    ap.add_argument("--docs", action="store_true")
    ap.add_argument("--save", type=Path, default=None, help="keep the measurements in this JSON file")
    ap.add_argument("--replot", type=Path, default=None, help="render a --save file instead of measuring")
    ap.add_argument("--base-from", type=Path, default=None,
                    help="take the before column from a --save file's own before column (measured then, on this "
                         "machine) instead of measuring a --baseline checkout now")
    a = ap.parse_args(argv)
    from _docs import commit

    def rev(tree):
        r = subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
        return r.stdout.strip() or "unknown"

    if a.replot is not None:  # re-render a saved run
        saved = json.loads(a.replot.read_text())
        now, base, label, base_label = saved["now"], saved["base"], saved["label"], saved["base_label"]
    else:
        base = None
        base_label = "before"
        if a.baseline is not None:
            base = measure(a.baseline.resolve(), a.suite)
            base_label = f"before ({rev(a.baseline)})"
        elif a.base_from is not None:
            saved = json.loads(a.base_from.read_text())
            base, base_label = saved["base"], saved["base_label"] + ", measured in the saved run"
        now = measure(ROOT, a.suite)
        label = f"this commit ({commit()})"
        if a.save is not None:
            a.save.write_text(json.dumps({"now": now, "base": base, "label": label, "base_label": base_label},
                                         default=str))
    text = render(now, base, label, base_label)
    head = (f"(benchmarks/speed_mustshow.py --docs, {datetime.date.today()}, {os.cpu_count()} cores; "
            f"the quiet rows with no other job on the machine)\n\n")
    print(head + text)
    if a.docs:
        from _docs import write_between

        write_between("docs/accuracy-and-speed.md", "speed_mustshow", head + text)


if __name__ == "__main__":
    main()
