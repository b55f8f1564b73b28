#!/usr/bin/env python3
"""The converged real-time iteration of rtigen's generated NMPC against IPOPT (CasADi).

Each case runs one generated solver of features.rti to convergence at a fixed x0
(converge.c: prepare + feedback without a shift until the QP step is below 1e-10) and
solves the same discretised OCP with IPOPT. The OCP is written here from the documented
semantics (docs/dsl.md), not from the generated code: the pendulum's equations, the
Gauss-Legendre 1 integrator (implicit midpoint, its stage equations as NLP constraints),
the least-squares costs, the soft bounds (lo + c - s <= h <= hi - c + s, s >= 0, cost
l1 s + l2 s^2 / 2, on every stage and, for a bound on the states only, at node N with its
own slack), the hard bounds (a state-only one also at node N, not at the fixed node 0),
the linear cost, the terminal bounds (node N only), the piecewise residual. Each case
asserts:
  - the RTI converged (step < 1e-10, every call SOLVED);
  - its trajectory satisfies this file's dynamics and constraints;
  - its controls equal IPOPT's to 1e-6 relative and its objective IPOPT's to 1e-8;
  - the feature is active (a slack used, a bound reached) or, where meant, inactive.
"""
import argparse
import json
import math
import os
import subprocess
import sys

X0 = [0.0, 0.35, 0.0, 0.0]
M, MB, L, G = 1.0, 0.1, 0.8, 9.81  # cart mass, bob mass, rod length, gravity
INF = math.inf
# tight enough that the optimum is known to far below the checks' 1e-6
IPOPT_OPTIONS = {"print_time": False, "ipopt": {
    "print_level": 0, "tol": 1e-13, "constr_viol_tol": 1e-13, "acceptable_iter": 0,
    "bound_relax_factor": 0.0, "max_iter": 1000, "mu_strategy": "adaptive"}}


def pend_rhs(ca, x, u):
    p, th, v, om = x[0], x[1], x[2], x[3]
    F = u[0]
    s, c = ca.sin(th), ca.cos(th)
    den = M + MB - MB * c**2
    return ca.vertcat(v, om, (-MB * L * s * om**2 + MB * G * c * s + F) / den,
                      (-MB * L * c * s * om**2 + F * c + (M + MB) * G * s) / (L * den))


# The constraint expressions of features.rti: (function of x, u; uses the control).
EXPRS = {
    "p": (lambda ca, x, u: x[0], False),
    "v": (lambda ca, x, u: x[2], False),
    "theta": (lambda ca, x, u: x[1], False),
    "omega": (lambda ca, x, u: x[3], False),
    "Fv": (lambda ca, x, u: u[0] * x[2], True),
    "bob": (lambda ca, x, u: x[0] - L * ca.sin(x[1]), False),
    "vcos": (lambda ca, x, u: x[2] * ca.cos(x[1]) + 0.1 * x[3], False),
    "F": (lambda ca, x, u: u[0], True),
}


def asymmetric_angle(ca, x, u):
    """pend_piecewise's stage residual: the angle counted twice when positive."""
    return [x[0], ca.if_else(x[1] > 0, 2 * x[1], x[1]), x[2], x[3], u[0]]


def bound(expr, lo, hi, soft=False, l1=0.0, l2=0.0, backoff=0.0, terminal=False):
    """A `bound` (terminal=False) or a `terminal bound` (on x_N only); the terminal ones
    come after every path bound, so a path bound's index is its row on the stages."""
    return dict(expr=expr, lo=lo, hi=hi, soft=soft, l1=l1, l2=l2, backoff=backoff,
                terminal=terminal)


STAGE_W = [10, 10, 0.1, 0.1, 0.01]
SOFT_SET = [bound("p", -0.25, 0.25, True, 1, 20, 0.02), bound("Fv", -1.5, 1.5, True, 0.5, 5),
            bound("omega", -20, 20, True, 3, 30)]
