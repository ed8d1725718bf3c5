"""analysis.substep_bound: the members of one spacing and sub-step bound make an ensemble; the
tables give their mean ± standard error, the difference from the finest bound and the density
verdict by twice the combined standard error; failed members and members not at rest are left out."""

import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.substep_bound import density_table, finest_table, measure_table, samples, spread_table  # noqa: E402

pytestmark = pytest.mark.unit

VARIANTS = ["dx3.125_b1e-4_m0", "dx3.125_b1e-4_m1", "dx3.125_b1e-5_m0", "dx3.125_b1e-5_m1", "dx3.125_b1e-5_m2"]
# runout[variant][e0]: at 1e-4 the looser runs farther by far more than the spread, at 1e-5 not
RUNOUT = {"dx3.125_b1e-4_m0": (1.80, 2.00), "dx3.125_b1e-4_m1": (1.82, 2.02),
          "dx3.125_b1e-5_m0": (1.90, 1.91), "dx3.125_b1e-5_m1": (1.92, 1.89), "dx3.125_b1e-5_m2": (9.0, 9.0)}


def collapse(path: Path) -> Path:
    shape = (len(VARIANTS), 1, 2)
    runout = np.array([[RUNOUT[v]] for v in VARIANTS])
    stop = np.full(shape, "rest", dtype=object)
    stop[4, 0, 1] = "t_end"  # the third 1e-5 member: one not at rest, one failed
    failed = np.zeros(shape, dtype=bool)
    failed[4, 0, 0] = True
    ds = xr.Dataset(
        {"runout_final": (("variant", "aspect_ratio", "e0"), runout),
         "height_final": (("variant", "aspect_ratio", "e0"), np.full(shape, 1.1) - 0.1 * np.arange(2)),
         "wall_time": (("variant", "aspect_ratio", "e0"), np.full(shape, 60.0)),
         "spacing": (("variant", "aspect_ratio", "e0"), np.full(shape, 0.003125)),
         "failed": (("variant", "aspect_ratio", "e0"), failed),
         "stop_reason": (("variant", "aspect_ratio", "e0"), stop.astype(str))},
        coords={"variant": VARIANTS, "aspect_ratio": [1.5], "e0": [0.75, 1.05]})
    ds.to_netcdf(path / "collapse.nc")
    return path / "collapse.nc"


def test_members_of_a_bound_make_one_ensemble_and_the_failed_are_left_out(tmp_path):
    data = samples(str(collapse(tmp_path)))
    assert sorted(data) == [(1.5, 3.125, b, e0) for b in (1e-5, 1e-4) for e0 in (0.75, 1.05)]
    assert data[(1.5, 3.125, 1e-5, 0.75)]["runout"] == pytest.approx([1.90, 1.92])
    assert data[(1.5, 3.125, 1e-4, 1.05)]["runout"] == pytest.approx([2.00, 2.02])
    rows = measure_table(data)
    assert any(r.startswith("| 1.5 | 3.125 | 0.0001 (default) | 0.75 | 1.810 ± 0.010 (2) |") for r in rows)


def test_the_density_verdict_and_the_finest_bound_difference(tmp_path):
    data = samples(str(collapse(tmp_path)))
    density = {r.split(" | ")[2]: r for r in density_table(data)[2:]}
    assert "| holds |" in density["0.0001"]  # +0.20 against a combined SE of 0.014
    assert "| not resolved |" in density["1e-05"]  # -0.01 against 0.014
    assert density["0.0001"].endswith("| -0.100 ± 0.000 | holds |")  # the looser 0.1 lower, members alike
    finest = [r for r in finest_table(data)[2:] if "| 0.75 |" in r]
    assert len(finest) == 1 and "-0.100 ± 0.014 (-5.2 %)" in finest[0]


def test_the_bounds_pooled_widen_the_spread_the_storage_order_gives(tmp_path):
    """At e0 = 0.75 the members of one bound lie 0.02 apart, the two bounds' means 0.10: the pooled
    spread is the wider, and the pooled density verdict takes all four members of each e0."""
    data = samples(str(collapse(tmp_path)))
    row = next(r for r in spread_table(data)[2:] if "| 0.75 |" in r)
    order, both = (float(x.strip(" %|")) for x in row.split(" | ")[3:5])
    assert order == pytest.approx(100 * 0.02 / np.sqrt(2) / 1.86, abs=0.05) and both > 2 * order
    assert any("| all pooled (4 / 4) | +0.095 ± 0.044 | holds |" in r for r in density_table(data))
