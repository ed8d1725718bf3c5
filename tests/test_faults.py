"""Faults: a run killed by SIGKILL or SIGTERM and started again resumes from its checkpoint and
ends with the same bits as an uninterrupted run; broken or foreign checkpoints are never used;
a killed job leaves no partial record."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from sphsand import io, resolve, runner
from sphsand import checkpoint as checkpoint_mod
from sphsand.run_state import RunState
from sphsand.simulation import Simulation

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

SCENE = {"name": "restart", "scene": "column", "spacing": 0.01,
         "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}},
         "column": {"aspect_ratio": 2.0}, "output": {"snapshots": [0.03, 0.09]}, "run": {"t_end": 0.12}}


def cli(*args, threads=1):
    return [sys.executable, "-m", "sphsand", "run", *map(str, args), "--quiet", "--threads", str(threads)]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("restart")
    (d / "scene.yaml").write_text(yaml.safe_dump(SCENE))
    r = subprocess.run(cli(d / "scene.yaml", "--out", d / "ref.nc", "--no-checkpoint"), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return d, io.open_record(d / "ref.nc")


def assert_same_bits(a, b):
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values), name
    for key in ("steps", "stop_reason", "scene", "n_particles"):
        assert a.attrs[key] == b.attrs[key], key


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT], ids=["SIGKILL", "SIGTERM", "SIGINT"])
def test_killed_run_resumes_bitwise(reference, sig):
    d, ref = reference
    out, ck = d / f"run{int(sig)}.nc", d / f"run{int(sig)}.nc.checkpoint.npz"
    proc = subprocess.Popen(cli(d / "scene.yaml", "--out", out, "--checkpoint-interval", "1e-9"),
                            stderr=subprocess.PIPE, text=True)
    while not ck.exists() and proc.poll() is None:
        time.sleep(0.02)
    time.sleep(0.3)
    proc.send_signal(sig)
    rc = proc.wait()
    stderr = proc.stderr.read()
    assert rc == {signal.SIGKILL: -9, signal.SIGTERM: 143, signal.SIGINT: 130}[sig], stderr
    assert "Traceback" not in stderr  # Ctrl-C as SIGTERM: a checkpoint and one line, no traceback
    assert ck.exists() and not out.exists()
    # no half-written record (a SIGKILL during a checkpoint write may leave the checkpoint's own
    # temporary file, which the finished run removes below)
    assert not [p for p in d.iterdir() if p.name.startswith(f".{out.name}.") and not p.name.startswith(f".{ck.name}.")]
    # resumed on two threads: the engine's results do not depend on the thread count
    r = subprocess.run(cli(d / "scene.yaml", "--out", out, threads=2), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    back = io.open_record(out)
    assert back.attrs["resumed"] == 1
    assert_same_bits(ref, back)
    assert not ck.exists()  # removed once the record is written, with any temporary file of it
    assert not [p for p in d.iterdir() if p.name.startswith(f".{out.name}")]


def test_checkpoint_round_trip_in_process(tmp_path):
    scene = resolve(SCENE)
    ck = tmp_path / "ck.npz"
    sim = Simulation(scene)
    sim.advance(0.01)
    saved = RunState(outputs_done=3, quiet_since=0.25, release_potential_energy=12.5, wall_time=4.0)
    saved.series.add(0.0, kinetic_energy=0.0, potential_energy=12.5)
    checkpoint_mod.save(ck, sim, saved)
    other = Simulation(scene)
    state = checkpoint_mod.load(ck, other)
    assert state == saved
    for name in checkpoint_mod.ENGINE_FIELDS:
        assert np.array_equal(getattr(sim.engine, name), getattr(other.engine, name)), name
    assert other.engine.clock() == sim.engine.clock()
    sim.advance(0.02)
    other.advance(0.02)
    assert np.array_equal(sim.engine.stress, other.engine.stress)
    assert np.array_equal(sim.engine.position, other.engine.position)


def test_foreign_or_corrupt_checkpoint_is_not_used(tmp_path, caplog):
    ck = tmp_path / "ck.npz"
    sim = Simulation(resolve(SCENE))
    sim.advance(0.005)
    checkpoint_mod.save(ck, sim, RunState())
    other_scene = resolve({**SCENE, "material": {**SCENE["material"], "parameters": {"initial_void_ratio": 0.9}}})
    fresh = Simulation(other_scene)
    assert checkpoint_mod.load(ck, fresh) is None and fresh.time == 0.0
    assert "another scene" in caplog.text
    ck.write_bytes(ck.read_bytes()[:200])  # truncated, as by a crash of the file system
    fresh = Simulation(resolve(SCENE))
    assert checkpoint_mod.load(ck, fresh) is None and fresh.time == 0.0
    assert "unreadable" in caplog.text


def test_uninterrupted_run_with_checkpoints_matches_one_without(reference, tmp_path):
    _, ref = reference
    out = runner.run(resolve(SCENE), checkpoint=tmp_path / "ck.npz", checkpoint_interval=1e-9)
    assert (tmp_path / "ck.npz").exists()
    from sphsand import record

    assert_same_bits(ref, record.build(out))


def test_a_finished_runs_checkpoint_rebuilds_its_lost_record_without_a_step(reference, tmp_path, monkeypatch):
    """A workflow job keeps its checkpoint, holding the finished state, after writing the record:
    a scheduler discards the record of a job that ends at its time limit (it counts as failed),
    and the job run again then rebuilds the same record from the checkpoint without a step
    (before, the checkpoint was gone with the record and the point ran again from its start)."""
    _, ref = reference
    ck, out = tmp_path / "ck.npz", tmp_path / "run.nc"
    first, _ = runner.run_and_record(resolve(SCENE), out, threads=1, checkpoint=ck, keep_checkpoint=True)
    finished = checkpoint_mod.peek(ck)
    assert finished["steps"] == first.sim.steps and finished["time"] == first.sim.time
    out.unlink()  # what the scheduler does to a job that ended at its limit

    def no_step(*args, **kwargs):
        raise AssertionError("the finished run took a step again")

    monkeypatch.setattr(Simulation, "advance", no_step)
    again, _ = runner.run_and_record(resolve(SCENE), out, threads=1, checkpoint=ck)
    assert again.resumed and again.stop_reason == first.stop_reason == "t_end"
    assert_same_bits(ref, io.open_record(out))
    assert not ck.exists()  # without keep_checkpoint (sphsand run) the checkpoint goes with the record written


def test_engine_identity_is_a_hash_of_the_engine_sources_and_build_options():
    """The identity that keys checkpoints and workflow jobs is recomputed here from the engine's
    sources (cmake/engine_identity.cmake): it does not depend on the git revision, so a commit
    that touches no engine source (the documentation, a study) leaves every checkpoint and
    every finished grid point valid."""
    import hashlib

    from sphsand import _core

    root = Path(__file__).resolve().parents[1]
    files = sorted([str(p) for d in ("core", "bindings") for ext in ("*.hpp", "*.cpp") for p in (root / d).rglob(ext)]
                   + [str(root / "CMakeLists.txt")])
    text = f"options:{_core.build_options}\n" + "".join(
        f"{Path(f).relative_to(root)}:{hashlib.sha256(Path(f).read_bytes()).hexdigest()}\n" for f in files)
    assert _core.engine_identity == hashlib.sha256(text.encode()).hexdigest()[:16]


def test_checkpoint_fingerprint_ignores_execution_settings():
    from sphsand import checkpoint, resolve

    base = {"scene": "column", "spacing": 0.02, "column": {"aspect_ratio": 1.0},
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}}}
    fp = checkpoint.fingerprint(resolve(base))
    other = {**base, "numerics": {"threads": 2, "max_particles": 10_000}, "run": {"checkpoint_interval": 5.0}}
    assert checkpoint.fingerprint(resolve(other)) == fp
    assert checkpoint.fingerprint(resolve({**base, "spacing": 0.025})) != fp


def test_a_termination_as_a_snapshot_is_taken_resumes_with_it(tmp_path, monkeypatch):
    """SIGTERM can arrive just as advance reaches a snapshot time, before the snapshot is taken:
    the checkpoint then stands at that time without it, and the resumed run takes it (it used to
    skip it for good)."""
    from sphsand import record

    reference = record.build(runner.run(resolve(SCENE), threads=1))
    ck = tmp_path / "ck.npz"
    real = runner.probes_mod.snapshot

    def terminated_at_first(sim):
        monkeypatch.setattr(runner.probes_mod, "snapshot", real)
        raise runner.Terminated("as the snapshot is taken")

    monkeypatch.setattr(runner.probes_mod, "snapshot", terminated_at_first)
    with pytest.raises(runner.Terminated):
        runner.run(resolve(SCENE), threads=1, checkpoint=ck)
    assert ck.exists()
    resumed = runner.run(resolve(SCENE), threads=1, checkpoint=ck)
    assert resumed.resumed
    assert_same_bits(reference, record.build(resumed))


def test_a_termination_inside_the_bookkeeping_waits_for_its_end(tmp_path, monkeypatch):
    """Python runs a SIGTERM handler at some later bytecode of the main thread, so a signal that
    arrives as advance returns can run its handler in the middle of the output's bookkeeping
    (after the output counter moved, before the series took the sample): the Terminated waits for
    the bookkeeping to end, and the resumed run has every output (it used to lose one)."""
    import signal

    from sphsand import record

    reference = record.build(runner.run(resolve(SCENE), threads=1))
    ck = tmp_path / "ck.npz"
    before = {sig: signal.getsignal(sig) for sig in (signal.SIGTERM, signal.SIGINT)}
    runner.terminate_on_sigterm()
    real = runner.probes_mod.for_scene
    calls = {"n": 0}

    def probe_with_signal(scene):
        measure = real(scene)

        def probe(sim):
            calls["n"] += 1
            if calls["n"] == 4:  # the handler runs here, inside the bookkeeping of the third output
                signal.getsignal(signal.SIGTERM)(signal.SIGTERM, None)
            return measure(sim)

        return probe

    monkeypatch.setattr(runner.probes_mod, "for_scene", probe_with_signal)
    try:
        with pytest.raises(runner.Terminated):
            runner.run(resolve(SCENE), threads=1, checkpoint=ck)
    finally:
        for sig, handler in before.items():
            signal.signal(sig, handler)
    monkeypatch.setattr(runner.probes_mod, "for_scene", real)
    resumed = runner.run(resolve(SCENE), threads=1, checkpoint=ck)
    assert resumed.resumed
    assert_same_bits(reference, record.build(resumed))


def test_a_run_the_engine_refuses_or_that_breaks_is_a_failed_record(monkeypatch):
    """Failures are data: a scene whose initial state the engine refuses (a fixed time step above
    the stable one) and a run that raises an internal error both give an outcome marked failed
    with the reason, and a record with the final values as NaN."""
    from sphsand import record

    refused = runner.run({**SCENE, "numerics": {"time_step": 0.01}}, threads=1)
    assert refused.failed and refused.sim is None and refused.error.startswith("refused at start")
    ds = record.build(refused)
    assert ds.attrs["failed"] == 1 and ds.attrs["steps"] == 0 and np.isnan(float(ds.runout_final))
    assert ds.attrs["n_particles"] == 200

    def broken(scene):
        def probe(sim):
            raise ValueError("a defect")
        return probe

    monkeypatch.setattr(runner.probes_mod, "for_scene", broken)
    out = runner.run(resolve(SCENE), threads=1)
    assert out.failed and out.error == "internal error ValueError: a defect"
