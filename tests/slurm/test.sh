#!/usr/bin/env bash
# The Slurm test: a parameter sweep run as a real Slurm array job on a one-node cluster
# (tests/slurm/cluster.sh), merged by a dependent job, must give the same CSV, byte for byte,
# as the same sweep run on one machine.
#
#   bash tests/slurm/test.sh        # as root, after cargo build --release (CI: .ci/run)
#
# Skips (prints "SKIP: ..." and exits 0) only if the Slurm tools are not installed or it is
# not run as root; CI installs them first, so a skip there is visible in the log.
# Environment: SWEEP (default target/release/sweep), SPEC (default tests/slurm/small.toml),
# TASKS (default 4), SLURM_TEST_TIMEOUT (seconds to wait for the merge job, default 600).
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # the daemons live in /usr/sbin
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cd "$ROOT"

SWEEP=${SWEEP:-$ROOT/target/release/sweep}
SPEC=${SPEC:-$ROOT/tests/slurm/small.toml}
TASKS=${TASKS:-4}
TIMEOUT=${SLURM_TEST_TIMEOUT:-600}

fail() { echo "FAIL: $*" >&2; exit 1; }
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# (a) the tools
missing=()
for t in slurmctld slurmd sbatch squeue scontrol sinfo munged munge; do
  command -v "$t" >/dev/null || missing+=("$t")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "SKIP: Slurm not installed (missing: ${missing[*]}; apt-get install slurmctld slurmd slurm-client munge)"
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "SKIP: Slurm not usable (the test cluster runs its daemons as root; this is uid $(id -u))"
  exit 0
fi
[ -x "$SWEEP" ] || fail "$SWEEP not found (cargo build --release builds it)"
[ -f "$SPEC" ] || fail "spec $SPEC not found"

# (b) the cluster, stopped whatever happens
TMP=$(mktemp -d /tmp/webdyn-slurm.XXXXXX)
cleanup() {
  local rc=$?
  bash "$ROOT/tests/slurm/cluster.sh" stop "$TMP/cluster" || echo "WARNING: cluster.sh stop failed" >&2
  if [ "$rc" = 0 ]; then rm -rf "$TMP"; else echo "(files kept in $TMP)" >&2; fi
  exit "$rc"
}
trap cleanup EXIT
echo "-- starting a one-node cluster in $TMP/cluster"
bash "$ROOT/tests/slurm/cluster.sh" start "$TMP/cluster"
export SLURM_CONF=$TMP/cluster/slurm.conf

# (c) the single-machine sweep
echo "-- single machine: $SWEEP $SPEC --out $TMP/single.csv"
t0=$(now)
"$SWEEP" "$SPEC" --out "$TMP/single.csv"
t1=$(now)
[ -s "$TMP/single.csv" ] || fail "the single-machine sweep wrote no $TMP/single.csv"
echo "single machine: $(wc -l <"$TMP/single.csv") lines in $(secs "$t0" "$t1") s"

# (d) the same sweep through Slurm. Submitted from a directory of its own, so that any
# slurm-*.out the jobs write by default land there and not in the repository.
# With the options clusters use (issue 22, item 7): memory, account, QoS, a signal before
# the time limit, a throttle, a passed-through sbatch option and the merge job's own time
# and partition; sbatch must accept every line (the one-node cluster has no accounting
# database, so any account and QoS name is taken).
mkdir -p "$TMP/submit"
OPTIONS=(--partition debug --time 0:30:00 --mem 100M --account webdyn --qos normal
  --signal B:TERM@60 --max-running 2 --sbatch-option=--comment=webdyn-test
  --sbatch-option=--nice=0 --merge-time 0:10:00 --merge-partition debug)
echo "-- Slurm: $SWEEP slurm $SPEC --tasks $TASKS ${OPTIONS[*]} --submit --out $TMP/merged.csv"
t2=$(now)
out=$(cd "$TMP/submit" && "$SWEEP" slurm "$SPEC" --tasks "$TASKS" "${OPTIONS[@]}" --submit --out "$TMP/merged.csv") \
  || { echo "$out"; fail "sweep slurm --submit failed"; }
for line in "--array=0-$((TASKS - 1))%2" '--mem="100M"' '--account="webdyn"' '--qos="normal"' \
  '--signal="B:TERM@60"' '--comment="webdyn-test"' '--nice="0"' '--time=0:30:00'; do
  grep -qxF "#SBATCH $line" "$TMP/merged.sbatch" || fail "the array script lacks #SBATCH $line"
