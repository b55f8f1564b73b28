#!/usr/bin/env python3
"""Per-stage data of perstage.rti against IPOPT (CasADi): weights, parameters, bounds.

Each case runs one generated solver of perstage.rti to convergence (converge.c:
the per-stage data set through the API, then prepare + feedback without a shift until
the QP step is below 1e-10) and solves the same discretised OCP with IPOPT, written here
from docs/dsl.md: the pendulum and its Gauss-Legendre 1 integrator as crosscheck.py has
them, stage k's cost 1/2 |y_k - yref|^2 with its own diagonal weight W_k, the force
bound |F_k| <= min(umax_k, 30) from stage k's parameter umax_k, the cart's position
-pmax_k <= p_k <= 2 pmax_k on the stages 1..N-1 (x_0 is fixed) and at node N with node
N's parameter. Each case asserts:
  - the RTI converged (step < 1e-10, every call SOLVED);
  - the bounds the solver evaluated from each stage's parameters are this file's;
  - its controls equal IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8;
  - the force bound is reached on stages with different umax_k, the position bound on
    nodes with different pmax_k, and the per-stage weights change the plan (against one
    weight for all).
"""
import json
import os
import subprocess
import sys

from crosscheck import Rows, IPOPT_OPTIONS, X0, Checks, cli, flatten, pend_rhs

N, T = 20, 1.0
W0, WN = [10, 10, 0.1, 0.1, 0.01], [20, 20, 1, 1]
YREF = [0.02, 0, 0, 0, 0]  # set for every stage with set_reference(-1, ...)
INF = float("inf")


def weights(k):
    """Stage k's diagonal weight: the angle weighed more late, the position early."""
    return [10 * (2 - k / 10), 10 * (1 + k / 5), 0.1, 0.1 * (1 + k / 10), 0.01 * (1 + k / 4)]


def params(k):
    """Node k's (umax, pmax)."""
    return [4.0 + 0.25 * k, 0.11 - 0.002 * k]


# case: (solver, weight per stage)
CASES = {
    "perstage_weights_param_bounds": ("ps_weights", True),
    "perstage_shared_weight_param_bounds": ("ps_shift", False),
}


