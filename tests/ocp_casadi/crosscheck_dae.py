#!/usr/bin/env python3
"""Algebraic states: rtigen's converged RTI on a DAE against IPOPT (CasADi) and its ODE form.

dae.rti's solver dae_pend (the pendulum on a cart as an index-1 DAE: the accelerations
a, alpha algebraic, M(theta) [a, alpha] = rhs) is run to convergence at a fixed x0
(converge.c). This file writes the same discretised problem from docs/dsl.md, not from
the generated code: the two-stage Gauss-Legendre collocation of the DAE itself, each
stage with its slopes K_i and its algebraic values Z_i as NLP variables under
K_i = f(X_i, Z_i) and 0 = g(X_i, Z_i, u) (no elimination: the form ACADO integrates),
and at each node k < N the algebraic value consistent with x_k, u_k (0 = g(x_k, z_k,
u_k)), which the stage residual (a weighed) and the hard bound on a use. Cases:
  - dae_vs_ipopt: the RTI converged, its plan feasible in this model, its controls equal
    IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8, the bound on a reached;
  - dae_vs_ode_form: the same problem written as an ODE (ode_pend, the mass matrix solved by
    hand) converges to the same controls and states, to 1e-9 relative;
  - dae_singular: a DAE whose dg/dz is singular at x0 (dae_sing) makes prepare return
    INTEGRATOR_FAILED (the value the generated header gives it).
"""
import json
import math
import os
import re
import subprocess
import sys

from crosscheck import Rows, IPOPT_OPTIONS, Checks, cli, flatten

X0 = [0.0, 0.35, 0.0, 0.0]
M, MB, L, G = 1.0, 0.1, 0.8, 9.81
N, T, FMAX, AMAX = 20, 1.0, 30.0, 4.0
W = [10, 10, 0.1, 0.1, 0.01, 0.001]
WN = [20, 20, 1, 1]
INF = math.inf
R3 = math.sqrt(3.0)
A_GL2 = [[0.25, 0.25 - R3 / 6], [0.25 + R3 / 6, 0.25]]
B_GL2 = [0.5, 0.5]


def f(ca, x, z):
    return ca.vertcat(x[2], x[3], z[0], z[1])


def g(ca, x, z, u):
    s, c = ca.sin(x[1]), ca.cos(x[1])
    a, al = z[0], z[1]
    return ca.vertcat((M + MB) * a - MB * L * c * al + MB * L * s * x[3]**2 - u[0],
                      L * al - c * a - G * s)


