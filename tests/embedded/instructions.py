#!/usr/bin/env python3
"""Instructions per prepare and feedback: x86-64 at -O2 and -O3 (callgrind) beside the
Cortex-M7's in double and the Cortex-M4F's in single (QEMU -icount), for the closed
loops of run_loop.py.

instructions.py --rtigen RTIGEN --work DIR [--json OUT] [--qemu-json-dir DIR]
                [--loop L]... [--samples K]

The host counts: the loop's harness built at each level (gcc, no -march) and run under
callgrind with K samples and with 1; a function's inclusive count of the first run
less that of the second, over K - 1, is its mean per call after the first (the first
prepare builds everything from a cold start). The ARM counts (the mean over the same
samples) come from run_loop.py's JSON (bench_qemu_<loop>_m7_double.json and
bench_qemu_<loop>_m4_single.json in --qemu-json-dir, as the embedded tests write them),
or from a run of it when one is missing. bench_rti and bench_vehicle read --json's
rows (their --instructions) and print the rows of the solvers they time.
"""
import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run_loop  # noqa: E402  (the loops' tables and generation)


def inclusive(outfile, functions):
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", outfile],
                          stdout=subprocess.PIPE, text=True, check=True).stdout
    got = {}
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+)\s+(?:\([^)]*\)\s+)?\S*?:?(\w+)\s*(?:\[|$)", line)
        if m and m.group(2) in functions:
            got[m.group(2)] = int(m.group(1).replace(",", ""))
    return got


def host_counts(args, loop, level, gen, defs):
    models, files, prefixes, solvers = run_loop.LOOPS[loop]
    functions = ["%s_%s" % (s, e) for s in solvers for e in ("prepare", "feedback")]
    srcs = [os.path.join(gen, f) for f in files] + [os.path.join(HERE, "loop_%s.c" % loop),
                                                     os.path.join(HERE, "platform_host.c")]
    counts = {}
    for samples in (args.samples, 1):
        exe = os.path.join(args.work, "%s_%s_%d" % (loop, level, samples))
        run_loop.run(["gcc", "-std=c89", "-" + level, "-g", "-DSAMPLES=%d" % samples, "-I" + gen, "-I" + HERE] +
                     defs + srcs + ["-o", exe, "-lm"])
        out = exe + ".callgrind"
        subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, exe],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        counts[samples] = inclusive(out, functions)
    return {f: round((counts[args.samples].get(f, 0) - counts[1].get(f, 0)) / (args.samples - 1))
            for f in functions}


def arm_counts(args, loop, cpu, precision):
    """solver -> call -> the mean over the samples the host counts cover (2 .. K); {} when
    run_loop.py writes no JSON"""
    path = os.path.join(args.qemu_json_dir or args.work, "bench_qemu_%s_%s_%s.json" % (loop, cpu, precision))
    # a JSON older than the generator holds another generator's code: run the loop again
    fresh = (os.path.exists(path) and os.path.getmtime(path) >= os.path.getmtime(args.rtigen) and
             all("prepare_per_sample" in v for v in json.load(open(path))["instructions"].values()))
    if not fresh:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        # not check=True: a single-precision loop that misses its criteria still writes
        # its counts (its embedded test is what fails on that)
        subprocess.run([sys.executable, os.path.join(HERE, "run_loop.py"), "--rtigen", args.rtigen, "--loop", loop,
                        "--cpu", cpu, "--precision", precision,
                        "--work", os.path.join(args.work, "qemu_%s_%s_%s" % (loop, cpu, precision)), "--json", path],
                       stdout=subprocess.DEVNULL)
    if not os.path.exists(path):
        print("no Cortex-%s %s counts for %s: run_loop.py wrote no %s" % (cpu.upper(), precision, loop, path))
        return {}
    out = {}
    for solver, v in json.load(open(path))["instructions"].items():
        out[solver] = {e: round(sum(v[e + "_per_sample"][1:args.samples]) / (args.samples - 1))
                       for e in ("prepare", "feedback")}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rtigen", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--json")
    ap.add_argument("--qemu-json-dir")
    ap.add_argument("--loop", action="append")
    ap.add_argument("--samples", type=int, default=11)
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    rows = []
    for loop in args.loop or ["pendulum", "crane", "vehicle"]:
        ns = argparse.Namespace(rtigen=args.rtigen, work=os.path.join(args.work, loop), precision="double")
        os.makedirs(ns.work, exist_ok=True)
        gen, _ = run_loop.generate(ns, run_loop.LOOPS[loop][0])
        o2 = host_counts(args, loop, "O2", gen, [])
        o3 = host_counts(args, loop, "O3", gen, [])
        m7 = arm_counts(args, loop, "m7", "double")
        m4 = arm_counts(args, loop, "m4", "single")
        for s in run_loop.LOOPS[loop][3]:
            for e in ("prepare", "feedback"):
                f = "%s_%s" % (s, e)
                rows.append({"solver": s, "call": e, "x86_O2": o2[f], "x86_O3": o3[f],
                             "O2_over_O3": round(o2[f] / o3[f], 2) if o3[f] else None,
                             "cortex_m7": m7.get(s, {}).get(e), "cortex_m4f_single": m4.get(s, {}).get(e)})
    print("instructions per call, mean over samples 2 .. %d: x86-64 gcc -O2 / -O3 (callgrind), "
          "Cortex-M7 double and Cortex-M4F single, -O2 (QEMU)" % args.samples)
    print("%-18s %-9s %12s %12s %7s %12s %12s" % ("solver", "call", "x86 -O2", "x86 -O3", "O2/O3", "Cortex-M7",
                                                  "M4F single"))
    for r in rows:
        ratio = "-" if r["O2_over_O3"] is None else "%.2f" % r["O2_over_O3"]
        print("%-18s %-9s %12d %12d %7s %12s %12s" % (r["solver"], r["call"], r["x86_O2"], r["x86_O3"], ratio,
                                                     r["cortex_m7"], r["cortex_m4f_single"]))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"samples": [2, args.samples], "instructions": rows}, fh, indent=2)


if __name__ == "__main__":
    main()
