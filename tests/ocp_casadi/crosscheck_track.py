#!/usr/bin/env python3
"""The race car of track.rti (a curvature table, the spatial form) against IPOPT (CasADi).

Each case runs one generated solver of track.rti to convergence (converge.c: prepare +
feedback without a shift until the QP step is below 1e-10) and solves the same
discretised OCP with IPOPT. This file writes the problem from docs/dsl.md, not from the
generated code: the car's equations divided by ds/dt, the Gauss-Legendre 1 integrator
(implicit midpoint, 2 steps per interval, its stage equations as NLP constraints), and
the curvature at each stage's position s0 + k H + (j + 1/2) h, known in advance: a
natural cubic spline whose coefficients are solved here (numpy, the whole tridiagonal
system), evaluated as its piecewise polynomial with CasADi's if_else, or CasADi's own
linear interpolant. Each case asserts:
  - the RTI converged (step < 1e-10, every call SOLVED) and its clock state (the last)
    is s0 + k H at node k;
  - its trajectory satisfies this file's dynamics and constraints;
  - its controls equal IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8;
  - the lateral-acceleration bound is reached and the curvature matters (the plan is not
    the straight-track one).
"""
import json
import math
import os
import subprocess
import sys

import numpy as np

from crosscheck import Rows, IPOPT_OPTIONS, Checks, cli, flatten

S_KNOTS = [0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40]
K_KNOTS = [0, 0, 0.04, 0.09, 0.08, 0.03, -0.02, -0.07, -0.04, 0, 0]
L, CD = 1.5, 0.02
N, H = 20, 1.0  # 20 intervals over 20 m
W, WN = [1, 1, 1, 0.1, 1], [1, 1, 1]
YREF = [0, 0, 10, 0, 0]
A_MAX, DELTA_MAX, ALAT_MAX = 4.0, 0.35, 5.0
INF = math.inf

# case: (solver, table kind, x0 = [n, alpha, v, s0])
CASES = {
    "track_cubic": ("track_cubic", "cubic", [0.1, 0.0, 9.0, 3.0]),
    "track_cubic_later": ("track_cubic", "cubic", [-0.2, 0.05, 10.5, 11.5]),
    "track_linear": ("track_linear", "linear", [0.1, 0.0, 9.0, 3.0]),
}


def natural_spline(x, y):
    """Per-segment coefficients (c0, c1, c2, c3) in d = s - x[i] of the natural cubic
    spline: the second derivatives from the full linear system."""
    n = len(x)
    h = np.diff(x)
    A = np.zeros((n, n))
    r = np.zeros(n)
    A[0, 0] = A[-1, -1] = 1.0
    for i in range(1, n - 1):
        A[i, i - 1], A[i, i], A[i, i + 1] = h[i - 1], 2 * (h[i - 1] + h[i]), h[i]
        r[i] = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1])
    M = np.linalg.solve(A, r)
    return [(y[i], (y[i + 1] - y[i]) / h[i] - h[i] * (2 * M[i] + M[i + 1]) / 6, M[i] / 2,
             (M[i + 1] - M[i]) / (6 * h[i])) for i in range(n - 1)]


def curvature(ca, kind):
    """kappa(s) as a CasADi function of a symbol (inside the knots: no clamping needed
    for the positions the horizons reach)."""
    s = ca.SX.sym("s")
    if kind == "linear":
        f = ca.interpolant("kappa", "linear", [S_KNOTS], K_KNOTS)
        return lambda v: f(v)
    coef = natural_spline(S_KNOTS, K_KNOTS)
    k = 0
    for i, (c0, c1, c2, c3) in enumerate(coef):
        d = s - S_KNOTS[i]
        inside = ca.logic_and(s >= S_KNOTS[i], s < S_KNOTS[i + 1])
        k = k + ca.if_else(inside, c0 + d * (c1 + d * (c2 + d * c3)), 0)
    fk = ca.Function("kappa", [s], [k])
    return lambda v: fk(v)


def rhs(ca, x, u, kappa):
    """d[n, alpha, v]/ds."""
    n, al, v = x[0], x[1], x[2]
    a, de = u[0], u[1]
    sdot = v * ca.cos(al) / (1 - n * kappa)
    return ca.vertcat(v * ca.sin(al), v * ca.tan(de) / L - kappa * sdot, a - CD * v**2) / sdot


