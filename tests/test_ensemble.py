"""Round-off ensembles: members that differ only in the order of their sums, combined into a
member dimension with their statistics; a ladder over ensemble means; failed members left out."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sphsand.study import combine, grid_points, load_study, run_point

pytestmark = pytest.mark.workflow

ROOT = Path(__file__).resolve().parents[1]
TINY = yaml.safe_load((ROOT / "tests/data/tiny_study.yaml").read_text())
SHORT = {**TINY["scene"], "run": {"t_end": 0.12, "output_interval": 0.02, "geostatic": {"max_time": 0.2}}}


def run_all(study, folder):
    paths = []
    for label, (a, e0, variant) in grid_points(study).items():
        paths.append(folder / f"{label}.nc")
        run_point(study, a, e0, paths[-1], variant=variant)
    return paths


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ensemble")
    study = load_study({**TINY, "name": "ens", "scene": SHORT, "grid": {"aspect_ratio": [1.0], "e0": [0.75]},
                        "resolution": {"ensemble": 2}})
    return study, combine(run_all(study, tmp), tmp / "collapse.nc", study), tmp


def test_members_are_variants_with_a_seeded_order():
    study = load_study({**TINY, "scene": SHORT, "resolution": {"ensemble": 3}})
    assert [v["name"] for v in study["variants"]] == ["m0", "m1", "m2"]
    assert [v.get("numerics") for v in study["variants"]] == [None, {"order_seed": 1}, {"order_seed": 2}]
    ladder = load_study({**TINY, "scene": SHORT, "grid": {"aspect_ratio": [1.0], "e0": [0.75]},
                         "resolution": {"ladder": [0.0125, 0.025], "ensemble": 2}})
    assert [v["name"] for v in ladder["variants"]] == ["dx25mm_m0", "dx25mm_m1", "dx12.5mm_m0", "dx12.5mm_m1"]


def test_an_ensemble_has_a_member_dimension_and_its_statistics(ensemble):
    study, ds, _ = ensemble
    assert ds.runout_final.dims == ("aspect_ratio", "e0", "member") and list(ds.member.values) == [0, 1]
    assert ds.runout.dims == ("aspect_ratio", "e0", "member", "t")
    for name in ("runout_final", "height_final", "runout_q99_final", "runout_thickness_final"):
        members = ds[name].values[0, 0]
        assert float(ds[f"{name}_mean"].values[0, 0]) == pytest.approx(members.mean())
        assert float(ds[f"{name}_std"].values[0, 0]) == pytest.approx(members.std(ddof=1))
        assert float(ds[f"{name}_min"].values[0, 0]) == members.min()
        assert float(ds[f"{name}_max"].values[0, 0]) == members.max()
    assert int(ds.members_used.values[0, 0]) == 2


def test_the_members_differ(ensemble):
    """The same physics in another order of the sums: the same lattice, at the release (after the
    geostatic stage) apart by round-off, later by more."""
    from sphsand import Simulation

    study, ds, tmp = ensemble
    from sphsand.study import grid_scene

    lattice = [Simulation(grid_scene(study, 1.0, 0.75, f"m{k}")).field("position") for k in (0, 1)]
    np.testing.assert_array_equal(*lattice)
    first, second = (xr.open_dataset(tmp / f"a1_e0.75_m{k}.nc") for k in (0, 1))
    with first, second:
        release = [r.position.isel(snapshot=0).values for r in (first, second)]
        np.testing.assert_allclose(*release, rtol=0, atol=1e-12)
        final = [r.position.isel(snapshot=-1).values for r in (first, second)]
        assert not np.array_equal(*final)
        assert np.abs(final[0] - final[1]).max() < 0.1 * 0.0125  # round-off, not another flow (yet)
        assert second.attrs["scene"].count('"order_seed": 1') == 1


def test_a_failed_member_is_left_out_of_the_statistics(ensemble, tmp_path):
    study, ds, tmp = ensemble
    broken = xr.open_dataset(tmp / "a1_e0.75_m1.nc").load()
    broken.attrs.update(failed=np.int32(1), stop_reason="failed", error="a guard stopped it")
    broken.to_netcdf(tmp_path / "a1_e0.75_m1.nc")
    out = combine([tmp / "a1_e0.75_m0.nc", tmp_path / "a1_e0.75_m1.nc"], tmp_path / "collapse.nc", study)
    assert int(out.members_used.values[0, 0]) == 1
    assert np.isnan(out.runout_final.values[0, 0, 1])
    assert float(out.runout_final_mean.values[0, 0]) == float(ds.runout_final.values[0, 0, 0])
    from sphsand.study import failures

    assert failures(out) == ["a = 1, e0 = 0.75, member 1: failed a guard stopped it"]


def test_a_ladder_over_an_ensemble_bars_at_least_its_spread(tmp_path):
    study = load_study({**TINY, "name": "ens_ladder", "scene": SHORT, "grid": {"aspect_ratio": [1.0], "e0": [0.75]},
                        "resolution": {"ladder": [0.025, 0.02, 0.0125], "ensemble": 2}})
    ds = combine(run_all(study, tmp_path), tmp_path / "collapse.nc", study)
    assert ds.runout_final.dims == ("spacing", "aspect_ratio", "e0", "member")
    assert ds.runout_final_mean.dims == ("spacing", "aspect_ratio", "e0")
    for q in ds.quantity.values:
        error, spread = ds[f"{q}_error"].values[0, 0], ds[f"{q}_final_std"].values[-1, 0, 0]
        if np.isfinite(error):
            assert error >= spread
    # the ladder's limit is of the ensemble means
    from sphsand import richardson

    est = richardson.extrapolate(ds.spacing.values, ds.height_final_mean.values[:, 0, 0])
    assert est.flag == int(ds.convergence_flag.sel(quantity="height").values[0, 0])
    if est.flag == 0:
        assert float(ds.height_limit.values[0, 0]) == pytest.approx(est.limit)


def test_an_ensemble_study_runs_end_to_end_and_judges_its_orders(tmp_path):
    """Through Snakemake: the members as jobs, collapse.nc with the member dimension, the Lube
    table of the members' means and the claims' significance from their standard errors."""
    import pandas as pd

    from test_workflow import snakemake, study_file

    name = "pytest_ensemble"
    path = study_file(tmp_path, name, scene=SHORT, grid={"aspect_ratio": [1.0], "e0": [0.75, 1.05]},
                      resolution={"ensemble": 2})
    snakemake("--cores", "2", "--configfile", str(path), workdir=tmp_path)
    results = tmp_path / "results" / name
    assert sorted(p.name for p in (results / "runs").glob("*.nc")) == [
        "a1_e0.75_m0.nc", "a1_e0.75_m1.nc", "a1_e1.05_m0.nc", "a1_e1.05_m1.nc"]
    with xr.open_dataset(results / "collapse.nc") as ds:
        assert ds.runout_final.dims == ("aspect_ratio", "e0", "member")
        means = ds.runout_final.mean("member").values
    lube = pd.read_csv(results / "lube_deviation.csv")
    np.testing.assert_allclose(lube.sort_values("e0").runout.values, means.ravel())
    assert set(lube.members) == {2}
    claims = pd.read_csv(results / "paper_claims.csv")
    row = claims[claims.claim == "a < 1.15: the runout grows with e0"].iloc[0]
    assert row.significance in ("holds", "reversed", "not resolved") and row.pairs.endswith(("holds", "reversed", "resolved"))
    for figure in ("fig11_final_runout_height.png", "fig12_final_deposits.png", "fig13_14_time_series.png"):
        assert (results / "figures" / figure).stat().st_size > 0


def test_an_ensemble_of_one_is_refused_with_its_key():
    from sphsand.config import ConfigError

    with pytest.raises(ConfigError, match="ensemble"):
        load_study({**TINY, "resolution": {"ensemble": 1}})
    with pytest.raises(ConfigError, match="order_seed"):
        from sphsand import resolve

        resolve({**SHORT, "column": {"aspect_ratio": 1.0}, "numerics": {"order_seed": -1}})


def test_members_are_scheduled_member_by_member():
    """Member 0 of every point and rung first (coarse rungs first within a member), so that a
    study stopped half-way has whole members."""
    from sphsand.study import job_priorities

    study = load_study(ROOT / "studies/runout_convergence.yaml")
    priority = job_priorities(study)
    order = sorted(priority, key=lambda p: -priority[p])
    members = [int(label.rsplit("_m", 1)[1]) for label in order]
    assert members == sorted(members)
    first = order[:len(order) // 4]
    assert [label.split("_")[2] for label in first[:3]] == ["dx10mm"] * 3 and first[-1].endswith("dx2mm_m0")


def test_the_convergence_and_toe_analyses_read_an_ensembles_records(ensemble):
    """analysis.runout_convergence (every measure per member from the final snapshot, the
    targets) and analysis.toe_diagnosis read a study's records."""
    import sys

    sys.path.insert(0, str(ROOT))
    from analysis.runout_convergence import measures, summary
    from analysis.toe_diagnosis import diagnose
    from sphsand import io
    from sphsand.study import point_record

    _, ds, tmp = ensemble
    runs = [point_record(io.open_record(tmp / f"a1_e0.75_m{k}.nc")) for k in (0, 1)]
    got = [measures(r, [0.015]) for r in runs]
    for m, k in zip(got, (0, 1)):
        assert m["q99"] == pytest.approx(float(ds.runout_q99_final.values[0, 0, k]))
        assert m["connected"] == pytest.approx(float(ds.runout_connected_final.values[0, 0, k]))
    s = summary({(1.0, 0.0125): got, (1.0, 0.025): got}, 1.0, [0.025, 0.0125], "q99")
    assert s["rows"][-1]["n"] == 2 and s["rows"][-1]["mean"] == pytest.approx(np.mean([m["q99"] for m in got]))
    toe = diagnose(runs[0], 0.015)
    assert 0.0 <= toe["toe_share"] <= 1.0 and toe["all_n"] == runs[0].sizes["particle"]


