#!/usr/bin/env bash
# The batch workflow on three small jobs (two missions and a photo folder),
# locally and through a one-node Slurm cluster started here: every job runs
# as a Slurm job, the outputs are byte-identical to the local run's, a bad
# mission fails alone and its rerun after the fix runs only it, and a job
# cancelled halfway leaves no output that looks complete and its rerun
# completes it. The jobs and results folders have spaces in their names.
# ctest: workflow.batch_through_slurm. Needs root (Slurm).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d /tmp/fleetmap_batch.XXXXXX)
cluster="$repo/tests/workflow/slurm_cluster.sh"
# The binary to test (ctest gives its build's), through scripts/batch.
fleetmap=${1:-$repo/build/fleetmap}
batch() { "$repo/scripts/batch" --fleetmap "$fleetmap" "$@"; }

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
cleanup() {
  local rc=$?
  "$cluster" stop "$tmp/cluster" || true
  if ((rc == 0)); then rm -rf "$tmp"; else echo "(left $tmp for a look)" >&2; fi
}
trap cleanup EXIT

# Every output except those that carry times (timing.json, the report's
# timing table and page, fleetmap's record of file times, the lock that
# names the run) and the logs.
outputs() {
  (cd "$1" && find . -type f -not -path './.snakemake/*' -not -path '*/logs/*' \
     -not -name timing.json -not -name timing.csv -not -name index.html \
     -not -name .fleetmap.json -not -name .fleetmap.lock | sort)
}
same_outputs() {  # same_outputs A B [JOB]: B's outputs (of JOB) are A's, byte for byte
  local a=$1 b=$2 job=${3:-} n=0 f
  while read -r f; do
    [[ -z "$job" || "$f" == ./"$job"/* ]] || continue
    cmp -s "$a/$f" "$b/$f" || fail "$b/$f differs from $a/$f"
    n=$((n + 1))
  done < <(outputs "$a")
  ((n > 0)) || fail "no outputs in $a${job:+/$job}"
  [[ -n "$job" ]] || [[ "$(outputs "$a")" == "$(outputs "$b")" ]] ||
    fail "$a and $b hold different files"
  echo "  $n files identical${job:+ ($job)}"
}
stamps() {  # every output's path, size and time, below RESULTS/$2
  (cd "$1" && find "$2" -type f -not -path './.snakemake/*' -not -path '*/logs/*' \
     -printf '%p %s %T@\n' | sort)
}
seconds() { date +%s.%N; }

mkdir -p "$tmp/field jobs/seneca9"
cp "$repo/tests/data/belmonte_small.yaml" "$tmp/field jobs/small_a.yaml"
sed 's/^seed: 2011$/seed: 7/' "$repo/tests/data/belmonte_small.yaml" > "$tmp/field jobs/small_b.yaml"
grep -q '^seed: 7$' "$tmp/field jobs/small_b.yaml" || fail "small_b.yaml: the seed was not changed"
cp -r "$repo/tests/data/seneca/images" "$tmp/field jobs/seneca9/images"

echo "== 1. three jobs on this machine"
t0=$(seconds)
batch "$tmp/field jobs" -o "$tmp/local" > "$tmp/local.log" 2>&1 ||
  { tail -n 30 "$tmp/local.log"; fail "the local batch failed"; }
t1=$(seconds)
for job in small_a small_b seneca9; do
  [[ -f "$tmp/local/$job/report/index.html" ]] || fail "local: $job has no report"
done

echo "== 2. the same jobs through Slurm"
eval "$("$cluster" start "$tmp/cluster")" || fail "the Slurm cluster did not start (see above)"
t2=$(seconds)
batch "$tmp/field jobs" -o "$tmp/slurm results" --cluster slurm > "$tmp/slurm.log" 2>&1 ||
  { tail -n 30 "$tmp/slurm.log"; fail "the batch through Slurm failed"; }
t3=$(seconds)
n=0
for log in "$tmp/slurm results"/*/logs/*.log; do
  [[ "$(basename "$log")" == slurm-* ]] && continue
  id=$(sed -n 's/^slurm_job_id: //p' "$log" | head -n 1)
  [[ "$id" =~ ^[0-9]+$ ]] || fail "$log: ran outside Slurm (slurm_job_id: ${id:-missing})"
  scontrol show job -o "$id" | grep -q 'JobState=COMPLETED' ||
    fail "$log: Slurm job $id did not complete: $(scontrol show job -o "$id" | grep -o 'JobState=[A-Z_]*')"
  n=$((n + 1))
done
((n == 11)) || fail "expected 11 stage logs (5 + 5 + 1), found $n"
echo "  $n stages ran as Slurm jobs, all COMPLETED"
same_outputs "$tmp/local" "$tmp/slurm results"
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" \
  'BEGIN { printf "  local %.1f s, through Slurm %.1f s\n", b - a, d - c }'

echo "== 3. a bad mission among good ones fails alone; after the fix only it runs"
printf 'name: broken\nfield: [40.1, \n' > "$tmp/field jobs/broken.yaml"
before=$(stamps "$tmp/slurm results" .)
if batch "$tmp/field jobs" -o "$tmp/slurm results" --cluster slurm > "$tmp/broken.log" 2>&1; then
  fail "the batch with a malformed mission file exited 0"
fi
grep -q 'error: .*broken.yaml' "$tmp/slurm results/broken/logs/plan.log" ||
  fail "broken/logs/plan.log does not name the file: $(cat "$tmp/slurm results/broken/logs/plan.log")"
[[ ! -e "$tmp/slurm results/broken/plan/waypoints.csv" ]] || fail "the broken job left a plan"
[[ "$(stamps "$tmp/slurm results" .)" == "$before" ]] || fail "the good jobs' outputs changed"
echo "  $(grep -m1 'error:' "$tmp/slurm results/broken/logs/plan.log")"
sed 's/^seed: 2011$/seed: 99/' "$repo/tests/data/belmonte_small.yaml" > "$tmp/field jobs/broken.yaml"
batch "$tmp/field jobs" -o "$tmp/slurm results" --cluster slurm > "$tmp/fixed.log" 2>&1 ||
  { tail -n 30 "$tmp/fixed.log"; fail "the batch after the fix failed"; }
[[ -f "$tmp/slurm results/broken/report/index.html" ]] || fail "the fixed job has no report"
for job in small_a small_b seneca9; do
  [[ "$(stamps "$tmp/slurm results" "$job")" == "$(grep "^\./$job/" <<<"$before" | sed 's|^\./||')" ]] ||
    fail "$job ran again after the fix of another job"
done
echo "  only the fixed job ran"

echo "== 4. a job cancelled halfway leaves nothing that looks complete; its rerun completes it"
rm -rf "$tmp/slurm results/small_b"
batch "$tmp/field jobs" -o "$tmp/slurm results" --cluster slurm > "$tmp/killed.log" 2>&1 &
bpid=$!
for _ in $(seq 600); do
  grep -q '^slurm_job_id:' "$tmp/slurm results/small_b/logs/capture.log" 2>/dev/null && break
  sleep 0.1
done
id=$(sed -n 's/^slurm_job_id: //p' "$tmp/slurm results/small_b/logs/capture.log" 2>/dev/null || true)
[[ "$id" =~ ^[0-9]+$ ]] || { kill "$bpid"; fail "small_b's capture never started"; }
scancel "$id"
if wait "$bpid"; then fail "the batch whose job was cancelled exited 0"; fi
scontrol show job -o "$id" | grep -q 'JobState=CANCELLED' || fail "job $id was not cancelled"
for f in geo.txt gcp_list.txt truth/cameras.csv map/mosaic.tif report/index.html; do
  [[ ! -e "$tmp/slurm results/small_b/$f" ]] || fail "the cancelled job left small_b/$f"
done
echo "  cancelled Slurm job $id during capture: no capture, map or report left"
batch "$tmp/field jobs" -o "$tmp/slurm results" --cluster slurm > "$tmp/resumed.log" 2>&1 ||
  { tail -n 30 "$tmp/resumed.log"; fail "the rerun after the cancel failed"; }
same_outputs "$tmp/local" "$tmp/slurm results" small_b
echo "PASS"
