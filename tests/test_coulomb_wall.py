"""A Coulomb wall against its analytic answer: a linear-elastic block on a plane tilted by theta
(gravity rotated by theta) slides with the acceleration g (sin theta - mu cos theta) of a rigid
block, and sticks for tan theta < mu.

The block starts in its sliding (or sticking) equilibrium, so that no elastic wave rings through
it: sigma_nn = -rho g cos(theta) (H - z), the lateral stresses nu / (1 - nu) of it, and the shear
that carries the basal traction, sigma_xz = min(mu, tan theta) rho g cos(theta) (H - z).

The sliding cases use mu = 0.1 and 0.2. At mu >= 0.28 (nu = 0 to 0.25) the steady sliding of the
elastic block is not steady: a surface oscillation grows at the block's front and runs to its
rear until the base sticks in patches (the mean acceleration then falls to 10-90 % of the rigid
block's). That is the flutter Martins, Guimaraes & Faria (1995, J. Vib. Acoust. 117:445) found
for an elastic body sliding on a rigid plane with a large Coulomb coefficient, and it vanishes
here when the friction strength is held fixed instead of following sigma_nn; docs/method.md,
"Walls"."""

import math

import numpy as np
import pytest

from sphsand import Simulation, resolve

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

G, RHO, NU = 9.81, 1000.0, 0.25
LENGTH, HEIGHT, SPACING = 0.1, 0.03, 0.005


def block_on_incline(theta_deg, mu):
    theta = math.radians(theta_deg)
    scene = {
        "spacing": SPACING,
        "material": {"model": "linear_elastic", "density": RHO,
                     "parameters": {"youngs_modulus": 1.0e7, "poisson_ratio": NU}},
        "gravity": [G * math.sin(theta), -G * math.cos(theta)],
        "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [LENGTH, HEIGHT]}}],
        "walls": [{"name": "plane", "normal": [0, 1], "span": [[-0.05, 0], [2.0, 0]],
                   "condition": "coulomb", "friction": mu}],
        "domain": {"lower": [-0.1, -0.1], "upper": [2.2, 0.5]},
    }
    r = resolve(scene)
    depth = HEIGHT - r.engine["positions"][:, 1]
    normal = -RHO * G * math.cos(theta) * depth
    stress = np.zeros((len(depth), 6))
    stress[:, 1] = normal
    stress[:, 0] = stress[:, 2] = NU / (1 - NU) * normal
    stress[:, 3] = -min(mu, math.tan(theta)) * normal
    r.engine["stresses"] = stress
    return Simulation(r)


def mean_velocity_along_the_plane(sim, times):
    m = np.asarray(sim.mass)
    out = []
    for t in times:
        if t > 0:
            sim.advance(t)
        out.append(float(np.sum(m * sim.velocity[:, 0]) / m.sum()))
    return np.array(out)


@pytest.mark.parametrize("theta_deg, mu", [(30.0, 0.1), (30.0, 0.2), (20.0, 0.1)])
def test_a_block_slides_with_the_rigid_blocks_acceleration(theta_deg, mu):
    theta = math.radians(theta_deg)
    times = np.linspace(0.0, 0.2, 21)
    v = mean_velocity_along_the_plane(block_on_incline(theta_deg, mu), times)
    measured = np.polyfit(times, v, 1)[0]
    expected = G * (math.sin(theta) - mu * math.cos(theta))
    print(f"\ntheta = {theta_deg} deg, mu = {mu}: {measured:.4f} m/s^2, rigid block {expected:.4f}")
    assert measured == pytest.approx(expected, rel=0.02)


@pytest.mark.parametrize("theta_deg, mu", [(10.0, 0.28), (14.0, 0.28), (20.0, 0.5)])
def test_a_block_sticks_below_the_friction_angle(theta_deg, mu):
    """tan theta < mu: the block stays put (its creep over 0.2 s below 1 % of a spacing, where
    sliding at the smallest excess acceleration here would move it 20 spacings)."""
    sim = block_on_incline(theta_deg, mu)
    x0 = np.asarray(sim.position)[:, 0].copy()
    v = mean_velocity_along_the_plane(sim, np.linspace(0.0, 0.2, 5))
    moved = float(np.mean(np.asarray(sim.position)[:, 0] - x0))
    print(f"\ntheta = {theta_deg} deg, mu = {mu}: moved {moved:.2e} m, velocity {v[-1]:.2e} m/s")
    assert abs(moved) < 0.01 * SPACING
    assert abs(v[-1]) < 1e-3
