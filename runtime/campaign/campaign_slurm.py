"""The sbatch script of a campaign: a job array, one task per chunk of runs.

Task t runs lines t*R+1 .. (t+1)*R of commands.txt one after another (rtigen-campaign
exec, which skips complete runs: submitting the script again resumes), with a joblog of
its own (DIR/slurm/joblog.t) and its output in DIR/slurm/task-t.out. --array 0-(T-1)%K
lets at most K tasks run at once.
"""
import os
import shlex


def write_sbatch(d, runs, per_task, max_running, campaign_script, partition=None,
                 time_limit=None, extra=()):
    tasks = (runs + per_task - 1) // per_task
    os.makedirs(os.path.join(d, "slurm"), exist_ok=True)
    q = shlex.quote
    lines = ["#!/bin/bash",
             "# written by rtigen-campaign slurm: %d runs in %d tasks of up to %d" % (runs, tasks, per_task),
             "#SBATCH --job-name=rtigen-campaign",
             "#SBATCH --array=0-%d%%%d" % (tasks - 1, max_running),
             "#SBATCH --ntasks=1",
             "#SBATCH --cpus-per-task=1",
             "#SBATCH --output=%s" % os.path.join(d, "slurm", "task-%a.out")]
    if partition:
        lines.append("#SBATCH --partition=%s" % partition)
    if time_limit:
        lines.append("#SBATCH --time=%s" % time_limit)
    lines += ["#SBATCH %s" % e for e in extra]
    lines += ["set -eu",
              "first=$(( SLURM_ARRAY_TASK_ID * %d + 1 ))" % per_task,
              "last=$(( first + %d ))" % (per_task - 1),
              "exec /usr/bin/python3 %s exec %s --lines \"$first-$last\" --joblog %s.\"$SLURM_ARRAY_TASK_ID\""
              % (q(campaign_script), q(d), q(os.path.join(d, "slurm", "joblog")))]
    path = os.path.join(d, "slurm.sbatch")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.chmod(path, 0o755)
    return path, tasks
