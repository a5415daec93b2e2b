"""The thread count of a run (wallsd/_threads.py): chosen from the cores other processes leave
free, overridable by WALLSD_THREADS, and results of the numba kernels independent of it."""

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from wallsd import _threads
from wallsd.errors import SceneError


def test_a_busy_process_is_seen_and_leaves_fewer_threads():
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.5)
        busy = _threads.other_busy_cores(0.5)
        n, why = _threads.choose(0.5)
    finally:
        burner.kill()
        burner.wait()
    assert busy is not None and busy >= 0.7  # the burner keeps one core busy
    assert 1 <= n <= max(1, _threads.cores() - 0.7 + 0.5)  # it is not counted as free
    assert "busy with other processes" in why


def test_the_environment_fixes_the_count(monkeypatch):
    monkeypatch.setenv("WALLSD_THREADS", "1")
    assert _threads.choose(0.01) == (1, "WALLSD_THREADS")
    monkeypatch.setenv("WALLSD_THREADS", "auto")
    assert _threads.from_environment() is None
    for bad in ("0", "-2", "many"):
        monkeypatch.setenv("WALLSD_THREADS", bad)
        with pytest.raises(SceneError, match="WALLSD_THREADS: expected a positive number of threads"):
            _threads.choose(0.01)


def test_numba_kernels_give_the_same_numbers_on_one_and_on_all_threads():
    """What lets the count follow the load: the far-field matrix between walls (numba-parallel
    assembly) is bit for bit the same on 1 and on all threads."""
    import numba

    from wallsd.dofs import DofMap
    from wallsd.walls.slit import graded_walls, sphere_patch_coupling

    walls = graded_walls(8.0, 10.0, 8.0, 1.5, 1.5)
    pos = np.array([[1.0, 2.0, 0.0], [4.0, 5.5, 0.3], [7.5, 3.0, -0.4]])
    d = DofMap(3, "FTS", "none")
    n0 = numba.get_num_threads()
    try:
        _threads.apply(1)
        one = sphere_patch_coupling(pos, np.ones(3), d, walls)
        _threads.apply(numba.config.NUMBA_NUM_THREADS)
        many = sphere_patch_coupling(pos, np.ones(3), d, walls)
    finally:
        _threads.apply(n0)
    assert all(np.array_equal(a, b) for a, b in zip(one, many))


def test_a_run_records_its_thread_count_and_resume_reuses_it(tmp_path, monkeypatch, capsys):
    """The BLAS's round-off depends on its thread count, so `--resume` computes with the count the
    run file recorded, whatever the load is then (and repeats the uninterrupted run bit for bit,
    tests/test_cli.py); WALLSD_THREADS still wins."""
    import h5py

    from tests.test_cli_lifecycle import WALL_SCENE
    from wallsd.cli import main
    from wallsd.io.runfile import run_threads

    monkeypatch.chdir(tmp_path)
    (tmp_path / "w.toml").write_text(WALL_SCENE)
    monkeypatch.setenv("WALLSD_THREADS", "1")
    try:
        assert main(["run", "w.toml", "--steps", "2"]) == 0
        assert "computing with 1 thread(s) (WALLSD_THREADS)" in capsys.readouterr().err
        with h5py.File("w.h5") as f:
            assert int(f.attrs["threads"]) == 1
        monkeypatch.delenv("WALLSD_THREADS")
        assert run_threads(tmp_path / "w.h5", resume=True) == (1, "as recorded in the run file")
        assert run_threads(tmp_path / "w.h5", resume=False)[1] != "as recorded in the run file"
        assert main(["run", "w.toml", "--steps", "3", "--resume"]) == 0
        assert "computing with 1 thread(s) (as recorded in the run file)" in capsys.readouterr().err
    finally:
        import numba

        _threads.apply(numba.config.NUMBA_NUM_THREADS)


