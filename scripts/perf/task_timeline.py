#!/usr/bin/env python3
"""A timeline of a generated solver's preparation, task by task, at 1 and 2 threads.

Where a parallel preparation loses its speedup is in the tasks' own times at two
threads against one (data the other core wrote), in the waits and in the idle end of
the region; wall times per call do not tell them apart. This script copies the
generated C of one of rtigen-sim's solvers, wraps each task of the condensing's
rounds (ocp_condense.c: the intervals, round 2's tasks, their spin-waits and the
Cholesky's) in rdtsc events, links an rtigen-sim with it, runs a scenario at each
thread count and prints per task kind the median time per prepare (waits left out),
the waits, and the region's wall time, work, end idle and the worker's arrival.

    scripts/perf/task_timeline.py                 # the vehicle MHE, icy_obstacles
    scripts/perf/task_timeline.py --solver nmpc   # the vehicle NMPC
    scripts/perf/task_timeline.py --gantt         # and each thread's tasks in one prepare
    scripts/perf/task_timeline.py --keep DIR      # and the raw event logs in DIR
    scripts/perf/task_timeline.py --instrument-only OUT.c   # the copy only (a test)

x86-64 only (rdtsc); needs the build tree (`make build`). The tsc rate is measured.
The machine's speed comes and goes: compare the two thread counts of one invocation.
"""
import argparse
import collections
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOLVERS = {  # rtigen-sim's generated solvers: directory in the build tree, prefix
    "mhe": ("runtime/sim/sim_gen_vehicle_mhe", "vehicle_est"),
    "nmpc": ("runtime/sim/sim_gen_vehicle", "vehicle_nmpc"),
}

HEADER = r'''#include <omp.h>
#include <x86intrin.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
/* task timeline (scripts/perf/task_timeline.py): one event per task and thread */
typedef struct { int region, thread, task; unsigned long long t0, t1, wait; } ins_ev;
#define INS_MAX 400000
#define INS_REGIONS 20000
static ins_ev ins_evs[INS_MAX];
static int ins_nev, ins_region;
static unsigned long long ins_reg0[INS_REGIONS], ins_reg1[INS_REGIONS];
static __thread int ins_cur = -99;
static __thread unsigned long long ins_t0, ins_wait;
static void ins_close(void)
{
  int i;
  unsigned long long t = __rdtsc();
  if (ins_cur == -99) return;
#pragma omp atomic capture
  i = ins_nev++;
  if (i < INS_MAX) {
    ins_evs[i].region = ins_region; ins_evs[i].thread = omp_get_thread_num();
    ins_evs[i].task = ins_cur; ins_evs[i].t0 = ins_t0; ins_evs[i].t1 = t; ins_evs[i].wait = ins_wait;
  }
  ins_cur = -99;
}
static void ins_open(int task) { ins_close(); ins_cur = task; ins_t0 = __rdtsc(); ins_wait = 0; }
/* the log's pages touched before the first event: a first touch inside a task is a page
   fault, microseconds in a VM, once every 85 events */
__attribute__((constructor)) static void ins_touch(void) { memset(ins_evs, 0, sizeof ins_evs); }
__attribute__((destructor)) static void ins_dump(void)
{
  int i;
  const char *f = getenv("INS_OUT");
  FILE *o;
  if (!f || !(o = fopen(f, "w"))) return;
  for (i = 0; i < ins_region && i < INS_REGIONS; i++) fprintf(o, "R %d %llu %llu\n", i, ins_reg0[i], ins_reg1[i]);
  for (i = 0; i < ins_nev && i < INS_MAX; i++)
    fprintf(o, "E %d %d %d %llu %llu %llu\n", ins_evs[i].region, ins_evs[i].thread, ins_evs[i].task,
            ins_evs[i].t0, ins_evs[i].t1, ins_evs[i].wait);
  fclose(o);
}
'''

# task codes: 1000 + k interval k; 2000 + 100 kind + index a later task; 3000 the Hessian
# task; 4000 cost-to-go, 4001 free response, 4100 + j Gam column j, 4200 + k stage cost k
CODE = r'''static int ins_code(P_int t)
{
  P_int p = t - PU_EARLY_TASKS, k = 0;
  if (t == 0) return 4000;
  if (t == 1) return 4001;
  if (p < 0) return t < PU_N + 2 ? 4100 + (int)(t - 2) : 4200 + (int)(2 * PU_N + 1 - t);
  if (p == PU_HESSIAN_TASK) return 3000;
  p = P_later_task(p < PU_HESSIAN_TASK ? p : p - 1, &k);
  return 2000 + 100 * (int)p + (int)k;
}
static P_int P_take_next_ins(P_int *next)
{
  P_int t = P_take_next(next);
  if (t < PU_EARLY_TASKS + PU_LATER_TASKS) ins_open(ins_code(t)); else ins_close();
  return t;
}
'''


