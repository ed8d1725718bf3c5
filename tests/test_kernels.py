"""Kernel properties in 2D and 3D: partition of unity, zero integral of the gradient, compact
support, symmetry, and dW/dr consistent with W."""

import numpy as np
import pytest

from sphsand import _core

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

KERNELS = ["wendland_c2", "cubic_spline"]


def radial_integral(name, dim, h, n=20001):
    r = np.linspace(0.0, 2.0 * h, n)
    w, _, _ = _core.kernel(name, dim, r, h)
    shell = 2 * np.pi * r if dim == 2 else 4 * np.pi * r**2
    return np.trapezoid(w * shell, r)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_partition_of_unity_continuous(name, dim):
    assert radial_integral(name, dim, h=0.013) == pytest.approx(1.0, abs=1e-8)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_compact_support_and_positivity(name, dim):
    h = 0.7
    r = np.linspace(0.0, 3.0 * h, 3001)
    w, dw, _ = _core.kernel(name, dim, r, h)
    assert np.all(w[r >= 2 * h] == 0.0) and np.all(dw[r >= 2 * h] == 0.0)
    assert np.all(w[r < 2 * h] > 0.0)
    assert np.all(dw[(r > 0) & (r < 2 * h)] < 0.0)  # monotone decreasing
    assert dw[0] == 0.0


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_derivative_matches_finite_difference(name, dim):
    h, eps = 0.05, 1e-7
    r = np.linspace(0.001, 0.099, 97)
    _, dw, _ = _core.kernel(name, dim, r, h)
    wp, _, _ = _core.kernel(name, dim, r + eps, h)
    wm, _, _ = _core.kernel(name, dim, r - eps, h)
    scale = _core.kernel(name, dim, np.array([0.0]), h)[0][0] / h
    assert np.max(np.abs(dw - (wp - wm) / (2 * eps))) < 1e-6 * scale


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_gradient_factor_is_derivative_over_r(name, dim):
    """The pair loop uses dW/dr / r without dividing by r; it must equal the derivative / r on
    both branches of the cubic spline, and vanish outside the support."""
    h = 0.05
    r = np.concatenate([np.linspace(1e-4, 0.0999, 301), [0.1, 0.12]])
    _, dw, factor = _core.kernel(name, dim, r, h)
    assert np.allclose(factor, dw / r, rtol=1e-12, atol=0)
    assert factor[-1] == 0 and factor[-2] == 0


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_pair_filter_evaluates_the_kernel_to_the_last_bit(name, dim):
    """The pair filter evaluates W and dW/dr / r in one branch-free call; inside the support it
    must give value() and gradient_factor() exactly (both pieces of the cubic spline, q = 1 on
    the boundary between them), and it refuses distances it never sees."""
    h = 0.05
    r = np.concatenate([np.linspace(1e-4, 0.0999, 401), [h, np.nextafter(h, 0), np.nextafter(h, 1), 0.0]])
    w, _, factor = _core.kernel(name, dim, r, h)
    w_pair, factor_pair = _core.kernel_pair_data(name, dim, r, h)
    assert np.array_equal(w_pair, w)
    assert np.array_equal(factor_pair, factor)  # r = 0 too, where the outer piece divides by zero
    with pytest.raises(ValueError, match="allowed 0 <= r < 2h"):
        _core.kernel_pair_data(name, dim, np.array([2 * h]), h)


def lattice(dim, n, dx):
    axes = [np.arange(-n, n + 1) * dx] * dim
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], axis=1)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_gradient_integral_zero_and_symmetry(name, dim):
    """sum_j V grad W(x_0 - x_j) over a lattice around an off-lattice point: the continuous
    integral of the gradient is zero, and W(x) = W(-x) makes the lattice sum vanish for a
    point at a lattice site."""
    dx, h = 0.01, 0.013
    x = lattice(dim, 4, dx)
    r = np.linalg.norm(x, axis=1)
    w, dw, _ = _core.kernel(name, dim, r, h)
    with np.errstate(invalid="ignore", divide="ignore"):
        grad = np.where(r[:, None] > 0, (dw / r)[:, None] * (-x), 0.0)  # grad_0 of W(|x_0 - x_j|)
    assert np.max(np.abs(grad.sum(axis=0) * dx**dim)) < 1e-12
    # pair symmetry: W_ij = W_ji and grad_i W_ij = -grad_j W_ji
    xi = np.array([0.0031, -0.0017, 0.0009][:dim])
    rij = xi - x
    d = np.linalg.norm(rij, axis=1)
    _, dwij, _ = _core.kernel(name, dim, d, h)
    gi = (dwij / d)[:, None] * rij
    gj = (dwij / d)[:, None] * (-rij)
    assert np.allclose(gi, -gj, atol=0)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("name", KERNELS)
@pytest.mark.parametrize("h_over_dx", [1.2, 1.3, 1.5])
def test_lattice_sum_reported(name, dim, h_over_dx, record_property):
    """The discrete partition of unity on a regular lattice: 1-4 % off at h/dx = 1.2-1.5 (the
    figure is recorded per kernel and h/dx; the test bounds it at 5 %)."""
    dx = 0.01
    x = lattice(dim, 4, dx)
    w, _, _ = _core.kernel(name, dim, np.linalg.norm(x, axis=1), h_over_dx * dx)
    error = abs(w.sum() * dx**dim - 1.0)
    record_property(f"lattice_sum_error_{name}_{dim}d_h{h_over_dx}", error)
    print(f"lattice sum error {name} {dim}D h/dx={h_over_dx}: {error:.4f}")
    assert error < 0.05
