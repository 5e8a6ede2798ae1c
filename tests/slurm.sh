#!/usr/bin/env bash
# make test-slurm: a real one-node Slurm cluster on localhost (Debian's slurmctld, slurmd,
# slurm-client and munge; no systemd needed). Submits scans/quick-shard.toml as a 4-task array
# with its dependent merge job (huntmap slurm --submit), waits, and checks that the merged map is
# byte-identical to the same scan run locally. Task 0 (the one shard with two of the scan's five
# lines) is requeued by Slurm while it runs (scontrol requeue, as a pre-emption does) after its
# first attempt has written one line into its checkpoint; the rerun must resume from it.
# Stops the daemons it started, by their PIDs.
# Needs root (to install the packages, and because the daemons run as root and munge).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-target/release/huntmap}
SCAN=scans/quick-shard.toml
TIMEOUT=${SLURM_TEST_TIMEOUT:-600}

say() { echo "test-slurm: $*" >&2; }

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
    ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
    if [ "$(id -u)" != 0 ]; then
        say "slurmctld/slurmd/slurm-client/munge are not installed and this is not root"
        exit 1
    fi
    say "installing slurmctld slurmd slurm-client munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q >/dev/null
    apt-get install -y -q slurmctld slurmd slurm-client munge >/dev/null
fi
if [ "$(id -u)" != 0 ]; then
    say "must run as root (it starts munged, slurmctld and slurmd)"
    exit 1
fi
[ -x "$BIN" ] || cargo build --release --bin huntmap

T=$(mktemp -d /tmp/huntmap-slurm.XXXXXX)
chmod 755 "$T"
PIDFILES=()
cleanup() {
    local rc=$?
    for f in "${PIDFILES[@]}"; do
        if [ -s "$f" ]; then
            pid=$(cat "$f")
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2>/dev/null || true
        fi
    done
    if [ $rc != 0 ]; then
        say "failed; logs:"
        for l in "$T"/*.log "$T"/results/slurm/*.out; do
            [ -e "$l" ] && { echo "== $l" >&2; tail -n 20 "$l" >&2; }
        done
    fi
    rm -rf "$T"
    exit $rc
}
trap cleanup EXIT

# munge: its own socket, pid and log under $T (a munged already running is left alone).
if [ ! -s /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
fi
mkdir -p /run/munge "$T/munge"
chown munge:munge /run/munge "$T/munge"
chmod 755 /run/munge
chmod 755 "$T/munge"
SOCK="$T/munge/munge.socket.2"
PIDFILES+=("$T/munge/munged.pid")
runuser -u munge -- /usr/sbin/munged --socket="$SOCK" --pid-file="$T/munge/munged.pid" \
    --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed"

# A free pair of ports (default 6817/6818 may be taken).
PORT=$((20000 + RANDOM % 20000))
NODE=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/' \
    -e 's/RealMemory=[0-9]*/RealMemory=500/')
mkdir -p "$T/state" "$T/spool"
export SLURM_CONF="$T/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=huntmaptest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
SchedulerType=sched/backfill
MinJobAge=600
$NODE
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
PIDFILES+=("$T/slurmctld.pid" "$T/slurmd.pid")
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N localhost
for i in $(seq 60); do
    state=$(sinfo -h -n localhost -o %t 2>/dev/null || true)
    case "$state" in idle*|mix*|alloc*) break ;; esac
    [ "$i" = 60 ] && { say "the node did not come up (state: ${state:-none})"; exit 1; }
    sleep 1
done
say "one-node cluster up (port $PORT), node $(sinfo -h -o '%n %t %c')"