def test_the_ensemble_grid_tables_judge_each_pair_of_e0(ensemble):
    """analysis.ensemble_grid: the table's cell is the members' mean ± standard error (members),
    and a pair of e0 is judged by twice the combined standard error: a second e0 whose runout
    members lie far above the first's holds the paper's order (runout rises with e0), one whose
    heights lie far above reverses it (height falls with e0), one within the spread is not
    resolved."""
    import sys

    sys.path.insert(0, str(ROOT))
    from analysis.ensemble_grid import grid_tables
    from sphsand.study.ensemble import add_statistics

    _, ds, _ = ensemble
    runout, height = ds.runout_final.values[0, 0], ds.height_final.values[0, 0]
    spread = abs(runout[1] - runout[0]) + 1e-3
    shifted = []
    for k, (dr, dh) in enumerate(((0.0, 0.0), (100 * spread, 100.0), (100 * spread, 100.0))):
        part = ds.copy(deep=True).assign_coords(e0=[0.75 + 0.1 * k])
        part["runout_final"] = part.runout_final + dr
        part["height_final"] = part.height_final + dh
        shifted.append(part)
    grid = xr.concat(shifted, dim="e0", data_vars="all")
    for name in ("runout_final", "height_final"):
        grid = add_statistics(grid, name)
    lines = grid_tables(grid)
    rows = [line for line in lines if line.startswith("| 1 |")]
    assert len(rows) == 2  # the runout's table, then the height's
    se = abs(runout[1] - runout[0]) / 2  # two members: std / sqrt(2)
    assert f"{runout.mean():.3f} ± {se:.3f} (2)" in rows[0]
    assert rows[0].endswith("| holds | not resolved |") and rows[1].endswith("| reversed | not resolved |")


