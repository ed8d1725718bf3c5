"""The runout measures (sphsand.fronts) against particle sets with a known answer."""

import numpy as np
import pytest

from sphsand import fronts

pytestmark = pytest.mark.unit

DX = 0.002


def lattice(length, height, dx=DX):
    """A filled rectangle of particles on the lattice, centres at (i + 1/2) dx."""
    s, z = np.meshgrid((np.arange(round(length / dx)) + 0.5) * dx, (np.arange(round(height / dx)) + 0.5) * dx)
    return s.ravel(), z.ravel()


def wedge(length, height, dx=DX):
    """The lattice particles under the surface z = height (1 - s / length)."""
    s, z = lattice(length, height, dx)
    keep = z < height * (1.0 - s / length)
    return s[keep], z[keep]


def test_a_rectangle_ends_at_its_length_by_every_measure():
    s, z = lattice(0.2, 0.05)
    m = np.ones(s.size)
    assert fronts.connected_extent(s, 0.0, DX) == pytest.approx(0.2)
    # the surface is linear between column centres: the rectangle's vertical face is spread over
    # the last column, which puts its foot half a spacing out
    assert fronts.thickness_front(s, z, DX, 0.01) == pytest.approx(0.2, abs=0.5 * DX)
    assert fronts.extrapolated_front(s, z, DX, 0.01) == pytest.approx(0.2 + 0.5 * DX, abs=1e-9)
    # the mass beyond x is (0.2 - x) / 0.2 exactly, each particle spread over its width
    assert fronts.mass_quantile_front(s, m, DX, 0.01) == pytest.approx(0.2 * 0.99, abs=1e-9)
    assert fronts.mass_quantile_front(s, m, DX, 0.005) == pytest.approx(0.2 * 0.995, abs=1e-9)


def test_the_surface_of_a_wedge_is_its_line():
    length, height = 0.3, 0.06
    s, z = wedge(length, height)
    centres, heights = fronts.surface_profile(s, z, DX)
    exact = height * (1.0 - centres / length)
    assert np.max(np.abs(heights - exact)[exact > DX]) <= DX


@pytest.mark.parametrize("slope", [0.2, 0.5])
def test_a_wedge_ends_where_its_line_meets_the_thickness_and_the_base(slope):
    length = 0.3
    height = slope * length
    s, z = wedge(length, height)
    # the lattice's surface is a staircase of steps dx high and dx / slope long about the line:
    # a level is found to within half a step's length, plus half a column
    resolution = 0.5 * DX / slope + 0.5 * DX
    for h_c in (0.006, 0.01, 0.02):
        assert fronts.thickness_front(s, z, DX, h_c) == pytest.approx(length * (1 - h_c / height), abs=resolution)
        # the line between h_c and 2 h_c continued to zero thickness: the wedge's tip
        assert fronts.extrapolated_front(s, z, DX, h_c) == pytest.approx(length, abs=resolution)
    # mass beyond x: ((length - x) / length)^2 of the whole
    for q in (0.01, 0.005):
        assert fronts.mass_quantile_front(s, np.ones(s.size), DX, q) == pytest.approx(length * (1 - np.sqrt(q)), abs=DX)


def test_a_thin_film_ahead_of_a_wedge_moves_only_the_connected_front():
    length, height = 0.3, 0.06
    s, z = wedge(length, height)
    film = s.max() + DX * np.arange(1, round(0.1 / DX) + 1)  # one particle thick, 10 cm long, touching
    s2, z2 = np.r_[s, film], np.r_[z, np.full(film.size, 0.5 * DX)]
    assert fronts.connected_extent(s2, 0.0, DX) == pytest.approx(film[-1] + 0.5 * DX)
    for h_c in (0.006, 0.01):  # three and five particles: the film is below both
        assert fronts.thickness_front(s2, z2, DX, h_c) == pytest.approx(fronts.thickness_front(s, z, DX, h_c))
        assert fronts.extrapolated_front(s2, z2, DX, h_c) == pytest.approx(fronts.extrapolated_front(s, z, DX, h_c))
    # the film's mass (50 particles of some 2,300) is 2 % of the whole: the 1 % front lies in it
    share = film.size / s2.size
    assert 0.01 < share < 0.03
    assert fronts.mass_quantile_front(s2, np.ones(s2.size), DX, 0.01) > length


def test_a_particle_in_flight_is_not_the_surface():
    s, z = lattice(0.2, 0.05)
    s2, z2 = np.r_[s, 0.3], np.r_[z, 0.03]  # 15 particles above the base, far ahead
    assert fronts.thickness_front(s2, z2, DX, 0.01) == pytest.approx(fronts.thickness_front(s, z, DX, 0.01))
    assert fronts.connected_extent(s2, 0.0, DX) == pytest.approx(0.2)


def test_measures_do_not_depend_on_the_particle_order(rng):
    s, z = wedge(0.3, 0.06)
    s, z = s + rng.uniform(-0.2, 0.2, s.size) * DX, z + rng.uniform(-0.2, 0.2, s.size) * DX
    m = rng.uniform(0.9, 1.1, s.size)
    order = rng.permutation(s.size)
    for f in (lambda a, b, c: fronts.thickness_front(a, b, DX, 0.01),
              lambda a, b, c: fronts.extrapolated_front(a, b, DX, 0.01),
              lambda a, b, c: fronts.mass_quantile_front(a, c, DX, 0.01)):
        assert f(s[order], z[order], m[order]) == pytest.approx(f(s, z, m), rel=1e-12)


def test_an_empty_or_thin_deposit_gives_a_front_not_an_error():
    assert fronts.thickness_front(np.zeros(0), np.zeros(0), DX, 0.01) == 0.0
    s, z = lattice(0.2, 0.004)  # two particles thick, below h_c
    assert fronts.thickness_front(s, z, DX, 0.01) == 0.0
    assert fronts.extrapolated_front(s, z, DX, 0.01) == 0.0