class Mismatch(Exception):
    pass


def replace_once(s, old, new):
    if old not in s:
        raise Mismatch("the generated C no longer holds:\n" + old)
    return s.replace(old, new, 1)


def instrument(src, prefix):
    P, PU = prefix, prefix.upper()
    s = src
    wait_old = ("static void P_wait_for(P_int *count, P_int n)\n{\n"
                "  while (P_seen(count) < n) {\n    PU_SPIN_PAUSE();\n  }\n}").replace("P_", P + "_").replace("PU_", PU + "_")
    wait_new = ("static void P_wait_for(P_int *count, P_int n)\n{\n  unsigned long long a = __rdtsc();\n"
                "  while (P_seen(count) < n) {\n    PU_SPIN_PAUSE();\n  }\n  ins_wait += __rdtsc() - a;\n}").replace("P_", P + "_").replace("PU_", PU + "_")
    s = replace_once(s, wait_old, wait_new)
    m = re.search(r"static void %s_qp_chol_wait\(%s_qp_workspace \*w, %s_int n\)\n\{\n    %s_int seen;\n"
                  % (P, P, P, P), s)
    if not m:
        raise Mismatch("the QP's Cholesky wait")
    end = s.index("\n}\n", m.end())
    s = s[:m.end()] + "    unsigned long long a = __rdtsc();\n" + s[m.end():end] + \
        "\n    ins_wait += __rdtsc() - a;" + s[end:]
    s = replace_once(s, "  const %s_int k = %s_N - 1 - t;\n" % (P, PU),
                     "  const %s_int k = %s_N - 1 - t;\n  ins_open(1000 + (int)k);\n" % (P, PU))
    rounds = ("static void %s_condense_rounds(%s_solver *s, %s_rounds *r, %s_int slot)\n{\n"
              "  %s_int t;\n" % (P, P, P, P, P))
    code = CODE.replace("PU_", PU + "_").replace("P_", P + "_")
    s = replace_once(s, rounds, code + rounds + "  ins_open(-1);\n  ins_close();\n")
    loop = ("  for (t = P_take_next(&r->next); t < PU_EARLY_TASKS + PU_LATER_TASKS;\n"
            "       t = P_take_next(&r->next)) {").replace("PU_", PU + "_").replace("P_", P + "_")
    s = replace_once(s, loop, loop.replace(P + "_take_next(", P + "_take_next_ins("))
    s = replace_once(s, "  %s_claims_next_epoch(s);\n" % P,
                     "  %s_claims_next_epoch(s);\n  if (ins_region < INS_REGIONS) ins_reg0[ins_region] = __rdtsc();\n" % P)
    mark = "  if (ins_region < INS_REGIONS) ins_reg1[ins_region] = __rdtsc();\n  ins_region++;\n"
    team = "s->team < %s_THREADS_MAX ? s->team : %s_THREADS_MAX" % (PU, PU)
    for tail in ("#pragma omp parallel num_threads(%s)\n    %s_condense_rounds(s, &r, "
                 "omp_get_thread_num());\n" % (team, P),
                 "#endif\n  %s_condense_rounds(s, &r, 0);\n" % P):
        s = replace_once(s, tail, tail + mark)
    return HEADER + s


def kind_names(src, prefix):
    m = re.search(r"enum \{\s*(%s_TASK_[^}]*)\}" % prefix.upper(), src)
    if not m:
        raise Mismatch("the enum of round 2's task kinds")
    return [w.strip()[len(prefix) + 6:].lower() for w in m.group(1).split(",") if w.strip()]