PROBLEMS = {
    "pend_l1": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30,
                    bounds=[bound("p", -0.25, 0.25, True, l1=2)]),
    "pend_l2": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30,
                    bounds=[bound("p", -0.25, 0.25, True, l2=50)]),
    "pend_soft": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30, bounds=SOFT_SET),
    "pend_predicted": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30, bounds=SOFT_SET),
    "pend_implicit": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30, bounds=SOFT_SET),
    "pend_path": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30, linear=0.4,
                      bounds=[bound("bob", -0.45, 0.45), bound("v", -0.9, 0.9, True, l1=4)]),
    "pend_terminal": dict(N=10, T=0.5, W=[10, 1, 0.1, 0.1, 0.01], WN=[1, 1, 1, 1], F=10,
                          bounds=[bound("theta", -0.5, 0.12, True, l1=1, l2=200)]),
    "pend_tbound": dict(N=20, T=1.0, W=[10, 1, 0.1, 0.1, 0.01], WN=[1, 1, 1, 1], F=30,
                        bounds=[bound("bob", -0.05, 0.05, terminal=True),
                                bound("vcos", -0.2, 0.2, True, l1=1, l2=100, terminal=True)]),
    "pend_piecewise": dict(N=20, T=1.0, W=STAGE_W, WN=[20, 20, 1, 1], F=30,
                           # abs(F) <= 8 of features.rti as the equivalent smooth
                           # -8 <= F <= 8: IPOPT stalls at the kink of |F| from F = 0
                           residual=asymmetric_angle, bounds=[bound("F", -8, 8)]),
}

# case: (solver, threads, per-stage bounds {stage: (lo list, hi list)}, what must be active)
# "active" entries: ("slack", bound index, "path"|"N", True = used / False = zero),
# ("reach", bound index) a hard bound reached on some stage, ("reachN", i) at node N,
# ("reachU", i) a bound on the controls at some stage, ("both_signs", state index) the
# state on both sides of 0 (an if() on it takes both branches).
STAGE_BOUNDS = {**{k: ([-0.12, -1.5, -20], [0.12, 1.5, 20]) for k in range(5, 10)},
                20: ([-0.1, -20], [0.1, 20])}
CASES = {
    "soft_l1_only": ("pend_l1", 1, {}, [("slack", 0, "path", True)]),
    "soft_l2_only": ("pend_l2", 1, {}, [("slack", 0, "path", True)]),
    "soft_both_backoff": ("pend_soft", 1, {}, [("slack", 0, "path", True),
                                               ("slack", 1, "path", True),
                                               ("slack", 2, "path", False)]),
    "soft_both_backoff_2threads": ("pend_soft", 2, {}, [("slack", 0, "path", True)]),
    "stage_bounds_at_run_time": ("pend_soft", 1, STAGE_BOUNDS, [("slack", 0, "path", True)]),
    "warmstart_predicted": ("pend_predicted", 1, {}, [("slack", 0, "path", True)]),
    "warmstart_predicted_2threads": ("pend_predicted", 2, {}, [("slack", 1, "path", True)]),
    "qp_basis_implicit": ("pend_implicit", 1, {}, [("slack", 0, "path", True),
                                                   ("slack", 1, "path", True)]),
    "qp_basis_implicit_2threads": ("pend_implicit", 2, STAGE_BOUNDS, [("slack", 0, "path", True)]),
    "linear_cost_and_path": ("pend_path", 1, {}, [("reach", 0), ("slack", 1, "path", True)]),
    "terminal_soft": ("pend_terminal", 1, {}, [("slack", 0, "N", True)]),
    "terminal_soft_2threads": ("pend_terminal", 2, {}, [("slack", 0, "N", True)]),
    "terminal_bounds": ("pend_tbound", 1, {}, [("reachN", 0), ("slack", 1, "N", True)]),
    "terminal_bounds_2threads": ("pend_tbound", 2, {}, [("reachN", 0), ("slack", 1, "N", True)]),
    "piecewise": ("pend_piecewise", 1, {}, [("reachU", 0), ("both_signs", 1)]),
}


