"""The limit at zero spacing from a spacing ladder (sphsand.richardson): exact on synthetic data
f(dx) = f0 + C dx^p, and flagged where the ladder is not in the asymptotic range; a CI-sized
ladder through the workflow gives collapse.nc its spacing dimension and the estimates."""

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sphsand.richardson import FLAGS, SAFETY_FACTOR, extrapolate

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("p", [0.6, 1.0, 1.5, 2.0, 3.0])
@pytest.mark.parametrize("ladder", [[0.01, 0.005, 0.0025], [0.01, 0.004, 0.0025], [0.0125, 0.01, 0.005, 0.002]])
def test_exact_on_a_power_law(p, ladder):
    dx = np.array(ladder)
    f = 3.0 - 40.0 * dx ** p
    est = extrapolate(dx[::-1], f[::-1])  # any order
    assert est.flag == 0 and est.meaning == "asymptotic"
    assert est.order == pytest.approx(p, rel=1e-6)
    assert est.limit == pytest.approx(3.0, rel=1e-9)
    # the error bar is F_s times the Richardson correction of the finest run, so it covers the truth
    assert abs(est.limit - f[-1]) * SAFETY_FACTOR == pytest.approx(est.error, rel=1e-6)
    assert abs(3.0 - f[-1]) <= est.error


def test_non_monotone_ladder_is_flagged_without_a_limit():
    est = extrapolate([0.01, 0.005, 0.0025], [1.84, 2.15, 2.05])
    assert est.meaning == "non_monotone" and np.isnan(est.limit) and np.isnan(est.error)


def test_implausible_order_is_flagged():
    dx = np.array([0.01, 0.005, 0.0025])
    est = extrapolate(dx, 3.0 - 1e4 * dx ** 6.0)  # p = 6: far above what the scheme can give
    assert est.meaning == "order_out_of_range" and np.isnan(est.limit) and est.order == pytest.approx(6.0)


def test_two_rungs_assume_first_order_with_roache_factor_three():
    est = extrapolate([0.01, 0.005], [2.0, 2.5])
    assert est.meaning == "two_rungs_assumed_order"
    assert est.limit == pytest.approx(3.0) and est.error == pytest.approx(1.5)


def test_a_failed_rung_gives_no_estimate():
    assert extrapolate([0.01, 0.005, 0.0025], [2.0, np.nan, 2.5]).meaning == "missing_run"


def test_flags_are_documented_in_order():
    assert list(FLAGS) == list(range(len(FLAGS)))


@pytest.fixture(scope="module")
def ladder_result(tmp_path_factory):  # the workflow tier's part of this module
    tmp = tmp_path_factory.mktemp("ladder")
    name = "pytest_ladder"
    study = {"name": name, "threads": 1, "t_max": 4.0, "t_samples": 41,
             "scene": {"scene": "column", "material": {"model": "simsand", "set": "toyoura"},
                       "run": {"t_end": 0.3, "output_interval": 0.02, "geostatic": {"max_time": 0.2}}},
             "grid": {"aspect_ratio": [1.0], "e0": [0.95]},
             "resolution": {"ladder": [0.0125, 0.025, 0.02]}}
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(study))
    r = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp),
                        "--cores", "2", "--configfile", str(path)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    yield tmp / "results" / name, r.stdout + r.stderr


@pytest.mark.workflow
def test_a_ladder_through_the_workflow(ladder_result):
    results, log = ladder_result
    assert sorted(p.name for p in (results / "runs").glob("*.nc")) == [
        "a1_e0.95_dx12.5mm.nc", "a1_e0.95_dx20mm.nc", "a1_e0.95_dx25mm.nc"]
    with xr.open_dataset(results / "collapse.nc") as ds:
        assert list(ds.spacing.values) == [0.025, 0.02, 0.0125] and ds.spacing.attrs["units"] == "m"
        assert ds.runout.dims == ("spacing", "aspect_ratio", "e0", "t")
        for name in ("runout_limit", "runout_error", "height_limit", "height_error"):
            assert ds[name].dims == ("aspect_ratio", "e0") and ds[name].attrs["units"] == "1", name
            assert "Richardson" in ds[name].attrs["comment"]
        flag = ds.convergence_flag
        assert flag.attrs["flag_meanings"].split() == list(FLAGS.values())
        assert list(flag.attrs["flag_values"]) == list(FLAGS)
        finals = ds.runout_final.values[:, 0, 0]
        est = extrapolate(ds.spacing.values, finals)
        assert int(flag.sel(quantity="runout").values[0, 0]) == est.flag
        np.testing.assert_equal(float(ds.runout_limit.values[0, 0]), est.limit)
        print(f"\nladder 25 / 20 / 12.5 mm, a = 1: runouts {np.round(finals, 3)}, {est.meaning}, "
              f"limit {est.limit:.3f} +- {est.error:.3f}, order {est.order:.2f}")
        study = json.loads(ds.attrs["study"])
        assert study["resolution"]["ladder"] == [0.0125, 0.025, 0.02]
    table = (results / "lube_deviation.csv").read_text().splitlines()
    assert "runout_limit_deviation_error" in table[0] and len(table) == 2
    assert (results / "figures" / "fig11_final_runout_height.png").stat().st_size > 0


