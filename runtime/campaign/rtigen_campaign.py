#!/usr/bin/python3
"""rtigen-campaign: many rtigen-sim runs over varied scenario parameters.

  rtigen-campaign plan FILE.toml --out DIR     one exact rtigen-sim command per run
  rtigen-campaign run DIR [-j N] [--resume] [--sshlogin S]... [-- PARALLEL_OPTIONS]
                                               the runs on GNU parallel (joblog: DIR/joblog)
  rtigen-campaign exec DIR [--lines A-B]       the runs (or lines A..B) one after another
  rtigen-campaign slurm DIR [--runs-per-task N] [--max-running K] [--submit [--wait]]
                                               an sbatch job array (one task per N runs)
  rtigen-campaign report DIR                   DIR/report/report.json and its figures

DIR holds campaign.toml (a copy), plan.json, commands.txt (line n: run n-1's command),
runs/NNNN/ (each run's rtigen-sim folder: complete or absent) and report/. A run that
failed its criteria is a result (rtigen-sim exit 1); a run without summary.json is
missing (it could not be carried out, or it has not run yet). See README.md.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from campaign_plan import Campaign, CampaignError  # noqa: E402


def default_sim():
    """RTIGEN_SIM, else the build tree's rtigen-sim beside this folder, else PATH's."""
    if os.environ.get("RTIGEN_SIM"):
        return os.path.abspath(os.environ["RTIGEN_SIM"])
    beside = os.path.join(os.path.dirname(HERE), "sim", "rtigen-sim")
    return beside if os.path.exists(beside) else (shutil.which("rtigen-sim") or "rtigen-sim")


def read_plan(d):
    try:
        with open(os.path.join(d, "plan.json")) as f:
            return json.load(f)
    except OSError:
        raise CampaignError("%s: no plan.json (run `rtigen-campaign plan FILE --out %s` first)" % (d, d))


def cmd_plan(a):
    c = Campaign(a.file)
    out = os.path.abspath(a.out)
    if os.path.exists(os.path.join(out, "plan.json")) and not a.force:
        raise CampaignError("%s: already planned (--force to plan again: the runs stay)" % out)
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    plan = c.commands(a.sim or default_sim(), out)
    shutil.copyfile(c.path, os.path.join(out, "campaign.toml"))
    with open(os.path.join(out, "commands.txt"), "w") as f:
        f.writelines(cmd + "\n" for _, _, _, cmd in plan)
    doc = {"campaign": c.name, "file": c.path, "scenario": c.scenario, "design": c.design,
           "seed": c.seed, "parameters": [v.name for v in c.vary],
           "runs": [{"id": rid, "draw": draw, "set": [k + "=" + t for k, t in assigns],
                     "command": cmd} for rid, draw, assigns, cmd in plan]}
    with open(os.path.join(out, "plan.json"), "w") as f:
        json.dump(doc, f, indent=1)
    print("rtigen-campaign: %d runs of %s planned in %s (commands.txt)" % (len(plan), c.name, out))
    return 0


def missing_runs(d):
    return [r["id"] for r in read_plan(d)["runs"]
            if not os.path.exists(os.path.join(d, "runs", r["id"], "summary.json"))]


def finish(d, what):
    miss = missing_runs(d)
    n = len(read_plan(d)["runs"])
    print("rtigen-campaign: %s: %d of %d runs complete%s" % (
        what, n - len(miss), n, (", missing: " + " ".join(miss[:20]) + (" ..." if len(miss) > 20 else "")) if miss else ""))
    return 0 if not miss else 1


def cmd_run(a):
    d = os.path.abspath(a.dir)
    read_plan(d)
    if not shutil.which("parallel"):
        raise CampaignError("GNU parallel not found (Debian: apt-get install parallel; "
                            "or `rtigen-campaign exec DIR` for one run after another)")
    args = ["parallel", "--will-cite", "--joblog", os.path.join(d, "joblog"), "-j", str(a.jobs)]
    if a.resume:
        args.append("--resume")
    for s in a.sshlogin or []:
        args += ["--sshlogin", s]
    args += a.parallel_args
    with open(os.path.join(d, "commands.txt")) as cmds:
        rc = subprocess.call(args, stdin=cmds)
    # parallel's status counts the runs that exited non-zero: criteria failures (1)
    # are results; what matters is which runs have no summary
    if rc > 100:
        print("rtigen-campaign: parallel failed (status %d)" % rc, file=sys.stderr)
    return finish(d, "run")


def parse_lines(spec, n):
    if not spec:
        return 1, n
    lo, _, hi = spec.partition("-")
    lo, hi = int(lo), int(hi or lo)
    if not 1 <= lo <= hi:
        raise CampaignError("--lines %s: expected A-B with 1 <= A <= B" % spec)
    return lo, min(hi, n)


def cmd_exec(a):
    """Runs lines A..B of commands.txt one after another, skipping complete runs; logs in
    GNU parallel's joblog format (Seq, Host, Starttime, JobRuntime, Send, Receive,
    Exitval, Signal, Command) to DIR/joblog or the --joblog given."""
    d = os.path.abspath(a.dir)
    plan = read_plan(d)["runs"]
    lo, hi = parse_lines(a.lines, len(plan))
    log_path = a.joblog or os.path.join(d, "joblog")
    new = not os.path.exists(log_path)
    host = os.uname().nodename
    worst = 0
    with open(log_path, "a") as log:
        if new:
            log.write("Seq\tHost\tStarttime\tJobRuntime\tSend\tReceive\tExitval\tSignal\tCommand\n")
        for seq in range(lo, hi + 1):
            run = plan[seq - 1]
            if os.path.exists(os.path.join(d, "runs", run["id"], "summary.json")):
                continue
            t0 = time.time()
            p = subprocess.run(["/bin/sh", "-c", run["command"]])
            rc, sig = (p.returncode, 0) if p.returncode >= 0 else (-1, -p.returncode)
            log.write("%d\t%s\t%.3f\t%.3f\t0\t0\t%d\t%d\t%s\n" % (seq, host, t0, time.time() - t0, rc, sig, run["command"]))
            log.flush()
            worst = max(worst, 2 if rc < 0 or rc >= 2 else 0)
    return worst


def cmd_slurm(a):
    from campaign_slurm import write_sbatch
    d = os.path.abspath(a.dir)
    n = len(read_plan(d)["runs"])
    script, tasks = write_sbatch(d, n, a.runs_per_task, a.max_running, os.path.realpath(__file__),
                                 a.partition, a.time, a.sbatch_arg or [])
    print("rtigen-campaign: %s: %d array tasks of up to %d runs, at most %d at once"
          % (script, tasks, a.runs_per_task, a.max_running))
    if not a.submit:
        print("submit with: sbatch %s" % script)
        return 0
    args = ["sbatch", "--parsable"] + (["--wait"] if a.wait else []) + [script]
    p = subprocess.run(args, stdout=subprocess.PIPE, text=True)
    print("rtigen-campaign: sbatch: job %s (status %d)" % (p.stdout.strip(), p.returncode))
    if p.returncode != 0:
        return 2
    return finish(d, "slurm") if a.wait else 0


def cmd_report(a):
    from campaign_report import write_report
    d = os.path.abspath(a.dir)
    rep = write_report(d, read_plan(d), plots=not a.no_plots)
    s = rep["success"]
    print("rtigen-campaign: %s: %d of %d runs succeeded (%.1f %%, 95 %% interval %.1f-%.1f %%), %d missing"
          % (rep["campaign"], s["succeeded"], s["runs"], 100 * s["rate"], 100 * s["wilson95"][0],
             100 * s["wilson95"][1], len(rep["missing"])))
    print("report: %s" % os.path.join(d, "report", "report.json"))
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtigen-campaign", description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("plan", help="write one rtigen-sim command per run")
    p.add_argument("file")
    p.add_argument("--out", required=True)
    p.add_argument("--sim", help="the rtigen-sim to run (default: RTIGEN_SIM, the build tree's)")
    p.add_argument("--force", action="store_true", help="plan again into a planned folder")
    p = sub.add_parser("run", help="run the plan on GNU parallel")
    p.add_argument("dir")
    p.add_argument("-j", "--jobs", default="100%", help="parallel jobs per host (default: one per core)")
    p.add_argument("--resume", action="store_true", help="skip the runs in DIR/joblog (parallel --resume)")
    p.add_argument("--sshlogin", "-S", action="append",
                   help="hosts for parallel (e.g. ':' this one, '8/user@host'); repeatable; "
                        "DIR and rtigen-sim must be at the same paths there (a shared file system)")
    p = sub.add_parser("exec", help="run the plan (or lines A-B) one run after another")
    p.add_argument("dir")
    p.add_argument("--lines", help="A-B: lines of commands.txt (1-based, inclusive)")
    p.add_argument("--joblog", help="default: DIR/joblog")
    p = sub.add_parser("slurm", help="write (and submit) an sbatch job array")
    p.add_argument("dir")
    p.add_argument("--runs-per-task", type=int, default=10)
    p.add_argument("--max-running", type=int, default=64, help="the array's %%K: tasks at once")
    p.add_argument("--partition")
    p.add_argument("--time", help="per task, e.g. 00:30:00")
    p.add_argument("--sbatch-arg", action="append", help="one more #SBATCH line's option")
    p.add_argument("--submit", action="store_true")
    p.add_argument("--wait", action="store_true", help="with --submit: until the array ends")
    p = sub.add_parser("report", help="gather the summaries into DIR/report/")
    p.add_argument("dir")
    p.add_argument("--no-plots", action="store_true")
    argv = sys.argv[1:] if argv is None else list(argv)
    rest = argv[argv.index("--") + 1:] if "--" in argv else []  # run: more options for parallel
    a = ap.parse_args(argv[:len(argv) - len(rest) - (1 if "--" in argv else 0)])
    a.parallel_args = rest
    if a.cmd == "slurm" and (a.runs_per_task < 1 or a.max_running < 1):
        ap.error("--runs-per-task and --max-running must be >= 1")
    try:
        return {"plan": cmd_plan, "run": cmd_run, "exec": cmd_exec, "slurm": cmd_slurm,
                "report": cmd_report}[a.cmd](a)
    except CampaignError as e:
        print("rtigen-campaign: error: %s" % e, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
