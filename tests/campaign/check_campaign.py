#!/usr/bin/python3
"""A 64-run campaign, for real (ctest label `campaign`):

  check_campaign.py serial|parallel|resume|slurm --campaign FILE --work DIR

serial: plans into DIR/serial, runs commands.txt with sh (the plan's lines as they are,
one after another), reports, and checks the report against the summaries themselves.
parallel: the same plan on GNU parallel (-j 2); resume: on GNU parallel, killed (SIGKILL to
the whole process group) half-way, then `run --resume`; slurm: as a job array on a
single-node Slurm cluster on this machine (scripts/slurm/local-cluster.sh, stopped at the
end whatever happens). Each then checks that every run's summary.json and log.csv equal the
serial run's byte for byte, and that the reports agree.
Needs RTIGEN_SIM (the rtigen-sim to run) and RTIGEN_CAMPAIGN (rtigen-campaign).
"""
import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

CAMPAIGN = os.environ.get("RTIGEN_CAMPAIGN", "rtigen-campaign")
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
SKIP = 77  # ctest SKIP_RETURN_CODE


def fail(msg):
    print("check_campaign: FAIL: " + msg)
    sys.exit(1)


def campaign(*args, check=True):
    p = subprocess.run([CAMPAIGN] + list(args))
    if check and p.returncode != 0:
        fail("rtigen-campaign %s: exit status %d" % (" ".join(args), p.returncode))
    return p.returncode


def plan(args, name):
    d = os.path.join(args.work, name)
    shutil.rmtree(d, ignore_errors=True)
    campaign("plan", args.campaign, "--out", d)
    return d


def load(d):
    with open(os.path.join(d, "report", "report.json")) as f:
        return json.load(f)


def comparable(rep, d):
    """The report without what depends on where and how the runs went (paths, joblogs)."""
    rep = json.loads(json.dumps(rep).replace(d, "DIR"))
    for k in ("cost", "partial_folders"):
        rep.pop(k, None)
    return rep


def read(path):
    with open(path, "rb") as f:
        return f.read()


def check_report_itself(d):
    """The report's figures, counted again from the run folders."""
    rep = load(d)
    plan_runs = json.load(open(os.path.join(d, "plan.json")))["runs"]
    sums = {r["id"]: json.load(open(os.path.join(d, "runs", r["id"], "summary.json"))) for r in plan_runs}
    ok = sorted(i for i, s in sums.items() if s["success"])
    bad = sorted(i for i, s in sums.items() if not s["success"])
    s = rep["success"]
    if (s["runs"], s["succeeded"]) != (len(sums), len(ok)):
        fail("report: %d of %d succeeded, the summaries: %d of %d" % (s["succeeded"], s["runs"], len(ok), len(sums)))
    if not s["wilson95"][0] <= s["rate"] <= s["wilson95"][1] or s["wilson95"][1] - s["wilson95"][0] > 0.3:
        fail("report: Wilson interval %s around %s" % (s["wilson95"], s["rate"]))
    if [f["id"] for f in rep["failing"]] != bad:
        fail("report: failing runs %s, the summaries: %s" % ([f["id"] for f in rep["failing"]], bad))
    for f in rep["failing"]:
        if f["failed_criteria"] != sums[f["id"]]["failed_criteria"]:
            fail("report: run %s's failed criteria differ" % f["id"])
    if not ok or not bad:
        fail("the test campaign should have both outcomes (succeeded %d, failed %d)" % (len(ok), len(bad)))
    for name, bins in rep["success_by_parameter"].items():
        if sum(b["runs"] for b in bins) != len(sums) or sum(b["succeeded"] for b in bins) != len(ok):
            fail("report: the bins of %s do not add up" % name)
    c = rep["metrics"]["clearance_m: obstacle 1 (2 m wide, passed on the left)"]
    mins = [x["min_clearance_m"][0] for x in sums.values() if x["min_clearance_m"][0] is not None]
    if abs(c["min"] - min(mins)) > 0 or c["count"] != len(mins):
        fail("report: clearance to obstacle 1: %s, the summaries: min %s of %d" % (c, min(mins), len(mins)))
    for name in ("histograms.png", "success_by_parameter.png", "parameter_grid.png"):
        if read(os.path.join(d, "report", name))[:4] != b"\x89PNG":
            fail("report: %s is not a PNG" % name)
    print("check_campaign: the report agrees with the %d summaries (%d succeeded)" % (len(sums), len(ok)))


def same_as_serial(args, d):
    ref = os.path.join(args.work, "serial")
    if not os.path.exists(os.path.join(ref, "report", "report.json")):
        fail("no serial reference in %s (the campaign.serial test sets it up)" % ref)
    runs = json.load(open(os.path.join(d, "plan.json")))["runs"]
    for r in runs:
        for f in ("summary.json", "log.csv"):
            a, b = os.path.join(d, "runs", r["id"], f), os.path.join(ref, "runs", r["id"], f)
            if not os.path.exists(a):
                fail("run %s has no %s" % (r["id"], f))
            if read(a) != read(b):
                fail("run %s: %s differs from the serial run's" % (r["id"], f))
    if comparable(load(d), d) != comparable(load(ref), ref):
        fail("the report differs from the serial run's")
    print("check_campaign: %d runs equal to the serial run's, byte for byte; same report" % len(runs))