# A task rerun by Slurm (failed, pre-empted) resumes from its checkpoint: task 0 is requeued
# while it runs. The jobs run huntmap through a wrapper (--huntmap) that, in the first attempt of
# task 0 only (a marker directory tells), computes one of the shard's two lines (a half-done
# checkpoint, as a killed task leaves it), asks Slurm to requeue the running task and waits to be
# killed by the requeue. The rerun (Slurm restarts the same batch script) goes straight to
# huntmap and must resume from the checkpoint.
REAL_BIN=$(readlink -f "$BIN")
cat >"$T/huntmap-wrapper" <<WRAP
#!/bin/bash
if [ "\${1:-}" = scan ] && [ "\${SLURM_ARRAY_TASK_ID:-}" = 0 ] && mkdir "$T/task0-attempt1" 2>/dev/null; then
    echo "wrapper: first attempt of task 0 (job \$SLURM_JOB_ID): one line, then scontrol requeue"
    "$REAL_BIN" "\$@" --max-lines 1 || exit 1
    scontrol requeue "\$SLURM_JOB_ID" || { echo "wrapper: scontrol requeue failed"; exit 1; }
    sleep 300
    echo "wrapper: not killed by the requeue"
    exit 1
fi
exec "$REAL_BIN" "\$@"
WRAP
chmod 755 "$T/huntmap-wrapper"
# The scan as a 4-task array plus the merge, and the same scan locally.
ids=$("$BIN" slurm "$SCAN" --tasks 4 --partition debug --time 0:10:00 --out "$T/results" \
    --huntmap "$T/huntmap-wrapper" --submit)
say "$ids"
array=$(echo "$ids" | sed -n 's/^array job \([0-9]*\), merge job \([0-9]*\)$/\1/p')
merge=$(echo "$ids" | sed -n 's/^array job \([0-9]*\), merge job \([0-9]*\)$/\2/p')
[ -n "$array" ] && [ -n "$merge" ] || { say "no job ids in: $ids"; exit 1; }
"$BIN" scan "$SCAN" --out "$T/local" --threads 2 2>/dev/null
start=$SECONDS
while [ -n "$(squeue -h -j "$array,$merge" -o %i 2>/dev/null)" ]; do
    if [ $((SECONDS - start)) -gt "$TIMEOUT" ]; then
        squeue >&2 || true
        say "jobs still queued after $TIMEOUT s"
        exit 1
    fi
    sleep 1
done
say "jobs done in $((SECONDS - start)) s"
mstate=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
[ "$mstate" = COMPLETED ] || { say "merge job $merge: ${mstate:-unknown}"; exit 1; }
for i in 0 1 2 3; do
    [ -s "$T/results/shard-$i-of-4.bin" ] || { say "shard $i/4 missing"; exit 1; }
done
# Task 0: the first attempt ran (the marker), Slurm restarted it (Restarts=1), and the rerun
# resumed from the line the first attempt left ("1 of 5 lines done") and completed.
log0="$T/results/slurm/scan-${array}_0.out"
[ -d "$T/task0-attempt1" ] && grep -q "wrapper: first attempt of task 0" "$log0" ||
    { say "task 0's first attempt did not run through the wrapper"; exit 1; }
grep -q "stopped with 1 of 2 lines done" "$log0" ||
    { say "task 0's first attempt did not leave a half-done checkpoint"; exit 1; }
restarts=$(scontrol show job "${array}_0" 2>/dev/null | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p' | head -n 1)
[ "${restarts:-0}" -ge 1 ] || { say "task 0 was not requeued (Restarts=${restarts:-unknown})"; exit 1; }
if grep -q "not killed by the requeue" "$log0"; then
    say "task 0's first attempt outlived its requeue"
    exit 1
fi
grep -Eq "resuming from .*: 1 of [0-9]+ lines done" "$log0" ||
    { say "task 0 did not resume from its first attempt's checkpoint"; exit 1; }
grep -q "shard 0/4 done (2 lines, 1 computed" "$log0" ||
    { say "task 0's rerun did not complete the shard from the checkpoint"; exit 1; }
tstate=$(scontrol show job "${array}_0" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
[ "$tstate" = COMPLETED ] || { say "task 0 ended ${tstate:-unknown}"; exit 1; }
for f in map.bin cells.csv boundaries.csv regions_w1.svg; do
    cmp "$T/local/$f" "$T/results/$f" || { say "$f differs from the local scan"; exit 1; }
done
say "ok: 4 array tasks (task 0 requeued while running, Restarts=$restarts, and resumed from its checkpoint) + merge job; map.bin, cells.csv, boundaries.csv identical to the local scan"