done
grep -qxF '#SBATCH --time=0:10:00' "$TMP/merged.merge.sbatch" || fail "the merge script lacks its own --time"
grep -q -- '--signal' "$TMP/merged.merge.sbatch" && fail "the merge script has the array's --signal"
echo "$out" | sed 's/^/  sweep slurm: /'
array_id=$(echo "$out" | sed -n 's/^array job \([0-9][0-9]*\)$/\1/p' | head -n 1)
merge_id=$(echo "$out" | sed -n 's/^merge job \([0-9][0-9]*\)$/\1/p' | head -n 1)
[ -n "$array_id" ] || fail "no line 'array job <ID>' in the output of sweep slurm --submit"
[ -n "$merge_id" ] || fail "no line 'merge job <ID>' in the output of sweep slurm --submit"
echo "array job $array_id ($TASKS tasks), merge job $merge_id (afterok:$array_id)"

# The value of FIELD in `scontrol show job -o` record(s) of job $1, one line per record.
job_field() { scontrol show job -o "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p"; }
# What Slurm made of the options.
for f in MinMemoryNode Account QOS Comment TimeLimit ArrayTaskThrottle; do
  echo "  array $f=$(job_field "$array_id" "$f" | head -n 1)"
done
[ "$(job_field "$array_id" ArrayTaskThrottle | head -n 1)" = 2 ] || fail "the array's throttle is not 2"
[ "$(job_field "$merge_id" TimeLimit | head -n 1)" = 00:10:00 ] || fail "the merge job's time limit is not its own"

# Job logs: the StdOut/StdErr paths scontrol reports for every record (array tasks too).
print_logs() {
  local id f seen=" "
  for id in "$array_id" "$merge_id"; do
    for f in $(job_field "$id" StdOut) $(job_field "$id" StdErr); do
      case $seen in *" $f "*) continue ;; esac
      seen="$seen$f "
      if [ -f "$f" ]; then
        echo "---- job log $f"
        cat "$f"
      fi
    done
  done
}

# (e) wait for the merge job to end (it waits for the whole array: afterok)
state=
deadline=$(( $(date +%s) + TIMEOUT ))
last=
while :; do
  state=$(job_field "$merge_id" JobState | head -n 1)
  reason=$(job_field "$merge_id" Reason | head -n 1)
  case $state in
    PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|REQUEUE_HOLD|REQUEUE_FED|RESIZING|SIGNALING|STAGE_OUT) ;;
    "") state=GONE; break ;;
    *) break ;;
  esac
  # A pending merge whose dependency can never be satisfied has failed
  # (cluster.sh sets kill_invalid_depend, so this is only a second line of defence).
  [ "$reason" = DependencyNeverSatisfied ] && { state="PENDING ($reason)"; break; }
  if [ "$(date +%s)" -ge "$deadline" ]; then
    squeue || true
    print_logs
    fail "the merge job $merge_id has not ended after $TIMEOUT s (state $state, reason $reason)"
  fi
  if [ "$state/$reason" != "$last" ]; then
    echo "  $(date -u +%T) merge job $merge_id: $state ($reason); array: $(squeue -h -j "$array_id" -o '%t' 2>/dev/null | sort | uniq -c | tr -s ' \n' ' ')"
    last="$state/$reason"
  fi
  sleep 1
done
t3=$(now)

echo "-- job records"
scontrol show job -o "$array_id" | tr ' ' '\n' | grep -E '^(JobId|ArrayTaskId|JobState|ExitCode|RunTime|NodeList)=' | paste -sd ' ' \
  | sed 's/ JobId=/\nJobId=/g' || true
scontrol show job -o "$merge_id" | tr ' ' '\n' | grep -E '^(JobId|JobState|ExitCode|RunTime|NodeList|Dependency)=' | paste -sd ' ' || true
echo "-- job logs"
print_logs

# (f) every array task and the merge completed, with exit code 0, and the CSVs agree
bad=$(scontrol show job -o "$array_id" | grep -v 'JobState=COMPLETED' \
  | grep -o 'ArrayTaskId=[0-9-]* .*JobState=[A-Z_]*' | sed 's/ .*JobState=/ /' | paste -sd ',' || true)
[ -z "$bad" ] || fail "array tasks that did not complete: $bad"
ntasks=$(scontrol show job -o "$array_id" | grep -c 'JobState=COMPLETED' || true)
[ "$ntasks" = "$TASKS" ] || fail "$ntasks of $TASKS array tasks completed"
[ "$state" = COMPLETED ] || fail "the merge job $merge_id ended $state"
[ "$(job_field "$merge_id" ExitCode)" = 0:0 ] || fail "the merge job $merge_id exited $(job_field "$merge_id" ExitCode)"
[ -f "$TMP/merged.csv" ] || fail "the merge job wrote no $TMP/merged.csv"
if ! cmp "$TMP/single.csv" "$TMP/merged.csv"; then
  diff "$TMP/single.csv" "$TMP/merged.csv" | head -n 20 || true
  fail "the merged CSV differs from the single-machine CSV"
