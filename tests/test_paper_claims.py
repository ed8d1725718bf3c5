"""sphsand.paper.claims on synthetic collapses whose answers are known: a grid built to every claim
of Yin et al. (2018) meets all of them, and each claim fails, naming the slice, when its
property is broken."""

import json

import numpy as np
import pytest
import xarray as xr

from sphsand.paper import claims as paper_claims

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

A = [0.5, 1.0, 1.5, 3.0, 7.0]
E0 = [0.75, 0.85, 0.95, 1.05]
T = np.round(np.arange(0.0, 8.0001, 0.05), 10)
SPACING = 0.002


def smoothstep(t, duration):
    s = np.clip(t / duration, 0.0, 1.0)
    return 3 * s**2 - 2 * s**3  # speed 0 at both ends, peak at duration / 2


def grid(duration=3.5, flip_runout_at=None, gate=None, uplift=0.02, tongue_at=None):
    """A grid that behaves as the paper says: S-shaped runouts peaking at duration / 2 and still
    from `duration` on; runout up and height down with e0 at a > 1.15, the top kept at a < 1.15;
    an early uplift that falls with e0 (h/di units)."""
    shape = (len(A), len(E0), len(T))
    runout, height = np.zeros(shape), np.zeros(shape)
    for i, a in enumerate(A):
        for k, e0 in enumerate(E0):
            sign = -1.0 if a == flip_runout_at else 1.0
            final = 1.2 * a * (1 + sign * 0.2 * (e0 - 0.9))
            h_final = a if a < 1.15 else a**0.4 * (1 - 0.2 * (e0 - 0.9))
            step = smoothstep(T, duration)
            bump = uplift * (1.05 - e0) / 0.3 * np.where(T < 0.8, np.sin(np.pi * T / 0.8), 0.0)
            runout[i, k] = final * step
            height[i, k] = a - (a - h_final) * smoothstep(T - 0.8, duration - 0.8) + bump  # falls after the bump
    wide = runout[..., -1].copy()
    if tongue_at is not None:  # a tongue beyond a gap of 3-6 dx at e0 = 0.85: the wide front reaches it
        wide[A.index(tongue_at), E0.index(0.85)] *= 1.3
    tc = np.sqrt(np.array(A) * 0.1 / 9.81)  # di = 0.1 m, the column template's
    scene = {"scene": "column", "spacing": SPACING}
    if gate:
        scene["column"] = {"gate": gate}
    return xr.Dataset(
        {"runout": (("aspect_ratio", "e0", "t"), runout), "height": (("aspect_ratio", "e0", "t"), height),
         "runout_final": (("aspect_ratio", "e0"), runout[..., -1]),
         "runout_final_wide": (("aspect_ratio", "e0"), wide),
         "height_final": (("aspect_ratio", "e0"), height[..., -1]),
         "tc": (("aspect_ratio", "e0"), np.repeat(tc[:, None], len(E0), axis=1)),
         "spacing": (("aspect_ratio", "e0"), np.full((len(A), len(E0)), SPACING)),
         "stop_reason": (("aspect_ratio", "e0"), np.full((len(A), len(E0)), "rest", dtype="<U8"))},
        coords={"aspect_ratio": A, "e0": E0, "t": T},
        attrs={"study": json.dumps({"name": "synthetic", "scene": scene})})


def row(table, start):
    hits = table[table.claim.str.startswith(start)]
    assert len(hits) == 1, start
    return hits.iloc[0]


def test_a_grid_built_to_the_paper_meets_every_claim():
    table = paper_claims.claims(grid(gate={"mode": "lift", "speed": 1.0}))
    assert len(table) == 11
    assert table.holds.all(), table[~table.holds].to_string()
    m = paper_claims.column_measures(grid())
    assert np.allclose(m.t_peak_speed, 1.75, atol=0.051)
    # within 1 % of the final runout when 3 u^2 - 2 u^3 = 0.01, u = 1 - t / 3.5 = 0.0583: t = 3.296
    assert np.allclose(m.t_rest, 3.30)
    assert (m[m.aspect_ratio < 1.15].top_loss_spacings.abs() < 1e-9).all()
    # the bump of 0.02 h/di at e0 = 0.75 (di = 0.1 m) is one spacing of 2 mm, none at e0 = 1.05
    assert np.allclose(m[m.e0 == 0.75].uplift_spacings, 1.0)
    assert np.allclose(m[m.e0 == 1.05].uplift_spacings, 0.0)


