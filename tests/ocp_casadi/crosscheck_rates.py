#!/usr/bin/env python3
"""The input rates of rtigen's generated NMPC against IPOPT (CasADi).

Each case runs one generated solver of rates.rti to convergence at a fixed x0 with
u_{-1} set (converge.c with `prev U`: prepare + feedback without a shift until the QP
step is below 1e-10) and solves the same discretised OCP with IPOPT. The OCP is
crosscheck.py's (the pendulum, gl1, the least squares, the bounds), with the rates
written here from docs/dsl.md: the cost 1/2 w (u_k - u_{k-1})^2 and the rows
lo <= u_k - u_{k-1} <= hi on the stages k = 0..N-1, u_{-1} the previous control. Each
case asserts:
  - the RTI converged (step < 1e-10, every call SOLVED);
  - its trajectory satisfies this file's dynamics and constraints (rates included);
  - its controls equal IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8;
  - the rates matter: a penalty moves the optimum clearly away from the one without
    rates, a bound is reached on some stages (stage 0's against u_{-1} where meant).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crosscheck import STAGE_W, X0, Checks, Ocp, bound, cli, compare_with_ipopt  # noqa: E402

BASE = dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30)
PROBLEMS = {
    "pend_rate": dict(BASE, bounds=[], rate_w=0.05),
    "pend_rate_bound": dict(BASE, bounds=[], rate_lo=-3.0, rate_hi=2.5),
    "pend_rate_both": dict(BASE, bounds=[bound("p", -0.25, 0.25, True, 1, 20),
                                         bound("omega", -1, 1)],
                           rate_w=0.02, rate_lo=-3.0, rate_hi=2.5),
}
# case: (solver, threads, u_{-1}, checks): ("moved", tol) the controls differ from the
# optimum without rates by more than tol; ("reach", stages) the rate bound reached on
# some stage (on one of `stages` if given); ("slack", used) the soft row's slack used;
# ("reachx", state, lo, hi) a hard state bound reached at some node
CASES = {
    "rate_penalty": ("pend_rate", 1, 1.5, [("moved", 0.5)]),
    "rate_penalty_2threads": ("pend_rate", 2, -2.0, [("moved", 0.5)]),
    "rate_bound": ("pend_rate_bound", 1, 1.5, [("reach", None), ("reach", [0])]),
    "rate_bound_2threads": ("pend_rate_bound", 2, 1.5, [("reach", None)]),
    "rate_both_with_rows": ("pend_rate_both", 1, -1.0, [("reach", None), ("moved", 0.5),
                                                        ("slack",), ("reachx", 3, -1, 1)]),
}


class RateOcp(Ocp):
    """crosscheck.py's OCP with the rates of `prob` added (prob without them: none)."""

    def __init__(self, ca, prob, u_prev, with_rates=True):
        super().__init__(ca, prob, {})
        self.u_prev, self.with_rates = u_prev, with_rates

    def rates(self, U):
        return [U[k][0] - (self.u_prev if k == 0 else U[k - 1][0]) for k in range(self.N)]

    def build(self, X, U, K, S, SN):
        J, g, lbg, ubg = super().build(X, U, K, S, SN)
        if not self.with_rates:
            return J, g, lbg, ubg
        rows = []
        for r in self.rates(U):
            J += 0.5 * self.prob.get("rate_w", 0.0) * r**2
            if "rate_lo" in self.prob:
                rows.append(r)
                lbg = lbg + [self.prob["rate_lo"]]
                ubg = ubg + [self.prob["rate_hi"]]
        return J, self.ca.vertcat(g, *rows), lbg, ubg


def run_case(name, drivers):
    import json
    import subprocess

    import casadi as ca

    solver, threads, u_prev, checks = CASES[name]
    prob = PROBLEMS[solver]
    ocp = RateOcp(ca, prob, u_prev)
    cmd = [os.path.join(drivers, "converge_" + solver), str(threads)] + [repr(v) for v in X0]
    cmd += ["prev", repr(u_prev)]
    rti = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    check = Checks()
    print(f"case {name}: solver {solver}, {threads} thread(s), u_-1 = {u_prev}")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}, "
          f"status {rti['status']}")
    J_rti, viol, u_rti, S, _ = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent model: violation {viol:.2e}")
    compare_with_ipopt(check, ocp.solve(), u_rti, J_rti)
    rates = ocp.rates([[u] for u in u_rti])
    for c in checks:
        if c[0] == "slack":
            smax = max(float(s[0]) for s in S)
            check(smax > 1e-4, f"the soft row's slack is used: max {smax:.3e}")
        elif c[0] == "reachx":
            v = [rti["x"][4 * k + c[1]] for k in range(1, ocp.N + 1)]
            gap = min(min(abs(x - c[2]), abs(x - c[3])) for x in v)
            check(gap <= 1e-8, f"hard bound on state {c[1]} reached: closest {gap:.2e}")
        elif c[0] == "moved":
            free = RateOcp(ca, prob, u_prev, with_rates=False).solve()
            moved = max(abs(a - b) for a, b in zip(u_rti, free["u"]))
            check(free["ok"] and moved > c[1],
                  f"the rates move the optimum: max |u - u_without_rates| = {moved:.3g} "
                  f"(> {c[1]})")
        else:
            stages = c[1] if c[1] is not None else range(ocp.N)
            gap = min(min(abs(rates[k] - prob["rate_lo"]), abs(rates[k] - prob["rate_hi"]))
                      for k in stages)
            at = [k for k in range(ocp.N)
                  if min(abs(rates[k] - prob["rate_lo"]), abs(rates[k] - prob["rate_hi"])) <= 1e-8]
            check(gap <= 1e-8, f"rate bound reached on stage(s) {at} (checked: "
                               f"{'all' if c[1] is None else list(stages)}; closest {gap:.2e})")
    return not check.fails


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
