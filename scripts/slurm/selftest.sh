#!/usr/bin/env bash
# scripts/slurm/sweep.sbatch on a real Slurm, on this one machine: installs Debian's
# slurm-wlm and munge if missing, starts munged, slurmctld and slurmd (one node on localhost,
# 2 CPUs, SlurmUser=root, proctrack/linuxproc, task/none, 4 stand-in GPUs), submits a
# 4-task array of a tiny sweep (6 runs of the tiny fed wheel), waits for it, merges, and
# checks that every run's wheel.csv and stats.csv are bit-identical to the same sweep run
# serially. It stops the daemons it started, on failure too. Needs root.
#
#   scripts/slurm/selftest.sh [RENDER]
#
# RENDER is the binary (default target/debug/render, which `cargo test` builds). The
# cluster's files, logs and the two sweeps go to a fresh folder under /tmp (kept on failure).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
render=$(realpath "${1:-$root/target/debug/render}")
started=$(date +%s)
say() { echo "selftest [$(( $(date +%s) - started )) s]: $*" >&2; }
[ -x "$render" ] || { echo "no binary at $render: run cargo build first" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "the Slurm self-test runs its daemons as root: run it as root" >&2; exit 1; }
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
work=$(mktemp -d /tmp/mps-wheel-slurm.XXXXXX)
pids=()
cleanup() {
    status=$?
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
    if [ "$status" = 0 ]; then
        rm -rf "$work"
    else
        say "FAILED; the cluster's logs and the sweeps are in $work"
    fi
}
trap cleanup EXIT
mkdir -p "$work"/{etc,state,spool,munge}
host=$(hostname -s)

# munge, on its own key and socket (a system munged, if any, is left alone).
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --force --foreground --key-file="$work/munge/munge.key" \
    --socket="$work/munge/socket" --pid-file="$work/munge/munged.pid" \
    --log-file="$work/munge/munged.log" --seed-file="$work/munge/seed" \
    >"$work/munge/stdout" 2>&1 &
pids+=($!)

# Slurm, on its own ports, state and spool folders.
export SLURM_CONF="$work/etc/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=mpswheelselftest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
GresTypes=gpu
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 Gres=gpu:4 State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
# Four stand-in GPUs (character devices every machine has), so that --gres=gpu:1 schedules;
# the tasks run on whatever Vulkan driver the environment names (lavapipe here).
for device in null zero full urandom; do
    echo "NodeName=$host Name=gpu File=/dev/$device"
done >"$work/etc/gres.conf"
sleep 1
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.stdout" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.stdout" 2>&1 &
pids+=($!)
for _ in $(seq 60); do
    state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
    case "$state" in idle | inval* | drain*) break ;; esac
    sleep 1
done
[ "$state" = idle ] || { say "the node did not come up (state: '$state')"; exit 1; }
say "one-node cluster up: $(sinfo -h -o '%P %D nodes %c CPUs %G %T')"

sweep=(--scenario "$root/tests/scenarios/tiny-feed.toml" --set wheel.omega=-2
    --vary wheel.load_torque=0,0.01,0.02 --vary inflow.velocity.1=-1,-0.8
    --frames 12 --settle 6)
cd "$work"
say "submitting a 4-task array of a 6-run sweep"
job=$(RENDER="$render" sbatch --parsable --array=0-3 --output="$work/task-%a.out" \
    "$root/scripts/slurm/sweep.sbatch" "${sweep[@]}" --out "$work/sharded")
for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
    sleep 0.5
done
[ -z "$(squeue -h -j "$job")" ] || { say "job $job still queued or running after 300 s"; exit 1; }
for k in 0 1 2 3; do
    state=$(scontrol -o show job "${job}_$k" | grep -o 'JobState=[A-Z]*')
    [ "$state" = JobState=COMPLETED ] || { say "task $k of job $job: $state"; exit 1; }
done
for k in 0 1 2 3; do
    grep -h "^run_\|^shard" "$work/task-$k.out" | sed "s/^/  task $k: /" >&2
done
say "array done; merging"
"$render" sweep --merge "$work/sharded"
say "the same sweep serially"
"$render" sweep "${sweep[@]}" --out "$work/serial" 2>/dev/null
for run in 0 1 2 3 4 5; do
    for log in wheel.csv stats.csv; do
        file=$(printf 'run_%04d/%s' "$run" "$log")
        cmp "$work/serial/$file" "$work/sharded/$file" ||
            { say "$file differs between the array and the serial sweep"; exit 1; }
    done
done
rows=$(($(wc -l <"$work/sharded/sweep.csv") - 1))
[ "$rows" = 6 ] || { say "sweep.csv of the array has $rows rows, not 6"; exit 1; }
say "PASSED: 6 runs in 4 shards, every wheel.csv and stats.csv bit-identical to the serial sweep's"
