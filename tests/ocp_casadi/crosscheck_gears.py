#!/usr/bin/env python3
"""The engine-speed bounds of an integer control (gears.rti) against IPOPT (CasADi).

Each case runs one generated solver of gears.rti to convergence at a fixed x0
(converge.c: prepare + feedback without a shift until the QP step is below 1e-10) and
solves the same discretised OCP with IPOPT. This file writes the problem from docs/dsl.md,
not from the generated code: the controls T and the multipliers w_1..w_3 (in [0, 1], sum
1), the dynamics sum_i w_i f_i(v, T) with f_i the vehicle in gear i, the Gauss-Legendre 1
integrator (implicit midpoint, 2 steps per interval, its stage equations as NLP
constraints), the least squares, and the bound lo <= we <= hi on the engine speed
we_i = v ratio_i / r as the vanishing constraints of docs/dsl.md on the stages 0..N-1:
  w_i (we_i - hi + b) <= e,   w_i (lo + b - we_i) <= e   (each gear i),
soft ones with a slack s >= 0 each (the row's upper end e + s, the cost l1 s + l2 s^2 / 2).
Each case asserts:
  - the RTI converged (step < 1e-10, every call SOLVED);
  - its trajectory satisfies this file's dynamics and constraints;
  - IPOPT started from the RTI's plan (which it first pushes into the interior of the
    bounds) returns to it: controls (T, w) to 1e-6 relative, objective to 1e-8, so the
    plan is a local optimum of the NLP written here;
  - IPOPT started from the guess both solvers start from (Ocp.guess) ends no lower: the
    relaxed problem has local optima (a gear kept just below its limit at a node is
    worth holding the speed there), and the RTI's is at least as good;
  - the engine-speed bound matters: the plan differs from the optimum without the
    bound, and a gear past its limit is held by its row to w_i = e / (we_i - hi + b) on
    some stage, or (below every gear's idle speed) the soft rows' slacks are used.
"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from crosscheck import (IPOPT_OPTIONS, Checks, Rows, cli, compare_with_ipopt, flatten,  # noqa: E402
                        midpoint_stages)

MASS, R, CD, T_MAX, W_BEST, W_BAND = 1200, 0.3, 0.45, 400, 250, 180
RATIOS = [9.0, 5.0, 3.0]
N, HORIZON, VREF = 10, 5.0, 25.0
NG = len(RATIOS)
INF = math.inf

HARD = dict(lo=120.0, hi=350.0, soft=False, backoff=0.0, relax=1e-4)
SOFT = dict(lo=120.0, hi=350.0, soft=True, l1=0.5, l2=0.05, backoff=5.0, relax=1e-3)
PROBLEMS = {"gear_speed": HARD, "gear_speed_soft": SOFT}
# case: (solver, threads, v0, checks): "held", a gear past its limit held by its upper row
# to w_i = e / (we_i - hi + b) on some stage; "slack", a soft row's slack used (at 2 m/s
# every gear is below its idle speed, where a hard lower bound has no feasible point)
CASES = {
    "gear_speed_from_6": ("gear_speed", 1, 6.0, ["held"]),
    "gear_speed_from_11": ("gear_speed", 1, 11.0, ["held"]),
    "gear_speed_from_11_2threads": ("gear_speed", 2, 11.0, ["held"]),
    "gear_speed_from_12": ("gear_speed", 1, 12.0, ["held"]),
    "gear_speed_from_14": ("gear_speed", 1, 14.0, ["held"]),
    "gear_speed_soft": ("gear_speed_soft", 1, 11.0, ["held"]),
    "gear_speed_soft_from_2": ("gear_speed_soft", 1, 2.0, ["slack"]),
}


def engine(v, i):
    return v * RATIOS[i] / R


def f_gear(ca, v, T, i):
    we = engine(v, i)
    torque = T_MAX * T * ca.exp(-((we - W_BEST) / W_BAND)**2)
    return (RATIOS[i] * torque / R - CD * v**2) / MASS


def rhs(ca, x, u):
    return sum(u[1 + i] * f_gear(ca, x[0], u[0], i) for i in range(NG))


class Ocp:
    def __init__(self, ca, bound, v0):
        self.ca, self.b, self.v0 = ca, bound, v0
        self.h = HORIZON / N / 2
        self.ns = 2 * NG if bound and bound["soft"] else 0

    def guess(self):
        """The common starting point of both solvers: full torque, on each interval the
        gear of largest force among those whose engine speed at its start is within the
        bound (the bound's own lower end if none is), simulated with the integrator."""
        ca, b = self.ca, self.b or HARD
        X, U, K = [self.v0], [], []
        for k in range(N):
            v = X[-1]
            ok = [i for i in range(NG) if b["lo"] <= engine(v, i) <= b["hi"]] or [NG - 1]
            i = max(ok, key=lambda i: float(f_gear(ca, v, 1.0, i)))
            u = [1.0] + [1.0 if j == i else 0.0 for j in range(NG)]
            Kk = midpoint_stages(ca, [ca.DM([v])], [ca.DM(u)], self.h, lambda x, uu, kk, j: rhs(ca, x, uu))
            K += [float(q) for q in Kk]
            X.append(v + self.h * sum(K[-2:]))
            U.append(u)
        return X, U, K

    def vanishing(self, x, u):
        """The rows w_i (excess) of the bound, per gear: (lower side, upper side)."""
        b = self.b
        out = []
        for i in range(NG):
            we = engine(x[0], i)
            out += [u[1 + i] * (b["lo"] + b["backoff"] - we), u[1 + i] * (we - b["hi"] + b["backoff"])]
        return out

    def build(self, X, U, K, S):
        ca = self.ca
        J = 0
        rows = Rows()
        rows.add(X[0] - self.v0, 0, 0)
        for k in range(N):
            x, u = X[k], U[k]
            J += 0.5 * ((x[0] - VREF)**2 + (0.3 * u[0])**2)
            xs = x
            for j in range(2):
                Kj = K[2 * k + j]
                rows.add(Kj - rhs(ca, xs + 0.5 * self.h * Kj, u), 0, 0)
                xs = xs + self.h * Kj
            rows.add(X[k + 1] - xs, 0, 0)
            rows.add(sum(u[1 + i] for i in range(NG)), 1, 1)
            if self.b is None:
                continue
            for j, e in enumerate(self.vanishing(x, u)):
                if self.b["soft"]:
                    s = S[k][j]
                    J += self.b["l1"] * s + 0.5 * self.b["l2"] * s**2
                    rows.add(e - s, -INF, self.b["relax"])
                else:
                    rows.add(e, -INF, self.b["relax"])
        J += 0.5 * 5 * (X[N][0] - VREF)**2
        return J, ca.vertcat(*rows.g), flatten(rows.lo), flatten(rows.hi)

    def solve(self, start=None):
        """IPOPT from `start` (the flat w: X, U, K, S), else from the guess."""
        ca = self.ca
        X = [ca.SX.sym(f"x{k}", 1) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", 1 + NG) for k in range(N)]
        K = [ca.SX.sym(f"k{k}", 1) for k in range(2 * N)]
        S = [ca.SX.sym(f"s{k}", self.ns) for k in range(N)]
        J, g, lbg, ubg = self.build(X, U, K, S)
        w = ca.vertcat(*X, *U, *K, *S)
        nu = 1 + NG
        lbw = [-INF] * (N + 1) + [0.0] * (nu * N) + [-INF] * (2 * N) + [0.0] * (self.ns * N)
        ubw = [INF] * (N + 1) + [1.0] * (nu * N) + [INF] * (2 * N) + [INF] * (self.ns * N)
        if start is None:
            X0, U0, K0 = self.guess()
            start = X0 + [v for u in U0 for v in u] + K0 + [0.0] * (self.ns * N)
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": g}, IPOPT_OPTIONS)
        r = nlp(x0=start, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        return dict(ok=st["success"], status=st["return_status"], J=float(r["f"]),
                    u=wv[N + 1:N + 1 + nu * N], iterations=st["iter_count"])

    def evaluate(self, rti):
        """Objective and largest violation of the RTI's plan, its stage values solved
        from its own trajectory with this file's integrator equations."""
        ca = self.ca
        nv = rti["nv"]
        X = [ca.DM([rti["x"][k]]) for k in range(N + 1)]
        U = [ca.DM(rti["u"][nv * k:nv * k + 1 + NG]) for k in range(N)]
        S = [ca.DM(rti["u"][nv * k + 1 + NG:nv * k + nv]) for k in range(N)]
        K = midpoint_stages(ca, X, U, self.h, lambda x, u, k, j: rhs(ca, x, u))
        J, g, lbg, ubg = self.build(X, U, K, S)
        gv = [float(v) for v in ca.DM(g).full().ravel()]
        viol = max(max(lo - v, v - hi, 0.0) for v, lo, hi in zip(gv, lbg, ubg))
        box = max(max(-float(v), float(v) - 1) for u in U for v in u.full().ravel())
        box = max(box, max([-float(v) for s in S for v in s.full().ravel()] + [0.0]))
        flat = [float(v) for q in X + U + K + S for v in q.full().ravel()]
        return float(J), max(viol, box, 0.0), [float(v) for u in U for v in u.full().ravel()], flat


def run_case(name, drivers):
    import casadi as ca

    solver, threads, v0, checks = CASES[name]
    bound = PROBLEMS[solver]
    ocp = Ocp(ca, bound, v0)
    X0, U0, _ = ocp.guess()
    cmd = [os.path.join(drivers, "converge_" + solver), str(threads), repr(v0)]
    for k in range(N + 1):
        cmd += ["x", str(k), repr(X0[k])] + (["u", str(k)] + [repr(v) for v in U0[k]] if k < N else [])
    rti = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    check = Checks()
    print(f"case {name}: solver {solver}, {threads} thread(s), v0 = {v0}")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}")
    check(rti["nv"] == 1 + NG + ocp.ns, f"controls and slacks per stage: {rti['nv']} (expected "
                                        f"{1 + NG + ocp.ns})")
    J_rti, viol, u_rti, plan = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent model: violation {viol:.2e}")
    print("  IPOPT started from the RTI's plan (pushed into the interior of its bounds):")
    compare_with_ipopt(check, ocp.solve(plan), u_rti, J_rti)
    ip = ocp.solve()
    check(ip["ok"] and J_rti <= ip["J"] + 1e-8 * max(1.0, abs(ip["J"])),
          f"IPOPT from the common guess: objective {ip['J']:.12g}, the RTI's no higher "
          f"({J_rti:.12g}); controls apart by {max(abs(a - c) for a, c in zip(u_rti, ip['u'])):.2e}")
    nv = rti["nv"]
    nv, b = rti["nv"], bound
    rows = [(k, i, rti["u"][nv * k + 1 + i], engine(rti["x"][k], i) - b["hi"] + b["backoff"])
            for k in range(N) for i in range(NG)]
    active = [(k, i, w, d) for k, i, w, d in rows if abs(w * d - b["relax"]) <= 1e-9]
    if "held" in checks:
        held = [(k, i + 1, f"{w:.2e}") for k, i, w, d in active if d > 1]
        check(bool(held), f"a gear past its limit held to w = e / excess: (stage, gear, w) {held}")
    if "slack" in checks:
        smax = max(rti["u"][nv * k + 1 + NG + j] for k in range(N) for j in range(ocp.ns))
        check(smax > 1e-3, f"the soft rows' slacks are used: max {smax:.3g}")
    free = Ocp(ca, None, v0).solve()
    moved = max(abs(a - b) for a, b in zip(u_rti, free["u"]))
    check(free["ok"] and moved > 1e-2, f"the bound moves the optimum: max |u - u_unbounded| = {moved:.3g}")
    return not check.fails


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