class Ocp:
    """The discretised OCP of one solver, in CasADi."""

    def __init__(self, ca, prob, stage_bounds):
        self.ca, self.prob = ca, prob
        self.N, self.nx, self.nu = prob["N"], 4, 1
        self.h = prob["T"] / prob["N"] / 2  # gl1, 2 steps per interval
        self.bounds = prob["bounds"]
        self.path = [i for i, b in enumerate(self.bounds) if not b["terminal"]]
        assert all(self.bounds[i]["terminal"] for i in range(len(self.path), len(self.bounds)))
        self.term = [i for i, b in enumerate(self.bounds) if not EXPRS[b["expr"]][1]]
        self.ns = sum(1 for i in self.path if self.bounds[i]["soft"])
        self.nsn = sum(1 for i in self.term if self.bounds[i]["soft"])
        self.stage_bounds = stage_bounds

    def limits(self, k, i):
        """Bounds of path constraint i at stage k (k = N: of the terminal ones)."""
        b = self.bounds[i]
        if k in self.stage_bounds:
            lo, hi = self.stage_bounds[k]
            j = self.term.index(i) if k == self.N else i
            return lo[j], hi[j]
        return b["lo"], b["hi"]

    def build(self, X, U, K, S, SN):
        """Objective and constraints (g, lbg, ubg) over the symbols or values given."""
        ca, N, prob = self.ca, self.N, self.prob
        W, WN = prob["W"], prob["WN"]
        J = 0
        rows = Rows()
        g, lbg, ubg, add = rows.g, rows.lo, rows.hi, rows.add

        add(X[0] - ca.DM(X0), [0] * 4, [0] * 4)
        for k in range(N):
            x, u = X[k], U[k]
            y = ca.vertcat(*prob["residual"](ca, x, u)) if "residual" in prob else ca.vertcat(x, u)
            J += 0.5 * sum(W[i] * y[i]**2 for i in range(5))
            J += prob.get("linear", 0.0) * u[0]
            xs = x
            for j in range(2):
                Kj = K[2 * k + j]
                add(Kj - pend_rhs(ca, xs + 0.5 * self.h * Kj, u), [0] * 4, [0] * 4)
                xs = xs + self.h * Kj
            add(X[k + 1] - xs, [0] * 4, [0] * 4)
            si = 0
            for i in self.path:
                b = self.bounds[i]
                f, uses_u = EXPRS[b["expr"]]
                e = f(ca, x, u)
                lo, hi = self.limits(k, i)
                if b["soft"]:
                    s = S[k][si]
                    si += 1
                    J += b["l1"] * s + 0.5 * b["l2"] * s**2
                    add(e + s, lo + b["backoff"], INF)
                    add(e - s, -INF, hi - b["backoff"])
                elif k > 0 or uses_u:  # a hard state-only bound at the fixed x_0: none
                    add(e, lo, hi)
        x = X[N]
        J += 0.5 * sum(WN[i] * x[i]**2 for i in range(4))
        sn = 0
        for i in self.term:
            b = self.bounds[i]
            e = EXPRS[b["expr"]][0](ca, x, None)
            lo, hi = self.limits(N, i)
            if b["soft"]:
                s = SN[sn]
                sn += 1
                J += b["l1"] * s + 0.5 * b["l2"] * s**2
                add(e + s, lo + b["backoff"], INF)
                add(e - s, -INF, hi - b["backoff"])
            else:
                add(e, lo, hi)
        return J, ca.vertcat(*g), lbg, ubg

    def solve(self):
        ca, N = self.ca, self.N
        X = [ca.SX.sym(f"x{k}", 4) for k in range(N + 1)]
        U = [ca.SX.sym(f"u{k}", 1) for k in range(N)]
        K = [ca.SX.sym(f"k{k}", 4) for k in range(2 * N)]
        S = [ca.SX.sym(f"s{k}", self.ns) for k in range(N)]
        SN = ca.SX.sym("sN", self.nsn)
        J, g, lbg, ubg = self.build(X, U, K, S, SN)
        lbg, ubg = flatten(lbg), flatten(ubg)
        w = ca.vertcat(*X, *U, *K, *S, SN)
        lbw = [-INF] * (4 * (N + 1)) + [-self.prob["F"]] * N + [-INF] * (8 * N) \
            + [0.0] * (self.ns * N + self.nsn)
        ubw = [INF] * (4 * (N + 1)) + [self.prob["F"]] * N + [INF] * (8 * N) \
            + [INF] * (self.ns * N + self.nsn)
        w0 = X0 * (N + 1) + [0.0] * N + [0.0] * (8 * N) + [0.0] * (self.ns * N + self.nsn)
        nlp = ca.nlpsol("nlp", "ipopt", {"x": w, "f": J, "g": g}, IPOPT_OPTIONS)
        r = nlp(x0=w0, lbx=lbw, ubx=ubw, lbg=lbg, ubg=ubg)
        stats = nlp.stats()
        wv = [float(v) for v in r["x"].full().ravel()]
        U_opt = wv[4 * (N + 1):4 * (N + 1) + N]
        return dict(ok=stats["success"], status=stats["return_status"], J=float(r["f"]),
                    u=U_opt, iterations=stats["iter_count"])

    def evaluate(self, rti):
        """Objective and largest constraint violation of the RTI's plan, with the stage
        values K solved from its trajectory (the integrator's own equations)."""
        ca, N = self.ca, self.N
        nv = rti["nv"]
        X = [ca.DM(rti["x"][4 * k:4 * k + 4]) for k in range(N + 1)]
        U = [ca.DM([rti["u"][nv * k]]) for k in range(N)]
        S = [ca.DM(rti["u"][nv * k + 1:nv * k + nv]) for k in range(N)]
        SN = ca.DM(rti["u"][nv * N:nv * N + rti["nsn"]])
        K = []
        kv = ca.SX.sym("k", 4)
        for k in range(N):
            xs = X[k]
            for j in range(2):
                res = ca.Function("res", [kv], [kv - pend_rhs(ca, xs + 0.5 * self.h * kv, U[k])])
                Kj = ca.rootfinder("rf", "newton", res, {"abstol": 1e-15, "max_iter": 100})(
                    pend_rhs(ca, xs, U[k]))
                K.append(Kj)
                xs = xs + self.h * Kj
        J, g, lbg, ubg = self.build(X, U, K, S, SN)
        gv = [float(v) for v in ca.DM(g).full().ravel()]
        lbg, ubg = flatten(lbg), flatten(ubg)
        viol = max(max(l - v, v - u, 0.0) for v, l, u in zip(gv, lbg, ubg))
        return float(J), viol, [float(u[0]) for u in U], S, SN


