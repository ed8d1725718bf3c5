"""Results are bitwise identical with 1 and 2 OpenMP threads (gather-style loops; sums over
fixed chunks added in order): a Drucker-Prager collapse of 2,560 particles (above the serial
threshold of 2,048, so the parallel path runs), 300 steps: the fields and the energy ledger."""

import pytest
import numpy as np

from sphsand import Simulation, _core

from scene_builders import block, wall

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)


def collapse(threads):
    _core.set_num_threads(threads)
    walls = [wall("base", [0, 1], [-0.01, 0], [0.4, 0], "coulomb", friction=0.28),
             wall("back", [1, 0], [0, 0], [0, 0.12], "coulomb", friction=0.28)]
    scene = block([0, 0], [0.16, 0.1], 0.0025, material={"model": "drucker_prager", "set": "bui2008_aluminium"},
                  walls=walls, gravity=[0, -9.81], domain={"lower": [-0.05, -0.05], "upper": [0.5, 0.2]},
                  numerics={"artificial_stress": True})
    sim = Simulation(scene)
    for _ in range(300):
        sim.step()
    out = {name: np.array(sim.field(name)) for name in ("position", "velocity", "stress", "density", "deviatoric_plastic_strain")}
    out.update({f"ledger_{k}": np.array(v) for k, v in sim.ledger().items()})
    out["kinetic_energy"] = np.array(sim.engine.kinetic_energy())
    return out


def test_bitwise_identical_1_and_2_threads():
    one = collapse(1)
    two = collapse(2)
    for name in one:
        assert np.array_equal(one[name], two[name]), name
    assert np.abs(one["velocity"]).max() > 0  # something happened
