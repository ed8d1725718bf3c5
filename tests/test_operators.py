"""SPH velocity-gradient operator on a regular lattice: a linear velocity field v = A x + b is
reproduced in the interior within 5 % by the plain kernels (the figure is recorded per kernel and
h/dx), and to round-off with the Bonet & Lok (1999) kernel-gradient correction."""

import numpy as np
import pytest

from sphsand import Simulation

from scene_builders import block

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

A2 = np.array([[0.3, -1.1], [0.7, 0.2]])
A3 = np.array([[0.3, -1.1, 0.4], [0.7, 0.2, -0.5], [-0.6, 0.9, 0.1]])


def gradient_error(kernel, h_over_dx, dim, corrected):
    dx = 0.01
    n = 14 if dim == 2 else 10
    sim = Simulation(block([0.0] * dim, [n * dx] * dim, dx, numerics={
        "kernel": kernel, "h_over_dx": h_over_dx, "gradient_correction": corrected}))
    A = A2 if dim == 2 else A3
    x = np.array(sim.position)
    sim.velocity[:] = x @ A.T + 0.5  # written through the zero-copy view
    L = sim.velocity_gradient()
    margin = 2.0 * h_over_dx * dx
    interior = np.all((x > margin) & (x < n * dx - margin), axis=1)
    assert interior.sum() > 10
    return np.max(np.linalg.norm(L[interior] - A, axis=(1, 2))) / np.linalg.norm(A)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
@pytest.mark.parametrize("h_over_dx", [1.2, 1.3, 1.5])
def test_plain_gradient_within_5_percent(kernel, h_over_dx, dim, record_property):
    error = gradient_error(kernel, h_over_dx, dim, corrected=False)
    record_property(f"gradient_error_{kernel}_{dim}d_h{h_over_dx}", error)
    print(f"plain velocity-gradient error {kernel} {dim}D h/dx={h_over_dx}: {error:.4f}")
    assert error < 0.05


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
def test_corrected_gradient_to_round_off(kernel, dim):
    assert gradient_error(kernel, 1.3, dim, corrected=True) < 1e-11