class Ocp:
    def __init__(self, ca, kind, x0):
        self.ca, self.x0 = ca, x0
        self.h = H / 2
        kf = curvature(ca, kind)
        s0 = x0[3]
        # the curvature at every stage point of every step: interval start + offset
        self.kap = [[float(kf(s0 + k * H + (j + 0.5) * self.h)) for j in range(2)]
                    for k in range(N)]

    def build(self, X, U, K):
        ca = self.ca
        J = 0
        rows = Rows()
        g, lbg, ubg, add = rows.g, rows.lo, rows.hi, rows.add

        add(X[0] - ca.DM(self.x0[:3]), [0] * 3, [0] * 3)
        for k in range(N):
            x, u = X[k], U[k]
            y = ca.vertcat(x, u) - ca.DM(YREF)
            J += 0.5 * sum(W[i] * y[i]**2 for i in range(5))
            xs = x
            for j in range(2):
                Kj = K[2 * k + j]
                add(Kj - rhs(ca, xs + 0.5 * self.h * Kj, u, self.kap[k][j]), [0] * 3, [0] * 3)
                xs = xs + self.h * Kj
            add(X[k + 1] - xs, [0] * 3, [0] * 3)
            add(x[2]**2 * ca.tan(u[1]) / L, -ALAT_MAX, ALAT_MAX)
        yN = X[N] - ca.DM(YREF[:3])
        J += 0.5 * sum(WN[i] * yN[i]**2 for i in range(3))
        return J, ca.vertcat(*g), flatten(lbg), flatten(ubg)

    def solve(self):
        ca = self.ca
        X = [ca.SX.sym(f"x{k}", 3) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", 2) for k in range(N)]
        K = [ca.SX.sym(f"k{k}", 3) for k in range(2 * N)]
        J, g, lbg, ubg = self.build(X, U, K)
        w = ca.vertcat(*X, *U, *K)
        lbw = [-INF] * (3 * (N + 1)) + [-A_MAX, -DELTA_MAX] * N + [-INF] * (6 * N)
        ubw = [INF] * (3 * (N + 1)) + [A_MAX, DELTA_MAX] * N + [INF] * (6 * N)
        w0 = self.x0[:3] * (N + 1) + [0.0] * (2 * N) + [0.0] * (6 * N)
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": g}, IPOPT_OPTIONS)
        r = nlp(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        return dict(ok=st["success"], status=st["return_status"], J=float(r["f"]),
                    u=wv[3 * (N + 1):3 * (N + 1) + 2 * N], iterations=st["iter_count"])

    def evaluate(self, rti):
        """Objective and largest violation of the RTI's plan, its stage values solved
        from its own trajectory with this file's integrator equations."""
        ca = self.ca
        nx = rti["nx"]
        X = [ca.DM(rti["x"][nx * k:nx * k + 3]) for k in range(N + 1)]
        U = [ca.DM(rti["u"][2 * k:2 * k + 2]) for k in range(N)]
        K = []
        kv = ca.SX.sym("k", 3)
        for k in range(N):
            xs = X[k]
            for j in range(2):
                res = ca.Function("res", [kv], [kv - rhs(ca, xs + 0.5 * self.h * kv, U[k],
                                                           self.kap[k][j])])
                Kj = ca.rootfinder("rf", "newton", res, {"abstol": 1e-15, "max_iter": 100})(
                    rhs(ca, xs, U[k], self.kap[k][j]))
                K.append(Kj)
                xs = xs + self.h * Kj
        J, g, lbg, ubg = self.build(X, U, K)
        gv = [float(v) for v in ca.DM(g).full().ravel()]
        viol = max(max(lo - v, v - hi, 0.0) for v, lo, hi in zip(gv, lbg, ubg))
        ubox = max(max(abs(float(u[0])) - A_MAX, abs(float(u[1])) - DELTA_MAX) for u in U)
        return float(J), max(viol, ubox, 0.0)


def run_case(name, drivers):
    import casadi as ca

    solver, kind, x0 = CASES[name]
    cmd = [os.path.join(drivers, "converge_" + solver), "1"] + [repr(v) for v in x0]
    rti = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    check = Checks()

    print(f"case {name}: solver {solver}, {kind} curvature table, x0 {x0}")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}")
    nx = rti["nx"]
    clock = max(abs(rti["x"][nx * k + 3] - (x0[3] + k * H)) for k in range(N + 1))
    check(nx == 4 and clock <= 1e-12, f"clock state: s_k = s0 + k H to {clock:.1e}")
    ocp = Ocp(ca, kind, x0)
    J_rti, viol = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent model: violation {viol:.2e}")
    ip = ocp.solve()
    check(ip["ok"], f"IPOPT: {ip['status']} after {ip['iterations']} iterations")
    u_rti = rti["u"][:2 * N]
    du = max(abs(a - b) for a, b in zip(u_rti, ip["u"]))
    scale = max(1.0, max(abs(b) for b in ip["u"]))
    check(du <= 1e-6 * scale, f"controls: max |u_rti - u_ipopt| = {du:.2e} (scale {scale:.3g})")
    dJ = abs(J_rti - ip["J"])
    check(dJ <= 1e-8 * max(1.0, abs(ip["J"])),
          f"objective: {J_rti:.15g} against {ip['J']:.15g} (difference {dJ:.2e})")
    alat = max(abs(rti["x"][nx * k + 2]**2 * math.tan(rti["u"][2 * k + 1]) / L) for k in range(N))
    check(abs(alat - ALAT_MAX) <= 1e-8, f"lateral acceleration bound reached: max {alat:.10g}")
    straight = Ocp(ca, kind, x0)
    straight.kap = [[0.0, 0.0] for _ in range(N)]
    u0 = straight.solve()["u"]
    dstraight = max(abs(a - b) for a, b in zip(u_rti, u0))
    check(dstraight > 1e-2, f"the curvature changes the plan: {dstraight:.3g} from the straight track's")
    return not check.fails


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
