#!/usr/bin/env python3
"""A generated solver's closed loop on an emulated Cortex-M against the host build.

run_loop.py --rtigen RTIGEN --loop pendulum|crane|vehicle --cpu m7|m4
            --precision double|single --work DIR [--json OUT]

Generates the loop's solvers (models/), builds the harness (tests/embedded/loop_*.c)
with them twice, for the host (gcc) and as a bare-metal image for QEMU's MPS2 board
(arm-none-eabi-gcc, newlib-nano's libc and libm, mps2.ld, startup_mps2.c), runs both
(QEMU with -icount shift=0: instructions as virtual time) and compares their logs:
the same statuses, and every number within --rtol relative to max(|value|, 1) (1e-9
by default in double); where the numbers differ by more (the two math libraries round sin, exp, ...
differently, and a closed loop can amplify that) both runs must meet the loop's
acceptance criteria. The image's link map must hold no malloc, free or _sbrk. Prints
and (--json) writes the instructions per prepare and feedback.
"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))

# loop -> (model files, generated C files, prefixes of their units, solvers in log order)
LOOPS = {
    "pendulum": (["pendulum.rti"], ["pendulum_model.c", "pendulum_swingup.c"],
                 ["pendulum", "pendulum_swingup"], ["pendulum_swingup"]),
    "crane": (["crane.rti"], ["crane_model.c", "crane_nmpc.c"], ["crane", "crane_nmpc"],
              ["crane_nmpc"]),
    "vehicle": (["vehicle_nmpc.rti", "vehicle_estimator.rti"],
                ["vehicle_model.c", "vehicle_nmpc.c", "vehicle_mhe_model.c", "vehicle_est.c"],
                ["vehicle", "vehicle_nmpc", "vehicle_mhe", "vehicle_est"],
                ["vehicle_est", "vehicle_nmpc"]),
}
CPUS = {  # board, compiler flags, the precision the FPU has
    "m7": ("mps2-an500", ["-mcpu=cortex-m7", "-mfpu=fpv5-d16", "-mfloat-abi=hard", "-mthumb"]),
    "m4": ("mps2-an386", ["-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-mthumb"]),
}
# the same arithmetic on both: no contraction into fused multiply-adds (the Cortex-M's
# VFMA), which x86-64's baseline gcc does not emit
COMMON = ["-std=c89", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror"]


def run(cmd, both=False, **kw):
    """stdout of cmd (with both: and stderr, where QEMU's semihosting console writes)"""
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s%s" % (r.returncode, " ".join(cmd), r.stdout[-3000:], r.stderr[-3000:]))
    return r.stdout + r.stderr if both else r.stdout


def generate(args, models):
    gen = os.path.join(args.work, "gen")
    os.makedirs(gen, exist_ok=True)
    flags = ["--precision", args.precision]
    for m in models:
        run([args.rtigen, os.path.join(SOURCE, "models", m), "-o", gen, "-q"] + flags)
    return gen, flags


def parse_log(text):
    samples, costs, accept = [], [], None
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "s":
            vals = []
            for h in f[4:]:
                raw = bytes.fromhex(h)
                vals.append(struct.unpack(">d" if len(raw) == 8 else ">f", raw)[0])
            samples.append((int(f[1]), int(f[2]), int(f[3]), vals))
        elif f[0] == "c":
            costs.append((int(f[1]), int(f[2]), int(f[3])))
        elif f[0] == "accept":
            accept = f[1] == "1"
    return samples, costs, accept


def compare(host, target):
    """(statuses equal, largest difference relative to max(|value|, 1), largest absolute one)"""
    if len(host) != len(target):
        return False, float("inf"), float("inf")
    same, rel, ab = True, 0.0, 0.0
    for (k, p, f, hv), (k2, p2, f2, tv) in zip(host, target):
        same = same and (k, p, f) == (k2, p2, f2) and len(hv) == len(tv)
        for a, b in zip(hv, tv):
            d = abs(a - b)
            if d != d:  # NaN
                return False, float("inf"), float("inf")
            ab = max(ab, d)
            rel = max(rel, d / max(abs(a), abs(b), 1.0))  # relative, absolute below 1
    return same, rel, ab


def cost_stats(costs, solvers):
    out = {}
    for j, name in enumerate(solvers):
        mine = costs[j::len(solvers)]
        if not mine:
            continue
        prep = [c[1] for c in mine]
        fb = [c[2] for c in mine]
        rest = lambda v: v[1:] if len(v) > 1 else v
        out[name] = {"prepare_first": prep[0], "prepare_mean": round(sum(rest(prep)) / len(rest(prep))),
                     "prepare_max": max(prep), "feedback_mean": round(sum(rest(fb)) / len(rest(fb))),
                     "feedback_max": max(fb), "samples": len(mine),
                     "prepare_per_sample": prep, "feedback_per_sample": fb}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rtigen", required=True)
    ap.add_argument("--loop", choices=sorted(LOOPS), required=True)
    ap.add_argument("--cpu", choices=sorted(CPUS), default="m7")
    ap.add_argument("--precision", choices=["double", "single"], default="double")
    ap.add_argument("--work", required=True)
    ap.add_argument("--json")
    ap.add_argument("--rtol", type=float)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--timeout", type=float, default=600)
    args = ap.parse_args()
    for tool in ("arm-none-eabi-gcc", args.qemu, "gcc"):
        if shutil.which(tool) is None:
            sys.exit("missing %s (scripts/install-deps.sh installs it)" % tool)
    rtol = args.rtol if args.rtol is not None else (1e-9 if args.precision == "double" else 1e-4)
    models, files, prefixes, solvers = LOOPS[args.loop]
    os.makedirs(args.work, exist_ok=True)
    gen, _ = generate(args, models)
    srcs = [os.path.join(gen, f) for f in files] + [os.path.join(HERE, "loop_%s.c" % args.loop)]
    inc = ["-I" + gen, "-I" + HERE]
    host_exe = os.path.join(args.work, "host_%s" % args.loop)
    run(["gcc"] + COMMON + inc + srcs + [os.path.join(HERE, "platform_host.c"), "-o", host_exe, "-lm"])
    board, cpu_flags = CPUS[args.cpu]
    elf = os.path.join(args.work, "%s_%s_%s.elf" % (args.loop, args.cpu, args.precision))
    mapfile = elf[:-4] + ".map"
    run(["arm-none-eabi-gcc"] + cpu_flags + COMMON + inc + ["-ffunction-sections", "-fdata-sections"] + srcs +
        [os.path.join(HERE, "platform_mps2.c"), os.path.join(HERE, "startup_mps2.c"),
         "-T", os.path.join(HERE, "mps2.ld"), "-nostartfiles", "--specs=nano.specs",
         "-Wl,--gc-sections", "-Wl,-Map=" + mapfile, "-o", elf, "-lm"])
    heap = sorted(set(re.findall(r"\b(_?malloc(?:_r)?|_?free(?:_r)?|_sbrk(?:_r)?)\b", open(mapfile).read())))
    size = run(["arm-none-eabi-size", elf]).splitlines()[-1].split()
    host_out = run([host_exe], timeout=args.timeout)
    target_out = run([args.qemu, "-M", board, "-nographic", "-monitor", "none", "-serial", "none",
                      "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
                      "-kernel", elf], both=True, timeout=args.timeout)
    hs, _, h_accept = parse_log(host_out)
    ts, tc, t_accept = parse_log(target_out)
    same, rel, ab = compare(hs, ts)
    stats = cost_stats(tc, solvers)
    result = {"loop": args.loop, "cpu": args.cpu, "board": board, "precision": args.precision,
              "precision_from": "rtigen --precision",
              "samples": len(ts) // len(solvers), "statuses_equal": same, "max_relative_difference": rel,
              "max_absolute_difference": ab, "rtol": rtol, "host_accepts": h_accept,
              "target_accepts": t_accept, "heap_symbols_in_map": heap,
              "image": {"text": int(size[0]), "data": int(size[1]), "bss": int(size[2])},
              "instructions": stats}
    print(json.dumps(result, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
    problems = []
    if heap:
        problems.append("the image links %s" % ", ".join(heap))
    if len(ts) < 100 * len(solvers) or len(ts) != len(hs):
        problems.append("%d target log lines, %d host ones (at least 100 samples, the same)" % (len(ts), len(hs)))
    if not (same and rel <= rtol):
        # beyond the tolerance (different math libraries): the criteria decide, on both
        if not (h_accept and t_accept):
            problems.append("logs differ (statuses equal: %s, relative %.3g > %.3g) and the criteria "
                            "do not hold on both (host %s, target %s)" % (same, rel, rtol, h_accept, t_accept))
    elif h_accept != t_accept:
        problems.append("the criteria hold on one build only (host %s, target %s)" % (h_accept, t_accept))
    if args.precision == "double" and not t_accept:
        problems.append("the target's closed loop misses its acceptance criteria")
    if problems:
        sys.exit("FAIL: " + "; ".join(problems))
    print("ok: %s on %s (%s), %d samples" % (args.loop, board, args.precision, len(ts) // len(solvers)))


if __name__ == "__main__":
    main()
