#!/usr/bin/env python3
"""The cost of the convexified gear: instructions per prepare (and feedback) of the
powertrain NMPC of models/vehicle_powertrain.rti against the same OCP with the gear fixed
(tests/gears/powertrain_fixed.rti), x86-64 gcc -O2, counted by callgrind.

  bench_powertrain.py RTIGEN WORK_DIR [SAMPLES]

Each solver runs bench_loop.c under callgrind with SAMPLES samples and with 1, collecting
only inside <p>_prepare (then <p>_feedback); the difference over SAMPLES - 1 is the mean
per call after the cold first one.
"""
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
SOLVERS = [  # (file, solver, model, has the integer control)
    (os.path.join(TOP, "models", "vehicle_powertrain.rti"), "powertrain_nmpc", "vehicle_powertrain", 1),
    (os.path.join(HERE, "powertrain_fixed.rti"), "powertrain_fixed_nmpc", "vehicle_powertrain_fixed", 0),
]


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def instructions(exe, function, work):
    out = os.path.join(work, os.path.basename(exe) + "." + function + ".callgrind")
    run(["valgrind", "-q", "--tool=callgrind", "--callgrind-out-file=" + out,
         "--toggle-collect=" + function, exe])
    for line in open(out):
        m = re.match(r"(?:summary|totals):\s+(\d+)", line)
        if m:
            return int(m.group(1))
    raise RuntimeError("no total in " + out)


def main():
    rtigen, work = sys.argv[1], sys.argv[2]
    samples = int(sys.argv[3]) if len(sys.argv) > 3 else 20
    os.makedirs(work, exist_ok=True)
    per = {}
    for rti, solver, model, integer in SOLVERS:
        gen = os.path.join(work, solver)
        run([rtigen, rti, "-o", gen, "-q"])
        counts = {}
        for k in (samples, 1):
            exe = os.path.join(work, "%s_%d" % (solver, k))
            run(["gcc", "-std=c89", "-O2", "-DSAMPLES=%d" % k, "-DSOLVER=%s" % solver,
                 "-DSOLVERU=%s" % solver.upper(), "-DHAS_INTEGER=%d" % integer,
                 '-DSOLVER_HEADER="%s.h"' % solver, '-DSOLVER_INTERNAL="%s_internal.h"' % solver,
                 "-I" + gen, os.path.join(HERE, "bench_loop.c"), os.path.join(gen, solver + ".c"),
                 os.path.join(gen, model + "_integrator.c"), os.path.join(gen, model + "_model.c"),
                 "-o", exe, "-lm"])
            counts[k] = {f: instructions(exe, "%s_%s" % (solver, f), work) for f in ("prepare", "feedback")}
        per[solver] = {f: (counts[samples][f] - counts[1][f]) / (samples - 1) for f in ("prepare", "feedback")}
    conv, fixed = per["powertrain_nmpc"], per["powertrain_fixed_nmpc"]
    for f in ("prepare", "feedback"):
        print("%-8s per call: convexified gear %10.0f, fixed gear %10.0f instructions: x %.2f" %
              (f, conv[f], fixed[f], conv[f] / fixed[f]))
    if not all(v > 0 for p in per.values() for v in p.values()):
        sys.exit("a count is not positive: %s" % per)


if __name__ == "__main__":
    main()
