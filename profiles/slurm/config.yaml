# SLURM profile (snakemake-executor-plugin-slurm), for a study on a SLURM cluster:
#   make study-slurm STUDY=<name> [SLURM_ARGS="--default-resources slurm_account=ACC slurm_partition=PART"]
# or snakemake --profile profiles/slurm --configfile studies/<name>.yaml --slurm-logdir results/<name>/slurm
# Account and partition are the site's and optional here: pass them as above, or let SLURM take
# its defaults (SBATCH_ACCOUNT and SBATCH_PARTITION in the environment are honoured by sbatch).
# Each grid point's job asks for the study's `threads` as CPUs per task and a runtime from the
# cost model (three times its estimate, at least 10 minutes; a study's `runtime` overrides it).
# A job killed at its time limit gets SLURM's SIGTERM first and writes a checkpoint: the same
# command again resumes it. Sites without accounting (no sacct): add
#   --slurm-status-command squeue --slurm-no-account
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
# a point reruns on its scene, its engine (params) and its files, not on a script's code
rerun-triggers: [mtime, params, input]
keep-going: true
default-resources:
  runtime: 30
  mem_mb: 2000
