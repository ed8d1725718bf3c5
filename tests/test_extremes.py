"""Numerical stability at the extremes: limits the engine must get exactly (free fall,
zero gravity), a time step above the stable one detected, a geostatic stage that does not come
to rest reported, and the tallest columns (a = 9 and 12, dense and loose) run to rest at the
coarsest spacing without NaN, energy growth, wall crossing or tension at the free surface."""

import numpy as np
import pytest

from sphsand import ConfigError, Simulation, _core, resolve, runner

from scene_builders import ELASTIC

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)


def test_single_particle_free_fall_follows_g_t2_over_2():
    scene = {"spacing": 0.01, "material": ELASTIC, "gravity": [0.0, -9.81],
             "bodies": [{"box": {"lower": [0.0, 0.99], "upper": [0.01, 1.0]}}],
             "domain": {"lower": [-1.0, -5.0], "upper": [1.0, 2.0]}}
    sim = Simulation(scene)
    z0 = float(sim.position[0, 1])
    for t in (0.05, 0.2, 0.5):
        sim.advance(t)
        assert float(sim.position[0, 1]) == pytest.approx(z0 - 0.5 * 9.81 * t * t, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("material", [ELASTIC, {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}])
def test_column_without_gravity_stays_at_rest(material):
    scene = {"spacing": 0.01, "material": material, "gravity": [0.0, 0.0],
             "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [0.1, 0.3]}}],
             "walls": [{"name": "base", "normal": [0, 1], "span": [[-0.05, 0], [0.2, 0]]}]}
    sim = Simulation(scene)
    x0 = np.array(sim.field("position"))
    sim.advance(0.05)
    assert np.max(np.abs(sim.velocity)) == 0.0
    assert np.array_equal(sim.field("position"), x0)


def falling_block(time_step):
    return {"spacing": 0.01, "material": ELASTIC, "gravity": [0.0, -9.81], "numerics": {"time_step": time_step},
            "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [0.1, 0.1]}}],
            "domain": {"lower": [-1.0, -10.0], "upper": [1.0, 1.0]}}


def test_fixed_time_step_above_the_stable_one_is_refused():
    """c = 34.6 m/s, h = 0.015 m: the acoustic limit h/c is 4.33e-4 s."""
    with pytest.raises(ConfigError) as info:
        Simulation(falling_block(1.0e-3))
    for word in ("numerics.time_step = 0.001", "exceeds the stable time step", "0.000433013", "particle"):
        assert word in str(info.value)


def test_fixed_time_step_that_becomes_unstable_stops_the_run():
    """The block falls: c + |v| grows until the fixed step 4e-4 s exceeds h/(c + |v|), at
    |v| = h/dt - c = 2.86 m/s, t = 0.29 s; the guard names the step, time and particle."""
    sim = Simulation(falling_block(4.0e-4))
    assert sim.dt == 4.0e-4
    with pytest.raises(_core.GuardError) as info:
        sim.advance(1.0)
    assert 0.28 < sim.time < 0.30
    for word in ("step 7", "t = 0.29", "particle", "|v| = 2.8"):
        assert word in str(info.value)


def test_geostatic_stage_that_does_not_come_to_rest_fails_the_run():
    scene = {"scene": "column", "spacing": 0.02, "column": {"aspect_ratio": 1.0},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}},
             "run": {"geostatic": {"max_time": 0.002}}}
    out = runner.run(resolve(scene))
    assert out.failed and out.stop_reason == "failed"
    assert "geostatic stage did not come to rest" in out.error


TALL = [(a, e0) for a in (9.0, 12.0) for e0 in (0.75, 1.05)]


@pytest.fixture(scope="module", params=TALL, ids=[f"a{a:g}_e{e:g}" for a, e in TALL])
def tall_column(request):
    """The tallest columns at the coarsest spacing the template accepts (4 particles across)."""
    a, e0 = request.param
    scene = {"scene": "column", "spacing": 0.025, "column": {"aspect_ratio": a},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}},
             "output": {"snapshots": [0.25 * k * np.sqrt(a * 0.1 / 9.81) for k in range(1, 17)]}}
    return a, e0, runner.run(resolve(scene))