def serial(args):
    d = plan(args, "serial")
    with open(os.path.join(d, "commands.txt")) as cmds:
        subprocess.run(["/bin/sh"], stdin=cmds)  # exit status: the last run's
    campaign("report", d)
    check_report_itself(d)


def parallel(args):
    d = plan(args, "parallel")
    campaign("run", d, "-j", "2")
    campaign("report", d)
    same_as_serial(args, d)


def kill_session(sid):
    """SIGKILL to every process of the session `sid` (started with start_new_session),
    until none is left: a crash of the whole campaign, runs included."""
    for _ in range(100):
        left = []
        for e in os.listdir("/proc"):
            try:
                if e.isdigit() and os.getsid(int(e)) == sid:
                    with open("/proc/%s/stat" % e) as f:
                        if f.read().rsplit(")", 1)[1].split()[0] != "Z":  # not yet reaped: ended
                            left.append(int(e))
            except OSError:
                pass  # gone meanwhile
        for pid in left:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        if not left:
            return
        time.sleep(0.05)
    fail("the campaign's processes did not end")


def resume(args):
    d = plan(args, "resume")
    n = len(json.load(open(os.path.join(d, "plan.json")))["runs"])
    p = subprocess.Popen([CAMPAIGN, "run", d, "-j", "2"], start_new_session=True)
    done = lambda: [i for i in os.listdir(os.path.join(d, "runs")) if not i.startswith(".")]
    t0 = time.time()
    while len(done()) < n // 2 and p.poll() is None and time.time() - t0 < 600:
        time.sleep(0.05)
    kill_session(p.pid)  # rtigen-campaign, parallel and every run (parallel gives each
    p.wait()             # job a process group of its own: killpg would leave them running)
    before = {i: os.stat(os.path.join(d, "runs", i, "summary.json")).st_ino for i in done()}
    with open(os.path.join(d, "joblog")) as f:
        logged = {int(line.split("\t")[0]) for line in f.readlines()[1:]}
    print("check_campaign: killed with %d of %d runs complete, %d logged" % (len(before), n, len(logged)))
    if not 0 < len(before) < n:
        fail("the kill came too late or too early (%d of %d complete)" % (len(before), n))
    campaign("report", d)
    if len(load(d)["missing"]) != n - len(before):
        fail("the report of the killed campaign misses %d runs, not %d" % (len(load(d)["missing"]), n - len(before)))
    campaign("run", d, "-j", "2", "--resume")
    for i, ino in before.items():  # the runs parallel had logged were not run again
        if int(i) + 1 in logged and os.stat(os.path.join(d, "runs", i, "summary.json")).st_ino != ino:
            fail("run %s was run again after the resume" % i)
    campaign("report", d)
    same_as_serial(args, d)


def free_port_pair():
    """A port p with p and p + 1 free (slurmctld, slurmd)."""
    for _ in range(100):
        with socket.socket() as a:
            a.bind(("", 0))
            p = a.getsockname()[1]
            if p >= 65535:
                continue
            try:
                with socket.socket() as b:
                    b.bind(("", p + 1))
                return p
            except OSError:
                continue
    fail("no two free consecutive ports")


def slurm(args):
    if os.geteuid() != 0 or not shutil.which("slurmctld") or not shutil.which("munged"):
        print("check_campaign: SKIP: needs root and slurm-wlm, munge (scripts/install-deps.sh)")
        return SKIP
    d = plan(args, "slurm")
    # a short state path (munge's socket path must fit 108 bytes) and free ports (another
    # checkout's test may run a cluster at the same time)
    state = tempfile.mkdtemp(prefix="rtigen-slurm-")
    cluster = os.path.join(SOURCE, "scripts", "slurm", "local-cluster.sh")
    env = dict(os.environ, SLURM_CONF=os.path.join(state, "slurm.conf"),
               RTIGEN_SLURM_PORT=str(free_port_pair()))
    ok = False
    try:
        if subprocess.run([cluster, "start", state], env=env).returncode != 0:
            fail("the local Slurm cluster did not start (logs in %s/log)" % state)
        p = subprocess.run([CAMPAIGN, "slurm", d, "--runs-per-task", "8", "--max-running", "2",
                            "--submit", "--wait"], env=env)
        if p.returncode != 0:
            fail("rtigen-campaign slurm: exit status %d (task output in %s/slurm)" % (p.returncode, d))
        ok = True
    finally:
        subprocess.run([cluster, "stop", state], env=env)
        if ok:
            shutil.rmtree(state, ignore_errors=True)
        else:
            print("check_campaign: the cluster's logs: %s/log" % state)
    script = open(os.path.join(d, "slurm.sbatch")).read()
    if "#SBATCH --array=0-7%2" not in script:
        fail("slurm.sbatch: expected --array=0-7%2 (64 runs, 8 per task, 2 at once)")
    logs = [f for f in os.listdir(os.path.join(d, "slurm")) if f.startswith("joblog.")]
    if len(logs) != 8:
        fail("expected 8 task joblogs, found %d" % len(logs))
    campaign("report", d)
    same_as_serial(args, d)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["serial", "parallel", "resume", "slurm"])
    ap.add_argument("--campaign", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    return {"serial": serial, "parallel": parallel, "resume": resume, "slurm": slurm}[args.mode](args) or 0


if __name__ == "__main__":
    sys.exit(main())
