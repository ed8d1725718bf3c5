"""The Snakemake study pipeline: dry runs of every study, a tiny 2 x 2 study end to end (also
through the cluster path), the combined dataset, failures reported with their grid point."""

import copy
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

pytestmark = pytest.mark.workflow  # the tier (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
TINY = yaml.safe_load((ROOT / "tests/data/tiny_study.yaml").read_text())


def snakemake(*args, workdir=None, check=True, env=None):
    """Snakemake on the repository's Snakefile; with `workdir`, every output goes under it
    (results/<study>/...), not into the repository."""
    where = ["-s", str(ROOT / "Snakefile"), "--directory", str(workdir)] if workdir else []
    r = subprocess.run([*SNAKEMAKE, *where, *args], cwd=ROOT, capture_output=True, text=True, env=env)
    if check:
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r


@pytest.mark.parametrize("study", sorted(p.name for p in (ROOT / "studies").glob("*.yaml")))
def test_dry_run_of_every_study(study):
    r = snakemake("-n", "--forceall", "--configfile", f"studies/{study}")
    assert "simulate" in r.stdout and "combine" in r.stdout


def study_file(tmp_path, name, **changes):
    s = {**TINY, "name": name, **changes}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(s))
    return path


@pytest.fixture(scope="module")
def tiny_result(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("study")
    name = "pytest_tiny"
    path = study_file(tmp, name)
    # a progress line every 0.2 s of wall time (a job's default is every minute)
    snakemake("--cores", "2", "--configfile", str(path), workdir=tmp,
              env={**os.environ, "SPHSAND_PROGRESS_SECONDS": "0.2"})
    snakemake("--cores", "1", "--configfile", str(path), "--report", f"results/{name}/report.html", workdir=tmp)
    yield tmp / "results" / name


def test_tiny_study_end_to_end(tiny_result):
    for f in ("collapse.nc", "report.html", "lube_deviation.csv", "paper_claims.csv", "column_measures.csv",
              "figures/fig11_final_runout_height.png",
              "figures/fig13_14_time_series.png", "figures/fig12_final_deposits.png", "figures/fig10_plastic_strain.png"):
        assert (tiny_result / f).stat().st_size > 0, f
    assert len(list((tiny_result / "benchmarks").glob("*.tsv"))) == 4
    # the jobs kept their finished checkpoints until combine took the records, which removed them
    assert (tiny_result / "checkpoints").is_dir() and not list((tiny_result / "checkpoints").iterdir())
    html = (tiny_result / "report.html").read_text()
    assert "fig11_final_runout_height.png" in html and "paper_claims.csv" in html
    # a report with categories and subcategories, and a landing page that states the study
    for words in ('"Final state"', '"In time"', "The paper", "Failed and missing points", "sphsand study pytest_tiny",
                  "spacing: 12.5 mm"):
        assert words in html, words
    claims = pd.read_csv(tiny_result / "paper_claims.csv")
    assert len(claims) == 11 and set(claims.columns) >= {"claim", "criterion", "measured", "met", "of", "holds"}


def test_a_second_invocation_reruns_no_simulation(tiny_result):
    """A job depends on the scene, the engine's identity (a hash of the engine's sources and
    build options, not the git revision: a documentation commit leaves it, test_faults) and its
    inputs: invoked again with the same engine, the study reruns no simulation."""
    tmp = tiny_result.parents[1]
    r = snakemake("-n", "--configfile", str(tmp / "pytest_tiny.yaml"), workdir=tmp)
    assert "simulate" not in r.stdout, r.stdout[-2000:]


def test_combined_dataset_structure(tiny_result):
    with xr.open_dataset(tiny_result / "collapse.nc") as ds:
        assert dict(ds.sizes) == {"aspect_ratio": 2, "e0": 2, "t": 41}
        assert ds.runout.dims == ("aspect_ratio", "e0", "t") and ds.height.dims == ("aspect_ratio", "e0", "t")
        for name in ("runout_final", "height_final", "spacing", "particles", "steps", "wall_time", "stop_reason"):
            assert ds[name].dims == ("aspect_ratio", "e0"), name
        assert ds.runout_lube.dims == ("aspect_ratio",) and np.allclose(ds.runout_lube, [0.6, 1.2])
        assert np.allclose(ds.height_lube, [0.5, 1.0])
        # at the release only the geostatic settlement has moved the particles (micrometres): the
        # connected front is at di, the front with 1 % of the mass beyond it (the runout) at 0.99 di
        assert np.all(np.abs(ds.runout_connected.isel(t=0)) < 1e-3) and np.all(np.isfinite(ds.runout_final))
        assert np.all(np.abs(ds.runout.isel(t=0) + 0.01) < 1e-3)
        # every runout measure, final and in time; the connected front by a wider gap reaches at least as far
        for name in ("runout_connected", "runout_connected_wide", "runout_thickness", "runout_q99", "runout_q995",
                     "runout_extrapolated"):
            assert ds[f"{name}_final"].dims == ("aspect_ratio", "e0") and ds[name].dims == ("aspect_ratio", "e0", "t")
        assert np.all(ds.runout_connected_wide_final >= ds.runout_connected_final - 1e-12)
        assert np.all(ds.runout_q995_final >= ds.runout_q99_final)
        for name in ds.data_vars:
            assert "long_name" in ds[name].attrs, name
        assert ds.t.attrs["units"] == "1"
        # a single-spacing study says how far its numbers are from converged (sphsand.paper.accuracy)
        from sphsand.paper.accuracy import expected_error

        for a in (0.5, 1.0):  # of the measure the table was built from
            want = expected_error(a, 0.1 / 0.0125)["runout"]
            np.testing.assert_allclose(ds.runout_connected_expected_error.sel(aspect_ratio=a).values, want)
        assert "estimate" in ds.runout_connected_expected_error.attrs["long_name"]
    table = (tiny_result / "lube_deviation.csv").read_text().splitlines()
    assert "runout_connected_expected_error" in table[0] and "runout_connected_converged_estimate" in table[0]


def test_a_job_logs_its_progress(tiny_result):
    log = (tiny_result / "logs" / "a1_e1.05.log").read_text()
    lines = [line for line in log.splitlines() if "steps/s" in line]
    assert len(lines) >= 2, log[-2000:]
    assert "a = 1, e0 = 1.05: step" in lines[-1] and "t/tc = " in lines[-1] and "% of t_end" in lines[-1]
    assert ", runout " in lines[-1] and ", height " in lines[-1]


def test_notebook_executes_as_shipped(tiny_result, tmp_path):
    """analysis/example.ipynb, the users' example, runs as shipped: its kernel started in the
    notebook's folder of a project (as Jupyter starts it), no environment variable, it finds
    results/quick/collapse.nc of that project (here the tiny study's, a corner of the quick
    grid) and draws its figures and table."""
    import nbformat
    from nbclient import NotebookClient

    project = tmp_path / "project"
    (project / "analysis").mkdir(parents=True)
    (project / "Snakefile").write_text("")
    (project / "results" / "quick").mkdir(parents=True)
    shutil.copy(tiny_result / "collapse.nc", project / "results" / "quick" / "collapse.nc")
    nb = nbformat.read(ROOT / "analysis" / "example.ipynb", as_version=4)
    env = {k: v for k, v in os.environ.items() if k not in ("SPHSAND_COLLAPSE", "SPHSAND_STUDY")}
    previous = os.environ.copy()
    os.environ.clear()
    os.environ.update(env)
    try:
        NotebookClient(nb, timeout=300, kernel_name="python3",
                       resources={"metadata": {"path": str(project / "analysis")}}).execute()
    finally:
        os.environ.clear()
        os.environ.update(previous)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert str(project / "results" / "quick" / "collapse.nc") in str(nb.cells[1].outputs)
    assert sum("image/png" in o.get("data", {}) for o in outputs) == 2
    assert "runout / Lube" in str(nb.cells[-1].outputs[0]["data"]["text/plain"])


def test_failed_run_is_reported_with_its_grid_point(tmp_path):
    """A base too short for the runout (runout_room 0.1 di) lets the flow leave the domain: the
    guard stops each run, its record is written marked failed with the reason (step, time,
    particle), the combine step lists each grid point with its reason, and the workflow
    finishes."""
    name = "pytest_fail"
    scene = {**TINY["scene"], "column": {"aspect_ratio": 1.0, "runout_room": 0.1}}
    path = study_file(tmp_path, name, scene=scene, grid={"aspect_ratio": [1.0], "e0": [0.75, 1.05]})
    r = snakemake("results/pytest_fail/collapse.nc", "--cores", "2", "--configfile", str(path), workdir=tmp_path)
    results = tmp_path / "results" / name
    with xr.open_dataset(results / "collapse.nc") as ds:
        assert set(ds.stop_reason.values.ravel()) == {"failed"}
        assert all("left the domain" in str(e) for e in ds.error.values.ravel())
    assert "failed grid point a = 1, e0 = 0.75" in r.stdout + (results / "logs" / "combine.log").read_text()
    assert not (ROOT / "results" / name).exists()


def test_cluster_path_with_local_submit_script(tmp_path):
    # in the repository: the profile's submit command is a path relative to it
    name = "pytest_cluster"
    shutil.rmtree(ROOT / "results" / name, ignore_errors=True)
    path = study_file(tmp_path, name, grid={"aspect_ratio": [0.5], "e0": [0.75, 1.05]})
    try:
        snakemake("results/pytest_cluster/collapse.nc", "--profile", "profiles/local-cluster", "--configfile", str(path))
        with xr.open_dataset(ROOT / "results" / name / "collapse.nc") as ds:
            assert dict(ds.sizes)["e0"] == 2 and np.all(ds.failed == 0)
    finally:
        shutil.rmtree(ROOT / "results" / name, ignore_errors=True)


def test_study_variants_combine_into_a_convergence_table(tmp_path):
    """Variants add a grid axis: one record per (a, e0, variant), combined with a `variant`
    dimension; the table compares each variant with the finest spacing, which deviates by 0."""
    from sphsand.paper.convergence import table
    from sphsand.study import combine, grid_points, load_study, reference_variant, run_point

    study = load_study({
        "name": "variants", "scene": {"scene": "column", "spacing": 0.025, "material": {"model": "simsand", "set": "toyoura"},
                                      "run": {"t_end": 0.05, "geostatic": {"max_time": 0.2}}},
        "grid": {"aspect_ratio": [1.0, 2.0], "e0": [0.9]},
        "variants": [{"name": "coarse", "spacing": 0.025}, {"name": "fine", "spacing": 0.02, "aspect_ratio": [1.0]},
                     {"name": "cfl", "numerics": {"cfl": 0.4}}],
    })
    points = grid_points(study)
    assert sorted(points) == ["a1_e0.9_cfl", "a1_e0.9_coarse", "a1_e0.9_fine", "a2_e0.9_cfl", "a2_e0.9_coarse"]
    paths = [tmp_path / f"{label}.nc" for label in points]
    for path, (a, e0, variant) in zip(paths, points.values()):
        run_point(study, a, e0, path, variant=variant)
    ds = combine(paths, tmp_path / "collapse.nc", study)
    assert ds.runout_final.dims == ("variant", "aspect_ratio", "e0")
    assert str(ds.sel(variant="fine", aspect_ratio=2.0, e0=0.9).stop_reason.values) == "not_in_study"
    assert float(ds.sel(variant="fine", aspect_ratio=1.0, e0=0.9).spacing) == 0.02
    assert reference_variant(study, 1.0) == "fine" and reference_variant(study, 2.0) == "coarse"
    df = table(ds, lambda a: reference_variant(study, a))
    assert len(df) == 5
    ref = df[df["variant"] == df["reference"]]
    assert np.allclose(ref["deviation"], 0.0)
    assert json.loads(ds.attrs["missing_points"]) == []


def test_every_reader_takes_a_run_record_and_a_study_record(tmp_path):
    """One record format: a study's run record is an ordinary run record, its grid point as
    scalar coordinates (a record of before 0.2.0, with one-element grid dimensions, reads the
    same). `sphsand plot`, plot_snapshot, export_vtk, `analysis.deposit_toe --records`, status
    and combine take a `sphsand run` record and a study's alike."""
    import matplotlib

    matplotlib.use("Agg")
    from sphsand import io
    from sphsand.cli import main
    from sphsand.plotting import export_vtk, plot_snapshot
    from sphsand.study.status import status
    from sphsand.study import combine, grid_scene, load_study, run_point

    study = load_study({**TINY, "grid": {"aspect_ratio": [0.5], "e0": [0.75, 1.05]},
                        "scene": {**TINY["scene"], "run": {"t_end": 0.02, "geostatic": {"max_time": 0.2}}}})
    results = tmp_path / "results"
    of_study = results / "runs" / "a0.5_e0.75.nc"
    run_point(study, 0.5, 0.75, of_study)
    single = tmp_path / "single.nc"
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(grid_scene(study, 0.5, 1.05)))
    assert main(["run", str(tmp_path / "scene.yaml"), "--out", str(single), "--quiet"]) == 0
    ds = io.open_record(of_study)
    assert ds.runout_final.dims == () and float(ds.aspect_ratio) == 0.5 and float(ds.e0) == 0.75
    with xr.open_dataset(of_study) as raw:  # the file itself, not only the reader, has no grid dimensions
        assert not {"aspect_ratio", "e0", "variant"} & set(raw.dims)
    # a record as 0.1.0 wrote it: one-element grid dimensions
    old = tmp_path / "old.nc"
    ds.expand_dims(aspect_ratio=[0.5], e0=[0.75]).to_netcdf(old)
    for path in (of_study, single, old):
        record = io.open_record(path)
        assert record.runout_final.dims == () and record.position.dims[0] == "snapshot", path
        assert main(["plot", str(path), "--out", str(tmp_path / f"{path.stem}.png")]) == 0, path
        plot_snapshot(xr.open_dataset(path))
        assert export_vtk(xr.open_dataset(path), tmp_path / f"vtk_{path.stem}").is_file()
        r = subprocess.run([sys.executable, "-m", "analysis.deposit_toe", "--records", str(path)], cwd=ROOT,
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert f"runout {float(record.runout_final):.4g}" in r.stdout
    shutil.copy(single, results / "runs" / "a0.5_e1.05.nc")  # a run of the point's scene is its record
    assert [r["state"] for r in status(study, results)] == ["done", "done"]
    combined = combine(sorted((results / "runs").glob("*.nc")), tmp_path / "collapse.nc", study)
    assert float(combined.runout_final.sel(aspect_ratio=0.5, e0=0.75)) == float(ds.runout_final)


def test_status_tells_done_failed_running_checkpointed_and_pending_points(tmp_path, capsys, monkeypatch):
    """`sphsand status STUDY.yaml`, run from any directory, finds the results of the project the
    study file is in and reads the workflow's layout: a record in runs/ is done (with its wall
    time) or failed (with its reason), a checkpoint in checkpoints/ is checkpointed (with the
    simulated time and the wall time so far), a job whose log is being written is running, the
    rest pending; points not done carry an estimate of the time left. A failed point makes the
    exit status 1."""
    from sphsand import Simulation, checkpoint
    from sphsand.run_state import RunState
    from sphsand.cli import main
    from sphsand.study.status import status
    from sphsand.study import grid_scene, load_study, run_point

    project = tmp_path / "project"
    (project / "studies").mkdir(parents=True)
    (project / "Snakefile").write_text("")
    study_file = project / "studies" / "tiny.yaml"
    study_file.write_text(yaml.safe_dump({**TINY, "scene": {**TINY["scene"], "run": {
        "t_end": 0.02, "geostatic": {"max_time": 0.2}}}}))
    study = load_study(study_file)
    results = project / "results" / "tiny"
    run_point(study, 0.5, 0.75, results / "runs" / "a0.5_e0.75.nc")
    sim = Simulation(grid_scene(study, 1.0, 1.05))
    for _ in range(3):
        sim.step()
    checkpoint.save(results / "checkpoints" / "a1_e1.05.npz", sim, RunState(wall_time=12.5))
    (results / "benchmarks").mkdir()
    (results / "benchmarks" / "a0.5_e0.75.tsv").write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        "2351.52\t0:39:11\t100.50\t190.92\t72.67\t81.90\t5.87\t3.75\t50.34\t1184.03\n")
    (results / "logs").mkdir()
    (results / "logs" / "a1_e0.75.log").write_text("2026-01-01 00:00:00,000 INFO t/tc 0.1\n")  # written just now
    rows = {r["point"]: r for r in status(study, results)}
    assert rows["a0.5_e0.75"]["state"] == "done" and rows["a0.5_e0.75"]["wall_time"] > 0
    assert rows["a0.5_e0.75"]["cpu_time"] == 1184.03 and rows["a0.5_e0.75"]["piece_wall_time"] == 2351.52
    assert rows["a0.5_e0.75"]["resumed"] is False and "cpu_time" not in rows["a1_e1.05"]
    assert rows["a1_e1.05"]["state"] == "checkpointed"
    assert rows["a1_e1.05"]["steps"] == 3 and rows["a1_e1.05"]["wall_time"] == 12.5
    assert rows["a1_e0.75"]["state"] == "running" and rows["a0.5_e1.05"]["state"] == "pending"
    assert all(rows[p]["left"] > 0 for p in ("a1_e0.75", "a0.5_e1.05"))
    monkeypatch.chdir(tmp_path)  # elsewhere: the results are found from the study file
    assert main(["status", str(study_file)]) == 0
    out = capsys.readouterr().out
    assert "1 of 4 done, 1 running, 1 checkpointed, 1 pending" in out
    assert "cpu 1184 s of 2352 s" in out
    # a failed point: listed with its reason, and the exit status says so
    failing = load_study({**study, "scene": {**study["scene"], "run": {"t_end": 0.02, "geostatic": {"max_time": 0.001}}}})
    run_point(failing, 0.5, 1.05, results / "runs" / "a0.5_e1.05.nc")
    assert main(["status", str(study_file)]) == 1
    out = capsys.readouterr().out
    assert "a0.5_e1.05" in out and "failed" in out and "geostatic stage did not come to rest" in out
    assert "1 failed" in out


