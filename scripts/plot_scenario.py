#!/usr/bin/python3
"""Plots of a scenario run (rtigen-sim ... --out DIR; `rtigen-sim --plot` runs it).

  scripts/plot_scenario.py DIR [SCENARIO.toml]

A vehicle run (a state ey): DIR/figure2_trajectory.png (the lateral offset ey over s with
the obstacles, the road edges and the MHE's estimate; below it the estimated and the true
friction mu) and DIR/figure3_errors.png (the estimation errors over s, per state group),
after the paper's figures. Any other run: DIR/states.png (states and controls over time).
A run with an integer control (outer convexification) also gets DIR/integer.png: the
applied value, the relaxed multipliers, the per-value output against its bounds, the
speed (v or vx) with its obstacles.
Reads DIR/log.csv and, for the obstacles and road edges, the scenario as run (default:
DIR/scenario.toml, with the run's --set overrides, else the `file` in DIR/summary.json).
Needs Debian's python3-matplotlib: run it with /usr/bin/python3.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:
    import tomllib  # Python 3.11
except ImportError:  # pragma: no cover
    tomllib = None


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], rows[1:]
    cols = {h: [float(r[i]) for r in data] for i, h in enumerate(head)}
    return cols


def read_toml(path):
    if tomllib is None or not path or not os.path.exists(path):
        return {}
    with open(path, "rb") as f:
        return tomllib.load(f)


def plot_states(out, log, summary):
    """Every state and control over time, one panel each (a run of any model)."""
    names = [h for h in log if h.startswith("x_") or h.startswith("u_")]
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 1.6 * len(names) + 0.8),
                             sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        ax.plot(log["t"], log[name], lw=1.2)
        ax.set_ylabel(name, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("%s (seed %s)" % (summary.get("scenario"), summary.get("seed")))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "states.png"), dpi=100)
    print("plots: %s" % os.path.join(out, "states.png"))


def plot_integer(out, log, summary, scen):
    """A run with an integer control (summary "integer"): over s (or t), the applied
    value and the relaxed multipliers of the first interval, the per-value output in the
    applied value against its bounds, and the speed (the state v or vx, else the first
    state) with the obstacles on it."""
    g = summary["integer"]
    x = log.get("independent", log["t"])
    xlabel = "s [m]" if "independent" in log else "t [s]"
    stem = g["control"]
    applied = [c for c in log if c.endswith("_applied") and not c.startswith("ua_")][0]
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    axes[0].step(x, log[applied], where="post", color="k", lw=1.5, label="applied (rounded)")
    axes[0].set_ylabel(applied.replace("_applied", ""))
    axes[0].set_yticks(g["values"])
    axes[0].legend(fontsize=8, loc="lower right")
    for i, v in enumerate(g["values"]):
        axes[1].plot(x, log["relaxed_%s[%d]" % (stem, i)], lw=1.0, label="%s = %d" % (stem, v))
    axes[1].set_ylabel("relaxed %s\n(first interval)" % stem, fontsize=8)
    axes[1].legend(fontsize=7, ncol=len(g["values"]), loc="center right")
    if "integer_output" in log:
        axes[2].plot(x, log["integer_output"], "b-", lw=1.2, label="%s (applied value)" % g["output"])
        for key, name in (("output_upper", "upper"), ("output_lower", "lower")):
            if g.get(key) is not None:
                axes[2].axhline(g[key], color="r", ls="--", lw=0.8, label=name)
        axes[2].set_ylabel(g["output"], fontsize=8)
        axes[2].legend(fontsize=7, loc="upper right")
    speeds = [c for c in ("x_v", "x_vx") if c in log]
    first = speeds[0] if speeds else [c for c in log if c.startswith("x_")][0]
    axes[3].plot(x, log[first], "k-", lw=1.3, label=first[2:])
    for ob in scen.get("obstacle", []):
        if ob.get("state") == first[2:] and "upper" in ob:
            axes[3].plot([ob["from"], ob["to"]], [ob["upper"]] * 2, "r--", lw=1.0, label=ob.get("name"))
    axes[3].set_ylabel(first[2:])
    axes[3].legend(fontsize=7, loc="lower right")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    fig.suptitle("%s: %d shifts, bang-bang %.0f %% of the horizons" %
                 (summary.get("scenario"), g["shifts"], 100 * g["bangbang_fraction_of_horizon"]))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "integer.png"), dpi=100)
    print("plots: %s" % os.path.join(out, "integer.png"))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    log = read_log(os.path.join(out, "log.csv"))
    summary = json.load(open(os.path.join(out, "summary.json")))
    as_run = os.path.join(out, "scenario.toml")
    scen = read_toml(sys.argv[2] if len(sys.argv) > 2 else
                     as_run if os.path.exists(as_run) else summary.get("file"))
    if "integer" in summary:
        plot_integer(out, log, summary, scen)
    if "x_ey" not in log or "independent" not in log:
        return plot_states(out, log, summary)
    s = log["independent"]

    # ---- Figure 2: trajectory with obstacles, MHE estimates; friction ----
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True,
                                   gridspec_kw={"height_ratios": [2, 1]})
    lims = scen.get("limits", {})
    lo, hi = lims.get("constraint_lower"), lims.get("constraint_upper")
    # the car's half width: the gap between an obstacle's CoG bound and its extent
    half = 0.9
    # the obstacles as the run had them (summary.json: extent and bounds, also of an
    # obstacle given by center, width and side), else as the scenario file writes them
    obstacles = [{k: v for k, v in ob.items() if v is not None}
                 for ob in summary.get("metrics", {}).get("obstacles", [])]
    if not obstacles or "lower" not in obstacles[0] and "upper" not in obstacles[0]:
        obstacles = scen.get("obstacle", [])
    for ob in obstacles:
        if "extent" in ob and "lower" in ob:
            half = ob["lower"] - ob["extent"][1]
        elif "extent" in ob and "upper" in ob:
            half = ob["extent"][0] - ob["upper"]
    if lo and hi and len(lo) > 1:
        for y in (lo[1] - half, hi[1] + half):
            ax1.axhline(y, color="k", lw=1.5)
        # the road, whatever a diverged estimate does
        ax1.set_ylim(lo[1] - half - 0.75, hi[1] + half + 0.75)
    for ob in obstacles:
        # the obstacle's own extent when given, else a sliver at its bound
        bound = ob.get("lower", ob.get("upper"))
        y0, y1 = ob.get("extent", [bound - 0.05, bound + 0.05])
        ax1.add_patch(plt.Rectangle((ob["from"], y0), ob["to"] - ob["from"], y1 - y0,
                                    color="tab:red", alpha=0.5, label=ob.get("name")))
        bound = ob.get("lower", ob.get("upper"))
        ax1.plot([ob["from"], ob["to"]], [bound, bound], "r--", lw=0.8)
    ax1.plot(s, log["x_ey"], "k-", lw=1.5, label="true ey (CoG)")
    if "xhat_ey" in log:
        ax1.plot(s, log["xhat_ey"], "c--", lw=1.2, label="MHE estimate")
    ax1.fill_between(s, [e - half for e in log["x_ey"]], [e + half for e in log["x_ey"]],
                     color="0.6", alpha=0.3, label="car body (1.8 m)")
    ax1.set_ylabel("ey [m]")
    ax1.set_title("Figure 2: %s (seed %s): trajectory, obstacles, MHE estimates"
                  % (summary.get("scenario"), summary.get("seed")))
    ax1.legend(loc="lower left", fontsize=7, ncol=3)
    ax1.grid(alpha=0.3)
    if "xhat_mu" in log:
        ax2.plot(s, log["xhat_mu"], "c-", label="estimated mu")
    if "true_mu" in log:
        ax2.plot(s, log["true_mu"], "k-", lw=1.5, label="true mu")
    ax2.set_ylim(0, 1.25)
    ax2.set_xlabel("s [m]")
    ax2.set_ylabel("mu [-]")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figure2_trajectory.png"), dpi=120)

    # ---- Figure 3: estimation errors per group ----
    groups = [g["states"] for g in scen.get("estimate_group", [])] or [
        ["ey", "epsi"], ["vx", "vy", "dpsi"], ["r", "p", "wx", "wy"],
        ["om[0]", "om[1]", "om[2]", "om[3]"], ["delta"], ["mu"]]
    names = [g["name"] for g in scen.get("estimate_group", [])] or [", ".join(g) for g in groups]
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 1.8 * len(groups)), sharex=True)
    for ax, g, name in zip(axes, groups, names):
        for st in g:
            if "xhat_" + st not in log:
                continue
            truth = log.get("x_" + st, log.get("true_" + st))
            if truth is None:
                continue
            ax.plot(s, [a - b for a, b in zip(log["xhat_" + st], truth)], lw=0.9, label=st)
        ax.set_ylabel("error")
        ax.set_title(name, fontsize=9)
        ax.legend(fontsize=7, ncol=4, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("s [m]")
    fig.suptitle("Figure 3: MHE estimation errors (estimate - truth)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "figure3_errors.png"), dpi=110)
    print("plots: %s, %s" % (os.path.join(out, "figure2_trajectory.png"),
                             os.path.join(out, "figure3_errors.png")))


if __name__ == "__main__":
    main()
