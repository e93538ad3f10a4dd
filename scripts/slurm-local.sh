#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, and the README's recipe run on it: starts
# munged, slurmctld and slurmd as root with a private configuration under a temporary
# folder (nothing in /etc is used or changed), submits deploy/slurm/render-part.sbatch as
# a job array and deploy/slurm/merge.sbatch with --dependency=afterok on it, waits for
# both, records every task's state with sacct in WORK/sacct.txt, and stops every daemon it
# started by its PID (also on failure or Ctrl-C). Exit 0 when every task succeeded and the
# merge wrote WORK/final.exr; exit 1, saying which task failed, when a task failed and the
# merge therefore never ran.
# Usage: scripts/slurm-local.sh [--octrace BIN] [--work DIR] [--scene SCENE] [--tasks N]
#                               [--spp N] [--fail-task I]
#   --fail-task I   task I renders a scene path that does not exist (to see the merge held back)
#   OCTRACE_SLURM_KEEP=1 keeps the cluster's folder (configuration, logs) afterwards
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
args=("$@")
octrace=$root/build/release/src/octrace work= scene=$root/scenes/cornell-bunny.json
tasks=4 spp=8 fail_task=
while [ $# -gt 0 ]; do
  case "$1" in
    --octrace) octrace=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --scene) scene=$2; shift 2 ;;
    --tasks) tasks=$2; shift 2 ;;
    --spp) spp=$2; shift 2 ;;
    --fail-task) fail_task=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "slurm-local: unknown argument $1" >&2; exit 2 ;;
  esac
done
if [ "$(id -u)" -ne 0 ]; then exec sudo --preserve-env=PATH "$0" ${args[@]+"${args[@]}"}; fi
"$root/scripts/install-deps.sh" --slurm
[ -x "$octrace" ] || { echo "slurm-local: $octrace is not an executable (build it first)" >&2; exit 2; }
octrace=$(cd "$(dirname "$octrace")" && pwd)/$(basename "$octrace")
scene=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
[ -n "$work" ] || work=$(mktemp -d /tmp/octrace-slurm-work.XXXXXX)
mkdir -p "$work"
work=$(cd "$work" && pwd)
cluster=$(mktemp -d /tmp/octrace-slurm.XXXXXX)
pids=()

# Cancels the jobs still in the queue, then stops, by PID, every daemon this script
# started, newest first, and waits for each to go.
stop_cluster() {
  local i pid
  if [ ${#pids[@]} -eq 3 ] && squeue -h -o %i 2> /dev/null | grep -q .; then
    scancel --quiet --user=root 2> /dev/null || true  # jobs still queued or running: their tasks go too
    wait_for 10 bash -c '! squeue -h -o %i | grep -q .' || true
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid=${pids[$i]}
    kill "$pid" 2> /dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
  pids=()
  [ -n "${OCTRACE_SLURM_KEEP:-}" ] || rm -rf "$cluster"
}
trap stop_cluster EXIT
trap 'exit 130' INT TERM

# Two free TCP ports in a row (slurmctld's and slurmd's), so that runs side by side do not meet.
free_ports() {
  local port
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 20000))
    ss -Htan | awk '{print $4}' | grep -Eq ":($port|$((port + 1)))\$" || { echo "$port"; return; }
  done
  echo "slurm-local: no free TCP port found" >&2
  exit 1
}

