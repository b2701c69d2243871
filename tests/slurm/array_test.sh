#!/usr/bin/env bash
# Runs a helicam sweep as a real Slurm job array on a one-node cluster on localhost, and checks that the
# merged summary equals the summary of the same batch run locally in one piece.
#
# Usage: tests/slurm/array_test.sh HELICAM [SOURCE_DIR]   (exit 0 passed, 77 skipped: not root, else failed)
#   HELICAM     the helicam executable
#   SOURCE_DIR  the repository (default: two levels above this script)
# Environment: HELICAM_SLURM_KEEP=1 keeps the temporary folder (configuration, logs, outputs).
#
# As root (slurmd starts the job steps), with Debian's slurmctld, slurmd, slurm-client and munge installed
# (scripts/setup.sh). Nothing of the system's Slurm or munge is used or touched: the test makes a fresh munge
# key, runs its own munged on its own socket, writes its own slurm.conf (no cgroups: proctrack/linuxproc,
# task/none, no accounting) with free ports, and starts slurmctld and slurmd on it, all in a temporary folder.
# The daemons are always stopped, on success, failure, interrupt, or if this script is killed (a watchdog
# outside its process group stops them).
set -euo pipefail
export PATH=$PATH:/usr/sbin:/sbin # the daemons, munged and mungekey live there