def flatten(v):
    out = []
    for e in v:
        out.extend(e if isinstance(e, list) else [e])
    return out


def run_case(name, drivers):
    import casadi as ca

    solver, threads, stage_bounds, active = CASES[name]
    prob = PROBLEMS[solver]
    ocp = Ocp(ca, prob, stage_bounds)
    cmd = [os.path.join(drivers, "converge_" + solver), str(threads)] + [repr(v) for v in X0]
    for k, (lo, hi) in sorted(stage_bounds.items()):
        cmd += [str(k)] + [repr(v) for v in lo] + [repr(v) for v in hi]
    rti = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    check = Checks()
    print(f"case {name}: solver {solver}, {threads} thread(s)")
    check(rti["status"] == 0 and rti["prepare_status"] == 0 and rti["step"] < 1e-10,
          f"RTI converged: {rti['iterations']} iterations, last step {rti['step']:.2e}, "
          f"status {rti['status']}")
    check(rti["nsn"] == ocp.nsn and rti["nv"] == 1 + ocp.ns,
          f"slacks: {rti['nv'] - 1} per stage, {rti['nsn']} at N (expected {ocp.ns}, {ocp.nsn})")
    J_rti, viol, u_rti, S, SN = ocp.evaluate(rti)
    check(viol <= 1e-8, f"RTI plan feasible in the independent model: violation {viol:.2e}")
    compare_with_ipopt(check, ocp.solve(), u_rti, J_rti)
    soft_path = [i for i in ocp.path if prob["bounds"][i]["soft"]]
    soft_term = [i for i in ocp.term if prob["bounds"][i]["soft"]]
    for a in active:
        if a[0] == "slack":
            _, i, where, used = a
            if where == "path":
                j = soft_path.index(i)
                smax = max(float(s[j]) for s in S)
            else:
                smax = float(SN[soft_term.index(i)])
            ok = smax > 1e-4 if used else smax <= 1e-9
            check(ok, f"slack of bound {i} ({prob['bounds'][i]['expr']}) at "
                      f"{'the stages' if where == 'path' else 'node N'}: max {smax:.3e}, "
                      f"{'used' if used else 'unused'} as meant")
        elif a[0] == "both_signs":  # the if() of the residual takes both branches
            v = [rti["x"][4 * k + a[1]] for k in range(1, ocp.N)]
            check(min(v) < -1e-3 and max(v) > 1e-3,
                  f"state {a[1]} on both sides of the if(): {min(v):.3g} .. {max(v):.3g}")
        elif a[0] == "reachU":  # a bound on the controls reached at some stage
            i = a[1]
            f = EXPRS[prob["bounds"][i]["expr"]][0]
            gap = min(min(abs(float(f(ca, None, [u])) - b) for b in ocp.limits(k, i))
                      for k, u in enumerate(u_rti))
            check(gap <= 1e-8, f"hard bound {i} ({prob['bounds'][i]['expr']}) reached: "
                               f"closest {gap:.2e}")
        else:
            i = a[1]
            f = EXPRS[prob["bounds"][i]["expr"]][0]
            nodes = [ocp.N] if a[0] == "reachN" else range(1, ocp.N + 1)
            gap = min(min(abs(float(f(ca, ca.DM(rti["x"][4 * k:4 * k + 4]), None)) - b)
                          for b in ocp.limits(k, i)) for k in nodes)
            check(gap <= 1e-8, f"hard bound {i} ({prob['bounds'][i]['expr']}) reached: "
                               f"closest {gap:.2e}")
    return not check.fails


