"""The neighbour search (cell grid + Verlet list) equals brute force on random clouds, 2D and
3D, also after the particles moved within half the skin; beyond that the list reports stale."""

import numpy as np
import pytest

from sphsand import _core

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)


def brute_force(x, radius):
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(-1)
    np.fill_diagonal(d2, np.inf)
    return [np.nonzero(d2[i] < radius * radius)[0] for i in range(len(x))]


def search(x, radius, skin=0.0, x_now=None):
    fn = _core.neighbours_2d if x.shape[1] == 2 else _core.neighbours_3d
    args = (x, radius, skin) if x_now is None else (x, radius, skin, x_now)
    offsets, j, stale = fn(*args)
    return np.asarray(offsets), np.asarray(j), stale


def cloud(rng, dim, n):
    x = rng.uniform(-0.3, 0.7, size=(n, dim))
    x[:50] = x[50:100] + 1e-9  # near-duplicates
    return x


@pytest.mark.parametrize("dim,n", [(2, 3000), (3, 2500)])
def test_matches_brute_force(dim, n, rng):
    x = cloud(rng, dim, n)
    radius = 0.06 if dim == 2 else 0.12
    offsets, j, _ = search(x, radius)
    for i, expect in enumerate(brute_force(x, radius)):
        found = j[offsets[i]:offsets[i + 1]]
        assert np.array_equal(found, expect), i  # every pair, in ascending j


@pytest.mark.parametrize("dim,n", [(2, 3000), (3, 2500)])
def test_skin_covers_motion_below_half_the_skin(dim, n, rng):
    x = cloud(rng, dim, n)
    radius = 0.06 if dim == 2 else 0.12
    skin = 0.2 * radius
    # every particle moves by just under skin/2 in a random direction: pairs closing in by up
    # to the whole skin, which the candidates must still hold
    step = rng.normal(size=x.shape)
    step *= 0.499 * skin / np.linalg.norm(step, axis=1, keepdims=True)
    x_now = x + step
    offsets, j, stale = search(x, radius, skin, x_now)
    assert not stale
    for i, expect in enumerate(brute_force(x_now, radius)):
        assert np.array_equal(j[offsets[i]:offsets[i + 1]], expect), i
    # one particle beyond half the skin: the list must be rebuilt
    x_far = x_now.copy()
    x_far[7] = x[7] + 0.51 * skin * np.eye(dim)[0]
    assert search(x, radius, skin, x_far)[2]


def test_zero_skin_is_always_stale():
    x = np.array([[0.0, 0.0], [0.05, 0.0]])
    assert search(x, 0.1, 0.0)[2]


def test_empty_neighbourhoods_and_single_particle():
    offsets, j, _ = search(np.array([[0.0, 0.0], [1.0, 1.0]]), 0.1)
    assert list(offsets) == [0, 0, 0] and list(j) == []
