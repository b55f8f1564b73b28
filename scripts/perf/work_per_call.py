#!/usr/bin/env python3
"""The work (instructions executed) of every prepare and feedback call of a benchmark.

Wall-clock percentiles on a shared machine mix the solver's own tail with the host's
(preemption, other guests, frequency). The instruction count of a call is deterministic:
its tail is the solver's. The benchmarks (tests/ocp/bench_common.hpp) dump callgrind's
counters after every prepare and every feedback (client requests, no-ops outside
valgrind); this runs one under callgrind and reads the dumps.

    work_per_call.py [--json OUT] [--top K] -- BENCH [ARGS...]
    e.g. work_per_call.py -- build/tests/ocp/bench_rti /dev/null --only pendulum_swingup

Prints, per phase: median, p90, p99, p99.9, max, max / median of the instructions per
call, and for the calls of most work the functions (self cost) that did more than in the
median call: where the tail's work goes.
"""
import argparse
import collections
import json
import math
import os
import re
import subprocess
import sys
import tempfile


def parse(path):
    """[(phase, {function: self instructions})] in call order."""
    calls, names = [], {}
    phase, costs, fn, skip = None, None, None, False
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith("part:"):
                if costs is not None and phase:
                    calls.append((phase, costs))
                phase, costs, fn, skip = None, collections.Counter(), None, False
            elif line.startswith("desc: Trigger: Client Request:"):
                phase = line.split(":", 3)[3].strip()
            elif line.startswith(("cfn=", "cfi=", "cfl=")):
                m = re.match(r"cf[nil]=\((\d+)\) (.*)", line.strip())
                if m and line.startswith("cfn="):
                    names[m.group(1)] = m.group(2)  # a name's first use may be a call's
            elif line.startswith("fn="):
                m = re.match(r"fn=\((\d+)\)(?: (.*))?", line.strip())
                if m:
                    if m.group(2):
                        names[m.group(1)] = m.group(2)
                    fn = names.get(m.group(1), m.group(1))
                else:
                    fn = line[3:].strip()
            elif line.startswith("calls="):
                skip = True  # the next cost line is the call's inclusive cost
            elif costs is not None and line[:1] != "" and (line[0].isdigit() or line[0] in "+-*"):
                if skip:
                    skip = False
                    continue
                parts = line.split()
                if len(parts) >= 2 and fn is not None and parts[1].isdigit():
                    costs[fn] += int(parts[1])
    if costs is not None and phase:
        calls.append((phase, costs))
    return calls


def quantile(sorted_values, q):
    """Nearest rank, as the benchmarks' own."""
    r = max(1, min(len(sorted_values), math.ceil(q * len(sorted_values) - 1e-9)))
    return sorted_values[r - 1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--top", type=int, default=3, help="calls of most work to break down per phase")
    ap.add_argument("--keep", help="keep callgrind's output in this file")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd:
        ap.error("no benchmark command given")
    out = a.keep or tempfile.mktemp(prefix="work_per_call.", suffix=".cg")
    vg = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "--combine-dumps=yes",
          "--dump-line=no", "--compress-pos=no"]
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"))
    subprocess.run(vg + cmd, check=True, env=env, stdout=sys.stderr)
    calls = parse(out)
    if not a.keep:
        os.remove(out)
    report = {}
    for phase in sorted({p for p, _ in calls}):
        idx = [i for i, (p, _) in enumerate(calls) if p == phase]
        work = [sum(calls[i][1].values()) for i in idx]
        s = sorted(work)
        med = quantile(s, 0.5)
        r = {"calls": len(work), "median": med, "p90": quantile(s, 0.9), "p99": quantile(s, 0.99),
             "p99.9": quantile(s, 0.999), "max": s[-1], "max_over_median": s[-1] / med if med else 0,
             "p99.9_over_median": quantile(s, 0.999) / med if med else 0}
        print("%-9s %5d calls: instructions median %d, p90 %d, p99 %d, p99.9 %d, max %d "
              "(p99.9/median %.2f, max/median %.2f)" % (phase, len(work), med, r["p90"], r["p99"],
                                                       r["p99.9"], r["max"], r["p99.9_over_median"],
                                                       r["max_over_median"]))
        median_call = calls[idx[min(range(len(work)), key=lambda j: abs(work[j] - med))]][1]
        worst = sorted(range(len(work)), key=lambda j: -work[j])[:a.top]
        r["worst"] = []
        for j in worst:
            c = calls[idx[j]][1]
            extra = sorted(((c[f] - median_call.get(f, 0), f) for f in c), reverse=True)[:5]
            r["worst"].append({"call": j, "instructions": work[j],
                               "more_than_median": {f: d for d, f in extra if d > 0}})
            print("  call %d: %d (%.2fx); more than the median call in: %s" % (
                j, work[j], work[j] / med if med else 0,
                ", ".join("%s +%d" % (f, d) for d, f in extra if d > 0)))
        r["sequence"] = work
        report[phase] = r
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
