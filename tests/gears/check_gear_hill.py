#!/usr/bin/env python3
"""The closed loop of scenarios/gear_hill.toml (issue 31), judged from its files:

  check_gear_hill.py RTIGEN_SIM SCENARIO OUT_DIR

rtigen-sim must exit 0 (every criterion of the scenario: the speed limit, the engine
speed bounds, the dwell, 25 m/s reached). Then, recomputed from log.csv rather than
taken from the summary: the plant drives in the rounded gear (its multipliers are that
gear's unit vector), the logged engine speed is v * ratio * i_final / Re of that gear,
never above the red line, no two shifts closer than the dwell, at least one upshift and
one downshift, 25 m/s (within 0.5) within 20 s. Prints the figures: shifts, the fewest
samples between two shifts, the highest engine speed, the bang-bang fraction of the
relaxed plans, the time to 25 m/s.
"""
import csv
import json
import os
import subprocess
import sys

RATIOS = [3.6, 2.1, 1.4, 1.0, 0.8]   # models/include/powertrain_body.rti
I_FINAL, RE, WE_MAX, DWELL = 3.9, 0.344, 628.0, 5


def main():
    sim, scenario, out = sys.argv[1:4]
    rc = subprocess.run([sim, scenario, "--out", out, "-q", "--no-timing"]).returncode
    summary = json.load(open(os.path.join(out, "summary.json")))
    print("failed criteria:", summary["failed_criteria"])
    assert rc == 0, "rtigen-sim exit status %d" % rc
    rows = list(csv.DictReader(open(os.path.join(out, "log.csv"))))
    assert len(rows) == 400, len(rows)
    gears = [int(float(r["gear_applied"])) for r in rows]
    for r, g in zip(rows, gears):
        for i in range(5):
            assert float(r["ua_w_gear[%d]" % i]) == (1.0 if i == g - 1 else 0.0), (r["t"], g, i)
        we = float(r["x_v"]) * RATIOS[g - 1] * I_FINAL / RE
        assert abs(we - float(r["integer_output"])) <= 1e-9 * we, (r["t"], we, r["integer_output"])
        assert we <= WE_MAX, (r["t"], g, we)
    shifts = [k for k in range(1, len(gears)) if gears[k] != gears[k - 1]]
    gaps = [b - a for a, b in zip(shifts, shifts[1:])]
    assert not gaps or min(gaps) >= DWELL, gaps
    assert any(gears[k] > gears[k - 1] for k in shifts), "no upshift"
    assert any(gears[k] < gears[k - 1] for k in shifts), "no downshift"
    reach = next(float(r["t"]) for r in rows if abs(float(r["x_v"]) - 25.0) <= 0.5)
    assert reach <= 20.0, reach
    g = summary["integer"]
    assert g["shifts"] == len(shifts) and g["dwell_samples"] == DWELL
    print("shifts %d (up %d, down %d), fewest samples between shifts %s (dwell %d), "
          "max engine speed %.1f rad/s (bound %.0f, on the plant's substeps %.1f), "
          "bang-bang multipliers on %.1f %% of the horizons' intervals, "
          "first interval fractional in %d of %d samples, integrality gap max %.2f m, "
          "25 m/s reached at t = %.1f s" %
          (len(shifts), sum(gears[k] > gears[k - 1] for k in shifts),
           sum(gears[k] < gears[k - 1] for k in shifts), min(gaps) if gaps else "-", DWELL,
           max(float(r["integer_output"]) for r in rows), WE_MAX, g["output_max"],
           100 * g["bangbang_fraction_of_horizon"], g["fractional_first_interval_samples"],
           len(rows), g["integrality_gap_max"], reach))


if __name__ == "__main__":
    main()
