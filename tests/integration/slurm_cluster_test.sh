#!/bin/bash
# The cluster path on a real Slurm: starts a one-node cluster of its own (munged, slurmctld and slurmd from Debian's
# munge, slurmctld and slurmd packages, every file in a fresh temporary folder, its own ports and munge socket),
# submits examples/slurm/sweep_array.sh as a two-task job array (the script's first task submits the merge job),
# then a single-task resume of shard 2 (sbatch --array=2) after its folder was deleted, and checks the merged
# results.csv against an unsharded sweep of the same presses (wall-clock columns aside). It stops the daemons it
# started. Three short presses (2 N, a 200-patch sensor, a 0.3 s hold).
#
#   tests/integration/slurm_cluster_test.sh PALPATE SOURCE_DIR
#
# Exit 0 passed, 1 failed, 77 skipped: where Slurm cannot start here (not installed, not root) the test says why and
# skips, except in CI (CI=true), where that is a failure.
set -uo pipefail

PALPATE=$(realpath "$1")
SOURCE_DIR=$(realpath "$2")
SCRIPT="$SOURCE_DIR/examples/slurm/sweep_array.sh"

cannot_run() {
  echo "slurm_cluster_test: cannot run: $*" >&2
  if [[ "${CI:-}" == "true" ]]; then
    echo "slurm_cluster_test: CI=true, so this is a failure (./dev.sh installs munge, slurmctld, slurmd, slurm-client)" >&2
    exit 1
  fi
  echo "slurm_cluster_test: SKIPPED" >&2
  exit 77
}
fail() {
  echo "slurm_cluster_test: FAILED: $*" >&2
  FAILED=1
  exit 1
}

for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || PATH="$PATH:/usr/sbin" command -v "$tool" >/dev/null ||
    cannot_run "'$tool' is not installed (Debian packages munge, slurmctld, slurmd, slurm-client)"
done
PATH="$PATH:/usr/sbin"
[[ "$(id -u)" == 0 ]] || cannot_run "slurmd must run as root (it starts jobs as their user); this is uid $(id -u)"

T=$(mktemp -d /tmp/palpate-slurm.XXXXXX)
chmod 700 "$T"
PIDS=()
# shellcheck disable=SC2317  # run by the EXIT trap
cleanup() {
  if [[ -f "$T/slurm.conf" ]]; then scancel --quiet --full --user=root 2>/dev/null || true; fi
  # Only the daemons this test started, by their process ids.
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [[ "${KEEP:-0}" == 1 || "${FAILED:-0}" == 1 ]]; then echo "slurm_cluster_test: files in $T" >&2; else rm -rf "$T"; fi
}
trap cleanup EXIT

# --- munge: a key of its own, its socket in T ---
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge.key"
mkdir -m 700 "$T/munge"
munged --foreground --force --key-file="$T/munge.key" --socket="$T/munge/munge.socket" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed" \
  >"$T/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do [[ -S "$T/munge/munge.socket" ]] && break; sleep 0.1; done
[[ -S "$T/munge/munge.socket" ]] || { cat "$T/munged.out" "$T/munge/munged.log" >&2 2>/dev/null; cannot_run "munged did not start"; }

# --- slurm.conf: one node, this host, ports of its own ---
NODE=$(hostname -s)
CPUS=$(nproc)
# The node's memory as slurmd will find it, a little under (a node configured with more is refused).
MEMORY_MB=$(awk '/^MemTotal:/ { print int($2 / 1024 * 0.9) }' /proc/meminfo)
BASE_PORT=$((20000 + $$ % 20000))
mkdir -p "$T/state" "$T/spool" "$T/work"
cat >"$T/slurm.conf" <<EOF
ClusterName=palpatetest
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$BASE_PORT
SlurmdPort=$((BASE_PORT + 1))
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEMORY_MB State=UNKNOWN
PartitionName=test Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >"$T/slurmd.out" 2>&1 &
PIDS+=($!)
up=0
for _ in $(seq 120); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  if [[ "$state" == idle* ]]; then up=1; break; fi
  sleep 0.5
