#!/usr/bin/env python3
"""The costs beyond least squares of costs.rti against IPOPT (CasADi).

Each case runs one generated solver of costs.rti to convergence at a fixed x0
(converge.c: prepare + feedback without a shift until the QP step is below 1e-10) and
solves the same discretised OCP with IPOPT, written here from docs/dsl.md: the model's
equations (the pendulum of crosscheck.py, the race car of crosscheck_track.py with its
time dt/ds = 1/sdot as a fourth state), the Gauss-Legendre 1 integrator (2 steps per
interval, its stage equations as NLP constraints), the least squares, and the
`minimize [terminal] [linear] E` terms as they read: sum_k E(x_k, u_k) over the stages
0..N-1, E(x_N) at node N. Each case asserts:
  - the RTI converged (step < 1e-10, every call SOLVED);
  - its trajectory satisfies this file's dynamics and constraints;
  - its controls equal IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8;
  - the cost terms are active: IPOPT's plan without them differs (and, for the clipped
    case, the term's Hessian is indefinite at the solution; for the race, the track
    width or the lateral acceleration bound is reached).
"""
import json
import math
import os
import subprocess
import sys

from crosscheck import (IPOPT_OPTIONS, Checks, Rows, cli, compare_with_ipopt, flatten,
                        midpoint_stages, pend_rhs)
from crosscheck_track import L, curvature

INF = math.inf
PEND_X0 = [0.0, 0.35, 0.0, 0.0]
RACE_X0 = [0.0, 0.0, 9.0, 0.0, 3.0]  # n, alpha, v, t, and the clock s0


def pend_stage(ca, x, u):
    return ca.vertcat(x, u), [10, 10, 0.1, 0.1, 0.01]


def pend_terminal(ca, x):
    return x, [20, 20, 1, 1]


def race_rhs(ca, x, u, kappa):
    """d[n, alpha, v, t]/ds of racecar_body.rti with its time state."""
    n, al, v = x[0], x[1], x[2]
    a, de = u[0], u[1]
    sdot = v * ca.cos(al) / (1 - n * kappa)
    return ca.vertcat(v * ca.sin(al), v * ca.tan(de) / L - kappa * sdot, a - 0.02 * v**2,
                      1) / sdot


def race_stage(ca, x, u):
    return ca.vertcat(u[0], u[1], x[0]), [0.01, 1, 0.1]


PEND = dict(nx=4, nu=1, N=20, H=0.05, x0=PEND_X0, rhs=lambda ca, x, u, kap: pend_rhs(ca, x, u),
            stage=pend_stage, terminal=pend_terminal, ulo=[-30], uhi=[30], path=[], paths=[])
# an economic problem: no least squares, only the `minimize` terms
PEND_ECON = dict(PEND, stage=lambda ca, x, u: ([], []), terminal=None)
RACE = dict(nx=4, nu=2, N=20, H=1.0, x0=RACE_X0, rhs=race_rhs, stage=race_stage,
            terminal=None, ulo=[-4, -0.35], uhi=[4, 0.35],
            # (expression, lo, hi, uses the controls): a state-only one also at node N
            paths=[(lambda ca, x, u: x[2]**2 * ca.tan(u[1]) / L, -5, 5, True),
                   (lambda ca, x, u: x[0], -0.8, 0.8, False)])

# solver: (model, stage cost terms, terminal cost terms); each term a function of
# (ca, x, u) or (ca, x)
PROBLEMS = {
    "pend_linear": (PEND, [lambda ca, x, u: 2 * x[0] - 0.5 * x[3] + 0.1 * u[0]],
                    [lambda ca, x: 3 * x[0]]),
    "pend_general": (PEND, [lambda ca, x, u: 0.5 * ca.exp(2 * x[2]) + 0.02 * ca.exp(0.2 * u[0])],
                     [lambda ca, x: 30 * (1 - ca.cos(x[1])) + 5 * x[0]**4]),
    "pend_clipped": (PEND, [lambda ca, x, u: 3 * ca.cos(x[1]) + 0.2 * x[2] * x[3]], []),
    "race_time": (RACE, [], [lambda ca, x: x[3]]),
    "pend_econ": (PEND_ECON, [lambda ca, x, u: 5 * x[0]**2 + 5 * x[1]**2 + 0.05 * x[2]**2 +
                              0.05 * x[3]**2 + 0.005 * u[0]**2 + 0.2 * ca.exp(x[2])],
                  [lambda ca, x: 10 * x[0]**2 + 10 * x[1]**2 + 0.5 * x[2]**2 + 0.5 * x[3]**2]),
}