class DaeOcp:
    def __init__(self, ca):
        self.ca = ca
        self.h = T / N  # one step per interval

    def build(self, X, U, K, Z, Zn):
        """Objective and constraints over symbols or values: K[k][i], Z[k][i] the stages
        of interval k, Zn[k] node k's algebraic values."""
        ca, h = self.ca, self.h
        J = 0
        rows = Rows()
        G_, lb, ub, add = rows.g, rows.lo, rows.hi, rows.add

        add(X[0] - ca.DM(X0), [0] * 4, [0] * 4)
        for k in range(N):
            x, u = X[k], U[k]
            for i in range(2):
                Xi = x + h * sum(A_GL2[i][j] * K[k][j] for j in range(2))
                add(K[k][i] - f(ca, Xi, Z[k][i]), [0] * 4, [0] * 4)
                add(g(ca, Xi, Z[k][i], u), [0] * 2, [0] * 2)
            add(X[k + 1] - (x + h * sum(B_GL2[i] * K[k][i] for i in range(2))), [0] * 4, [0] * 4)
            add(g(ca, x, Zn[k], u), [0] * 2, [0] * 2)
            y = ca.vertcat(x, u, Zn[k][0])
            J += 0.5 * sum(W[i] * y[i]**2 for i in range(6))
            add(Zn[k][0], -AMAX, AMAX)  # bound acc: uses u (through a), so stages 0..N-1
        J += 0.5 * sum(WN[i] * X[N][i]**2 for i in range(4))
        return J, ca.vertcat(*G_), flatten(lb), flatten(ub)

    def solve(self):
        ca = self.ca
        X = [ca.SX.sym(f"x{k}", 4) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", 1) for k in range(N)]
        K = [[ca.SX.sym(f"k{k}_{i}", 4) for i in range(2)] for k in range(N)]
        Z = [[ca.SX.sym(f"z{k}_{i}", 2) for i in range(2)] for k in range(N)]
        Zn = [ca.SX.sym(f"zn{k}", 2) for k in range(N)]
        J, gg, lbg, ubg = self.build(X, U, K, Z, Zn)
        w = ca.vertcat(*X, *U, *[v for ks in K for v in ks], *[v for zs in Z for v in zs], *Zn)
        nw = w.shape[0]
        lbw, ubw = [-INF] * nw, [INF] * nw
        for k in range(N):
            lbw[4 * (N + 1) + k], ubw[4 * (N + 1) + k] = -FMAX, FMAX
        w0 = X0 * (N + 1) + [0.0] * (nw - 4 * (N + 1))
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": gg}, IPOPT_OPTIONS)
        r = nlp(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        return dict(ok=st["success"], status=st["return_status"], J=float(r["f"]),
                    u=wv[4 * (N + 1):4 * (N + 1) + N], iterations=st["iter_count"])

    def evaluate(self, rti):
        """The RTI plan's objective and constraint violation, its stages and node values
        solved from its trajectory by Newton on this file's equations."""
        ca, h = self.ca, self.h
        X = [ca.DM(rti["x"][4 * k:4 * k + 4]) for k in range(N + 1)]
        U = [ca.DM([rti["u"][rti["nv"] * k]]) for k in range(N)]
        K, Z, Zn = [], [], []
        kz = ca.SX.sym("kz", 12)
        zn = ca.SX.sym("zn", 2)
        for k in range(N):
            x, u = X[k], U[k]
            ks = [kz[6 * i:6 * i + 4] for i in range(2)]
            zs = [kz[6 * i + 4:6 * i + 6] for i in range(2)]
            res = []
            for i in range(2):
                Xi = x + h * sum(A_GL2[i][j] * ks[j] for j in range(2))
                res += [ks[i] - f(ca, Xi, zs[i]), g(ca, Xi, zs[i], u)]
            sol = ca.rootfinder("rf", "newton", ca.Function("r", [kz], [ca.vertcat(*res)]),
                                {"abstol": 1e-15, "max_iter": 100})(ca.DM.zeros(12))
            K.append([sol[0:4], sol[6:10]])
            Z.append([sol[4:6], sol[10:12]])
            Zn.append(ca.rootfinder("rn", "newton", ca.Function("n", [zn], [g(ca, x, zn, u)]),
                                    {"abstol": 1e-15, "max_iter": 100})(ca.DM.zeros(2)))
        J, gg, lbg, ubg = self.build(X, U, K, Z, Zn)
        gv = [float(v) for v in ca.DM(gg).full().ravel()]
        viol = max(max(lo - v, v - hi, 0.0) for v, lo, hi in zip(gv, lbg, ubg))
        return float(J), viol, [float(u[0]) for u in U], [float(z[0]) for z in Zn]


def converge(drivers, solver):
    cmd = [os.path.join(drivers, "converge_" + solver), "1"] + [repr(v) for v in X0]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def rel(a, b):
    return max(abs(x - y) for x, y in zip(a, b)) / max(1.0, max(abs(y) for y in b))


def run_case(name, drivers):
    import casadi as ca

    check = Checks()
    if name == "dae_singular":
        with open(os.path.join(drivers, "ocp_casadi_dae_gen", "dae_sing.h")) as h:
            failed = int(re.search(r"DAE_SING_INTEGRATOR_FAILED = (\d+)", h.read()).group(1))
        cmd = [os.path.join(drivers, "converge_dae_sing"), "1", "1.0"]
        out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        print(f"case {name}: solver dae_sing")
        check(out["prepare_status"] == failed,
              f"prepare status {out['prepare_status']} (INTEGRATOR_FAILED = {failed})")
        return not check.fails
    rti = converge(drivers, "dae_pend")
    print(f"case {name}: solver dae_pend")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}")
    if name == "dae_vs_ode_form":
        ode = converge(drivers, "ode_pend")
        check(ode["status"] == 0 and ode["step"] < 1e-10, f"ODE form converged: {ode['iterations']} "
              "iterations")
        du, dx = rel(rti["u"], ode["u"]), rel(rti["x"], ode["x"])
        check(du <= 1e-9, f"controls, DAE vs ODE form: {du:.2e} relative")
        check(dx <= 1e-9, f"states, DAE vs ODE form: {dx:.2e} relative")
        return not check.fails
    ocp = DaeOcp(ca)
    J_rti, viol, u_rti, a_rti = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent DAE: violation {viol:.2e}")
    ip = ocp.solve()
    check(ip["ok"], f"IPOPT: {ip['status']} after {ip['iterations']} iterations")
    du = rel(u_rti, ip["u"])
    check(du <= 1e-6, f"controls: max |u_rti - u_ipopt| = {du:.2e} relative")
    dJ = abs(J_rti - ip["J"])
    check(dJ <= 1e-8 * max(1.0, abs(ip["J"])),
          f"objective: {J_rti:.15g} against {ip['J']:.15g} (difference {dJ:.2e})")
    gap = min(AMAX - abs(a) for a in a_rti)
    check(gap <= 1e-8, f"bound |a| <= {AMAX} reached: closest {gap:.2e}")
    return not check.fails


CASES = ["dae_vs_ipopt", "dae_vs_ode_form", "dae_singular"]

if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
