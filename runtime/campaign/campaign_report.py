"""A campaign's report: every run's summary.json gathered into one answer.

report.json: the success rate with its Wilson 95 % interval; the failures by criterion;
the distributions of the clearance to each obstacle, the distance the friction estimate
takes to settle after the jump, the RMS estimation errors per group and the slack; the
solvers' timing over the runs (when recorded); each run's wall time from the joblogs;
the success rate over each varied parameter; the failing and the closest runs with their
exact commands. Figures: campaign_plots.py.
"""
import glob
import json
import math
import os
import re
from collections import Counter


def wilson(k, n, z=1.959963984540054):
    """The Wilson score interval of a proportion k/n (95 % by default)."""
    if n == 0:
        return [0.0, 1.0]
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z / d * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # exactly 0 / 1 at k = 0 / n (the formula gives them up to rounding)
    return [0.0 if k == 0 else max(0.0, c - h), 1.0 if k == n else min(1.0, c + h)]


def quantiles(values):
    """count, mean and the order statistics (linear interpolation) of the finite values."""
    v = sorted(x for x in values if x is not None and math.isfinite(x))
    out = {"count": len(v)}
    if not v:
        return out

    def q(p):
        i = p * (len(v) - 1)
        lo = int(math.floor(i))
        return v[lo] + (v[min(lo + 1, len(v) - 1)] - v[lo]) * (i - lo)
    out.update({"mean": sum(v) / len(v), "min": v[0], "p5": q(0.05), "p25": q(0.25),
                "median": q(0.5), "p75": q(0.75), "p95": q(0.95), "p99": q(0.99), "max": v[-1]})
    return out


def criterion_kind(text):
    """A failed criterion's kind: its name, numbers left out ("mu settles after the jump at #")."""
    name = text.split(": ", 1)[0]
    return re.sub(r"-?\d+(\.\d+)?(e-?\d+)?", "#", name)


def load_runs(d, plan):
    runs = []
    for r in plan["runs"]:
        path = os.path.join(d, "runs", r["id"], "summary.json")
        s = None
        if os.path.exists(path):
            with open(path) as f:
                s = json.load(f)
        runs.append(dict(r, summary=s))
    return runs


def read_joblogs(d):
    """Per command-line number, the last joblog entry (GNU parallel's, or exec's)."""
    by_seq = {}
    for path in [os.path.join(d, "joblog")] + sorted(glob.glob(os.path.join(d, "slurm", "joblog.*"))):
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for line in f:
                p = line.rstrip("\n").split("\t")
                if len(p) < 9 or p[0] == "Seq":
                    continue
                by_seq[int(p[0])] = {"host": p[1], "start": float(p[2]), "runtime": float(p[3]),
                                     "exit": int(p[6]), "signal": int(p[7])}
    return by_seq


def cost(d, runs):
    log = read_joblogs(d)
    done = [log[i + 1] for i, r in enumerate(runs) if r["summary"] is not None and i + 1 in log]
    if not done:
        return {"runs_logged": 0}
    span = max(e["start"] + e["runtime"] for e in done) - min(e["start"] for e in done)
    total = sum(e["runtime"] for e in done)
    return {"runs_logged": len(done), "run_wall_time_s": quantiles([e["runtime"] for e in done]),
            "sum_of_run_times_s": total, "campaign_wall_time_s": span,
            "hosts": sorted({e["host"] for e in done}),
            "note": "from the joblogs: a resumed campaign's span counts the pause"}


def metric_table(done):
    """Distributions over the completed runs (per obstacle, per estimate group)."""
    m = {}
    names = done[0]["summary"].get("obstacle_names", []) if done else []
    for o, name in enumerate(names):
        vals = [r["summary"]["min_clearance_m"][o] for r in done]
        m["clearance_m: " + name] = dict(quantiles(vals), never_reached=sum(v is None for v in vals))
    if done and "mu_settle_distance_m" in done[0]["summary"]:
        vals = [r["summary"]["mu_settle_distance_m"] for r in done]
        m["mu_settle_distance_m"] = dict(quantiles(vals), never_settled=sum(v is None for v in vals))
    for g in (done[0]["summary"].get("rms_estimation_error", {}) if done else {}):
        m["rms_estimation_error: " + g] = quantiles(
            [r["summary"]["rms_estimation_error"].get(g, {}).get("rms") for r in done])
    m["max_slack_m"] = quantiles([r["summary"].get("max_slack_m") for r in done])
    return m