def test_cost_model_against_measured_runs_orders_the_grid_and_sizes_each_job():
    """The cost model (sphsand.cost) against measured runs, one thread: the steps to rest of the
    runout-convergence columns (cfl 0.8, 10 to 2 mm) within 25 % (measured: 0.82-1.15 of the estimate); the wall time of the quick
    grid's jobs (12.5 mm, cfl 0.2, this project's 2-core Intel VM) and of the paper grid's at
    2 mm (0.1.0, cfl 0.2, AMD EPYC) within the range the model states; the longest first; every
    job asks a cluster for more than its estimate but not a day."""
    from sphsand import cost
    from sphsand.study import estimated_core_seconds, grid_points, grid_scene, job_priorities, load_study, runtime_minutes

    convergence = load_study(ROOT / "studies/runout_convergence.yaml")
    measured_steps = {("dx10mm", 0.5): 1636, ("dx2mm", 0.5): 9446, ("dx5mm", 1.5): 9223, ("dx2mm", 1.5): 22160,
                      ("dx10mm", 7.0): 10784, ("dx2mm", 7.0): 56005}
    for (rung, a), steps in measured_steps.items():
        assert cost.estimate(grid_scene(convergence, a, 0.95, f"{rung}_m0"), 0.8, a)["steps"] == pytest.approx(
            steps, rel=0.25), (rung, a)
    low, high = cost.MEASURED_OVER_ESTIMATE
    quick = load_study(ROOT / "studies/quick.yaml")
    for a, seconds in {0.5: 2.55, 1.0: 3.6, 1.5: 5.0, 3.0: 11.7, 7.0: 36.1, 9.0: 47.4}.items():
        assert low <= seconds / estimated_core_seconds(quick, a, 0.95) <= high, a
    study = load_study(ROOT / "studies/paper.yaml")
    at_measured_step = copy.deepcopy(study)  # those runs had the default cfl 0.2; the study runs 0.8
    at_measured_step["scene"]["numerics"] = {**study["scene"].get("numerics", {}), "cfl": 0.2}
    for a, seconds in {0.5: 57, 1.0: 197, 1.5: 375, 3.0: 1169, 7.0: 4397, 9.0: 6333}.items():
        assert low <= seconds / estimated_core_seconds(at_measured_step, a, 0.75) <= high, a
    prio = job_priorities(study)
    order = sorted(grid_points(study), key=lambda p: -prio[p])
    assert order[0].startswith("a9_") and order[-1].startswith("a0.5_")
    for label, point in grid_points(study).items():
        minutes = runtime_minutes(study, *point)
        assert estimated_core_seconds(study, *point) / 60 / study["threads"] < minutes < 24 * 60, label