def test_a_reversed_density_order_fails_its_claim_and_names_the_slice():
    table = paper_claims.claims(grid(flip_runout_at=3.0))
    r = row(table, "a > 1.15: the denser column runs out less")
    assert (r.met, r.of, r.holds) == (2, 3, False)
    assert "aspect_ratio = 3" in r.exceptions and "aspect_ratio = 7" not in r.exceptions
    assert row(table, "a > 1.15: the denser column stands higher").holds


def test_a_slow_collapse_fails_the_timing_claims():
    table = paper_claims.claims(grid(duration=5.0))
    assert not row(table, "the deceleration starts").holds  # peak at 2.5 tc
    assert not row(table, "the collapse ceases").holds  # still from 5 tc
    assert row(table, "S-shaped").holds


def test_a_late_jump_of_the_front_is_not_an_s_curve():
    ds = grid()
    late = ds.t >= 3.9
    ds["runout"].loc[{"aspect_ratio": 3.0, "e0": 0.85}] = xr.where(
        late, ds.runout.sel(aspect_ratio=3.0, e0=0.85) * 1.1, ds.runout.sel(aspect_ratio=3.0, e0=0.85))
    ds["runout_final"].loc[{"aspect_ratio": 3.0, "e0": 0.85}] = float(ds.runout.sel(aspect_ratio=3.0, e0=0.85)[-1])
    r = row(paper_claims.claims(ds), "S-shaped")
    assert (r.met, r.of) == (19, 20) and r.exceptions == "a = 3, e0 = 0.85"


def test_no_uplift_when_the_gate_is_removed_and_the_row_says_so():
    table = paper_claims.claims(grid(uplift=0.0))
    r = row(table, "the densest column's height rises first")
    assert r.met == 0 and not r.holds and "removed at once" in r.measured


def test_failed_points_are_left_out():
    ds = grid()
    ds["stop_reason"].loc[{"aspect_ratio": 7.0, "e0": 0.95}] = "failed"
    m = paper_claims.column_measures(ds)
    assert len(m) == len(A) * len(E0) - 1
    assert row(paper_claims.claims(ds), "S-shaped").of == len(m)


@pytest.mark.parametrize("series, expected", [([0, 1, 2, 3, 3, 3], 0.15), ([0, 1, 3.2, 2.0, 3, 3], 0.2),
                                              ([3, 3, 3, 3, 3, 3], 0.0)])
def test_settle_time(series, expected):
    t = np.arange(6) * 0.05
    assert paper_claims.settle_time(t, np.array(series, float), 3.0) == pytest.approx(expected)


def test_an_order_that_turns_on_a_tongue_is_told_apart():
    table = paper_claims.claims(grid(tongue_at=7.0))
    r = row(table, "a > 1.15: the denser column runs out less")
    assert (r.met, r.of, r.met_wide_gap) == (3, 3, 2)  # by the record's front it holds, not by the wider gap
    assert np.isnan(row(table, "a > 1.15: the denser column stands higher").met_wide_gap)  # not a runout claim


def test_a_wider_gap_takes_in_a_parted_tongue():
    from sphsand.probes import GAP, WIDE_GAP, connected_extent

    dx = 0.01
    body = np.arange(0.0, 0.2, dx)
    tongue = 0.2 + 4 * dx + np.arange(0.0, 0.05, dx)  # parted from the body by 4 dx
    x = np.concatenate([body, tongue])
    assert connected_extent(x, 0.0, dx, GAP) == pytest.approx(body[-1] + dx / 2)
    assert connected_extent(x, 0.0, dx, WIDE_GAP) == pytest.approx(tongue[-1] + dx / 2)


def test_a_ladder_is_judged_on_its_finest_rung():
    coarse = grid(flip_runout_at=3.0).drop_vars("spacing").expand_dims(spacing=[0.004])
    fine = grid().drop_vars("spacing").expand_dims(spacing=[SPACING])
    ladder = xr.concat([coarse, fine], dim="spacing")
    ladder.attrs = fine.attrs
    table = paper_claims.claims(ladder)
    assert row(table, "a > 1.15: the denser column runs out less").holds  # the coarse rung's flip is not read
    assert (table.met == paper_claims.claims(grid()).met).all()