def timing_table(done):
    """Per solver phase: the distribution over the runs of each run's median, p99, max [us]."""
    keys = sorted({k for r in done for k in r["summary"].get("timing", {})})
    return {k: {stat: quantiles([r["summary"]["timing"][k][stat] for r in done if k in r["summary"].get("timing", {})])
                for stat in ("median", "p99", "max")} for k in keys}


def solver_statuses(done):
    """Per solver and phase, each status: in how many runs it occurred (and how many of
    those failed their criteria): where a run's trouble started."""
    out = {}
    for r in done:
        for who, c in r["summary"].get("status_counts", {}).items():
            for key, phase in (("prepare_status", "prepare"), ("status", "feedback")):
                for st in c.get(key, {}):
                    e = out.setdefault(who, {}).setdefault(phase, {}).setdefault(st, [0, 0])
                    e[0] += 1
                    e[1] += 0 if r["summary"]["success"] else 1
    return {who: {ph: {st: {"runs": n, "failed": f} for st, (n, f) in sorted(sts.items())}
                  for ph, sts in phases.items()} for who, phases in out.items()}


def by_parameter(done, names, bins=6):
    """Per varied parameter: the success rate in bins of its values (equal counts)."""
    out = {}
    for name in names:
        pts = sorted((r["draw"][name], r["summary"]["success"]) for r in done)
        distinct = sorted({x for x, _ in pts})
        if len(distinct) <= bins:
            groups = [[p for p in pts if p[0] == x] for x in distinct]
        else:
            size = len(pts) / bins
            groups = [pts[int(round(i * size)):int(round((i + 1) * size))] for i in range(bins)]
        rows = []
        for g in groups:
            if not g:
                continue
            k = sum(ok for _, ok in g)
            rows.append({"from": g[0][0], "to": g[-1][0], "runs": len(g), "succeeded": k,
                         "rate": k / len(g), "wilson95": wilson(k, len(g))})
        out[name] = rows
    return out


def closest(done, n=10):
    """The runs that came closest to an obstacle (smallest clearance, any obstacle)."""
    def worst(r):
        c = [v for v in r["summary"].get("min_clearance_m", []) if v is not None]
        return min(c) if c else float("inf")
    rows = sorted(done, key=lambda r: (worst(r), r["id"]))[:n]
    return [{"id": r["id"], "min_clearance_m": worst(r), "draw": r["draw"],
             "success": r["summary"]["success"], "command": r["command"]} for r in rows]


def write_report(d, plan, plots=True):
    runs = load_runs(d, plan)
    done = [r for r in runs if r["summary"] is not None]
    ok = sum(bool(r["summary"]["success"]) for r in done)
    failing = [r for r in done if not r["summary"]["success"]]
    kinds = Counter(criterion_kind(c) for r in failing for c in r["summary"]["failed_criteria"])
    rep = {
        "campaign": plan["campaign"], "scenario": plan["scenario"], "design": plan["design"],
        "parameters": plan["parameters"], "planned": len(runs),
        "missing": [r["id"] for r in runs if r["summary"] is None],
        "partial_folders": sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, "runs", ".*.partial-*"))),
        "success": {"runs": len(done), "succeeded": ok, "rate": ok / len(done) if done else 0.0,
                    "wilson95": wilson(ok, len(done))},
        "failed_criteria": dict(sorted(kinds.items(), key=lambda kv: (-kv[1], kv[0]))),
        "metrics": metric_table(done),
        "success_by_parameter": by_parameter(done, plan["parameters"]),
        # an estimate more than 1 (m, m/s, rad, rad/s) off in RMS: the estimator diverged,
        # whether or not the run met its criteria
        "diverged_estimates": [r["id"] for r in done if any(
            (g.get("rms") or 0) > 1.0 for g in r["summary"].get("rms_estimation_error", {}).values())],
        "solver_statuses": solver_statuses(done),
        "timing_us": timing_table(done),
        "cost": cost(d, runs),
        "failing": [{"id": r["id"], "draw": r["draw"], "failed_criteria": r["summary"]["failed_criteria"],
                     "command": r["command"]} for r in failing],
        "closest": closest(done),
    }
    out = os.path.join(d, "report")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump(rep, f, indent=1)
    if plots and done:
        from campaign_plots import plot_all
        rep_figs = plot_all(out, rep, done)
        with open(os.path.join(out, "figures.txt"), "w") as f:
            f.writelines(p + "\n" for p in rep_figs)
    return rep
