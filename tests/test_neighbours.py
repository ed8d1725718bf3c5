"""The cell-list neighbour search equals brute force on random clouds, 2D and 3D."""

import numpy as np
import pytest

from sphsand import _core


@pytest.mark.parametrize("dim,n", [(2, 3000), (3, 2500)])
def test_matches_brute_force(dim, n, rng):
    x = rng.uniform(-0.3, 0.7, size=(n, dim))
    x[:50] = x[50:100] + 1e-9  # near-duplicates
    radius = 0.06 if dim == 2 else 0.12
    offsets, j = _core.neighbours_2d(x, radius) if dim == 2 else _core.neighbours_3d(x, radius)
    offsets, j = np.asarray(offsets), np.asarray(j)
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(-1)
    np.fill_diagonal(d2, np.inf)
    for i in range(n):
        found = np.sort(j[offsets[i]:offsets[i + 1]])
        expect = np.nonzero(d2[i] < radius * radius)[0]
        assert np.array_equal(found, expect), i


def test_empty_neighbourhoods_and_single_particle():
    offsets, j = _core.neighbours_2d(np.array([[0.0, 0.0], [1.0, 1.0]]), 0.1)
    assert list(offsets) == [0, 0, 0] and list(j) == []