def test_parts_of_a_grid_split_by_aspect_ratio_join_into_one(ensemble):
    """analysis.ensemble_grid joins the collapse.nc of a grid split by a (the 2 mm paper grid
    runs in three parts): the parts' values land at their own a, in order whatever order the
    parts come in, the axes without a are kept, and the claims across a see every a. An a in two
    parts, or parts with other e0, are refused by name instead of joined with NaN."""
    import sys

    sys.path.insert(0, str(ROOT))
    from analysis.ensemble_grid import claims_table, grid_tables, joined_parts

    _, ds, _ = ensemble
    low = ds.load()
    high = ds.copy(deep=True).assign_coords(aspect_ratio=[2.0])
    for name in ("runout_final", "runout_final_mean", "height_final", "height_final_mean"):
        high[name] = high[name] * 2.0
    joined = joined_parts([high, low], ["high.nc", "low.nc"])
    assert list(joined.aspect_ratio.values) == [1.0, 2.0]
    np.testing.assert_array_equal(joined.runout_final.sel(aspect_ratio=1.0).values,
                                  low.runout_final.sel(aspect_ratio=1.0).values)
    np.testing.assert_array_equal(joined.runout_final.sel(aspect_ratio=2.0).values,
                                  2.0 * low.runout_final.sel(aspect_ratio=1.0).values)
    assert joined.sizes["t"] == low.sizes["t"] and joined.sizes["member"] == 2
    rows = [line for line in grid_tables(joined) if line.startswith(("| 1 |", "| 2 |"))]
    assert len(rows) == 4  # each a in the runout's table and in the height's
    grows = [line for line in claims_table(joined) if "the runout grows with a" in line]
    assert len(grows) == 1 and "| 1 of 1 |" in grows[0]
    with pytest.raises(ValueError, match="aspect ratio 1 is in both a.nc and b.nc"):
        joined_parts([low, low], ["a.nc", "b.nc"])
    other_e0 = high.assign_coords(e0=[0.95])
    with pytest.raises(ValueError, match="do not share their other axes"):
        joined_parts([low, other_e0], ["low.nc", "other.nc"])
