"""Simple limits the engine must get exactly or keep exactly (first tests of the robustness work)."""

import numpy as np
import pytest

from sphsand import Simulation

from scenes import ELASTIC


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