def task_kind(code, kinds):
    if code == -1:
        return "arrival"
    if 1000 <= code < 2000:
        return "interval"
    if 2000 <= code < 3000:
        return kinds[(code - 2000) // 100]
    return {3000: "hessian_task", 4000: "cost_to_go", 4001: "free_response"}.get(
        code, "gam_column" if code < 4200 else "stage_cost")


def task_label(code, kinds):
    """The kind with the task's index (interval k, stage k, column j, part i, ...)."""
    kind = task_kind(code, kinds)
    if code == -1 or code in (3000, 4000, 4001):
        return kind
    return "%s %d" % (kind, code % 100 if code < 4000 else (code - 4000) % 100)


def gantt(path, kinds, rate, skip, threads):
    """Each thread's tasks in the region of median wall time: start, end, work, wait (us
    from the region's start), as text."""
    regions, events = load_events(path)
    keep = sorted(sorted(regions)[skip:], key=lambda r: regions[r][1] - regions[r][0])
    r = keep[len(keep) // 2]
    r0, r1 = regions[r]
    out = ["  %d thread(s), prepare %d (the median's): %.1f us; per thread: task, start, end, "
           "work, wait" % (threads, r, (r1 - r0) / rate)]
    for th in sorted({e[0] for e in events[r]}):
        out.append("    thread %d" % th)
        for _, code, t0, t1, wt in sorted((e for e in events[r] if e[0] == th), key=lambda e: e[2]):
            out.append("      %-16s %7.1f %7.1f %6.1f %5.1f" % (
                task_label(code, kinds), (t0 - r0) / rate, (t1 - r0) / rate,
                (t1 - t0 - wt) / rate, wt / rate))
    return "\n".join(out)


def ninja_commands(build, target):
    out = subprocess.run(["ninja", "-C", build, "-t", "commands", target], check=True,
                         capture_output=True, text=True).stdout
    return out.splitlines()


def build_sim(build, gen_dir, prefix, src_c, out_bin, tmp):
    """rtigen-sim with the instrumented copy in place of the solver's object."""
    lines = ninja_commands(build, "runtime/sim/rtigen-sim")
    orig = os.path.join(os.path.abspath(build), gen_dir, prefix + ".c")
    compile_line = next(l for l in lines if l.rstrip().endswith("-c " + orig))
    args = shlex.split(compile_line)
    obj = args[args.index("-o") + 1]
    args[args.index("-o") + 1] = os.path.join(tmp, "ins.o")
    args[-1] = src_c
    kept = []  # without the dependency file's flags, and C99 for the timeline's code
    for i, x in enumerate(args):
        if x.startswith("-std=") or x == "-MD" or x in ("-MT", "-MF") or \
                (i > 0 and args[i - 1] in ("-MT", "-MF")):
            continue
        kept.append(x)
    subprocess.run(kept + ["-std=gnu99"], check=True, cwd=build)
    link = next(l for l in lines if "-o runtime/sim/rtigen-sim" in l)
    # the archive that holds the solver's object: replace that member in a copy
    archive = None
    for a in shlex.split(link.replace(":", " ").replace("&&", " ")):
        if a.endswith(".a") and os.path.exists(os.path.join(build, a)):
            members = subprocess.run(["ar", "t", os.path.join(build, a)], capture_output=True,
                                     text=True).stdout.split()
            if os.path.basename(obj) in members:
                archive = a
    if archive is None:
        raise Mismatch("no archive of rtigen-sim holds " + obj)
    copy = os.path.join(tmp, os.path.basename(archive))
    subprocess.run(["cp", os.path.join(build, archive), copy], check=True)
    member = os.path.join(tmp, os.path.basename(obj))
    os.replace(os.path.join(tmp, "ins.o"), member)
    subprocess.run(["ar", "r", copy, member], check=True, capture_output=True)
    link = link.replace(": && ", "").replace(" && :", "")
    link = link.replace(" " + archive + " ", " " + copy + " ")
    link = link.replace("-o runtime/sim/rtigen-sim", "-o " + out_bin)
    subprocess.run(link, shell=True, check=True, cwd=build)


def tsc_per_us():
    """The tsc's rate: a C probe that counts it over 0.2 s of the monotonic clock."""
    with tempfile.TemporaryDirectory() as d:
        c = os.path.join(d, "t.c")
        with open(c, "w") as f:
            f.write("#include <stdio.h>\n#include <x86intrin.h>\n#include <time.h>\n"
                    "int main(void){struct timespec a,b;unsigned long long x,y;"
                    "clock_gettime(CLOCK_MONOTONIC,&a);x=__rdtsc();"
                    "do clock_gettime(CLOCK_MONOTONIC,&b);while((b.tv_sec-a.tv_sec)*1e9+(b.tv_nsec-a.tv_nsec)<2e8);"
                    "y=__rdtsc();printf(\"%f\\n\",(y-x)/((b.tv_sec-a.tv_sec)*1e6+(b.tv_nsec-a.tv_nsec)/1e3));return 0;}\n")
        subprocess.run(["cc", "-O2", c, "-o", os.path.join(d, "t")], check=True)
        return float(subprocess.run([os.path.join(d, "t")], capture_output=True, text=True,
                                    check=True).stdout)


def load_events(path):
    """The instrumented run's log: regions (index: tsc at start, end) and per region its
    events (thread, task code, tsc at start, end, tsc spent waiting)."""
    regions, events = {}, collections.defaultdict(list)
    with open(path) as f:
        for line in f:
            p = line.split()
            if p[0] == "R":
                regions[int(p[1])] = (int(p[2]), int(p[3]))
            else:
                events[int(p[1])].append(tuple(int(x) for x in p[2:]))
    return regions, events


def summarise(path, kinds, rate, skip):
    regions, events = load_events(path)
    med = statistics.median
    keep = sorted(regions)[skip:]
    wall, work, waits, idle, arrival = [], [], [], [], []
    per = collections.defaultdict(list)
    per_wait = collections.defaultdict(list)
    for r in keep:
        r0, r1 = regions[r]
        wall.append((r1 - r0) / rate)
        ev = events[r]
        sums, wsum = collections.defaultdict(float), collections.defaultdict(float)
        for th in sorted({e[0] for e in ev}):
            mine = [e for e in ev if e[0] == th]
            idle.append((r1 - max(e[3] for e in mine)) / rate)
        for th, code, t0, t1, wt in ev:
            if code == -1:
                if th > 0:
                    arrival.append((t0 - r0) / rate)
                continue
            k = task_kind(code, kinds)
            sums[k] += (t1 - t0 - wt) / rate
            wsum[k] += wt / rate
        work.append(sum(sums.values()))
        waits.append(sum(wsum.values()))
        for k in sums:
            per[k].append(sums[k])
            per_wait[k].append(wsum[k])
    return {
        "regions": len(keep), "wall": med(wall), "work": med(work), "waits": med(waits),
        "idle": med(idle), "arrival": med(arrival) if arrival else float("nan"),
        "kinds": {k: (med(v), med(per_wait[k])) for k, v in per.items()},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--solver", choices=sorted(SOLVERS), default="mhe")
    ap.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "icy_obstacles.toml"))
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--skip", type=int, default=10, help="first prepares left out (cold)")
    ap.add_argument("--instrument-only", metavar="OUT_C")
    ap.add_argument("--keep", metavar="DIR", help="keep the raw event logs there (tN.txt)")
    ap.add_argument("--gantt", action="store_true",
                    help="also print each thread's tasks in one prepare (the median's)")
    a = ap.parse_args()
    gen_dir, prefix = SOLVERS[a.solver]
    src_path = os.path.join(a.build, gen_dir, prefix + ".c")
    with open(src_path) as f:
        src = f.read()
    try:
        out = instrument(src, prefix)
        kinds = kind_names(src, prefix)
    except Mismatch as e:
        sys.exit("task_timeline.py: %s: %s" % (src_path, e))
    if a.instrument_only:
        with open(a.instrument_only, "w") as f:
            f.write(out)
        return
    with tempfile.TemporaryDirectory() as tmp:
        c = os.path.join(tmp, prefix + "_timeline.c")
        with open(c, "w") as f:
            f.write(out)
        sim = os.path.join(tmp, "rtigen-sim")
        try:
            build_sim(os.path.abspath(a.build), gen_dir, prefix, c, sim, tmp)
        except (Mismatch, StopIteration) as e:
            sys.exit("task_timeline.py: cannot link rtigen-sim from %s's commands: %s" %
                     (a.build, e or "the solver's compile or link line is not there"))
        rate = tsc_per_us()
        res, charts = {}, []
        if a.keep:
            os.makedirs(a.keep, exist_ok=True)
        for t in a.threads:
            log = os.path.join(a.keep or tmp, "t%d.txt" % t)
            env = dict(os.environ, INS_OUT=log)
            subprocess.run([sim, a.scenario, "--out", os.path.join(tmp, "run%d" % t),
                            "--threads", str(t)], check=True, env=env, stdout=subprocess.DEVNULL)
            res[t] = summarise(log, kinds, rate, a.skip)
            if a.gantt:
                charts.append(gantt(log, kinds, rate, a.skip, t))
    print("%s, %s: medians per prepare in us (tsc %.0f per us), %d prepares each" %
          (prefix, os.path.basename(a.scenario), rate, res[a.threads[0]]["regions"]))
    print("  %-13s" % "" + "".join("%11s" % ("%d thr" % t) for t in a.threads))
    for key, label in (("wall", "region"), ("work", "tasks' work"), ("waits", "waits"),
                       ("idle", "end idle/thr"), ("arrival", "worker arrives")):
        print("  %-13s" % label + "".join("%11.1f" % res[t][key] for t in a.threads))
    base = res[a.threads[0]]
    for t in a.threads[1:]:
        print("  at %d threads: speedup of the region %.3f, work %.3fx" %
              (t, base["wall"] / res[t]["wall"], res[t]["work"] / base["work"]))
    print("  %-13s" % "task kind" + "".join("%11s" % ("%d thr" % t) for t in a.threads) +
          "   (work; waits at the last count)")
    last = a.threads[-1]
    for k in sorted(base["kinds"], key=lambda k: -base["kinds"][k][0]):
        print("  %-13s" % k + "".join("%11.1f" % res[t]["kinds"].get(k, (0, 0))[0]
                                      for t in a.threads) +
              "   %5.1f" % res[last]["kinds"].get(k, (0, 0))[1])
    for chart in charts:
        print(chart)


if __name__ == "__main__":
    main()
