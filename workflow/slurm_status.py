#!/usr/bin/env python3
"""Snakemake's --cluster-status for Slurm: prints running, success or failed
for the job id that `sbatch --parsable` gave.

scontrol first, which needs no accounting (a cluster keeps a finished job
for MinJobAge seconds); then sacct, where the cluster has accounting.
"""

import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "REQUEUE_HOLD", "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED"}


def state_from(text, key):
    for word in text.split():
        if word.startswith(key):
            return word[len(key):].split("+")[0]
    return None


def main():
    if len(sys.argv) != 2:
        print("usage: slurm_status.py JOBID", file=sys.stderr)
        return 1
    job = sys.argv[1].split(";")[0]
    try:
        sc = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True,
                            text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        print(f"slurm_status: scontrol: {e}; asking again later", file=sys.stderr)
        print("running")
        return 0
    state = state_from(sc.stdout, "JobState=") if sc.returncode == 0 else None
    if state is None and "Invalid job id" not in sc.stderr and sc.returncode != 0:
        print(f"slurm_status: scontrol: {sc.stderr.strip()}; asking again later", file=sys.stderr)
        print("running")
        return 0
    if state is None:
        try:
            sa = subprocess.run(["sacct", "-j", job, "-X", "-n", "-P", "-o", "State"],
                                capture_output=True, text=True, timeout=60)
            state = sa.stdout.split()[0].split("+")[0] if sa.returncode == 0 and sa.stdout.split() else None
        except (OSError, subprocess.TimeoutExpired):
            state = None
    if state is None:
        print(f"slurm_status: job {job} is known neither to scontrol nor to sacct", file=sys.stderr)
        print("failed")
    elif state == "COMPLETED":
        print("success")
    elif state in RUNNING:
        print("running")
    else:  # FAILED, CANCELLED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, ...
        print("failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
