#!/usr/bin/env bash
# CI: a 4-point sweep sent to a single-node Slurm on localhost through a row
# workspace, collected, and compared with a local run of the same sweep (same
# seeds: every column but the wall and CPU seconds must match to the last
# digit).
# Needs root, Debian's slurmctld/slurmd/slurm-client/munge and `row` on PATH
# (.ci/run installs them). Stops every daemon it started, also on failure.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DENSEST=${CARGO_TARGET_DIR:-$ROOT/target}/release/densest
SWEEP=$ROOT/runs/sweep_ci_fat_cross.toml
BASE=$(mktemp -d /tmp/densest-slurm.XXXXXX)
export SLURM_CONF=$BASE/slurm.conf ROW_HOME=$BASE/rowhome ROW_CLUSTER=local-slurm ROW_NO_PROGRESS=true
PIDS=()

stop_daemons() {
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  [ -s /run/munge/munged.pid ] && kill -TERM "$(cat /run/munge/munged.pid)" 2>/dev/null || true
}
trap stop_daemons EXIT

mkdir -p "$BASE/state/ctld" "$BASE/state/d" "$BASE/log" "$ROW_HOME/.config/row"
cat > "$SLURM_CONF" <<CONF
ClusterName=densestci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$BASE/state/ctld
SlurmdSpoolDir=$BASE/state/d
SlurmctldPidFile=$BASE/state/slurmctld.pid
SlurmdPidFile=$BASE/state/slurmd.pid
SlurmctldLogFile=$BASE/log/slurmctld.log
SlurmdLogFile=$BASE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=localhost CPUs=$(nproc) RealMemory=$(( $(awk '/MemTotal/{print $2}' /proc/meminfo) / 1024 - 1024 )) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

# munge: the Debian package writes the key but starts nothing without systemd.
[ -s /etc/munge/munge.key ] || mungekey --create --force
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge && chmod 755 /run/munge
runuser -u munge -- /usr/sbin/munged
for _ in $(seq 1 50); do [ -S /run/munge/munge.socket.2 ] && break; sleep 0.1; done
munge -n | unmunge > /dev/null
slurmctld -D > "$BASE/log/slurmctld.out" 2>&1 & PIDS+=($!)
slurmd -D -N localhost > "$BASE/log/slurmd.out" 2>&1 & PIDS+=($!)
for _ in $(seq 1 120); do sinfo -h -o %T 2>/dev/null | grep -qx idle && break; sleep 0.25; done
sinfo -h -o %T | grep -qx idle || { sinfo; tail -n 20 "$BASE"/log/*; exit 1; }
echo "slurm is up (node idle)"

cat > "$ROW_HOME/.config/row/clusters.toml" <<'TOML'
[[cluster]]
name = "local-slurm"
identify.always = false
scheduler = "slurm"
[[cluster.partition]]
name = "debug"
maximum_gpus_per_job = 0
TOML

"$DENSEST" sweep "$SWEEP" --workspace "$BASE/proj"
(cd "$BASE/proj" && row submit --yes)
for _ in $(seq 1 1200); do [ -z "$(squeue -h -o %i)" ] && break; sleep 0.5; done
[ -z "$(squeue -h -o %i)" ] || { echo "jobs still queued after 600 s"; squeue; exit 1; }
(cd "$BASE/proj" && row show status)
"$DENSEST" sweep --collect "$BASE/proj"
for r in "$BASE"/proj/workspace/*/result.json; do
  grep -q '"slurm_job_id": "[0-9]' "$r" || { echo "$r: not run by Slurm"; cat "$r"; exit 1; }
done

"$DENSEST" sweep "$SWEEP" --out "$BASE/local"
strip_seconds() { sed 's/,[^,]*,[^,]*$//' "$1"; }
if diff <(strip_seconds "$BASE/proj/sweep.csv") <(strip_seconds "$BASE/local/sweep.csv"); then
  echo "row + Slurm sweep equals the local sweep ($(($(wc -l < "$BASE/local/sweep.csv") - 1)) points):"
  cat "$BASE/proj/sweep.csv"
else
  echo "row + Slurm sweep differs from the local sweep"; exit 1
fi
