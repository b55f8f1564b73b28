#!/usr/bin/env python3
"""The generated solvers' footprint on a Cortex-M7, and their RAM as the generator states it.

footprint.py --rtigen RTIGEN --work DIR [--json OUT] [--memory-only]

1. Generates every model in models/ in double and in single precision
   (rtigen --precision) and checks, for each solver header, that <PREFIX>_MEMORY_BYTES
   equals sizeof(<prefix>_solver) at compile time: host gcc and arm-none-eabi-gcc
   (Cortex-M7), and that report.json states the same size for the Cortex-M.
2. Compiles the solvers of FOOTPRINT for the Cortex-M7 (-O2, -mfpu=fpv5-d16) with
   -fstack-usage and -fcallgraph-info=su, and measures .text/.data/.bss of each
   (arm-none-eabi-size) and the worst-case stack of its prepare, feedback and shift:
   each function's own frame (the .ci graph's, the same as the .su file's) plus the
   deepest chain of calls below it. The call graph must be acyclic (no recursion) and
   every frame static; calls out of the unit (libm) are listed, as the bound holds up
   to their stack.
Writes the figures to OUT (the bench JSON, build/bench_footprint.json). --memory-only:
the first part alone (a quick test).
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
FOOTPRINT = ["pendulum_swingup", "crane_nmpc", "crane_nmpc50", "crane_limited", "vehicle_nmpc", "vehicle_est",
             "cart_nmpc", "cart_mhe"]
M7 = ["-mcpu=cortex-m7", "-mfpu=fpv5-d16", "-mfloat-abi=hard", "-mthumb"]
ENTRIES = ["prepare", "feedback", "shift"]


def run(cmd, cwd=None):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd)
    if r.returncode != 0:
        sys.exit("failed: %s\n%s%s" % (" ".join(cmd), r.stdout[-3000:], r.stderr[-3000:]))
    return r.stdout


def check_memory_bytes(gen, header, prefix, work, report):
    """MEMORY_BYTES == sizeof on the host and the Cortex-M7 (the report's figure there)"""
    up = prefix.upper()
    src = os.path.join(work, "memory_%s.c" % prefix)
    with open(src, "w") as f:
        f.write('#include "%s"\n' % os.path.basename(header))
        f.write("typedef char %s_memory_bytes_is_sizeof[%s_MEMORY_BYTES == sizeof(%s_solver) ? 1 : -1];\n"
                % (prefix, up, prefix))
        f.write("typedef char %s_report_is_sizeof[sizeof(void *) != 4 || %dUL == sizeof(%s_solver) ? 1 : -1];\n"
                % (prefix, report["memory"]["bytes"]["ilp32"], prefix))
    for cc, flags in (("gcc", []), ("arm-none-eabi-gcc", M7)):
        run([cc] + flags + ["-std=c89", "-I" + gen, "-fsyntax-only", src])


def callgraph(ci_text):
    """{function: (own stack bytes, qualifier)}, {function: set of callees}"""
    nodes, edges = {}, {}
    for m in re.finditer(r'node: \{ title: "([^"]+)" label: "([^"]*)"', ci_text):
        name, label = m.group(1), m.group(2)
        s = re.search(r"(\d+) bytes \(([a-z,]+)\)", label)
        nodes[name] = (int(s.group(1)), s.group(2)) if s else (None, "external")
    for m in re.finditer(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', ci_text):
        edges.setdefault(m.group(1), set()).add(m.group(2))
    return nodes, edges


def worst_stack(root, nodes, edges):
    """(bytes, the deepest chain, the external functions reached); exits on recursion"""
    memo, externals = {}, set()

    def visit(f, path):
        if f in path:
            sys.exit("recursion: " + " -> ".join(path + [f]))
        if f in memo:
            return memo[f]
        own, kind = nodes.get(f, (None, "external"))
        if own is None:
            externals.add(f)
            memo[f] = (0, [f])
            return memo[f]
        if kind != "static":
            sys.exit("%s: stack frame %s (%s), not static" % (f, own, kind))
        best = (0, [])
        for g in sorted(edges.get(f, ())):
            best = max(best, visit(g, path + [f]), key=lambda b: b[0])
        memo[f] = (own + best[0], [f] + best[1])
        return memo[f]

    total, chain = visit(root, [])
    return total, chain, sorted(externals)


def footprint(gen, prefix, work):
    src = os.path.join(gen, prefix + ".c")
    obj = os.path.join(work, prefix + ".o")
    run(["arm-none-eabi-gcc"] + M7 + ["-std=c89", "-O2", "-fstack-usage", "-fcallgraph-info=su", "-I" + gen, "-c",
                                       src, "-o", obj], cwd=work)
    text, data, bss = (int(v) for v in run(["arm-none-eabi-size", obj]).splitlines()[-1].split()[:3])
    ci = open(os.path.join(work, prefix + ".ci")).read()
    nodes, edges = callgraph(ci)
    su = {}  # the .su file's frames, which the graph's must match
    for line in open(os.path.join(work, prefix + ".su")):
        loc, size, kind = line.rsplit("\t", 2)
        su[loc.rsplit(":", 1)[-1]] = int(size)
    for name, (own, _) in nodes.items():
        if own is not None and su.get(name, own) != own:
            sys.exit("%s: .ci says %d bytes, .su %d" % (name, own, su[name]))
    stack = {}
    for e in ENTRIES:
        total, chain, ext = worst_stack("%s_%s" % (prefix, e), nodes, edges)
        # static functions are named file:function in the graph
        stack[e] = {"bytes": total, "deepest": [f.rsplit(":", 1)[-1] for f in chain], "calls_out": ext}
    return {"text": text, "data": data, "bss": bss, "stack": stack}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rtigen", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--json")
    ap.add_argument("--memory-only", action="store_true")
    ap.add_argument("--ram-budget", action="append", default=[],
                    help="NAME[+NAME...]=DOUBLE:SINGLE: the solvers' structs together on a "
                         "Cortex-M take at most that many bytes in each precision")
    args = ap.parse_args()
    out = {"cortex_m7": {}, "memory_bytes_checked": []}
    # (solver, precision) -> its report, the folder of its generated files
    reports, dirs = {}, {}
    for m in sorted(glob.glob(os.path.join(SOURCE, "models", "*.rti"))):
        for prec in ("double", "single"):
            d = os.path.join(args.work, os.path.basename(m)[:-4] + "_" + prec)
            run([args.rtigen, m, "-o", d, "-q", "--precision", prec])
            for s in json.load(open(os.path.join(d, "report.json"))).get("solvers", []):
                if s["memory"]["precision"] != prec:
                    sys.exit("%s: report.json states %s, generated in %s" % (s["name"], s["memory"]["precision"], prec))
                reports[s["name"], prec], dirs[s["name"], prec] = s, d
    for key in sorted(reports):
        name = key[0]
        check_memory_bytes(dirs[key], os.path.join(dirs[key], name + ".h"), name, args.work, reports[key])
        out["memory_bytes_checked"].append("%s (%s)" % key)
    for name in [] if args.memory_only else FOOTPRINT:
        if (name, "double") not in reports:
            sys.exit("no solver %s in models/" % name)
        f = footprint(dirs[name, "double"], name, args.work)
        f["ram_bytes"] = reports[name, "double"]["memory"]["bytes"]["ilp32"]
        f["ram_bytes_single"] = reports[name, "single"]["memory"]["bytes"]["ilp32"]
        f["ram_members"] = reports[name, "double"]["memory"]["members_ilp32"]
        out["cortex_m7"][name] = f
        print("%-16s .text %7d .data %4d .bss %4d  RAM (struct) %8d (single %8d)  stack: prepare %5d feedback %5d shift %5d"
              % (name, f["text"], f["data"], f["bss"], f["ram_bytes"], f["ram_bytes_single"],
                 f["stack"]["prepare"]["bytes"], f["stack"]["feedback"]["bytes"], f["stack"]["shift"]["bytes"]))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)
    print("MEMORY_BYTES == sizeof (host, Cortex-M7): %d solvers and precisions" % len(out["memory_bytes_checked"]))
    check_budgets(args.ram_budget, reports)


def check_budgets(budgets, reports):
    """each NAME+...=DOUBLE:SINGLE: the solvers' Cortex-M struct sizes added up, within it;
    over it, the largest members say where the bytes went"""
    over = False
    for b in budgets:
        names, limits = b.split("=")
        for prec, limit in zip(("double", "single"), (int(v) for v in limits.split(":"))):
            total = sum(reports[n, prec]["memory"]["bytes"]["ilp32"] for n in names.split("+"))
            print("RAM %s in %s: %d bytes (budget %d)" % (names, prec, total, limit))
            if total > limit:
                over = True
                for n in names.split("+"):
                    top = reports[n, prec]["memory"]["members_ilp32"][:6]
                    print("  %s: %s" % (n, ", ".join("%s %d" % (m["member"], m["bytes"]) for m in top)))
    if over:
        sys.exit("over the RAM budget")


if __name__ == "__main__":
    main()
