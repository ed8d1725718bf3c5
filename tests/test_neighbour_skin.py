"""The Verlet skin changes the cost of the neighbour search, not the result: a SIMSAND column
collapse (gate removed at t = 0, 2D, about 2,600 particles: the parallel path) gives bitwise
identical fields with the candidates rebuilt every step (skin 0) and with skins that keep them
for many steps, on 1 and 2 threads."""

import numpy as np
import pytest

from sphsand import Simulation, _core

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

FIELDS = ("position", "velocity", "stress", "density", "void_ratio", "deviatoric_plastic_strain")


def collapse(skin, threads, sort_interval, steps=400):
    _core.set_num_threads(threads)
    scene = {"scene": "column", "spacing": 0.003125, "column": {"aspect_ratio": 2.0},
             "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}},
             "numerics": {"neighbour_skin": skin, "sort_interval": sort_interval}}
    sim = Simulation(scene)
    for _ in range(steps):
        sim.step()
    fields = {name: np.array(sim.field(name)) for name in FIELDS}
    return fields, sim.engine.neighbour_builds, sim.engine.n_pairs


_references = {}


def reference(sort_interval):
    """The candidates rebuilt every step (skin 0), one thread."""
    if sort_interval not in _references:
        _references[sort_interval] = collapse(0.0, 1, sort_interval)
    return _references[sort_interval]


# with sort_interval 0 the candidates are rebuilt only when a particle has moved half the skin:
# a thin skin (0.02) is rebuilt several times in the 400 steps, a thick one (0.3) never
@pytest.mark.parametrize("skin,threads,sort_interval,min_builds",
                         [(0.1, 1, 10, 40), (0.5, 2, 10, 40), (0.02, 2, 0, 3), (0.3, 1, 0, 1)])
def test_skin_gives_identical_results(skin, threads, sort_interval, min_builds):
    fields, builds, pairs = collapse(skin, threads, sort_interval)
    ref_fields, ref_builds, ref_pairs = reference(sort_interval)
    assert ref_builds == 400 and min_builds <= builds < ref_builds / 5, (ref_builds, builds)
    assert pairs == ref_pairs
    for name in FIELDS:
        assert np.array_equal(fields[name], ref_fields[name]), name
    assert np.abs(ref_fields["velocity"]).max() > 1e-3  # the column is collapsing
