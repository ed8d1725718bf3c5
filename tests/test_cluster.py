"""The study on a real SLURM cluster (make test-cluster: tests/cluster/slurm_one_node.sh starts a
one-node cluster on this machine and runs this module with --cluster).

Through `--profile profiles/slurm` with only the overrides a site without accounting needs: the
grid's collapse.nc equals a local run's bit for bit; each job asked SLURM for the study's
threads as CPUs per task and ran with that many threads; a job killed at its SLURM time limit
(SIGTERM before the kill) leaves a checkpoint, Snakemake reports it failed with its log and goes
on with the other points, `sphsand status` shows it checkpointed, and the same command again
resumes it to the bits of an uninterrupted run.
"""

import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sphsand import checkpoint

pytestmark = [pytest.mark.workflow, pytest.mark.cluster]

ROOT = Path(__file__).resolve().parents[1]
SITE_WITHOUT_ACCOUNTING = ["--slurm-status-command", "squeue", "--slurm-no-account"]
COLUMN = {"scene": "column", "material": {"model": "simsand", "set": "toyoura"}}
MAX_PIECES = 12  # a bound on the test's time (a slow machine needs more pieces), not on progress


def snakemake(workdir, study, *args, check=True):
    r = subprocess.run([sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
                        "--configfile", str(study), *args], cwd=ROOT, capture_output=True, text=True)
    if check:
        assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    return r


def on_slurm(workdir, study, *args, check=True):
    return snakemake(workdir, study, "--profile", str(ROOT / "profiles/slurm"), *SITE_WITHOUT_ACCOUNTING,
                     "--slurm-logdir", str(workdir / "slurm-logs"), "--slurm-init-seconds-before-status-checks", "1",
                     *args, check=check)


def study_file(folder, name, **study):
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"name": name, **study}))
    return path


def same(x: np.ndarray, y: np.ndarray) -> bool:
    """Bit for bit, NaN where NaN (a series after its run's end)."""
    return np.array_equal(x, y, equal_nan=x.dtype.kind == "f")


def same_data(a: Path, b: Path) -> None:
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        assert set(x.data_vars) == set(y.data_vars)
        for name in x.data_vars:
            if name in ("wall_time", "engine_revision", "threads"):
                continue  # provenance: how long, on which build, how many threads
            assert same(x[name].values, y[name].values), name


@pytest.fixture(scope="module")
def slurm():
    if not os.environ.get("SLURM_CONF"):
        pytest.fail("no SLURM cluster: run through make test-cluster (tests/cluster/slurm_one_node.sh)")
    r = subprocess.run(["sinfo", "-h", "-o", "%c"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return int(r.stdout.split()[0])


def test_a_grid_on_slurm_equals_the_local_run_with_the_studys_threads(slurm, tmp_path):
    study = study_file(tmp_path, "slurm_grid", scene={**COLUMN, "spacing": 0.0125,
                                                       "run": {"t_end": 0.3, "output_interval": 0.02}},
                       grid={"aspect_ratio": [0.5, 1.0], "e0": [0.75, 1.05]}, threads=2, t_max=4.0, t_samples=41)
    local = threading.Thread(target=snakemake, args=(tmp_path / "local", study, "--cores", "1",
                                                      "results/slurm_grid/collapse.nc"))
    local.start()
    on_slurm(tmp_path / "slurm", study, "results/slurm_grid/collapse.nc")
    local.join()
    results = tmp_path / "slurm" / "results" / "slurm_grid"
    same_data(results / "collapse.nc", tmp_path / "local" / "results" / "slurm_grid" / "collapse.nc")
    for log in sorted((results / "logs").glob("a*.log")):
        text = log.read_text()
        assert "2 CPUs per task" in text and "2 threads for the run" in text, log
    for record in sorted((results / "runs").glob("*.nc")):
        with xr.open_dataset(record) as ds:
            assert int(ds.attrs["threads"]) == 2, record
    status = subprocess.run([sys.executable, "-m", "sphsand", "status", str(study), "--results", str(results)],
                            capture_output=True, text=True)
    assert status.returncode == 0 and "4 of 4 done" in status.stdout, status.stdout + status.stderr


def test_a_job_killed_at_its_time_limit_resumes_to_the_same_bits(slurm, tmp_path):
    """A one-minute limit against a column of some two and a half minutes on one core (a = 9 at
    7.14 mm, the default cfl: 68,000 steps at about 450 a second on this project's machines; at
    10 mm it came to rest in 57 s on one of them, inside the limit, so the test tested nothing
    there): SLURM's SIGTERM at the limit makes the job write a checkpoint; Snakemake reports the
    job failed with its log and finishes the other point (--keep-going, the profile's); status
    shows the killed point checkpointed; the same command again resumes it (as often as the
    limit needs on this machine, each killed piece moving the checkpoint on), and its record is
    the uninterrupted run's. A piece that finishes as the limit falls is timed out all the same
    and Snakemake deletes its record; the job has left its finished state in the checkpoint, and
    the next piece rebuilds the record from it."""
    scene = {**COLUMN, "spacing": 0.1 / 14}
    study = study_file(tmp_path, "slurm_limit", scene=scene, grid={"aspect_ratio": [0.5, 9.0], "e0": [0.95]},
                       threads=1, runtime=1)
    label = "a9_e0.95"
    reference = threading.Thread(target=snakemake, args=(tmp_path / "local", study, "--cores", "1",
                                                          f"results/slurm_limit/runs/{label}.nc"))
    reference.start()
    workdir = tmp_path / "slurm"
    results = workdir / "results" / "slurm_limit"
    first = on_slurm(workdir, study, check=False)
    assert first.returncode != 0
    said = first.stdout + first.stderr
    assert "Error in rule simulate" in said and f"logs/{label}.log" in said, said[-3000:]
    assert (results / "runs" / "a0.5_e0.95.nc").is_file()  # the other point went on
    assert (results / "checkpoints" / f"{label}.npz").is_file()
    first_log = (results / "logs" / f"{label}.log").read_text()
    assert "checkpoint" in first_log, ("the first piece wrote no checkpoint: if its log says the column came to "
                                       "rest, this machine ran it inside the limit and the column must be longer\n"
                                       + first_log[-1000:])
    status = subprocess.run([sys.executable, "-m", "sphsand", "status", str(study), "--results", str(results)],
                            capture_output=True, text=True)
    assert "checkpointed" in status.stdout and "1 of 2 done" in status.stdout, status.stdout
    # each piece gets a minute of which start-up takes a part, so how many pieces the column needs
    # depends on the machine; what must hold is that every killed piece moved the checkpoint on
    reached = [checkpoint.peek(results / "checkpoints" / f"{label}.npz")["time"]]
    for _ in range(MAX_PIECES):
        again = on_slurm(workdir, study, check=False)
        if again.returncode == 0:
            break
        reached.append(checkpoint.peek(results / "checkpoints" / f"{label}.npz")["time"])
        print(f"piece {len(reached) - 1}: checkpoint at t = {reached[-1]:.4f} s")
        assert reached[-1] > reached[-2], f"a piece made no progress: checkpoints at t = {reached} s"
    assert again.returncode == 0, f"checkpoints at t = {reached} s\n" + again.stdout[-3000:] + again.stderr[-3000:]
    reference.join()
    with xr.open_dataset(results / "runs" / f"{label}.nc") as resumed, \
            xr.open_dataset(tmp_path / "local" / "results" / "slurm_limit" / "runs" / f"{label}.nc") as whole:
        assert int(resumed.attrs["resumed"]) == 1
        for name in whole.data_vars:
            assert same(resumed[name].values, whole[name].values), name