class Ocp:
    def __init__(self, ca, per_stage):
        self.ca, self.h = ca, T / N / 2
        self.W = [weights(k if per_stage else 0) for k in range(N)]
        self.P = [params(k) for k in range(N + 1)]

    def build(self, X, U, K):
        ca = self.ca
        J = 0
        rows = Rows()
        g, lbg, ubg, add = rows.g, rows.lo, rows.hi, rows.add

        add(X[0] - ca.DM(X0), [0] * 4, [0] * 4)
        for k in range(N):
            x, u = X[k], U[k]
            y = ca.vertcat(x, u) - ca.DM(YREF)
            J += 0.5 * sum(self.W[k][i] * y[i]**2 for i in range(5))
            xs = x
            for j in range(2):
                Kj = K[2 * k + j]
                add(Kj - pend_rhs(ca, xs + 0.5 * self.h * Kj, u), [0] * 4, [0] * 4)
                xs = xs + self.h * Kj
            add(X[k + 1] - xs, [0] * 4, [0] * 4)
            if k > 0:
                add(x[0], -self.P[k][1], 2 * self.P[k][1])
        add(X[N][0], -self.P[N][1], 2 * self.P[N][1])
        J += 0.5 * sum(WN[i] * X[N][i]**2 for i in range(4))
        return J, ca.vertcat(*g), flatten(lbg), flatten(ubg)

    def umax(self, k):
        return min(self.P[k][0], 30.0)

    def solve(self):
        ca = self.ca
        X = [ca.SX.sym(f"x{k}", 4) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", 1) for k in range(N)]
        K = [ca.SX.sym(f"k{k}", 4) for k in range(2 * N)]
        J, g, lbg, ubg = self.build(X, U, K)
        w = ca.vertcat(*X, *U, *K)
        lbw = [-INF] * (4 * (N + 1)) + [-self.umax(k) for k in range(N)] + [-INF] * (8 * N)
        ubw = [INF] * (4 * (N + 1)) + [self.umax(k) for k in range(N)] + [INF] * (8 * N)
        w0 = X0 * (N + 1) + [0.0] * N + [0.0] * (8 * N)
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": g}, IPOPT_OPTIONS)
        r = nlp(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        return dict(ok=st["success"], status=st["return_status"], J=float(r["f"]),
                    u=wv[4 * (N + 1):4 * (N + 1) + N], iterations=st["iter_count"])

    def objective(self, rti):
        """The objective of the RTI's plan, its stage values solved from its own
        trajectory by Newton's method on this file's integrator equations."""
        ca = self.ca
        X = [ca.DM(rti["x"][4 * k:4 * k + 4]) for k in range(N + 1)]
        U = [ca.DM([rti["u"][rti["nv"] * k]]) for k in range(N)]
        kv = ca.SX.sym("k", 4)
        K = []
        for k in range(N):
            xs = X[k]
            for _ in range(2):
                res = ca.Function("res", [kv], [kv - pend_rhs(ca, xs + 0.5 * self.h * kv, U[k])])
                Kj = ca.rootfinder("rf", "newton", res, {"abstol": 1e-15, "max_iter": 100})(
                    pend_rhs(ca, xs, U[k]))
                K.append(Kj)
                xs = xs + self.h * Kj
        return float(self.build(X, U, K)[0])


def run_case(name, drivers):
    import casadi as ca

    solver, per_stage = CASES[name]
    args = [os.path.join(drivers, "converge_" + solver), "1"] + [repr(v) for v in X0]
    ocp = Ocp(ca, per_stage)
    if per_stage:
        for k in range(N):
            args += ["w", str(k)] + [repr(v) for v in ocp.W[k]]
    else:
        args += ["w", "-1"] + [repr(v) for v in ocp.W[0]]
    args += ["p", "-1", "50", "10"]  # then node by node
    for k in range(N + 1):
        args += ["p", str(k)] + [repr(v) for v in ocp.P[k]]
    args += ["r", "-1"] + [repr(v) for v in YREF]
    rti = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    check = Checks()
    nv = rti["nv"]
    print(f"case {name}: solver {solver}, weight {'per stage' if per_stage else 'shared'}")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}")
    dev = max([abs(rti["ubu"][nv * k] - ocp.umax(k)) for k in range(N)] +
              [abs(rti["lbu"][nv * k] + ocp.umax(k)) for k in range(N)] +
              [abs(rti["lbh"][k] + ocp.P[k][1]) for k in range(N)] +
              [abs(rti["ubh"][k] - 2 * ocp.P[k][1]) for k in range(N)] +
              [abs(rti["lbhN"][0] + ocp.P[N][1]), abs(rti["ubhN"][0] - 2 * ocp.P[N][1])])
    check(dev <= 1e-15, f"bounds evaluated from each stage's parameters: deviation {dev:.1e}")
    ip = ocp.solve()
    check(ip["ok"], f"IPOPT: {ip['status']} after {ip['iterations']} iterations")
    u_rti = [rti["u"][nv * k] for k in range(N)]
    du = max(abs(a - b) for a, b in zip(u_rti, ip["u"]))
    scale = max(1.0, max(abs(b) for b in ip["u"]))
    check(du <= 1e-6 * scale, f"controls: max |u_rti - u_ipopt| = {du:.2e} (scale {scale:.3g})")
    J = ocp.objective(rti)
    dJ = abs(J - ip["J"])
    check(dJ <= 1e-8 * max(1.0, abs(ip["J"])),
          f"objective: {J:.15g} against {ip['J']:.15g} (difference {dJ:.2e})")
    reached = sorted({round(ocp.umax(k), 12) for k in range(N) if abs(abs(u_rti[k]) - ocp.umax(k)) <= 1e-8})
    check(len(reached) >= 2, f"force bound reached at stages with umax_k = {reached}")
    at = [k for k in range(1, N + 1) if min(abs(rti["x"][4 * k] - 2 * ocp.P[k][1]),
                                            abs(rti["x"][4 * k] + ocp.P[k][1])) <= 1e-8]
    check(len(at) >= 2, f"position bound -pmax_k or 2 pmax_k reached at nodes {at}")
    if per_stage:
        flat = Ocp(ca, False)
        flat.W = [W0] * N
        d = max(abs(a - b) for a, b in zip(flat.solve()["u"], ip["u"]))
        check(d > 1e-2, f"the per-stage weights change the plan: {d:.3g} from one weight's")
    return not check.fails


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