class Rows:
    """An NLP's constraint rows with their bounds: add(expr, lo, hi) appends one block."""

    def __init__(self):
        self.g, self.lo, self.hi = [], [], []

    def add(self, expr, lo, hi):
        self.g.append(expr)
        self.lo.append(lo)
        self.hi.append(hi)


def midpoint_stages(ca, X, U, h, rhs, steps=2):
    """The stage values K of a plan (X, U) under the Gauss-Legendre 1 integrator with
    `steps` steps of length h per interval: each step's K = rhs(x + h/2 K, u, k, j)
    solved by Newton from rhs(x, u, k, j) (k the interval, j the step)."""
    K = []
    kv = ca.SX.sym("k", X[0].shape[0])
    for k in range(len(U)):
        xs = X[k]
        for j in range(steps):
            res = ca.Function("res", [kv], [kv - rhs(xs + 0.5 * h * kv, U[k], k, j)])
            Kj = ca.rootfinder("rf", "newton", res, {"abstol": 1e-15, "max_iter": 100})(
                rhs(xs, U[k], k, j))
            K.append(Kj)
            xs = xs + h * Kj
    return K


def compare_with_ipopt(check, ip, u_rti, J_rti):
    """IPOPT solved; the RTI's controls equal its to 1e-6 relative, its objective to 1e-8."""
    check(ip["ok"], f"IPOPT: {ip['status']} after {ip['iterations']} iterations")
    du = max(abs(a - b) for a, b in zip(u_rti, ip["u"]))
    scale = max(1.0, max(abs(b) for b in ip["u"]))
    check(du <= 1e-6 * scale, f"controls: max |u_rti - u_ipopt| = {du:.2e} (scale {scale:.3g})")
    dJ = abs(J_rti - ip["J"])
    check(dJ <= 1e-8 * max(1.0, abs(ip["J"])),
          f"objective: {J_rti:.15g} against {ip['J']:.15g} (difference {dJ:.2e})")


def cli(doc, cases_by_name, run):
    """The command line of a cross-check script: --list, or run the cases given."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--list", action="store_true", help="print the case names")
    ap.add_argument("--drivers", help="folder of the converge_<solver> executables")
    ap.add_argument("--case", action="append", help="case to run (default: all)")
    args = ap.parse_args()
    if args.list:
        print("\n".join(cases_by_name))
        return 0
    cases = args.case or list(cases_by_name)
    passed = sum(run(c, args.drivers) for c in cases)
    print(f"{passed} passed, {len(cases) - passed} failed")
    return 0 if passed == len(cases) else 1


class Checks:
    """Prints each check as it is made; `fails` lists those that failed."""

    def __init__(self):
        self.fails = []

    def __call__(self, ok, what):
        print(("  ok    " if ok else "  FAIL  ") + what)
        if not ok:
            self.fails.append(what)


if __name__ == "__main__":
    sys.exit(cli(__doc__, CASES, run_case))