# slurm.conf for one node, this machine, with every path under the cluster folder.
write_config() {
  local host port
  host=$(hostname -s)
  port=$(free_ports)
  mkdir -p "$cluster"/{state,spool,log,munge}
  cat > "$cluster/slurm.conf" << EOF
ClusterName=octrace-local
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge/munge.sock
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/log/slurmctld.log
SlurmdLogFile=$cluster/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobCompType=jobcomp/filetxt
JobCompLoc=$cluster/jobcomp.txt
AccountingStorageType=accounting_storage/none
MinJobAge=600
ReturnToService=2
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

# Waits up to $1 seconds for the command in the remaining arguments to succeed.
wait_for() {
  local seconds=$1; shift
  for _ in $(seq $((seconds * 10))); do "$@" > /dev/null 2>&1 && return 0; sleep 0.1; done
  return 1
}

node_idle() { sinfo -h -o %T | grep -qx idle; }

start_cluster() {
  write_config
  export SLURM_CONF=$cluster/slurm.conf
  dd if=/dev/urandom of="$cluster/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$cluster/munge/munge.key"
  munged --foreground --force --key-file="$cluster/munge/munge.key" \
    --socket="$cluster/munge/munge.sock" --pid-file="$cluster/munge/munged.pid" \
    --seed-file="$cluster/munge/seed" --log-file="$cluster/log/munged.log" 2> "$cluster/log/munged.out" &
  pids+=($!)
  wait_for 10 test -S "$cluster/munge/munge.sock" || fail_start munged "$cluster/log/munged.log"
  slurmctld -D -i > "$cluster/log/slurmctld.out" 2>&1 &
  pids+=($!)
  slurmd -D > "$cluster/log/slurmd.out" 2>&1 &
  pids+=($!)
  wait_for 30 node_idle || fail_start "slurmctld/slurmd" "$cluster/log/slurmctld.log" "$cluster/log/slurmd.log"
  echo "slurm-local: cluster up on $(hostname -s) (munged, slurmctld, slurmd: PIDs ${pids[*]}; config $SLURM_CONF)"
}

fail_start() {
  echo "slurm-local: $1 did not start; its log:" >&2
  shift
  tail -n 5 "$@" >&2 || true
  exit 1
}

# The recipe's batch scripts in the work folder; with --fail-task, task I gets a scene
# path that does not exist.
prepare_work() {
  cp "$root/deploy/slurm/render-part.sbatch" "$root/deploy/slurm/merge.sbatch" "$work/"
  if [ -n "$fail_task" ]; then
    sed -i "/^scene=\$1/a [ \"\$SLURM_ARRAY_TASK_ID\" != $fail_task ] || scene=$work/no-such-scene.json" \
      "$work/render-part.sbatch"
  fi
}

array_done() { ! squeue -h -j "$array" -o %i | grep -q .; }
# The merge job has ended, or waits for a dependency that can no longer be satisfied.
merge_settled() { ! squeue -h -j "$merge" -o %r | grep -qv DependencyNeverSatisfied; }

# The README's recipe, run in the work folder with octrace on PATH.
run_recipe() {
  cd "$work"
  PATH=$(dirname "$octrace"):$PATH
  export PATH
  array=$(sbatch --parsable --array=0-$((tasks - 1)) render-part.sbatch "$scene" "$spp")
  merge=$(sbatch --parsable --dependency=afterok:"$array" merge.sbatch)
  echo "slurm-local: array job $array ($tasks tasks of $spp spp), merge job $merge"
  wait_for 150 array_done ||
    { echo "slurm-local: the array did not finish in 150 s: $(squeue -h -j "$array" -o '%i %T %r')" >&2; exit 1; }
  wait_for 60 merge_settled ||
    { echo "slurm-local: the merge job is still queued: $(squeue -h -j "$merge" -o '%T %r')" >&2; exit 1; }
  if squeue -h -j "$merge" -o %r | grep -q DependencyNeverSatisfied; then
    echo "slurm-local: merge job $merge: dependency never satisfied; cancelling it"
    scancel "$merge"
  fi
}

# The array task a job id ran, from the controller's record of it.
array_task() { scontrol show job "$1" | grep -o 'ArrayTaskId=[0-9]*' | cut -d= -f2; }

# Every job's state from sacct (the completion log: this SLURM's reader knows no array
# fields there, so a task shows under its own job id and scontrol names its index), then
# the verdict.
report() {
  sacct -c -n -P -o JobID,JobName,State,ExitCode 2> "$work/sacct.err" | sort -t'|' -k2,2 -k1,1n > "$work/sacct.txt"
  grep -v 'Unknown type Array' "$work/sacct.err" >&2 || true
  local id name state code failed=() rendered=0 merge_state=
  while IFS='|' read -r id name state code; do
    echo "slurm-local: sacct: job $id $name $state exit $code"
    if [ "$name" = octrace-render ]; then
      rendered=$((rendered + 1))
      [ "$state" = COMPLETED ] || failed+=("task $(array_task "$id") (job $id) $state exit $code")
    elif [ "$id" = "$merge" ]; then
      merge_state=$state
    fi
  done < "$work/sacct.txt"
  if [ ${#failed[@]} -gt 0 ]; then
    echo "slurm-local: failed: ${failed[*]}; the merge job $merge never ran (${merge_state:-not in sacct})" >&2
    grep -h 'octrace: error' "$work"/slurm-"$array"_*.out >&2 || true
    exit 1
  fi
  if [ "$rendered" -ne "$tasks" ] || [ "$merge_state" != COMPLETED ] || [ ! -f "$work/final.exr" ]; then
    echo "slurm-local: $rendered of $tasks tasks recorded; the merge job $merge ended ${merge_state:-without a record}" >&2
    cat "$work/slurm-$merge.out" >&2 2> /dev/null || true
    exit 1
  fi
  echo "slurm-local: all $tasks tasks COMPLETED; merge job $merge COMPLETED: $work/final.exr"
}

start_cluster
prepare_work
run_recipe
report