def test_a_ladder_runs_the_coarse_rungs_first():
    from sphsand.study import grid_points, job_priorities, load_study

    study = load_study({"name": "order", "scene": {"scene": "column", "material": {"model": "simsand", "set": "toyoura"}},
                        "grid": {"aspect_ratio": [0.5, 3.0], "e0": [0.95]},
                        "resolution": {"ladder": [0.005, 0.0125, 0.01]}})
    prio = job_priorities(study)
    first = sorted(grid_points(study), key=lambda p: -prio[p])
    assert first == ["a3_e0.95_dx12.5mm", "a0.5_e0.95_dx12.5mm", "a3_e0.95_dx10mm", "a0.5_e0.95_dx10mm",
                     "a3_e0.95_dx5mm", "a0.5_e0.95_dx5mm"]


def test_a_ladder_and_variants_together_are_refused():
    from sphsand import ConfigError
    from sphsand.study import load_study

    with pytest.raises(ConfigError, match="resolution.ladder and variants"):
        load_study({"name": "both", "scene": {"scene": "column", "material": {"model": "simsand", "set": "toyoura"}},
                    "grid": {"aspect_ratio": [1.0], "e0": [0.95]}, "resolution": {"ladder": [0.02, 0.01]},
                    "variants": [{"name": "x", "spacing": 0.02}]})


def test_expected_error_table_interpolates_and_marks_its_edges():
    """The single-run error estimate (sphsand.paper.accuracy): exact at the table's nodes, between
    them in log a and log(di/dx), the nearest edge outside (marked); only for the template column
    with SIMSAND on its default base and numerics."""
    from sphsand import resolve
    from sphsand.paper import accuracy

    columns = accuracy.table()["columns"]
    a = sorted(columns)
    for ai in a:
        col = columns[ai]
        for j, nj in enumerate(col["particles_across"][:-1]):
            got = accuracy.expected_error(ai, nj)
            assert got["runout"] == pytest.approx(col["runout"][j]) and not got["outside"]
        finest = accuracy.expected_error(ai, col["particles_across"][-1])  # the reference itself
        assert np.isnan(finest["runout"]) and finest["outside"]
    n0 = columns[a[0]]["particles_across"][0]
    mid = accuracy.expected_error((a[0] * a[1]) ** 0.5, n0)
    assert mid["runout"] == pytest.approx(0.5 * (columns[a[0]]["runout"][0] + columns[a[1]]["runout"][0]))
    edge = accuracy.expected_error(a[-1] * 2, n0)
    assert edge["outside"] and edge["runout"] == pytest.approx(columns[a[-1]]["runout"][0])
    column = {"scene": "column", "spacing": 0.0125, "column": {"aspect_ratio": 1.5},
              "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}}
    assert accuracy.for_scene(resolve(column))["runout"] == pytest.approx(accuracy.expected_error(1.5, 8)["runout"])
    assert accuracy.for_scene(resolve({**column, "column": {"aspect_ratio": 1.5, "base": {"condition": "coulomb"}}})) is None
    assert accuracy.for_scene(resolve({**column, "numerics": {"viscosity_alpha": 0.2}})) is None


def test_rungs_within_their_ensemble_spread_converge_to_the_finest_mean():
    """Means that differ by less than twice the standard error of their difference tell no order
    apart: the limit is the finest mean, the error the larger of the last change and that noise."""
    from sphsand.richardson import extrapolate

    est = extrapolate([0.004, 0.0025, 0.002], [1.868, 1.867, 1.830], [0.010, 0.015, 0.027])
    assert est.meaning == "within_ensemble_spread" and est.limit == 1.830
    assert est.error == pytest.approx(max(0.037, 2 * math.hypot(0.015, 0.027)))
    # the same means without standard errors: Richardson's verdict (they turn back)
    assert extrapolate([0.004, 0.0025, 0.002], [1.868, 1.867, 1.830]).meaning != "within_ensemble_spread"
    # a change beyond the noise is still extrapolated
    est = extrapolate([0.004, 0.0025, 0.002], [1.50, 1.70, 1.76], [0.005, 0.005, 0.005])
    assert est.meaning == "asymptotic"