def test_cost_model_counts_a_3d_slab_by_its_particles_and_their_cost():
    """A 3D slab's estimate: the 2D column's particle-steps times the particles across the slab
    times the cost of a 3D particle-step over a 2D one (measured, sphsand.cost.PARTICLE_STEP_COST_3D,
    benchmarks/cost_3d.py)."""
    from sphsand import cost
    from sphsand.study import grid_scene, load_study

    study = load_study(ROOT / "studies/convergence.yaml")
    plane, slab = (cost.estimate(grid_scene(study, 1.5, 0.95, v), 0.2, 1.5) for v in ("dx5", "dx5_3d"))
    assert slab["steps"] == plane["steps"] and slab["particles"] == plane["particles"] * 10
    per_step = [(e["core_seconds"] - cost.STARTUP_SECONDS) / e["steps"] - cost.SECONDS_PER_STEP for e in (plane, slab)]
    assert per_step[1] == pytest.approx(per_step[0] * cost.PARTICLE_STEP_COST_3D * 10)
    assert 4.0 <= cost.PARTICLE_STEP_COST_3D <= 8.1  # the measured range


def test_status_works_from_any_directory(tmp_path):
    """The study schema ships with the package: `sphsand status` needs no repository around it;
    with no results where it looks it says so."""
    r = subprocess.run([sys.executable, "-m", "sphsand", "status", str(ROOT / "studies/quick.yaml"),
                        "--results", str(tmp_path / "none")], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    states = [line.split()[1] for line in r.stdout.splitlines() if line.startswith("a")]
    assert states == ["pending"] * 24 and "0 of 24 done, 24 pending" in r.stdout
    assert "no results of study quick at" in r.stderr


def test_a_study_over_a_dotted_scene_key(tmp_path):
    """Any scene key can be a grid axis by its dotted path: the gate's lifting speed here; each
    value is a variant of collapse.nc, and each run's recorded scene carries its value."""
    name = "pytest_dotted"
    scene = {**TINY["scene"], "run": {"t_end": 0.1, "output_interval": 0.02, "geostatic": {"max_time": 0.2}},
             "column": {"gate": {"mode": "lift"}}}
    path = study_file(tmp_path, name, scene=scene,
                      grid={"aspect_ratio": [0.5], "e0": [0.95], "column.gate.speed": [0.5, 2.0]})
    snakemake("--cores", "2", f"results/{name}/collapse.nc", "--configfile", str(path), workdir=tmp_path)
    results = tmp_path / "results" / name
    with xr.open_dataset(results / "collapse.nc") as ds:
        assert list(ds.variant.values) == ["column.gate.speed-0.5", "column.gate.speed-2"]
        assert ds.runout_final.dims == ("variant", "aspect_ratio", "e0")
    for value, label in ((0.5, "0.5"), (2.0, "2")):
        with xr.open_dataset(results / "runs" / f"a0.5_e0.95_column.gate.speed-{label}.nc") as run:
            assert json.loads(run.attrs["scene"])["column"]["gate"] == {"mode": "lift", "speed": value}


def test_a_study_survives_its_failures_and_make_study_says_so(tmp_path):
    """Failures are data: a point whose geostatic stage cannot settle is written marked failed
    (before its first output), collapse.nc has it as missing values with its reason, the figures
    and report are written, status lists it as failed, and `make study` exits non-zero with the
    summary line."""
    name = "pytest_failures"
    path = study_file(tmp_path, name, grid={"aspect_ratio": [0.5], "e0": [0.75]},
                      variants=[{"name": "settles"}, {"name": "unsettled", "set": {"run.geostatic.max_time": 0.001}}])
    r = subprocess.run(["make", "-o", ".venv/.installed", "study", f"STUDY_FILE={path}", f"WORKDIR={tmp_path}"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode != 0
    assert f"study {name} ({tmp_path}/results/{name}): 1 of 2 done, 1 failed" in r.stdout, r.stdout[-2000:] + r.stderr[-2000:]
    results = tmp_path / "results" / name
    for f in ("collapse.nc", "report.html", "convergence.csv", "figures/pareto.png"):
        assert (results / f).is_file(), f
    with xr.open_dataset(results / "collapse.nc") as ds:
        failed = ds.sel(variant="unsettled", aspect_ratio=0.5, e0=0.75)
        assert str(failed.stop_reason.values) == "failed" and "did not come to rest" in str(failed.error.values)
        assert np.isnan(float(failed.runout_final)) and np.isnan(failed.runout.values).all()
        assert np.isfinite(float(ds.runout_final.sel(variant="settles", aspect_ratio=0.5, e0=0.75)))
    assert not (ROOT / "results" / name).exists()


def test_a_point_the_engine_refuses_stops_the_study_before_any_job(tmp_path):
    """The study's pre-flight check builds every point's engine: a fixed time step above the stable
    one at the initial state is refused with the point named before any job runs or any file is
    written (it used to pass the check and die in its job)."""
    name = "pytest_refused"
    scene = {**TINY["scene"], "numerics": {"time_step": 0.001}}
    path = study_file(tmp_path, name, scene=scene, grid={"aspect_ratio": [0.5], "e0": [0.75]})
    r = snakemake("--cores", "1", "--configfile", str(path), workdir=tmp_path, check=False)
    assert r.returncode != 0
    assert "grid point a = 0.5, e0 = 0.75" in r.stdout + r.stderr and "not admissible" in r.stdout + r.stderr
    assert not (tmp_path / "results").exists()


def test_the_time_series_figure_follows_the_studys_own_grid(tmp_path, monkeypatch):
    """Fig. 13-14 draws the study's aspect ratios (a study over a = 2 used to get the paper's
    0.5 / 1.5 / 7 or nothing), at most four evenly picked with both ends, and says under the
    figure which points failed."""
    import matplotlib

    matplotlib.use("Agg")
    from sphsand.paper import figures

    t = np.linspace(0, 4, 9)
    a_vals, e_vals = [2.0, 3.0, 4.0, 5.0, 6.0], [0.75, 0.95]
    shape = (len(a_vals), len(e_vals))
    reason = np.full(shape, "rest", dtype=object)
    reason[0, 1] = "failed"
    ds = xr.Dataset({"runout": (("aspect_ratio", "e0", "t"), np.ones(shape + (t.size,))),
                     "height": (("aspect_ratio", "e0", "t"), np.ones(shape + (t.size,))),
                     "stop_reason": (("aspect_ratio", "e0"), reason.astype(str)),
                     "error": (("aspect_ratio", "e0"), np.full(shape, "a guard").astype(str))},
                    coords={"aspect_ratio": a_vals, "e0": e_vals, "t": t})
    ds.to_netcdf(tmp_path / "collapse.nc")
    drawn = {}
    monkeypatch.setattr(figures.plt, "close", lambda fig: drawn.setdefault("fig", fig))
    figures.fig13_14([tmp_path / "collapse.nc"], tmp_path / "fig.png")
    titles = [ax.get_title() for ax in drawn["fig"].axes if ax.get_title()]
    assert titles == ["a = 2", "a = 3", "a = 5", "a = 6"] or titles == ["a = 2", "a = 4", "a = 5", "a = 6"], titles
    notes = " ".join(t.get_text() for t in drawn["fig"].texts)
    assert "not drawn: a = 2, e0 = 0.95: failed" in notes