done
if [[ $up != 1 ]]; then
  tail -n 20 "$T"/slurmctld.out "$T"/slurmd.out "$T"/slurmctld.log "$T"/slurmd.log >&2 2>/dev/null
  cannot_run "the one-node cluster did not come up (node state '${state:-none}'); the daemons' logs are above"
fi
echo "slurm_cluster_test: one-node cluster up on $NODE ($CPUS CPUs), slurmctld port $BASE_PORT"

# --- the sweep: three short presses, split in two shards ---
cat >"$T/short.yaml" <<EOF
patches: 200
target_force_N: 2
hold_s: 0.3
surface_gap_mm: 2
EOF
export PALPATE SWEEP_DIR="$T/sweep"
export SWEEP_OPTIONS="--scenario $T/short.yaml --materials aluminum,neoprene_50a,polyurethane_30a"

# Waits until no job of this cluster is left (pending or running), up to $1 seconds.
wait_for_jobs() {
  local limit=$1 t0=$SECONDS
  while (( SECONDS - t0 < limit )); do
    [[ -z "$(squeue -h -o %i 2>/dev/null)" ]] && return 0
    sleep 1
  done
  squeue >&2
  return 1
}
# One core per task (the script asks for four; the node may have two).
SBATCH=(sbatch --parsable --chdir="$T/work" --cpus-per-task=1 --mem-per-cpu=200M --time=00:10:00)

t0=$SECONDS
job=$("${SBATCH[@]}" --array=1-2 "$SCRIPT") || fail "sbatch of the array was refused"
echo "slurm_cluster_test: submitted the array as job $job"
wait_for_jobs 600 || fail "the array and its merge did not finish in 600 s"
echo "slurm_cluster_test: the array and its merge ran in $((SECONDS - t0)) s"
[[ -f "$SWEEP_DIR/merged/results.csv" ]] || { tail -n 30 "$T"/work/*.log >&2; fail "no merged results.csv after the array"; }
cp "$SWEEP_DIR/merged/results.csv" "$T/merged_first.csv"

# --- a single-task resume: shard 2's folder deleted, `sbatch --array=2` runs it again and merges again ---
rm -rf "$SWEEP_DIR/shard-2-of-2" "$SWEEP_DIR/merged"
t0=$SECONDS
job=$("${SBATCH[@]}" --array=2 "$SCRIPT") || fail "sbatch --array=2 was refused"
wait_for_jobs 600 || fail "the resumed task and its merge did not finish in 600 s"
echo "slurm_cluster_test: the single-task resume and its merge ran in $((SECONDS - t0)) s"
[[ -f "$SWEEP_DIR/merged/results.csv" ]] || { tail -n 30 "$T"/work/*.log >&2; fail "no merged results.csv after the resume"; }

# --- the unsharded sweep of the same presses, on this machine ---
# shellcheck disable=SC2086  # SWEEP_OPTIONS is a list of options
"$PALPATE" sweep $SWEEP_OPTIONS --jobs 2 --out "$T/whole" >"$T/whole.log" 2>&1 || { cat "$T/whole.log" >&2; fail "the unsharded sweep failed"; }

# The tables without the columns that depend on the machine's speed (and row_hash, which hashes them).
comparable() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) skip[i] = ($i == "sim_wall_s" || $i == "sim_realtime_factor" || $i == "row_hash") }
           { line = ""; for (i = 1; i <= NF; ++i) if (!skip[i]) line = line $i ","; print line }' "$1"
}
rows=$(($(wc -l <"$SWEEP_DIR/merged/results.csv") - 1))
[[ $rows == 3 ]] || fail "the merged results.csv has $rows rows, the sweep has 3 presses"
if ! diff <(comparable "$T/whole/results.csv") <(comparable "$SWEEP_DIR/merged/results.csv") >"$T/diff.txt"; then
  cat "$T/diff.txt" >&2
  fail "the merged results.csv differs from the unsharded sweep's"
fi
if ! diff <(comparable "$T/merged_first.csv") <(comparable "$SWEEP_DIR/merged/results.csv") >"$T/diff.txt"; then
  cat "$T/diff.txt" >&2
  fail "the merge after the resume differs from the first merge"
fi
echo "slurm_cluster_test: passed: the array's merge and the resumed merge equal the unsharded sweep ($rows rows)"
exit 0
