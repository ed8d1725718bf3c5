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

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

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


def test_progress_bar_follows_the_run_with_runout_and_height():
    """progress=True (or progress.Bar) draws a tqdm bar over t/tc with the latest runout and height."""
    import io as stdio

    from sphsand import progress, resolve

    scene = resolve({"scene": "column", "spacing": 0.025, "column": {"aspect_ratio": 1.0},
                     "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}},
                     "run": {"t_end": 0.05, "output_interval": 0.01, "geostatic": {"max_time": 0.2}}})
    out = stdio.StringIO()
    with progress.Bar(scene, file=out, mininterval=0) as bar:
        ds = run(scene, progress=bar)
    assert bar.bar.n == pytest.approx(float(ds.t[-1]), abs=1e-6)
    text = out.getvalue()
    assert "collapse" in text and "runout=" in text and "height=" in text and "tc" in text
    assert bar.postfix["runout"] == f"{float(ds.runout_final):.3f}"


def test_cli_template_prints_every_default_and_its_custom_form(tmp_path):
    from sphsand import resolve

    cmd = [sys.executable, "-m", "sphsand", "template", "column", "--aspect-ratio", "2", "--spacing", "0.0125"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    def printed_yaml(stdout):  # from the header on (an editable dev install reports its rebuild first)
        return yaml.safe_load(stdout[stdout.index("# sphsand "):])

    printed = printed_yaml(r.stdout)
    assert printed["run"]["t_end"] == pytest.approx(8 * (0.2 / 9.81) ** 0.5)
    assert printed["column"]["wall_friction"] == pytest.approx(np.tan(np.radians(31.5 / 2)))
    assert "K0 = 0.4775" in r.stdout and "base no_slip" in r.stdout
    r = subprocess.run(cmd + ["--custom"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    custom, template = resolve(printed_yaml(r.stdout)), resolve(printed)
    for key in ("positions", "stresses"):
        np.testing.assert_array_equal(custom.engine[key], template.engine[key])
    assert custom.engine["walls"] == template.engine["walls"] and custom.engine["model"] == template.engine["model"]


def test_cli_plot_draws_a_record(tmp_path):
    from sphsand import resolve

    scene = resolve({"scene": "column", "spacing": 0.025, "column": {"aspect_ratio": 1.0},
                     "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}},
                     "run": {"t_end": 0.03, "output_interval": 0.01, "geostatic": {"max_time": 0.2}}})
    run(scene, out=tmp_path / "run.nc")
    r = subprocess.run([sys.executable, "-m", "sphsand", "plot", str(tmp_path / "run.nc")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "run.png").stat().st_size > 10_000 and r.stdout.strip().endswith("run.png")
    r = subprocess.run([sys.executable, "-m", "sphsand", "plot", str(tmp_path / "none.nc")], capture_output=True, text=True)
    assert r.returncode == 2 and "does not exist" in r.stderr


def test_the_engine_stub_is_current():
    """bindings/sphsand/_core.pyi is what bindings/make_stub.py writes from the built module."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    sys.path.insert(0, str(root / "bindings"))
    try:
        import make_stub
    finally:
        sys.path.pop(0)
    assert make_stub.STUB.read_text() == make_stub.render(), "stale: run python bindings/make_stub.py"
    assert (root / "bindings" / "sphsand" / "py.typed").is_file()


def test_run_with_progress_true_draws_a_bar(capsys):
    scene = {"scene": "column", "spacing": 0.025, "column": {"aspect_ratio": 1.0},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}},
             "run": {"t_end": 0.02, "output_interval": 0.01, "geostatic": {"max_time": 0.2}}}
    ds = run(scene, progress=True)
    assert ds.attrs["stop_reason"] == "t_end" and "collapse" in capsys.readouterr().err


def test_an_existing_output_is_not_replaced_unless_asked(tmp_path):
    """`sphsand run` refuses an --out that exists (exit 2, the file untouched) unless --overwrite;
    a missing output folder is created."""
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(small_collapse(t_end=0.01)))
    out = tmp_path / "new" / "folder" / "out.nc"
    cmd = [sys.executable, "-m", "sphsand", "run", str(scene), "--out", str(out), "--quiet"]
    assert subprocess.run(cmd, capture_output=True, text=True).returncode == 0 and out.is_file()
    before = out.read_bytes()
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 2 and "exists" in r.stderr and "--overwrite" in r.stderr
    assert out.read_bytes() == before
    r = subprocess.run([*cmd, "--overwrite"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_settle_then_advance_is_what_run_does():
    """The Python API as the CLI: Simulation.settle() is run's geostatic stage, and advancing
    through the same output times after it gives the run's state bit for bit; every view is a
    property that dir() and help() show; sim.field() gives the original order."""
    from sphsand import resolve, runner

    scene = {"scene": "column", "spacing": 0.0125, "column": {"aspect_ratio": 1.0},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}},
             "run": {"t_end": 0.02, "output_interval": 0.01}}
    out = runner.run(resolve(scene), threads=1)
    sim = Simulation(scene, threads=1)
    geo = sim.settle()
    assert geo["converged"] and sim.time == 0.0
    assert geo == out.geostatic
    for k in (1, 2):
        sim.advance(k * 0.01)
    assert np.array_equal(sim.field("position"), out.sim.field("position"))
    assert np.array_equal(sim.field("stress"), out.sim.field("stress"))
    for name in ("position", "velocity", "stress", "density"):
        assert name in dir(sim) and "original order" in getattr(Simulation, name).__doc__
    assert not np.array_equal(np.asarray(sim.id), np.arange(sim.n_material))  # rows re-sorted by cell


def test_a_custom_form_run_at_another_spacing_is_the_template_at_that_spacing(tmp_path):
    """`sphsand template --custom` writes the scene in physical sizes: the walls reach past the
    corners and the domain past the walls by lengths that do not depend on the spacing, and the
    walls' dummies sit on the scene's lattice whatever the span. Changing only `spacing` in the
    printed form gives the template's run at that spacing, bit for bit (it used to keep the
    printed spacing's wall ends, and the gate's dummies, counted from the wall's top, moved
    half a spacing off the material's rows)."""
    from sphsand import resolve

    cmd = [sys.executable, "-m", "sphsand", "template", "column", "--aspect-ratio", "0.5", "--spacing", "0.0125",
           "--custom"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    custom = yaml.safe_load(r.stdout[r.stdout.index("# sphsand "):])
    custom["spacing"] = 0.00625
    template = {"scene": "column", "spacing": 0.00625, "column": {"aspect_ratio": 0.5},
                "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}}
    a, b = resolve(custom), resolve(template)
    for key in ("positions", "stresses"):
        np.testing.assert_array_equal(a.engine[key], b.engine[key])
    assert a.engine["walls"] == b.engine["walls"] and a.engine["domain"] == b.engine["domain"]
    ra, rb = run(custom, threads=1), run(template, threads=1)
    for name in ("runout", "height", "kinetic_energy", "position"):
        np.testing.assert_array_equal(ra[name].values, rb[name].values)
    # the dummies continue the material's lattice: along the base at the material's columns
    sim = Simulation(template)
    x = np.asarray(sim.engine.wall_position)
    assert len(x) > 0
    offsets = np.abs(np.round(x / 0.00625 - 0.5) - (x / 0.00625 - 0.5))
    assert offsets.max() < 1e-6


def test_particles_for_paraview_at_an_interval_and_from_a_record(tmp_path):
    """output.particles_interval: a snapshot every interval from the release, and beside the
    record a VTU file per snapshot with a .pvd series whose times are the snapshots'; `sphsand
    export RUN.nc --vtk DIR` writes the same from an existing record."""
    import xml.etree.ElementTree as ElementTree

    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({**small_collapse(t_end=0.02), "output": {"particles_interval": 0.005}}))
    out = tmp_path / "run.nc"
    r = subprocess.run([sys.executable, "-m", "sphsand", "run", str(scene), "--out", str(out), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    ds = io.open_record(out)
    times = ds.snapshot_t.values * float(ds.tc)
    np.testing.assert_allclose(times[:5], [0.0, 0.005, 0.01, 0.015, 0.02], atol=1e-12)
    pvd = tmp_path / "run_particles" / "run.pvd"
    steps = [float(d.get("timestep")) for d in ElementTree.parse(pvd).getroot().iter("DataSet")]
    assert len(steps) == ds.sizes["snapshot"] and len(list(pvd.parent.glob("*.vtu"))) == len(steps)
    np.testing.assert_allclose(steps, times, rtol=1e-8)
    r = subprocess.run([sys.executable, "-m", "sphsand", "export", str(out), "--vtk", str(tmp_path / "again")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "again").iterdir()) == sorted(p.name for p in pvd.parent.iterdir())