fi
# Its sidecar (spec, digest, units: the metadata readers get instead of comment lines) too.
cmp "$TMP/single.csv.meta.json" "$TMP/merged.csv.meta.json" \
  || fail "the merged table's sidecar differs from the single-machine one's"

# (g) the times
echo "single machine: $(secs "$t0" "$t1") s; Slurm ($TASKS array tasks + merge, submit to merge done): $(secs "$t2" "$t3") s"
echo "PASS: the merged Slurm CSV ($(wc -l <"$TMP/merged.csv") lines) equals the single-machine CSV byte for byte"

# (h) a task stopped as at its time limit keeps its rows, and the resubmitted array finishes
# them. At the limit Slurm sends SIGTERM (then SIGKILL after KillWait); scancel --signal=TERM
# sends the same signal now, without waiting a minute for the smallest --time.
LONG=$ROOT/tests/slurm/long.toml
echo "-- stop and resubmit: $LONG"
"$SWEEP" "$LONG" --out "$TMP/long-single.csv"
(cd "$TMP/submit" && "$SWEEP" slurm "$LONG" --tasks 2 --out "$TMP/long.csv")
t4=$(now)
long_id=$(cd "$TMP/submit" && sbatch --parsable "$TMP/long.sbatch" | cut -d';' -f1)
echo "array job $long_id (2 tasks), to be stopped with SIGTERM"
rows() { if [ -f "$1" ]; then grep -vc '^#' "$1" || true; else echo 0; fi; }
shards=("$TMP/long.shard-0-of-2.csv" "$TMP/long.shard-1-of-2.csv")
deadline=$(( $(date +%s) + TIMEOUT ))
# Wait until both tasks have written a few rows (header row + 3).
until [ "$(rows "${shards[0]}")" -ge 4 ] && [ "$(rows "${shards[1]}")" -ge 4 ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the tasks of $long_id wrote no rows in $TIMEOUT s"
  sleep 0.2
done
scancel --full --signal=TERM "$long_id"
while squeue -h -j "$long_id" 2>/dev/null | grep -q .; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the signalled tasks of $long_id did not end"
  sleep 0.5
done
scontrol show job -o "$long_id" | tr ' ' '\n' | grep -E '^(JobId|ArrayTaskId|JobState|ExitCode)=' | paste -sd ' ' \
  | sed 's/ JobId=/\nJobId=/g' || true
kept=0
for f in "${shards[@]}"; do
  n=$(( $(rows "$f") - 1 ))
  kept=$(( kept + n ))
  # What a stopped task kept is exactly the start of the single run's rows for its shard.
  grep -v '^#' "$f" | tail -n +2 > "$TMP/kept.rows"
  grep -v '^#' "$TMP/long-single.csv" | tail -n +2 | grep -Fxf "$TMP/kept.rows" | cmp - "$TMP/kept.rows" \
    || fail "$f holds rows that are not the single run's"
done
total=$(( $(rows "$TMP/long-single.csv") - 1 ))
[ "$kept" -lt "$total" ] || fail "the tasks finished before the signal ($kept of $total rows); the stop was not tested"
echo "stopped: the 2 tasks kept $kept of $total rows"
grep -E 'interrupted|stopped' "$TMP"/long.slurm-"$long_id"_*.log | sed 's/^/  task log: /' || true
# Resubmit the same script (--resume is in it), then the merge after it.
resubmit_id=$(cd "$TMP/submit" && sbatch --parsable "$TMP/long.sbatch" | cut -d';' -f1)
long_merge=$(cd "$TMP/submit" && sbatch --parsable --dependency=afterok:"$resubmit_id" "$TMP/long.merge.sbatch" | cut -d';' -f1)
echo "resubmitted: array job $resubmit_id, merge job $long_merge"
while :; do
  st=$(job_field "$long_merge" JobState | head -n 1)
  case $st in PENDING|CONFIGURING|RUNNING|COMPLETING) ;; *) break ;; esac
  [ "$(date +%s)" -lt "$deadline" ] || fail "merge job $long_merge has not ended (state $st)"
  sleep 0.5
done
[ "$st" = COMPLETED ] || { cat "$TMP"/long.slurm-*.log; fail "merge job $long_merge ended $st"; }
grep -h 'kept from before' "$TMP"/long.slurm-"$resubmit_id"_*.log | sed 's/^/  resumed task: /' || true
cmp "$TMP/long-single.csv" "$TMP/long.csv" || fail "the resubmitted, merged CSV differs from the single run"
echo "PASS: stopped with SIGTERM, resubmitted and merged in $(secs "$t4" "$(now)") s: byte for byte the single run"
