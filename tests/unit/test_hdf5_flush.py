"""The run file's batched flushes (`wallsd.io.hdf5.H5Writer`, ``flush_seconds``): the same frames
and checkpoint as a flush after every step; a checkpoint on disk never runs ahead of the frames
on disk; an interrupted run resumes exactly from what a batched writer left."""

import h5py
import numpy as np
import pytest

import wallsd
from wallsd.dynamics.simulation import Simulation
from tests.test_cli import SCENE as CLI_SCENE
from tests.test_sweep import _Interrupt, _StopAt  # a writer that interrupts a run (in process)
from wallsd.io.hdf5 import H5Writer, flush_interval, read_state

SCENE = CLI_SCENE.replace("steps = 10", "steps = 40")  # the three-sphere scene of the CLI tests


class _Spy(H5Writer):
    """Records, at every flush, the number of frames and the checkpoint step on disk."""

    def _write(self):
        super()._write()
        self.seen.append((self.f["frames/time"].shape[0], int(self.f["checkpoint"].attrs["step"])))


def _run(tmp_path, name, seconds, stop=None):
    scene = wallsd.load_scene(_toml(tmp_path))
    sim = Simulation(scene)
    w = _Spy(tmp_path / name, sim.model, flush_seconds=seconds)
    w.seen = []
    sim.writers = [w] + ([_StopAt(stop)] if stop else [])
    try:
        sim.run()
    except _Interrupt:
        pass
    return w


def _toml(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(SCENE)
    return p


def test_batched_file_equals_the_per_step_file(tmp_path):
    a = _run(tmp_path, "each.h5", 0.0)
    b = _run(tmp_path, "batched.h5", 1e9)
    assert len(a.seen) > 40 and len(b.seen) == 2  # every step; the first frame, then close
    with h5py.File(a.path) as fa, h5py.File(b.path) as fb:
        assert set(fa["frames"]) == set(fb["frames"])
        for k in fa["frames"]:
            assert np.array_equal(fa["frames"][k][...], fb["frames"][k][...]), k
        assert np.array_equal(fa["checkpoint/state"][...], fb["checkpoint/state"][...], equal_nan=True)
        assert fb["frames/step"][-1] == 40 and fb["frames/time"].shape == (41,)


def test_checkpoint_on_disk_never_runs_ahead_of_the_frames(tmp_path):
    w = _run(tmp_path, "each.h5", 0.0)
    # frames 0..k-1 hold steps 0..k-1; the checkpoint is the next state, at most step k
    assert all(step <= frames for frames, step in w.seen)


def test_interrupted_batched_run_resumes_exactly(tmp_path):
    full = _run(tmp_path, "full.h5", 1e9)
    part = _run(tmp_path, "part.h5", 1e9, stop=17)
    with h5py.File(part.path) as f:
        assert f["frames/step"][-1] == 16 and int(f["checkpoint"].attrs["step"]) == 17
    state, ms = read_state(part.path)
    scene = wallsd.load_scene(_toml(tmp_path))
    sim = Simulation(scene, state=state, model_state=ms)
    sim.writers = [H5Writer(part.path, sim.model, resume=True, flush_seconds=1e9)]
    sim.run()
    with h5py.File(part.path) as a, h5py.File(full.path) as b:
        assert np.array_equal(a["frames/step"][...], b["frames/step"][...])
        assert np.array_equal(a["frames/positions"][...], b["frames/positions"][...])


@pytest.mark.parametrize("env, want", [("0", 0.0), ("2.5", 2.5), ("-1", 1.0), ("nan", 1.0), ("x", 1.0), ("", 1.0)])
def test_flush_interval_from_the_environment(monkeypatch, env, want):
    monkeypatch.setenv("WALLSD_FLUSH_SECONDS", env)
    assert flush_interval() == want
