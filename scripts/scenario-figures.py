#!/usr/bin/python3
"""The paper's scenario's figures over several noise seeds, as the README's table.

  scripts/scenario-figures.py [--seeds N] [--build DIR] [--out DIR] [--scenario FILE]
                              [--reuse]

Runs `rtigen-sim SCENARIO --out OUT/sK --seed K -q` for K = 1..N (default 20; about 2 s
each), reads each OUT/sK/summary.json and prints a Markdown table: each figure at seed 1
and its range over the seeds. --reuse reads the summaries already in OUT without running
the simulator. Exit status 1 when a run fails its scenario's success criteria.
"""
import argparse
import json
import math
import os
import subprocess
import sys


def run_seeds(args):
    sim = os.path.join(args.build, "runtime", "sim", "rtigen-sim")
    if not args.reuse and not os.access(sim, os.X_OK):
        sys.exit(f"{sim} is missing: run `make build` first")
    summaries = []
    for seed in range(1, args.seeds + 1):
        out = os.path.join(args.out, f"s{seed}")
        if not args.reuse:
            # rtigen-sim exits non-zero when a success criterion fails; the summary says which
            subprocess.run([sim, args.scenario, "--out", out, "--seed", str(seed), "-q"],
                           check=False, stdout=subprocess.DEVNULL)
        path = os.path.join(out, "summary.json")
        if not os.path.exists(path):
            sys.exit(f"{path} is missing: the run of seed {seed} wrote no summary")
        with open(path) as f:
            summaries.append(json.load(f))
    return summaries


def mu_segments(summary):
    """The friction estimate's segments (before and after the jump), or []."""
    for est in summary.get("estimation") or []:
        if est.get("name") == "mu":
            return est["segments"]
    return []


def figures(summary):
    """Name -> value (None where the run has no such figure) of one run."""
    f = {}
    clear = summary.get("min_clearance_m") or []
    for i, c in enumerate(clear):
        f[f"min clearance, obstacle {i + 1} [m]"] = c
    f["max stage-0 slack [m]"] = summary.get("max_slack_m") or 0.0
    seg = mu_segments(summary)
    if seg:
        f["μ RMS error before the jump"] = seg[0].get("rms_error")
    f["μ within 0.05 of its new value after the jump [m]"] = summary.get("mu_settle_distance_m")
    if len(seg) > 1:
        f["μ RMS error after it settled"] = seg[1].get("rms_error_after_settling")
    for group, v in (summary.get("rms_estimation_error") or {}).items():
        if not group.startswith("friction"):
            f[f"RMS estimation error, {group}"] = v.get("rms")
    return f


def fmt(v):
    """Three significant digits; exponents without padding (8.90e-4)."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if v == 0:
        return "0"
    if abs(v) >= 1e-3:
        return f"{v:#.3g}"
    m, e = f"{v:.2e}".split("e")
    return f"{m}e{int(e)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default=os.path.join("out", "scenario-figures"))
    ap.add_argument("--scenario", default=os.path.join("scenarios", "icy_obstacles.toml"))
    ap.add_argument("--reuse", action="store_true")
    args = ap.parse_args()
    if args.seeds < 1:
        sys.exit("--seeds must be at least 1")
    runs = run_seeds(args)
    per_run = [figures(s) for s in runs]
    ok = sum(1 for s in runs if s.get("success"))
    print(f"{os.path.basename(args.scenario)}, seeds 1–{len(runs)}\n")
    print("| figure | seed 1 | over the seeds |")
    print("|---|---|---|")
    print(f"| success (both obstacles cleared, μ settled) | {'yes' if runs[0].get('success') else 'no'}"
          f" | {ok} of {len(runs)} |")
    for name in per_run[0]:
        vals = [r.get(name) for r in per_run if r.get(name) is not None]
        span = f"{fmt(min(vals))}–{fmt(max(vals))}" if vals else "—"
        print(f"| {name} | {fmt(per_run[0][name])} | {span} |")
    return 0 if ok == len(runs) else 1


if __name__ == "__main__":
    sys.exit(main())
