#!/usr/bin/env bash
# A one-node SLURM cluster on localhost for the cluster test (make test-cluster):
#   tests/cluster/slurm_one_node.sh COMMAND...
# installs Debian's slurmctld, slurmd, slurm-client and munge when they are missing, starts
# munged (as the munge user), slurmctld and slurmd with a configuration written into a
# temporary folder, runs COMMAND with SLURM_CONF set and SPHSAND_SLURM_DIR naming that folder,
# and stops every daemon it started by the pids it recorded, also when COMMAND fails. No
# accounting storage: sacct has nothing to say, so Snakemake's SLURM executor is run with
# --slurm-status-command squeue and --slurm-no-account (a site with accounting uses the defaults).
set -euo pipefail

SUDO=""
[ "$(id -u)" = 0 ] || SUDO="sudo"
missing=""
for tool in slurmctld slurmd sinfo munged; do
  command -v "$tool" > /dev/null || missing=1
done
if [ -n "$missing" ]; then
  echo "slurm_one_node: installing Debian's SLURM and munge packages"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurmctld slurmd slurm-client munge > /dev/null \
    || { $SUDO apt-get update -q > /dev/null && \
         $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurmctld slurmd slurm-client munge > /dev/null; }
fi

dir=$(mktemp -d -t sphsand-slurm.XXXXXX)  # under $TMPDIR
chmod 755 "$dir"
pids=()
stop() {
  for pid in "${pids[@]}"; do
    $SUDO kill "$pid" 2> /dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do $SUDO kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  done
  echo "slurm_one_node: stopped ${#pids[@]} daemons; logs in $dir"
}
trap stop EXIT

# munge: its key comes with the package; the daemon runs as the munge user
if [ ! -S /run/munge/munge.socket.2 ]; then
  $SUDO mkdir -p /run/munge /var/log/munge /var/lib/munge
  $SUDO chown munge:munge /run/munge /var/log/munge /var/lib/munge
  [ -f /etc/munge/munge.key ] || $SUDO -u munge /usr/sbin/mungekey --create > /dev/null 2>&1 || \
    $SUDO runuser -u munge -- /usr/sbin/mungekey --create
  $SUDO mkdir -p "$dir/munge" && $SUDO chown munge:munge "$dir/munge"
  $SUDO runuser -u munge -- /usr/sbin/munged --pid-file="$dir/munge/munged.pid"
  for _ in $(seq 50); do [ -s "$dir/munge/munged.pid" ] && break; sleep 0.1; done
  pids+=("$(cat "$dir/munge/munged.pid")")
fi

host=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
mkdir -p "$dir/state" "$dir/spool"
cat > "$dir/slurm.conf" <<CONF
ClusterName=sphsand-test
SlurmctldHost=$host
SlurmUser=$(id -un)
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
KillWait=30
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
# the jobs' own srun reads the default place (the executor does not pass SLURM_CONF on): the
# configuration goes there, a site's own kept aside and put back at the end
system_conf=/etc/slurm/slurm.conf
$SUDO mkdir -p /etc/slurm
if [ -e "$system_conf" ] && ! grep -q "^ClusterName=sphsand-test" "$system_conf"; then
  $SUDO mv "$system_conf" "$dir/slurm.conf.site"
fi
$SUDO cp "$dir/slurm.conf" "$system_conf"
restore() {
  stop
  $SUDO rm -f "$system_conf"
  [ -e "$dir/slurm.conf.site" ] && $SUDO mv "$dir/slurm.conf.site" "$system_conf"
  return 0
}
trap restore EXIT
export SLURM_CONF="$system_conf" SPHSAND_SLURM_DIR="$dir"
$SUDO /usr/sbin/slurmctld -f "$SLURM_CONF"
for _ in $(seq 100); do [ -s "$dir/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$dir/slurmctld.pid")")
$SUDO /usr/sbin/slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do [ -s "$dir/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$dir/slurmd.pid")")
for _ in $(seq 100); do
  sinfo -h -o %t 2> /dev/null | grep -q "idle" && break
  sleep 0.2
done
sinfo
"$@"
