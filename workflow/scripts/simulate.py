"""Snakemake job: one grid point -> its NetCDF record (atomic; marked failed on a guard)."""
import logging
import os

from sphsand.study import run_point

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(message)s")
from sphsand import runner  # noqa: E402
from sphsand.study import grid_points, load_study  # noqa: E402

study = load_study(snakemake.config)  # noqa: F821
if "SLURM_JOB_ID" in os.environ:  # what the scheduler gave the job, for its log (and the cluster test)
    logging.info("SLURM job %s: %s CPUs per task, time limit from the job's runtime; %d threads for the run",
                 os.environ["SLURM_JOB_ID"], os.environ.get("SLURM_CPUS_PER_TASK", "?"), snakemake.threads)  # noqa: F821
a, e0, variant = grid_points(study)[snakemake.wildcards.point]  # noqa: F821
# A job stopped by SIGTERM (cluster time limit, Ctrl-C of snakemake) or SIGINT writes a checkpoint of its
# current step; a SIGKILLed one keeps its last periodic one. The rerun (snakemake reruns
# incomplete jobs) resumes from it; it is removed once the record is written.
runner.terminate_on_sigterm()
try:
    ds = run_point(study, a, e0, snakemake.output[0], threads=snakemake.threads,  # noqa: F821
                   checkpoint=snakemake.params.checkpoint, variant=variant)  # noqa: F821
except runner.Terminated as exc:
    logging.error("grid point %s: %s; checkpoint %s kept for the rerun", snakemake.wildcards.point, exc,  # noqa: F821
                  snakemake.params.checkpoint)  # noqa: F821
    raise SystemExit(128 + exc.signum) from None
logging.info("%s: %s after %s steps, %.1f s wall", snakemake.wildcards.point, ds.attrs["stop_reason"],  # noqa: F821
             ds.attrs["steps"], ds.attrs["wall_time"])
if ds.attrs["failed"]:
    logging.error("grid point %s failed: %s", snakemake.wildcards.point, ds.attrs["error"])  # noqa: F821
