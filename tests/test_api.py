"""Python API: zero-copy field views, progress callback, Ctrl-C, the CLI and the run record."""

import json
import os
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest
import yaml

from sphsand import Simulation, io, run

from scene_builders import block, wall

DP = {"model": "drucker_prager", "set": "bui2008_aluminium"}


def small_collapse(t_end=0.05, **extra):
    scene = block([0, 0], [0.1, 0.05], 0.005, material=DP, gravity=[0, -9.81],
                  walls=[wall("base", [0, 1], [-0.01, 0], [0.3, 0], "coulomb"),
                         wall("back", [1, 0], [0, 0], [0, 0.08], "coulomb")],
                  domain={"lower": [-0.05, -0.05], "upper": [0.35, 0.15]})
    scene["run"] = {"t_end": t_end, "output_interval": 0.01}
    scene.update(extra)
    return scene


def test_views_are_zero_copy_and_live():
    sim = Simulation(small_collapse())
    a, b = sim.position, sim.position
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    assert a.base is not None and not a.flags.owndata
    before = np.array(a)
    sim.advance(0.002)
    assert not np.array_equal(before, sim.position)  # the same memory now holds x(t)
    assert sim.stress.shape == (sim.n_material, 6)
    v = sim.velocity
    v[0, 0] = 1.25  # writes reach the engine
    assert sim.velocity[0, 0] == 1.25


def test_field_returns_original_order():
    sim = Simulation(small_collapse())
    x0 = np.array(sim.scene.engine["positions"])
    for _ in range(11):  # passes a re-sort (every 10 steps)
        sim.step()
    assert not np.array_equal(np.asarray(sim.id), np.arange(sim.n_material))
    assert np.allclose(sim.field("position"), x0, atol=1e-3)


def test_progress_callback_and_exceptions_propagate():
    sim = Simulation(small_collapse())
    calls = []
    sim.advance(0.01, progress=lambda steps, t: calls.append((steps, t)), every=10)
    assert len(calls) >= 5 and all(c[0] % 10 == 0 for c in calls)

    def boom(steps, t):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        sim.advance(0.02, progress=boom, every=5)


def test_ctrl_c_interrupts_a_long_advance():
    # Python's own SIGINT handler, also when the test runs where SIGINT was inherited as
    # ignored (a background job of a non-interactive shell)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _interrupt_long_advance()
    finally:
        signal.signal(signal.SIGINT, previous)


def _interrupt_long_advance():
    sim = Simulation(small_collapse())
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance(100.0, every=50)  # would take many minutes
    timer.cancel()
    assert 0.0 < sim.time < 100.0


def test_run_record_round_trips(tmp_path):
    ds = run(small_collapse(), out=tmp_path / "run.nc")
    back = io.open_record(tmp_path / "run.nc")
    assert json.loads(back.attrs["scene"]) == json.loads(ds.attrs["scene"])
    assert back.attrs["stop_reason"] == "t_end"
    for name in back.data_vars:
        assert "units" in back[name].attrs and "long_name" in back[name].attrs, name
    assert np.allclose(back["kinetic_energy"], ds["kinetic_energy"])
    assert back.attrs["n_particles"] == 200
    assert list(tmp_path.iterdir()) == [tmp_path / "run.nc"]  # no temporary left behind


def test_cli_run_and_invalid_scene(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(small_collapse(t_end=0.02)))
    out = tmp_path / "out.nc"
    r = subprocess.run([sys.executable, "-m", "sphsand", "run", str(scene), "--out", str(out), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert io.open_record(out).attrs["model"] == "drucker_prager"
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({**small_collapse(), "spacing": -1}))
    out_bad = tmp_path / "bad.nc"
    r = subprocess.run([sys.executable, "-m", "sphsand", "run", str(bad), "--out", str(out_bad)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "spacing" in r.stderr and not out_bad.exists()
