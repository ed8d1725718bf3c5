#!/usr/bin/env bash
# A stand-in scheduler: takes sbatch-like options and the job script (last argument), runs the
# script in the background with its output in a log next to it, prints a job id.
set -euo pipefail
jobscript="${@: -1}"
log="${jobscript}.log"
nohup bash "$jobscript" > "$log" 2>&1 &
echo "local-$!"
