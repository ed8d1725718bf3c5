"""numerics.viscosity_shear_switch, Balsara's (1995) factor on the artificial viscosity:
f = |div v| / (|div v| + |curl v| + 1e-4 c/h) of each particle from the last step's velocity
gradient. In simple shear (div v = 0) the viscosity must all but vanish, in uniform compression
(curl v = 0) it must stay; off, the factor stays 1 (the pair loop then skips it); on, the
results do not depend on the thread count or on a restart from a checkpoint."""

import pytest
import numpy as np

from sphsand import Simulation, _core, resolve
from sphsand import checkpoint as checkpoint_mod
from sphsand.run_state import RunState

from scene_builders import block

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

RATE = 10.0  # 1/s; the block's elastic c is about 100 m/s, h = 7.5 mm: 1e-4 c/h ~ 1.3/s


def viscous_work_after_first_step(velocity_field, switch: bool, steps: int = 5) -> float:
    """The viscous work of steps 2..steps (the first step has no velocity gradient yet, so its
    factor is 1) of an elastic block given an initial velocity field, no gravity."""
    def run(n):
        sim = Simulation(block([0, 0], [0.1, 0.08], 0.005, numerics={"viscosity_alpha": 0.5, "viscosity_shear_switch": switch}))
        sim.velocity[:] = velocity_field(np.array(sim.position))
        for _ in range(n):
            sim.step()
        return sim.ledger()["viscous"]
    return run(steps) - run(1)


def simple_shear(x):
    return np.column_stack([RATE * (x[:, 1] - 0.04), np.zeros(len(x))])


def uniform_compression(x):
    return -RATE * (x - [0.05, 0.04])


def test_the_switch_removes_the_viscosity_of_simple_shear():
    plain = viscous_work_after_first_step(simple_shear, False)
    switched = viscous_work_after_first_step(simple_shear, True)
    assert plain > 0
    # measured 1.2e-3: the corrected velocity gradient is exact for a linear field, so div v
    # is round-off where the correction applies
    assert switched < 1e-2 * plain


def test_the_switch_keeps_the_viscosity_of_uniform_compression():
    plain = viscous_work_after_first_step(uniform_compression, False)
    switched = viscous_work_after_first_step(uniform_compression, True)
    # f = 20 / (20 + 1e-4 c/h) ~ 0.94 at the start; measured 0.977 of the plain viscous work
    assert 0.9 * plain < switched <= plain


def column(switch: bool):
    return resolve({"scene": "column", "spacing": 0.0025, "column": {"aspect_ratio": 2.0},
                    "numerics": {"viscosity_shear_switch": switch},
                    "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}})


def state(sim):
    return {name: np.array(getattr(sim.engine, name)) for name in ("position", "velocity", "stress", "density", "viscosity_switch")}


def test_the_switch_is_independent_of_the_thread_count():
    scene = column(True)
    runs = []
    for threads in (1, 2):
        _core.set_num_threads(threads)
        sim = Simulation(scene)
        assert sim.engine.n_material > 2048  # the parallel loops run
        for _ in range(150):  # three re-sorts of the material
            sim.step()
        runs.append(state(sim))
    for name in runs[0]:
        assert np.array_equal(runs[0][name], runs[1][name]), name
    f = runs[0]["viscosity_switch"]
    assert 0 < f.min() and f.max() <= 1 and f.min() < 0.5  # shear somewhere in the settling column


def test_the_switch_resumes_bitwise_from_a_checkpoint(tmp_path):
    scene = column(True)
    sim = Simulation(scene)
    for _ in range(60):
        sim.step()
    checkpoint_mod.save(tmp_path / "ck.npz", sim, RunState())
    other = Simulation(scene)
    assert checkpoint_mod.load(tmp_path / "ck.npz", other) is not None
    for s in (sim, other):
        for _ in range(60):
            s.step()
    a, b = state(sim), state(other)
    for name in a:
        assert np.array_equal(a[name], b[name]), name


def test_off_the_factor_stays_one():
    sim = Simulation(column(False))
    for _ in range(20):
        sim.step()
    assert np.all(np.array(sim.engine.viscosity_switch) == 1.0)