# case: (solver, threads)
CASES = {
    "linear_state_cost": ("pend_linear", 1),
    "linear_state_cost_2threads": ("pend_linear", 2),
    "general_cost": ("pend_general", 1),
    "general_cost_clipped": ("pend_clipped", 1),
    "minimum_time_race": ("race_time", 1),
    "minimum_time_race_2threads": ("race_time", 2),
    "economic_no_least_squares": ("pend_econ", 1),
}


class Ocp:
    """The discretised OCP of one solver, in CasADi; with_costs=False leaves out the
    `minimize` terms beyond least squares."""

    def __init__(self, ca, solver, with_costs=True):
        self.ca = ca
        self.m, stage_terms, term_terms = PROBLEMS[solver]
        self.stage_terms = stage_terms if with_costs else []
        self.term_terms = term_terms if with_costs else []
        m = self.m
        self.N, self.nx, self.nu, self.h = m["N"], m["nx"], m["nu"], m["H"] / 2
        self.x0 = m["x0"][:self.nx]
        if m is RACE:
            kf = curvature(ca, "cubic")
            s0 = m["x0"][4]
            self.kap = [[float(kf(s0 + k * m["H"] + (j + 0.5) * self.h)) for j in range(2)]
                        for k in range(self.N)]
        else:
            self.kap = [[0.0, 0.0] for _ in range(self.N)]

    def build(self, X, U, K):
        ca, m, N, nx = self.ca, self.m, self.N, self.nx
        J = 0
        rows = Rows()
        g, lbg, ubg, add = rows.g, rows.lo, rows.hi, rows.add

        add(X[0] - ca.DM(self.x0), [0] * nx, [0] * nx)
        for k in range(N):
            x, u = X[k], U[k]
            y, W = m["stage"](ca, x, u)
            J += 0.5 * sum(W[i] * y[i]**2 for i in range(len(W)))
            for c in self.stage_terms:
                J += c(ca, x, u)
            xs = x
            for j in range(2):
                Kj = K[2 * k + j]
                add(Kj - m["rhs"](ca, xs + 0.5 * self.h * Kj, u, self.kap[k][j]), [0] * nx,
                    [0] * nx)
                xs = xs + self.h * Kj
            add(X[k + 1] - xs, [0] * nx, [0] * nx)
            for f, lo, hi, uses_u in m["paths"]:
                if k > 0 or uses_u:  # a hard state-only bound at the fixed x_0: none
                    add(f(ca, x, u), lo, hi)
        x = X[N]
        if m["terminal"]:
            y, WN = m["terminal"](ca, x)
            J += 0.5 * sum(WN[i] * y[i]**2 for i in range(len(WN)))
        for c in self.term_terms:
            J += c(ca, x)
        for f, lo, hi, uses_u in m["paths"]:
            if not uses_u:
                add(f(ca, x, None), lo, hi)
        return J, ca.vertcat(*g), flatten(lbg), flatten(ubg)

    def solve(self):
        ca, N, nx, nu = self.ca, self.N, self.nx, self.nu
        X = [ca.SX.sym(f"x{k}", nx) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", nu) for k in range(N)]
        K = [ca.SX.sym(f"k{k}", nx) for k in range(2 * N)]
        J, g, lbg, ubg = self.build(X, U, K)
        w = ca.vertcat(*X, *U, *K)
        lbw = [-INF] * (nx * (N + 1)) + self.m["ulo"] * N + [-INF] * (2 * nx * N)
        ubw = [INF] * (nx * (N + 1)) + self.m["uhi"] * N + [INF] * (2 * nx * N)
        # the initial state held, time advancing at the initial speed (the race)
        xg = [list(self.x0) for _ in range(N + 1)]
        if self.m is RACE:
            for k in range(N + 1):
                xg[k][3] = k * self.m["H"] / self.x0[2]
        w0 = sum(xg, []) + [0.0] * (nu * N) + [0.0] * (2 * nx * N)
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": g}, IPOPT_OPTIONS)
        r = nlp(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        st = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        return dict(ok=st["success"], status=st["return_status"], J=float(r["f"]),
                    x=wv[:nx * (N + 1)], u=wv[nx * (N + 1):nx * (N + 1) + nu * N],
                    iterations=st["iter_count"])

    def evaluate(self, rti):
        """Objective and largest violation of the RTI's plan, its stage values solved
        from its own trajectory with this file's integrator equations."""
        ca, N, nx, nu = self.ca, self.N, self.nx, self.nu
        n = rti["nx"]
        X = [ca.DM(rti["x"][n * k:n * k + nx]) for k in range(N + 1)]
        U = [ca.DM(rti["u"][nu * k:nu * k + nu]) for k in range(N)]
        K = midpoint_stages(ca, X, U, self.h,
                            lambda x, u, k, j: self.m["rhs"](ca, x, u, self.kap[k][j]))
        J, g, lbg, ubg = self.build(X, U, K)
        gv = [float(v) for v in ca.DM(g).full().ravel()]
        viol = max(max(lo - v, v - hi, 0.0) for v, lo, hi in zip(gv, lbg, ubg))
        ubox = max(max(float(u[i]) - self.m["uhi"][i], self.m["ulo"][i] - float(u[i]))
                   for u in U for i in range(nu))
        return float(J), max(viol, ubox, 0.0)


def run_case(name, drivers):
    import casadi as ca

    solver, threads = CASES[name]
    ocp = Ocp(ca, solver)
    N, nx, nu = ocp.N, ocp.nx, ocp.nu
    cmd = [os.path.join(drivers, "converge_" + solver), str(threads)] + \
        [repr(v) for v in ocp.m["x0"]]
    rti = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    check = Checks()
    print(f"case {name}: solver {solver}, {threads} thread(s)")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}, "
          f"status {rti['status']}")
    J_rti, viol = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent model: violation {viol:.2e}")
    ip = ocp.solve()
    u_rti = rti["u"][:nu * N]
    compare_with_ipopt(check, ip, u_rti, J_rti)
    if ocp.m is PEND_ECON:  # the terms are the whole cost: the plan moves the cart
        moved = max(abs(v) for v in u_rti)
        check(moved > 1e-2, f"the terms alone drive the plan: max |u| {moved:.3g}")
    else:
        without = Ocp(ca, solver, with_costs=False).solve()
        dw = max(abs(a - b) for a, b in zip(u_rti, without["u"]))
        check(without["ok"] and dw > 1e-2,
              f"the cost terms change the plan: {dw:.3g} from the least squares' alone")
    n = rti["nx"]
    if solver == "pend_clipped":  # d^2/dtheta^2 of 3 cos(theta) < 0, v*omega indefinite
        hmin = min(-3 * math.cos(rti["x"][n * k + 1]) for k in range(N))
        check(hmin < -1, f"the term's Hessian is indefinite: theta curvature {hmin:.3g}")
    if solver == "race_time":
        t_rti, t_ip = rti["x"][n * N + 3], ip["x"][nx * N + 3]
        check(abs(t_rti - t_ip) <= 1e-8 and t_rti < without["x"][nx * N + 3] - 1e-2,
              f"time at x_N: {t_rti:.12g} s (IPOPT {t_ip:.12g}, without the time cost "
              f"{without['x'][nx * N + 3]:.6g})")
        reach = min(min(abs(abs(rti["x"][n * k]) - 0.8) for k in range(1, N + 1)),
                    min(abs(abs(rti["x"][n * k + 2]**2 * math.tan(u_rti[nu * k + 1]) / L) - 5)
                        for k in range(N)))
        check(reach <= 1e-8, f"track width or lateral acceleration bound reached: {reach:.2e}")
    return not check.fails


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