if [[ $# -lt 1 || $# -gt 2 ]]; then
  echo "usage: $0 HELICAM [SOURCE_DIR]" >&2
  exit 2
fi
helicam=$(realpath "$1")
src=$(realpath "${2:-$(dirname "$0")/../..}")
sbatch_script=$src/samples/slurm/sweep.sbatch

# The sweep: 3 jobs over 2 array tasks, so that one shard has 2 jobs and the other 1.
job_file=$src/tests/data/batch-slurm.toml
sweep=design.lambda=0.6:0.7:0.05
shards=2
node_timeout=60   # seconds for the node to come up idle
array_timeout=150 # seconds for the array and the merge job to finish
local_timeout=60  # seconds for the local run

say() { echo "slurm test: $*"; }
fail() {
  echo "slurm test: FAILED: $*" >&2
  exit 1
}
# Something the machine does not allow (not a defect of helicam or of the test).
blocked() {
  echo "slurm test: FAILED, blocked by the environment: $*" >&2
  exit 1
}

[[ -x $helicam ]] || fail "no helicam executable at $helicam"
[[ -f $job_file ]] || fail "no job file $job_file"
[[ -f $sbatch_script ]] || fail "no sbatch script $sbatch_script"
python=$(command -v /usr/bin/python3 python3 | head -n 1) || fail "python3 is not installed"
for c in munged mungekey munge unmunge slurmctld slurmd sbatch sinfo squeue scontrol scancel ss timeout setsid; do
  command -v "$c" >/dev/null || fail "$c is not installed (scripts/setup.sh installs slurmctld, slurmd," \
    "slurm-client and munge)"
done
if [[ $(id -u) -ne 0 ]]; then
  # Exit 77: ctest reports the test as skipped (SKIP_RETURN_CODE), not passed.
  echo "slurm test: SKIPPED: needs root (slurmd starts the job steps as the submitting user); run the suite" \
    "as root, or this script with sudo" >&2
  exit 77
fi

tmp=$(mktemp -d /tmp/helicam-slurm.XXXXXX)
chmod 755 "$tmp"
mkdir -p "$tmp"/{munge,state,spool,log,out}
chmod 711 "$tmp/munge"
conf=$tmp/slurm.conf
export SLURM_CONF=$conf
munge_socket=$tmp/munge/munge.socket
pids=() # daemons, in start order

print_logs() {
  local f
  for f in "$tmp"/log/* "$tmp"/out/*.out; do
    [[ -f $f ]] || continue
    echo "----- $(basename "$f") (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

stop_daemons() {
  local p i
  # Cancel whatever is still queued or running before stopping slurmd (with proctrack/linuxproc slurmd's
  # exit does not end job steps).
  if [[ -n ${array_id-} || -n ${merge_id-} ]]; then
    scancel --user="$(id -un)" 2>/dev/null || true # the test's own cluster: SLURM_CONF is ours
    for ((i = 0; i < 20; i++)); do
      [[ -z $(squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.5
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    p=${pids[i]}
    kill -TERM "$p" 2>/dev/null || continue
    for ((j = 0; j < 40; j++)); do
      kill -0 "$p" 2>/dev/null || break
      sleep 0.25
    done
    kill -KILL "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  pids=()
}

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_daemons
  [[ -n ${watchdog-} ]] && kill "$watchdog" 2>/dev/null
  if [[ $rc -ne 0 ]]; then print_logs; fi
  if [[ ${HELICAM_SLURM_KEEP-} == 1 ]]; then
    say "kept $tmp"
  else
    rm -rf "$tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Stops the daemons if this script dies without running its trap (e.g. SIGKILL from ctest's timeout): a
# process in its own session that polls this script's pid and kills what is listed in $tmp/pids.
start_watchdog() {
  local me=$$
  setsid bash -c '
    while kill -0 '"$me"' 2>/dev/null; do sleep 1; done
    [[ -f '"$tmp"'/pids ]] || exit 0
    SLURM_CONF='"$conf"' timeout 10 scancel --user="$(id -un)"
    sleep 1
    ours() { grep -qF '"$tmp"' "/proc/$1/cmdline" 2>/dev/null; } # not a recycled pid
    for p in $(tac '"$tmp"'/pids); do ours "$p" && kill -TERM "$p"; done
    sleep 3
    for p in $(cat '"$tmp"'/pids); do ours "$p" && kill -KILL "$p"; done
    rm -rf '"$tmp"'
  ' </dev/null >/dev/null 2>&1 &
  watchdog=$!
}
start_watchdog

# Runs "$@" in the background as a daemon of the test and records its pid.
start_daemon() {
  local name=$1
  shift
  "$@" >"$tmp/log/$name.out" 2>&1 &
  pids+=($!)
  echo $! >>"$tmp/pids"
}

# Two TCP ports nobody listens on, from a range picked by the pid so that concurrent runs do not collide.
free_ports() {
  local used port n=0
  used=$(ss -Htan | awk '{ n = split($4, a, ":"); print a[n] }' | sort -u)
  port=$((20000 + ($$ % 2000) * 10))
  while ((n < 2)); do
    if ! grep -qx "$port" <<<"$used"; then
      echo "$port"
      n=$((n + 1))
    fi
    port=$((port + 1))
  done
}

# ---- munge: a fresh key, our own daemon and socket
mungekey --create --keyfile="$tmp/munge/munge.key" --bits=1024 2>"$tmp/log/mungekey.err" ||
  blocked "mungekey could not create a key: $(cat "$tmp/log/mungekey.err")"
chmod 400 "$tmp/munge/munge.key"
# --force: munged refuses a socket folder below a world-writable one (/tmp) without it, although /tmp is sticky.
start_daemon munged munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$munge_socket" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" --log-file="$tmp/log/munged.log" \
  --num-threads=2
for ((i = 0; i < 40; i++)); do
  [[ -S $munge_socket ]] && break
  kill -0 "${pids[0]}" 2>/dev/null || blocked "munged exited at start: $(tail -n 5 "$tmp/log/munged.out")"
  sleep 0.25
done
[[ -S $munge_socket ]] || blocked "munged made no socket at $munge_socket within 10 s"
munge -n --socket="$munge_socket" | unmunge --socket="$munge_socket" >/dev/null ||
  blocked "munge could not encode and decode a credential with its own daemon"
say "munged up ($munge_socket)"

# ---- slurm.conf: one node, this machine, no cgroups, no accounting
node=$(hostname -s)
cpus=$(nproc)
mem_mb=$(($(awk '/^MemTotal:/ { print $2 }' /proc/meminfo) / 1024 * 9 / 10))
read -r ctld_port slurmd_port < <(free_ports | paste -s -d ' ')
cat >"$conf" <<EOF
# Written by tests/slurm/array_test.sh for a one-node test cluster on localhost.
ClusterName=helicamtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool/%n
SlurmctldPidFile=$tmp/state/slurmctld.pid
SlurmdPidFile=$tmp/spool/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
say "slurm.conf: node $node, $cpus CPUs, $mem_mb MB, ports $ctld_port (slurmctld) and $slurmd_port (slurmd)"

# ---- the daemons
start_daemon slurmctld slurmctld -D -c -f "$conf"
start_daemon slurmd slurmd -D -f "$conf" -N "$node"
deadline=$((SECONDS + node_timeout))
state=
while ((SECONDS < deadline)); do
  kill -0 "${pids[1]}" 2>/dev/null || blocked "slurmctld exited at start: $(tail -n 5 "$tmp/log/slurmctld.out")" \
    "$(grep -iE 'error|fatal' "$tmp/log/slurmctld.log" 2>/dev/null | tail -n 5)"
  kill -0 "${pids[2]}" 2>/dev/null || blocked "slurmd exited at start: $(tail -n 5 "$tmp/log/slurmd.out")" \
    "$(grep -iE 'error|fatal' "$tmp/log/slurmd.log" 2>/dev/null | tail -n 5)"
  state=$(sinfo -h -N -n "$node" -o %T 2>/dev/null || true)
  [[ $state == idle ]] && break
  if [[ $state == *drain* || $state == down* ]]; then
    blocked "node $node is $state: $(sinfo -h -R -o '%E' 2>/dev/null)"
  fi
  sleep 0.5
done
[[ $state == idle ]] || blocked "node $node not idle within $node_timeout s (state: '${state:-no answer from slurmctld}')"
say "slurmctld and slurmd up, node $node idle after $SECONDS s"

# ---- the array and the merge job, as docs/batch.md describes them
export HELICAM=$helicam JOBS=$job_file SWEEPS=$sweep OUT=$tmp/out
started=$SECONDS
array_id=$(sbatch --parsable --array=1-$shards --cpus-per-task=1 --chdir="$tmp/out" \
  --output="$tmp/out/slurm-%A_%a.out" --export=ALL "$sbatch_script") || fail "sbatch of the array failed"
array_id=${array_id%%;*}
say "submitted array job $array_id (tasks 1-$shards)"
merge_id=$(sbatch --parsable --dependency=afterany:"$array_id" --chdir="$tmp/out" \
  --output="$tmp/out/merge.out" --export=ALL \
  --wrap='"$HELICAM" batch-merge "$OUT"/shard-* --plot none --out "$OUT/merged"') || fail "sbatch of the merge job failed"
merge_id=${merge_id%%;*}
say "submitted merge job $merge_id (after $array_id)"

deadline=$((SECONDS + array_timeout))
while ((SECONDS < deadline)); do
  [[ -z $(squeue -h -j "$array_id,$merge_id" -o %i 2>/dev/null) ]] && break
  sleep 1
done
if [[ -n $(squeue -h -j "$array_id,$merge_id" -o %i 2>/dev/null) ]]; then
  squeue -j "$array_id,$merge_id" >&2 || true
  fail "the array and merge jobs did not finish within $array_timeout s"
fi
say "array and merge finished in $((SECONDS - started)) s"

# Each task's and the merge job's state and exit code (slurmctld keeps finished jobs for MinJobAge).
job_states=$(scontrol -o show job "$array_id" 2>/dev/null; scontrol -o show job "$merge_id" 2>/dev/null)
while read -r line; do
  [[ -n $line ]] || continue
  jid=$(grep -o 'JobId=[0-9]*' <<<"$line" | head -n 1)
  task=$(grep -o 'ArrayTaskId=[0-9]*' <<<"$line" || true)
  st=$(grep -o 'JobState=[A-Z_]*' <<<"$line")
  ec=$(grep -o ' ExitCode=[0-9:]*' <<<"$line")
  say "  $jid ${task:-merge} $st$ec"
done <<<"$job_states"
for k in $(seq 1 "$shards"); do
  [[ -f $OUT/shard-$k/summary.json ]] || fail "array task $k wrote no $OUT/shard-$k/summary.json"
  indexes=$("$python" -c 'import json, sys; print(*[r["index"] for r in json.load(open(sys.argv[1]))["rows"]])' \
    "$OUT/shard-$k/summary.json") || fail "cannot read $OUT/shard-$k/summary.json"
  say "  shard $k/$shards (array task $k) ran the jobs of index ${indexes:-none}"
done
completed=$(grep 'ArrayTaskId=' <<<"$job_states" | grep -c 'JobState=COMPLETED' || true)
((completed == shards)) || fail "$completed of the $shards array tasks completed (every job of the test passes" \
  "its checks, so every task must exit 0): $(cat "$OUT"/slurm-*.out 2>/dev/null | tail -n 20)"
grep -q 'JobState=COMPLETED' <<<"$(scontrol -o show job "$merge_id")" ||
  fail "the merge job did not complete: $(cat "$OUT/merge.out" 2>/dev/null)"
[[ -f $OUT/merged/summary.csv ]] || fail "the merge job wrote no $OUT/merged/summary.csv"

# ---- the same batch locally, in one piece (one job at a time on 2 threads, where the tasks had 1 thread each:
# the results must not depend on it)
set +e
timeout "$local_timeout" "$helicam" batch "$job_file" --sweep "$sweep" --plot none --jobs 1 --threads 2 \
  --out "$tmp/local" >"$tmp/log/local.out" 2>&1
local_rc=$?
set -e
((local_rc == 0)) || fail "the local run of the batch exited $local_rc: $(tail -n 5 "$tmp/log/local.out")"

cmp "$tmp/local/summary.csv" "$OUT/merged/summary.csv" ||
  fail "merged summary.csv differs from the local run's: $(diff "$tmp/local/summary.csv" "$OUT/merged/summary.csv" | head -n 20)"
# summary.json: the whole document (the batch's description, with shard 1/1, every row, ok, failed), parsed.
canonical() { "$python" -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1])), sort_keys=True, indent=1))' "$1"; }
local_json=$(canonical "$tmp/local/summary.json") || fail "cannot read $tmp/local/summary.json"
merged_json=$(canonical "$OUT/merged/summary.json") || fail "cannot read $OUT/merged/summary.json"
[[ $local_json == "$merged_json" ]] ||
  fail "merged summary.json differs from the local run's: $(diff <(echo "$local_json") <(echo "$merged_json") | head -n 20)"
say "PASSED: $(($(wc -l <"$tmp/local/summary.csv") - 1)) jobs in $shards shards, merged summary.csv (bytes) and summary.json equal the local run's ($SECONDS s)"
