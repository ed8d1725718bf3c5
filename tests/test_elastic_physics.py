"""Elastic physics through the whole engine: the P-wave speed and the geostatic column."""

import numpy as np
import pytest

from sphsand import Simulation

from scene_builders import block, wall

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

E, NU, RHO = 1.0e6, 0.25, 1000.0
K, G = E / (3 * (1 - 2 * NU)), E / (2 * (1 + NU))
C_P = np.sqrt((K + 4 * G / 3) / RHO)


def test_compression_wave_speed():
    """A piston (left wall moving at v0) drives a step wave into a laterally confined strip
    (free-slip top and bottom): the half-amplitude front travels at c_P = sqrt((K + 4G/3)/rho).
    Resolution: dx = 5 mm, 20 particles across, 200 along (4000 particles)."""
    dx, length, width, v0 = 0.005, 1.0, 0.1, 0.02
    walls = [
        wall("piston", [1, 0], [0, -0.02], [0, width + 0.02], "free_slip", velocity=[v0, 0]),
        wall("bottom", [0, 1], [-0.02, 0], [length + 0.05, 0], "free_slip"),
        wall("top", [0, -1], [-0.02, width], [length + 0.05, width], "free_slip"),
    ]
    sim = Simulation(block([0, 0], [length, width], dx, walls=walls,
                           domain={"lower": [-0.1, -0.1], "upper": [1.2, 0.2]}))
    probes = (0.3, 0.7)
    arrival = {}
    while len(arrival) < 2 and sim.time < 0.05:
        sim.advance(sim.time + 1e-4)
        x, v = np.array(sim.position), np.array(sim.velocity)
        for xp in probes:
            if xp in arrival:
                continue
            near = np.abs(x[:, 0] - xp) < 0.5 * dx + 1e-9
            if v[near, 0].mean() >= 0.5 * v0:
                arrival[xp] = sim.time
    speed = (probes[1] - probes[0]) / (arrival[probes[1]] - arrival[probes[0]])
    print(f"P-wave speed {speed:.2f} m/s vs c_P {C_P:.2f} m/s ({(speed / C_P - 1):+.2%})")
    assert speed == pytest.approx(C_P, rel=0.05)


def test_geostatic_column_settles_and_stays_at_rest():
    """A laterally confined elastic column (no-slip base, free-slip sides, default numerics:
    Wendland C2, h/dx = 1.5, dx = 5 mm, 20 x 40 particles) settles under gravity with damping
    to sigma_v = rho g (H - y0) (y0 the particle's initial height: the mass above it) within
    3 % of the local value, away from 3 particle layers at the base, 5 at the top and 2
    columns at each side wall (the wall corners); with the damping off it then stays at rest:
    max |v| < 1e-3 m/s (sqrt(g H) = 1.4 m/s) over 0.1 s."""
    dx, width, height, g = 0.005, 0.1, 0.2, 9.81
    walls = [
        wall("base", [0, 1], [-0.02, 0], [width + 0.02, 0], "no_slip"),
        wall("left", [1, 0], [0, 0], [0, height + 0.02], "free_slip"),
        wall("right", [-1, 0], [width, 0], [width, height + 0.02], "free_slip"),
    ]
    c_d = 2.0 * np.pi * C_P / (2 * height)  # critical for the lowest mode
    sim = Simulation(block([0, 0], [width, height], dx, walls=walls, gravity=[0, -g],
                           numerics={"damping": c_d}))
    sim.advance(0.4)
    sim.engine.set_damping(0.0)
    sim.engine.zero_velocities()
    x0 = np.asarray(sim.scene.engine["positions"])[np.asarray(sim.id)]
    syy = -np.array(sim.stress)[:, 1]
    keep = ((x0[:, 1] > 3 * dx) & (x0[:, 1] < height - 5 * dx)
            & (x0[:, 0] > 2 * dx) & (x0[:, 0] < width - 2 * dx))
    exact = RHO * g * (height - x0[keep, 1])
    error = np.max(np.abs(syy[keep] - exact) / exact)
    print(f"geostatic sigma_v max relative error {error:.4f}")
    assert error < 0.03
    t0 = sim.time
    vmax = 0.0
    while sim.time < t0 + 0.1:
        sim.advance(sim.time + 0.01)
        vmax = max(vmax, float(np.max(np.linalg.norm(sim.velocity, axis=1))))
    print(f"max speed after release of the damping: {vmax:.2e} m/s")
    assert vmax < 1e-3
