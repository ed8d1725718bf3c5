# The cluster path exercised on one machine (tests/test_workflow.py): the cluster-generic
# executor submits every job through submit.sh, which runs it in the background.
executor: cluster-generic
cluster-generic-submit-cmd: "bash profiles/local-cluster/submit.sh --cpus {threads} --mem {resources.mem_mb} --time {resources.runtime} --name {rule}"
jobs: 4
latency-wait: 5
seconds-between-status-checks: 1
default-resources:
  mem_mb: 1000
  runtime: 10
rerun-incomplete: true
# a point reruns on its scene, its engine (params) and its files, not on a script's code
rerun-triggers: [mtime, params, input]
