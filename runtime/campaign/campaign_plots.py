"""A campaign report's figures (PNG, matplotlib): histograms of the metrics, the success
rate over each parameter, success and failure over every pair of parameters, timing."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OK, BAD = "tab:green", "tab:red"


def _save(fig, out, name, title):
    fig.suptitle(title)
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _hist(ax, title, runs, value):
    """Stacked histogram of value(run) for succeeded and failed runs."""
    good = [value(r) for r in runs if r["summary"]["success"]]
    bad = [value(r) for r in runs if not r["summary"]["success"]]
    good = [v for v in good if v is not None and math.isfinite(v)]
    bad = [v for v in bad if v is not None and math.isfinite(v)]
    bins = 30
    pos = [v for v in good + bad if v > 0]
    if pos and min(good + bad) >= 0 and max(pos) > 1e3 * min(pos):  # outliers: log scale
        zeros = sum(v <= 0 for v in good + bad)
        good, bad = [v for v in good if v > 0], [v for v in bad if v > 0]
        lo, hi = math.log10(min(pos)), math.log10(max(pos))
        bins = [10 ** (lo + (hi - lo) * i / 30) for i in range(31)]
        ax.set_xscale("log")
        title += " (log%s)" % (", %d at 0 left out" % zeros if zeros else "")
    if good or bad:
        ax.hist([good, bad], bins=bins, stacked=True, color=[OK, BAD],
                label=["succeeded (%d)" % len(good), "failed (%d)" % len(bad)])
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def histograms(out, runs):
    s0 = runs[0]["summary"]
    panels = []
    for o, name in enumerate(s0.get("obstacle_names", [])):
        panels.append(("clearance [m]: " + name, lambda r, o=o: r["summary"]["min_clearance_m"][o]))
    if "mu_settle_distance_m" in s0:
        panels.append(("mu settling distance after the jump [m]", lambda r: r["summary"]["mu_settle_distance_m"]))
    for g in s0.get("rms_estimation_error", {}):
        panels.append(("RMS estimation error: " + g,
                       lambda r, g=g: r["summary"]["rms_estimation_error"].get(g, {}).get("rms")))
    panels.append(("max slack (stage 0) [m]", lambda r: r["summary"].get("max_slack_m")))
    cols = 3
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(13, 3.0 * rows), squeeze=False)
    for ax, (title, f) in zip(axes.flat, panels):
        _hist(ax, title, runs, f)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    return _save(fig, out, "histograms.png", "distributions over %d runs" % len(runs))


def success_by_parameter(out, rep):
    table = rep["success_by_parameter"]
    n = len(table)
    if n == 0:
        return None
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.0 * rows), squeeze=False)
    for ax, (name, bins) in zip(axes.flat, table.items()):
        x = [(b["from"] + b["to"]) / 2 for b in bins]
        rate = [100 * b["rate"] for b in bins]
        lo = [max(0.0, 100 * (b["rate"] - b["wilson95"][0])) for b in bins]  # (rounding)
        hi = [max(0.0, 100 * (b["wilson95"][1] - b["rate"])) for b in bins]
        ax.errorbar(x, rate, yerr=[lo, hi], fmt="o-", capsize=3)
        for b in bins:
            ax.axvspan(b["from"], b["to"], color="0.9" if bins.index(b) % 2 else "0.97", zorder=0)
        ax.set_ylim(-5, 105)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("success [%]")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    return _save(fig, out, "success_by_parameter.png",
                 "success rate over each parameter (bins of equal counts, Wilson 95 %)")


def parameter_grid(out, rep, runs):
    names = [p for p in rep["parameters"]
             if all(isinstance(r["draw"][p], (int, float)) for r in runs)
             and len({r["draw"][p] for r in runs}) > 1 and not p.endswith("seed")]
    if len(names) < 2:
        return None
    n = len(names) - 1
    fig, axes = plt.subplots(n, n, figsize=(2.6 * n + 1, 2.6 * n + 0.6), squeeze=False)
    good = [r for r in runs if r["summary"]["success"]]
    bad = [r for r in runs if not r["summary"]["success"]]
    for i in range(n):
        for j in range(n):
            ax = axes[i][j]
            if j > i:
                ax.axis("off")
                continue
            px, py = names[j], names[i + 1]
            ax.scatter([r["draw"][px] for r in good], [r["draw"][py] for r in good], s=5, c=OK, alpha=0.5)
            ax.scatter([r["draw"][px] for r in bad], [r["draw"][py] for r in bad], s=14, c=BAD, marker="x")
            if i == n - 1:
                ax.set_xlabel(px, fontsize=8)
            if j == 0:
                ax.set_ylabel(py, fontsize=8)
            ax.tick_params(labelsize=7)
    return _save(fig, out, "parameter_grid.png", "success (green) and failure (red x) over the "
                 "parameters (%d succeeded, %d failed)" % (len(good), len(bad)))


def timing(out, rep, runs):
    keys = list(rep["timing_us"])
    if not keys:
        return None
    cols = min(3, len(keys))
    rows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.0 * rows), squeeze=False)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    for ax, k in zip(axes.flat, keys):
        stats = {stat: [max(r["summary"]["timing"][k][stat] * 1e-3, 1e-4) for r in runs
                        if k in r["summary"].get("timing", {})] for stat in ("median", "p99", "max")}
        lo = math.log10(min(min(v) for v in stats.values()))
        hi = math.log10(max(max(v) for v in stats.values())) + 1e-9
        bins = [10 ** (lo + (hi - lo) * i / 40) for i in range(41)]  # milliseconds span decades
        for (stat, v), color in zip(stats.items(), ("tab:blue", "tab:orange", "tab:red")):
            ax.hist(v, bins=bins, histtype="step", color=color, label=stat)
        ax.set_xscale("log")
        ax.set_title(k.replace("_us", "") + " [ms] (log)", fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    return _save(fig, out, "timing.png", "per-run median / p99 / max of each solver phase")


def plot_all(out, rep, runs):
    paths = [histograms(out, runs), success_by_parameter(out, rep), parameter_grid(out, rep, runs),
             timing(out, rep, runs)]
    return [p for p in paths if p]
