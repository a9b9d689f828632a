#!/usr/bin/env bash
# Snakemake's --cluster-status for Slurm: prints running, success or failed
# for the job id that `sbatch --parsable` gave.
#
# scontrol first, which needs no accounting (a cluster keeps a finished job
# for MinJobAge seconds); then sacct, where the cluster has accounting.
# Snakemake calls this once a job a round, every second (scripts/batch), on
# the machine it runs on: so it is bash and Slurm's own commands, 70 ms a
# call on a busy 2-core machine. (In Python it took 0.75 s a call where
# python3 is a pyenv shim, and its polling slowed a one-node cluster's jobs.)
set -uo pipefail

if (($# != 1)); then
  echo "usage: slurm_status.sh JOBID" >&2
  exit 1
fi
job=${1%%;*}

# The word after KEY= in TEXT, without a "+..." suffix (CANCELLED+ etc.).
state_from() {
  local word
  for word in $1; do
    if [[ "$word" == "$2"* ]]; then
      word=${word#"$2"}
      echo "${word%%+*}"
      return
    fi
  done
}

out=$(timeout 60 scontrol show job -o "$job" 2>&1)
rc=$?
state=""
((rc == 0)) && state=$(state_from "$out" "JobState=")
if [[ -z "$state" && $rc -ne 0 && "$out" != *"Invalid job id"* ]]; then
  echo "slurm_status: scontrol: ${out//$'\n'/ } (exit $rc); asking again later" >&2
  echo running
  exit 0
fi
if [[ -z "$state" ]]; then
  out=$(timeout 60 sacct -j "$job" -X -n -P -o State 2>/dev/null) && state=$(state_from "$out" "")
fi

case "$state" in
  "")
    echo "slurm_status: job $job is known neither to scontrol nor to sacct" >&2
    echo failed ;;
  COMPLETED) echo success ;;
  PENDING|CONFIGURING|RUNNING|COMPLETING|SUSPENDED|REQUEUED|REQUEUE_HOLD|REQUEUE_FED|RESIZING|SIGNALING|STAGE_OUT|STOPPED)
    echo running ;;
  *) echo failed ;;  # FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, ...
esac
exit 0
