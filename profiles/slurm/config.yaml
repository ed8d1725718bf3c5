# SLURM profile (snakemake-executor-plugin-slurm): snakemake --profile profiles/slurm --configfile studies/paper.yaml
# Set your account and partition; threads per run come from the study's `threads`.
executor: slurm
jobs: 100
# a job killed at its time limit (SIGTERM) checkpoints; the rerun resumes from it
latency-wait: 60
default-resources:
  slurm_account: YOUR_ACCOUNT
  slurm_partition: YOUR_PARTITION
  runtime: 120
  mem_mb: 2000
rerun-incomplete: true