def test_tall_column_runs_to_rest_without_failure(tall_column):
    a, e0, out = tall_column
    print(f"\na = {a:g}, e0 = {e0:g}: {out.stop_reason} at t/tc = {out.series.t[-1] / np.sqrt(a * 0.1 / 9.81):.2f}, "
          f"{out.sim.steps} steps, {out.wall_time:.0f} s")
    assert not out.failed, out.error
    assert out.stop_reason == "rest"
    tc = np.sqrt(a * 0.1 / 9.81)
    assert out.series.t[-1] / tc < 5.0  # motion ends by about 3 to 4 tc (+ the rest hold)


def test_tall_column_no_energy_growth_no_wall_crossing(tall_column):
    """Energy: the budget closes (to the tolerance of test_scenes.py), every dissipation is non-decreasing, and the kinetic energy
    never exceeds the released potential energy by more than the elastic energy the geostatic
    stage stored (bounded here by 2 % of m g hi)."""
    a, e0, out = tall_column
    v = {k: np.array(x) for k, x in out.series.values.items()}
    ke, pe = v["kinetic_energy"], v["potential_energy"]
    released = pe[0] - pe
    assert np.all(np.isfinite(ke))
    dissipated = sum(v[f"work_{k}"] for k in ("stress", "viscous", "friction", "damping", "contact"))
    residual = ke + pe + dissipated - v["work_wall"] - (ke[0] + pe[0])
    print(f"\na = {a:g}, e0 = {e0:g}: energy budget residual {np.max(np.abs(residual)) / released.max():.1e} of released")
    assert np.max(np.abs(residual)) < 1e-3 * released.max()  # the leapfrog's own error (test_scenes.py)
    for k in ("viscous", "friction", "contact"):
        assert np.all(np.diff(v[f"work_{k}"]) >= -1e-12 * released.max()), k
    mgh = float(np.sum(out.sim.mass)) * 9.81 * a * 0.1
    assert np.all(ke <= released + 0.02 * mgh)
    assert ke[-1] < 1e-4 * released[-1]
    for snap in out.snapshots:
        x = snap["position"]
        assert np.all(np.isfinite(x))
        assert x[:, 0].min() > 0.0, "a particle crossed the back wall"
        assert x[:, 1].min() > 0.0, "a particle crossed the base"


def test_tall_column_free_surface_carries_no_tension(tall_column):
    """Particles at the free surface end near p' = 0: no tension (p' >= 0, q <= M p' up to the
    return tolerance) and no stiffness blow-up (the wave speed stays within that of the base)."""
    a, e0, out = tall_column
    final = out.snapshots[-1]
    assert np.all(final["p"] >= -1e-9)
    assert np.all(final["q"] <= 2.0 * final["p"] + 1e-6 * max(final["p"].max(), 1.0))
    c = np.asarray(out.sim.wave_speed)
    assert np.all(np.isfinite(c)) and c.min() > 0.0
    assert c.max() < 3.0 * np.percentile(c, 99)


def test_energy_guard_is_checked_every_step_and_names_the_particle():
    """Armed with no energy supplied, a block moving at 1 m/s trips the guard at the first step."""
    scene = {"spacing": 0.01, "material": ELASTIC, "gravity": [0.0, 0.0],
             "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [0.05, 0.05]}, "velocity": [1.0, 0.0]}]}
    sim = Simulation(scene)
    sim.engine.arm_energy_guard(sim.potential_energy(), 0.0, 0.05, 1e-9)
    with pytest.raises(_core.GuardError) as info:
        sim.advance(1.0)
    assert sim.steps == 1
    for word in ("step 1", "kinetic energy", "exceeds the energy supplied", "fastest particle"):
        assert word in str(info.value)
    sim = Simulation(scene)
    sim.engine.arm_energy_guard(sim.potential_energy(), sim.kinetic_energy(), 0.05, 1e-9)
    sim.advance(0.01)  # the same block with its kinetic energy accounted for runs on
