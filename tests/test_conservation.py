"""Linear momentum is conserved to round-off without walls (pairwise-antisymmetric forces);
angular momentum of a spinning elastic disc drifts only slowly (the stress form of SPH does not
conserve it exactly): its drift over a quarter turn is measured and bounded."""

import numpy as np
import pytest

from sphsand import Simulation

from scene_builders import ELASTIC, block

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)


# n = 4 takes the force loop's fourth-power form, n = 3 the general pow() form
@pytest.mark.parametrize("exponent", [4.0, 3.0])
def test_linear_momentum_round_off(rng, exponent):
    sim = Simulation(block([0, 0], [0.1, 0.08], 0.005, numerics={"artificial_stress": True,
                                                                  "artificial_stress_exponent": exponent,
                                                                  "viscosity_beta": 1.0}))
    v = rng.normal(0.0, 0.5, size=sim.velocity.shape)
    sim.velocity[:] = v
    m = np.array(sim.mass)
    p0 = (m[:, None] * sim.velocity).sum(axis=0)
    scale = (m[:, None] * np.abs(sim.velocity)).sum()
    for _ in range(300):
        sim.step()
    p1 = (np.array(sim.mass)[:, None] * sim.velocity).sum(axis=0)
    assert np.max(np.abs(p1 - p0)) < 1e-13 * scale


def angular_momentum(sim):
    x, v, m = np.array(sim.position), np.array(sim.velocity), np.array(sim.mass)
    c = (m[:, None] * x).sum(0) / m.sum()
    r = x - c
    return float((m * (r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0])).sum())


def spin_drift(corrected: bool, turns: float) -> float:
    omega = 20.0  # rim speed 2 m/s against c_P = 34.6 m/s
    scene = {"spacing": 0.005, "material": ELASTIC, "gravity": [0, 0],
             "numerics": {"gradient_correction": corrected},
             "bodies": [{"disc": {"centre": [0.0, 0.0], "radius": 0.1}, "angular_velocity": omega}]}
    sim = Simulation(scene)
    L0 = angular_momentum(sim)
    sim.advance(turns * 2 * np.pi / omega)
    drift = abs(angular_momentum(sim) - L0) / abs(L0)
    print(f"angular momentum drift, corrected={corrected}, {turns} turn: {drift:.2e} ({sim.steps} steps)")
    return drift


def test_angular_momentum_drift_of_spinning_disc():
    """Default numerics (corrected velocity gradient): the drift over a quarter turn stays below
    1e-3 (measured 1e-5)."""
    assert spin_drift(True, 0.25) < 1e-3


def test_plain_gradient_is_not_objective_at_free_surface():
    """With the plain kernel gradient, rigid rotation produces a spurious strain rate at the free
    surface (the kernel is truncated there), stresses build up and angular momentum is lost:
    > 10 % in a quarter turn. This is why the corrected gradient is the default."""
    assert spin_drift(False, 0.25) > 0.1


def viscous_run(rng_seed: int, floor: float, steps: int):
    scene = block([0, 0], [0.1, 0.08], 0.005, numerics={"viscosity_alpha": 0.5, "viscosity_wave_speed_floor": floor})
    sim = Simulation(scene)
    sim.velocity[:] = np.random.default_rng(rng_seed).normal(0.0, 0.5, size=sim.velocity.shape)
    for _ in range(steps):
        sim.step()
    return sim


def test_the_viscosity_wave_speed_floor_replaces_slower_wave_speeds_only():
    """numerics.viscosity_wave_speed_floor: below every particle's wave speed it changes no bit;
    above it (the elastic block's c is uniform at the start) the linear viscosity scales by
    floor / c, while the time step keeps the material's c."""
    plain = viscous_run(7, 0.0, 20)
    below = viscous_run(7, 1.0, 20)
    assert np.array_equal(plain.position, below.position) and np.array_equal(plain.velocity, below.velocity)
    start = viscous_run(7, 0.0, 0).field("wave_speed")  # the c of the first step: uniform
    c = float(np.max(start))
    assert np.ptp(start) < 1e-9 * c
    first, floored = viscous_run(7, 0.0, 1), viscous_run(7, 3.0 * c, 1)
    assert floored.time == first.time  # the same first step: the time step keeps the material c
    # the stored acceleration is the first step's, from the initial state, where the stress is
    # zero: it is the viscous acceleration alone, linear in c (beta = 0)
    a_plain, a_floored = first.field("acceleration"), floored.field("acceleration")
    assert np.abs(a_plain).max() > 0
    assert np.allclose(a_floored, 3.0 * a_plain, rtol=1e-6, atol=1e-9 * np.abs(a_plain).max())