def test_the_follower_counts_the_other_processes_and_sets_numbas_threads(monkeypatch):
    """`Follower.poll` from two samples of /proc/stat and the process's own CPU time: the cores the
    others kept busy, the threads they leave free (between 1 and the run's count), numba set to
    them; nothing before `interval` has passed; inactive with WALLSD_THREADS or a count of 1."""
    import numba

    monkeypatch.setattr(_threads, "cores", lambda: 2)
    monkeypatch.setattr(os, "cpu_count", lambda: 2)
    samples = iter([((0, 0), 0.0, 0.0),          # at the start
                    ((100, 200), 0.0, 1.0),      # one core busy, not ours: one thread left
                    ((150, 400), 1.0, 2.0),      # half a core busy in all, all of it ours: two
                    ((250, 600), 1.0, 3.0)])     # one core busy, ours idle: one again
    monkeypatch.setattr(_threads.Follower, "_sample", staticmethod(lambda: next(samples)))
    monkeypatch.delenv("WALLSD_THREADS", raising=False)
    n0 = numba.get_num_threads()
    try:
        f = _threads.Follower(2, interval=0.0)
        assert f.active
        assert f.poll() == 1 and numba.get_num_threads() == 1
        assert f.poll() == min(2, numba.config.NUMBA_NUM_THREADS) and f.threads == 2
        assert f.poll() == 1 and f.changes == 3
        f.restore()
        assert numba.get_num_threads() == min(2, numba.config.NUMBA_NUM_THREADS)
    finally:
        numba.set_num_threads(n0)
    samples = iter([((0, 0), 0.0, 0.0), ((100, 200), 0.0, 1.0)])
    assert _threads.Follower(2, interval=5.0).poll() is None  # one second after the start: too early
    monkeypatch.setenv("WALLSD_THREADS", "2")
    assert not _threads.Follower(2).active
    monkeypatch.delenv("WALLSD_THREADS")
    assert not _threads.Follower(1).active


def test_the_follower_drops_a_thread_when_a_process_takes_a_core(monkeypatch):
    """With a CPU-bound process started beside it, the next look leaves one thread."""
    import numba

    monkeypatch.delenv("WALLSD_THREADS", raising=False)
    if _threads.cores() < 2 or numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs two cores")
    n0 = numba.get_num_threads()
    f = _threads.Follower(2, interval=0.2)
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.8)
        assert f.poll() == 1 and numba.get_num_threads() == 1
    finally:
        burner.kill()
        burner.wait()
        numba.set_num_threads(n0)


def _imported_threads(env: dict) -> tuple:
    """([numba's threads, [each BLAS's threads], _threads.current()], stderr) of a fresh process
    that only imported wallsd, with ``env`` added (numba's pool of 2 even on a one-core machine)."""
    code = ("import json, numba, wallsd\nfrom threadpoolctl import threadpool_info\n"
            "print(json.dumps([numba.get_num_threads(), [i['num_threads'] for i in threadpool_info() "
            "if i['user_api'] == 'blas'], wallsd._threads.current()]))")
    full = {k: v for k, v in os.environ.items() if k != "WALLSD_THREADS"}
    full.update({"NUMBA_NUM_THREADS": "2", "OPENBLAS_NUM_THREADS": "2", **env})
    p = subprocess.run([sys.executable, "-c", code], env=full, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1]), p.stderr


def test_the_environments_count_holds_for_library_use_from_the_import():
    """WALLSD_THREADS=1 is applied when wallsd is imported (a Simulation in a script, not only
    `wallsd run`); unset, the import leaves numba's and the BLAS's pools alone; malformed, the
    import warns and leaves them alone (the CLI refuses it)."""
    (numba_n, blas, cur), _ = _imported_threads({"WALLSD_THREADS": "1"})
    assert numba_n == 1 and blas and all(b == 1 for b in blas) and cur == 1
    (numba_n, blas, cur), _ = _imported_threads({})
    assert numba_n == 2 and all(b == 2 for b in blas) and cur is None
    (numba_n, blas, cur), err = _imported_threads({"WALLSD_THREADS": "many"})
    assert numba_n == 2 and cur is None and "WALLSD_THREADS" in err and "'many'" in err
