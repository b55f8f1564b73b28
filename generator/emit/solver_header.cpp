// public_header and internal_header (see solver_header.hpp). The API's text follows
// OSQP's manner: each call says what it reads and writes, the array sizes and layouts,
// when to call it, and what every status it returns leaves behind.
#include "emit/solver_header.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "dsl/diagnostics.hpp"
#include "emit/c_number.hpp"
#include "emit/kernel_text.hpp"
#include "emit/model_emitter.hpp"
#include "emit/solver_costs.hpp"
#include "emit/solver_perstage.hpp"
#include "emit/rounding_emitter.hpp"
#include "emit/solver_ranges.hpp"
#include "kernels/kernel_registry.hpp"

namespace rtigen::emit {

namespace {

// "model/<file relative to the model's folder>:<line>": the kit's copy of the line.
std::string where(const SolverLayout& L, const dsl::SourceLoc& l) {
  namespace fs = std::filesystem;
  fs::path rel = fs::path(l.file).lexically_relative(L.source_dir.empty() ? "." : L.source_dir);
  if (rel.empty() || *rel.begin() == "..") rel = fs::path(l.file).filename();
  return "model/" + rel.generic_string() + ":" + std::to_string(l.line);
}

// The input rates: the penalty and rows they add, each with its model line.
std::string rates_text(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  if (P.rates.empty()) return "";
  std::ostringstream s;
  s << " *     Input rates, k = 0..N-1, u_{-1} the control applied at the previous sample\n"
    << " *     (set_previous_control; shift sets it to the control feedback wrote):\n";
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(v <= -1e300 ? "-inf" : v >= 1e300 ? "inf" : buf);
  };
  for (const ocp::Rate& r : P.rates) {
    const std::string u = L.model->controls[r.control].name;
    if (r.penalised)
      s << " *       + sum_k 1/2 " << num(r.weight) << " (" << u << "_k - " << u << "_{k-1})^2  ("
        << where(L, r.weight_loc) << ")\n";
    if (r.bounded)
      s << " *       " << num(r.lo) << " <= " << u << "_k - " << u << "_{k-1} <= " << num(r.hi)
        << ", hard  (" << where(L, r.bound_loc)
        << ")\n";
  }
  return s.str();
}

// The problem solved, in the notation the calls below use.
std::string problem_text(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const model::Model& m = *L.model;
  const std::string t = m.independent ? m.independent->name : std::string("t");
  std::ostringstream s;
  if (!L.mhe) {
    s << " * The problem, solved approximately once per sample by one Gauss-Newton step (RTI):\n"
      << " *   minimise over x_0..x_N, u_0..u_{N-1}   (N = " << P.N << " intervals over "
      << c_number(P.horizon) << " in " << t << ")\n"
      << " *     sum_k 1/2 |r(x_k, u_k) - yref_k|^2_W + 1/2 |rN(x_N) - yrefN|^2_WN\n"
      << (P.stage.zero_filler ? " *     (no least squares in the file: r = u with W = 0, so that set_weight can add one)\n" : "")
      << " *     + sum_k (l1' s_k + 1/2 s_k' diag(l2) s_k) + l1N' s_N + 1/2 s_N' diag(l2N) s_N\n"
      << cost_text(P, [&](const dsl::SourceLoc& l) { return where(L, l); })
      << " *   subject to x_0 = x0 (the state measured at the sample: feedback's argument),\n"
      << " *     x_{k+1} = F(x_k, u_k, p_k) (the model integrated over one interval),\n"
      << " *     lbu <= u_k <= ubu, lbh - s_k <= h(x_k, u_k) <= ubh + s_k (s_k only on soft\n"
      << " *     rows), s_k >= 0, and lbhN - s_N <= hN(x_N) <= ubhN + s_N: the path rows on\n"
      << " *     the states alone hold at node N too, a soft one with a slack s_N >= 0 of its\n"
      << " *     own; a soft row's bounds are tightened by its backoff.\n";
    s << rates_text(L);
    bool terminal_only = false;
    for (const ocp::Constraint& c : P.constraints) terminal_only = terminal_only || c.terminal;
    if (terminal_only)
      s << " *     The `terminal bound` rows of hN hold at node N only.\n";
  } else {
    s << " * The estimation problem, solved approximately once per sample by one Gauss-Newton\n"
      << " * step (RTI) over a moving window of N = " << P.N << " intervals (" << c_number(P.horizon)
      << " in " << t << "); node N is the newest:\n"
      << " *   minimise over x_0..x_N, w_0..w_{N-1}\n"
      << " *     |Pa (x_0 - xbar)|^2 (arrival cost: what the window has forgotten)\n"
      << " *     + sum_k 1/2 |r(x_k, w_k) - y_k|^2_W + 1/2 |h(x_N) - y_N|^2_WN + linear cost\n"
      << " *   subject to x_{k+1} = F(x_k, w_k, p_k) (the model integrated over one interval).\n"
      << " * x_0 is free (no measured state); w_k are the model's controls: the applied ones,\n"
      << " * measured (their residual is w_k - u_applied_k), and the Huber split variables.\n"
      << " * r stacks the state measurements h(x_k), the applied controls, the Huber\n"
      << " * residuals; the terminal residual is h(x_N) alone, compared with the newest y.\n";
  }
  if (m.clock >= 0)
    s << " * x[" << m.clock << "] is the independent variable " << m.states[m.clock].name
      << " itself (d" << m.states[m.clock].name << "/d" << t << " = 1), as the model uses it:\n"
      << " * x0[" << m.clock << "] is the current " << m.states[m.clock].name
      << "; the integrator evaluates the model at each interval's start\n"
      << " * plus its stages' offsets.\n";
  if (m.nz() > 0) {
    s << " * The model is an index-1 DAE: der x = f(x, z, u, p), 0 = g(x, z, u, p) with the\n"
      << " * algebraic states z = (";
    for (int k = 0; k < m.nz(); ++k) s << (k ? ", " : "") << m.algebraics[k].name;
    s << "), dg/dz nonsingular. Wherever z appears (f, r, h)\n"
      << " * it is solved from g = 0 at that point by Newton's method from z = 0, the\n"
      << " * derivatives through dz/d(x, u) = -(dg/dz)^-1 dg/d(x, u); at a node k, z is the one\n"
      << " * consistent with x_k, u_k. Where g = 0 is not solved (dg/dz singular, no\n"
      << " * convergence) the interval fails as an integrator failure.\n";
  }
  std::vector<sym::Expr> roots = m.xdot;  // what this solver evaluates
  roots.insert(roots.end(), P.stage.residual.begin(), P.stage.residual.end());
  if (P.terminal) roots.insert(roots.end(), P.terminal->residual.begin(), P.terminal->residual.end());
  for (const ocp::Constraint& c : P.constraints) roots.push_back(c.expr);
  for (const ocp::CostTerm& c : P.cost_terms) roots.push_back(c.expr);
  if (m.graph->uses(roots, sym::Op::Select))
    s << " * Piecewise functions (if, abs, min, max) appear: their derivatives jump where\n"
      << " * they switch, so an optimum at a switch may make the iteration chatter.\n";
  for (const auto& [name, k] : m.tables) {
    const sym::PiecewisePoly& tb = m.graph->table_data(k);
    s << " * Table " << name << ": " << (tb.degree == 1 ? "linear" : "cubic (natural spline)")
      << " on " << tb.segments() + 1 << " breakpoints in [" << c_number(tb.x.front()) << ", "
      << c_number(tb.x.back()) << "], "
      << (tb.outside == sym::Outside::Clamp ? "clamped" : "extrapolated") << " outside.\n";
  }
  for (const model::Model::External& x : m.externals) {
    const sym::ExternalFn& f = m.graph->external_data(x.index);
    s << " * External function " << x.name << " (" << f.nargs << " arguments, " << f.nout
      << " outputs): the user's " << f.name << " and " << f.name << "_jac (" << where(L, x.loc)
      << "),\n * linked from the library " << m.name << "_external; its Jacobian is the derivative.\n";
  }
  return s.str();
}

// The measurements' layout in y (MHE): one line per `measure` of state functions.
std::string measurement_layout(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  std::ostringstream s;
  s << " * Layout of y (feedback's measurement, " << L.nyn << " values), in the model's units:\n";
  int at = 0;
  for (const ocp::Measurement& ms : P.measurements) {
    int n = 0;
    for (sym::Expr e : ms.values) {
      bool control = false;
      for (sym::Expr u : L.model->u_vars()) control = control || u == e;
      n += control ? 0 : 1;
    }
    if (n == 0) continue;
    s << " *   y[" << at << (n > 1 ? ".." + std::to_string(at + n - 1) : std::string()) << "]: the `measure` of "
      << where(L, ms.loc) << " (" << n << " value" << (n > 1 ? "s" : "") << ")\n";
    at += n;
  }
  s << " * u_applied holds the plant's " << (L.nu - 2 * static_cast<int>(P.hubers.size()))
    << " controls (the model's first), in the model's order.\n";
  return s.str();
}

// The path and terminal rows, named, with the model line they come from.
std::string constraint_text(const SolverLayout& L) {
  std::ostringstream s;
  if (L.nh > 0) {
    s << " *\n * Path constraints (set_constraint_bounds, stages 0..N-1: lo/hi[" << L.PU << "_NH]):\n";
    for (int i = 0; i < L.nh; ++i)
      s << " *   " << i << " " << row_name(L, false, i) << ": " << (L.path[i]->soft ? "soft" : "hard")
        << "  (" << where(L, L.path[i]->loc) << ")\n";
  }
  if (L.nhn > 0) {
    s << " * Terminal constraints (set_constraint_bounds, stage N: lo/hi[" << L.PU << "_NHN]):\n";
    for (int i = 0; i < L.nhn; ++i)
      s << " *   " << i << " " << row_name(L, true, i) << ": "
        << (L.terminal[i]->soft ? "soft, a slack of its own" : "hard") << "  ("
        << where(L, L.terminal[i]->loc) << ")\n";
  }
  return s.str();
}

// #define <PU>_H_<NAME> i: the rows' indices by name (a repeated name gets its index).
std::string row_macros(const SolverLayout& L) {
  std::ostringstream s;
  for (int term = 0; term < 2; ++term) {
    std::map<std::string, int> seen;
    const int n = term ? L.nhn : L.nh;
    for (int i = 0; i < n; ++i) {
      std::string name = upper(row_name(L, term, i));
      if (seen[name]++) name += "_" + std::to_string(i);
      s << "#define " << L.PU << (term ? "_HN_" : "_H_") << name << " " << i << " /* "
        << where(L, (term ? L.terminal : L.path)[i]->loc) << " */\n";
    }
  }
  return s.str();
}

// The ranges the calls check (solver_ranges.hpp): each parameter's declared range, each
// measured state's plausibility.
std::string ranges_text(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const model::Model& m = *L.model;
  std::ostringstream s;
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  auto range = [&](const std::optional<double>& lo, const std::optional<double>& hi,
                   const char* none) {
    return "[" + (lo ? num(*lo) : "-" + std::string(none)) + ", " +
           (hi ? num(*hi) : std::string(none)) + "]";
  };
  const RangeTable pr = param_ranges(P);
  bool any = false;
  for (int i = 0; i < L.np; ++i) any = any || m.params[i].range.has_value();
  if (any) {
    s << " *\n * Parameter ranges (set_params: a value outside is BAD_ARGUMENT):\n";
    for (int i = 0; i < L.np; ++i)
      if (m.params[i].range)
        s << " *   p[" << i << "] " << m.params[i].name << " in " << range(pr.lo[i], pr.hi[i], "inf")
          << "  (" << where(L, m.params[i].range->loc) << ")\n";
  }
  const RangeTable xr = state_plausibility(P);
  std::ostringstream xs;
  auto line = [&](const std::string& entry, int i) {
    if (!xr.lo[i] && !xr.hi[i]) return;
    xs << " *   " << entry << " " << m.states[i].name << " in "
       << range(xr.lo[i], xr.hi[i], "PLAUSIBLE_MAX") << "  ("
       << (m.states[i].range ? "declared, " + where(L, m.states[i].range->loc)
                             : std::string("its hard bounds widened")) << ")\n";
  };
  if (L.mhe) {
    const std::vector<int> ms = measured_states(P);
    for (size_t k = 0; k < ms.size(); ++k)
      if (ms[k] >= 0) line("y[" + std::to_string(k) + "]", ms[k]);
  } else {
    for (int i = 0; i < L.nx; ++i) line("x[" + std::to_string(i) + "]", i);
  }
  s << " *\n * Plausibility of " << (L.mhe ? "y (feedback's measurement)" : "x0 (feedback's measured state)")
    << ": a value outside is IMPLAUSIBLE_INPUT.\n * Each entry's range is +-" << L.PU
    << "_PLAUSIBLE_MAX (1e8, #define it to change)" << (xs.str().empty() ? ".\n" : ", but:\n")
    << xs.str();
  if (!L.mhe) {  // the references' (set_reference), entry by entry where not +-PLAUSIBLE_MAX
    std::ostringstream rs;
    auto refs = [&](const char* what, const std::vector<sym::Expr>& res) {
      const RangeTable t = reference_plausibility(P, res);
      for (std::size_t r = 0; r < res.size(); ++r)
        if (t.lo[r] || t.hi[r])
          rs << " *   " << what << "[" << r << "] in " << range(t.lo[r], t.hi[r], "PLAUSIBLE_MAX") << "\n";
    };
    refs("yref", P.stage.residual);
    if (P.terminal) refs("yrefN", P.terminal->residual);
    if (!rs.str().empty())
      s << " *\n * Plausibility of the references (set_reference: a value outside is\n"
           " * IMPLAUSIBLE_INPUT, get_reference_range): an entry that is a state takes its\n"
           " * range above, else its bounds, soft ones too, widened the same way; a control\n"
           " * its bounds widened; any other +-PLAUSIBLE_MAX:\n"
        << rs.str();
  }
  return s.str();
}

std::string overview(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const model::Model& m = *L.model;
  const std::string p = L.p;
  std::ostringstream s;
  s << "/* " << p << ".h: the API of '" << p << "', a real-time iteration "
    << (L.mhe ? "moving horizon estimator (MHE)" : "NMPC solver") << " for the model '" << m.name
    << "'\n * (" << where(L, P.loc) << "), generated by rtigen. Internals: " << p << "_internal.h.\n *\n"
    << problem_text(L) << perstage_text(L) << " *\n"
    << " * Sizes: nx " << L.nx << ", nu " << L.nu << ", np " << L.np << ", ny " << L.ny << ", nyN "
    << L.nyn << ", slacks " << L.ns << " per stage and " << L.nsn << " at N, path rows " << L.nh << ", terminal rows " << L.nhn << ".\n"
    << " * Arrays: reals are " << p << "_real ("
    << (P.precision == model::Precision::Single ? "float: generated in single precision" : "double")
    << "),\n"
    << " * matrices column-major, vectors in the order of the model's declarations (see\n"
    << " * " << m.name << "_model.h), values in the model's units; sizes below (NX, NU, NY, ...)\n"
    << " * are the " << L.PU << "_NX, ... macros. Infinite bounds: +-1e300 (float: +-3e38).\n"
    << " * No call allocates, blocks on I/O or keeps global state: everything is in the\n"
    << " * struct (static or stack storage, sizeof(" << p << "_solver) bytes). Threads: with\n"
    << " * OpenMP (-fopenmp) prepare runs the intervals in parallel; one thread by default.\n"
    << " *\n * Use:\n"
    << " *   static " << p << "_solver s;                 (storage of your choice)\n"
    << " *   " << p << "_init(&s);                        once\n"
    << " *   every sample:\n"
    << " *     " << p << "_prepare(&s);                   before the measurement\n";
  if (L.mhe)
    s << " *     " << p << "_feedback(&s, y, u_applied, x_est); with the measurement\n";
  else
    s << " *     " << p << "_feedback(&s, x0, u0);         at the measurement: apply u0 now\n";
  s << " *     " << p << "_shift(&s);                     for the next sample\n";
  if (L.mhe)
    s << " * Before the first sample, fill the window: set_reference(&s, k, r) for k = 0..N-1\n"
      << " * with r = [y of the first measurement, the measured controls, 0 for the Huber\n"
      << " * residuals] (NY values), else the window starts from zero measurements.\n";
  if (L.mhe) s << " *\n" << measurement_layout(L);
  s << constraint_text(L) << ranges_text(L) << " */\n";
  return s.str();
}

struct Call {
  std::string proto;  // with the rti_ prefix
  std::string doc;    // lines without comment markers
};

std::vector<Call> api_calls(const SolverLayout& L) {
  const bool mhe = L.mhe;
  std::vector<Call> c;
  c.push_back({"rti_int rti_init(rti_solver *s)",
               "Sets every member from the model file: weights, references, bounds, parameters 0\n"
               "(within their declared ranges: the nearest end),"
               "the guess (states 0, controls inside their bounds as close to 0 as allowed" +
                   std::string(mhe ? ", the\narrival prior and weight" : "") +
                   "), one thread. Call once, before any other call. Returns SOLVED."});
  c.push_back({"rti_int rti_prepare(rti_solver *s)",
               "Preparation phase, before the measurement (the long one): integrates the N\n"
               "intervals with sensitivities at the current guess, linearises, condenses and factors\n"
               "the QP. SOLVED: prepared. INTEGRATOR_FAILED: a singular Newton matrix or a non-finite\n"
               "state; QP_FAILED: the QP's factorisation broke down. On failure nothing is prepared\n"
               "(feedback returns NOT_PREPARED) and the guess is kept: set a new guess, or shift."});
  if (!mhe)
    c.push_back({"rti_int rti_feedback(rti_solver *s, const rti_real *x0, rti_real *u0)",
                 "Feedback phase, at the measurement: x0[NX] the measured state, u0[NU] out: the\n"
                 "controls to apply now. Solves the prepared QP at x0 and takes the full step.\n"
                 "SOLVED; QP_ITERATION_LIMIT: the QP's last iterate was used (u0 valid). QP_FAILED:\n"
                 "the plan is kept, u0 = its first control (the previous solution, shifted).\n"
                 "NAN_INPUT (x0 not finite), IMPLAUSIBLE_INPUT (x0 outside its plausibility, listed\n"
                 "above: refused before it touches the plan) and NOT_PREPARED: nothing changed.\n"
                 "Either way the next sample needs prepare again."});
  else
    c.push_back({"rti_int rti_feedback(rti_solver *s, const rti_real *y, const rti_real *u_applied, "
                 "rti_real *x_est)",
                 "Feedback phase, with the newest measurement: y[NYN] (layout above), u_applied[NUP]\n"
                 "the plant's controls applied over the last interval; x_est[NX] out: the estimate of\n"
                 "the newest state x_N. The measurement and the control enter the window whatever\n"
                 "the QP does, each entry of y with a weight of 1 (used) or 0 (refused: it neither\n"
                 "pulls the estimate nor is repeated, and the arrival cost does not take it in).\n"
                 "Refused: an entry of y outside its plausibility (listed above); an entry of y more\n"
                 "than PRED_GATE_SIGMAS (1e3) standard deviations of its noise from the window's\n"
                 "prediction h(x_N) + JxN d_N while its gate is armed; every entry of a frame with\n"
                 "more than half of them refused. A measured control beyond PLAUSIBLE_MAX or\n"
                 "GATE_SIGMAS (1e5) from the plan's is refused and replaced by the last accepted one\n"
                 "(weight 0 would leave it free). An entry's gate is disarmed after GATE_STREAK (3)\n"
                 "refusals in a row (a real jump is then followed up to JUMP_GATE_SIGMAS, 1e4) and\n"
                 "armed again after N samples in a row inside it; from init, no gate until a sample\n"
                 "inside it, the tight one after N in a row. At this\n"
                 "sample a refused entry counts as equal to its prediction. SOLVED;\n"
                 "QP_ITERATION_LIMIT: the QP's last iterate was used. IMPLAUSIBLE_INPUT: entries were\n"
                 "refused (get_refused), the rest used, x_est = the step's estimate. QP_FAILED: no\n"
                 "step, x_est = the current guess of x_N. NAN_INPUT (y or u_applied not finite) and\n"
                 "NOT_PREPARED: the frame enters with weight 0 (a finite, plausible applied control\n"
                 "is used, another replaced as above), nothing else changed, x_est = the fallback. docs/fault_recovery.md."});
  c.push_back({"rti_int rti_shift(rti_solver *s)",
               mhe ? "After feedback: updates the arrival cost with node 0, then moves the window one\n"
                     "interval (states, controls, references, QP active set, integrator warm starts);\n"
                     "the newest node is predicted as the last. Returns SOLVED."
                   : std::string("After feedback: moves the plan one interval ahead (states, controls, the QP's\n"
                                 "active set, the integrators' warm starts): the warm start of the next sample;\n"
                                 "the last interval keeps its controls.") +
                         (L.problem->shift_references || L.problem->shift_params
                              ? std::string("\nIt also moves") +
                                    (L.problem->shift_references ? " the stage references (stage k gets k + 1's)" : "") +
                                    (L.problem->shift_references && L.problem->shift_params ? " and" : "") +
                                    (L.problem->shift_params ? " the parameters (node k gets k + 1's)" : "") +
                                    ";\nthe last stage and node N keep theirs: set them for the new horizon's end."
                              : std::string(" References and parameters stay where they are set (`shift\n"
                                            "references params` in the file moves them too).")) +
                         " Returns SOLVED."});
  c.push_back({"rti_int rti_reset(rti_solver *s)",
               "Any time: the plan back to the last good one (the last successful prepare's,\n"
               "shifted with the plan), every warm start cleared (the integrators' stages and\n"
               "factorisations, the QP's active set). Prepare does this by itself after a failure\n"
               "(docs/fault_recovery.md); init is never needed to recover. Returns SOLVED."});
  c.push_back({"rti_int rti_set_fallback_control(rti_solver *s, const rti_real *u)",
               "Any time: u[NU], the control feedback writes, clamped to stage 0's bounds, when\n"
               "no step is usable (any status but SOLVED and QP_ITERATION_LIMIT); u = 0 forgets\n"
               "it, and the last good plan's first control is written instead. NAN_INPUT: nothing\n"
               "changed."});
  const std::string later = "Takes effect at the next prepare. BAD_ARGUMENT (index out of range) and\n"
                            "NAN_INPUT: nothing changed.";
  c.push_back({"rti_int rti_set_reference(rti_solver *s, rti_int stage, const rti_real *yref)",
               "stage 0..N-1: yref[NY], the stage reference, or every stage's for -1; stage N:\n"
               "yref[NYN], the terminal one. IMPLAUSIBLE_INPUT: an entry outside its\n"
               "plausibility (get_reference_range), nothing changed.\n" +
                   later});
  c.push_back({"rti_int rti_get_reference_range(rti_int stage, rti_real *lo, rti_real *hi)",
               "The plausibility set_reference checks, entry by entry: lo/hi[NY] of a stage\n"
               "reference (stage 0..N-1 or -1), lo/hi[NYN] of the terminal one (stage N).\n"
               "BAD_ARGUMENT: stage out of range."});
  c.push_back({"rti_int rti_set_weight(rti_solver *s, rti_int stage, const rti_real *W)",
               std::string(L.problem->stage.per_stage
                               ? "stage 0..N-1: W[NY * NY], that stage's weight (the file's `per stage`), -1:\n"
                                 "every stage's; "
                               : "stage -1: W[NY * NY], the stage weight, one for all stages (a stage\n"
                                 "0..N-1 alone: BAD_ARGUMENT; `weight ... per stage` in the file keeps one per\n"
                                 "stage); ") +
                   "stage N: W[NYN * NYN], the terminal weight; column-major.\n"
               "BAD_ARGUMENT, nothing changed: a negative diagonal entry; a full\n"
               "(non-diagonal) W that is not symmetric (|W_ij - W_ji| > WEIGHT_TOL max|W|) or not\n"
               "positive semidefinite (its Cholesky factorisation with the diagonal shifted by\n"
               "dim WEIGHT_TOL max|W| fails; WEIGHT_TOL 1000 machine epsilons, #define it to\n"
               "change); a stage weight without a positive diagonal entry (W = 0)" +
                   std::string(mhe ? "; a stage weight that is not diagonal" : "") +
                   ". The weight kept is (W + W')/2. Takes effect at the next prepare. NAN_INPUT:\n"
                   "nothing changed."});
  c.push_back({"rti_int rti_set_params(rti_solver *s, rti_int stage, const rti_real *p)",
               "p[NP], the online parameters of node 0..N, or of every node for stage -1. With NP\n"
               "0 it does nothing. A value outside its declared range (listed above), or one that\n"
               "orders a bound given by parameters lower > upper: BAD_ARGUMENT, nothing changed. " +
                   later});
  c.push_back({"rti_int rti_set_constraint_bounds(rti_solver *s, rti_int stage, const rti_real *lo, "
               "const rti_real *hi)",
               "Bounds of the path rows of stage 0..N-1 (lo/hi[NH], order and names above) or of\n"
               "every stage for -1; stage N: the terminal rows (lo/hi[NHN]). Soft rows keep their\n"
               "backoff and penalties. lower > upper: BAD_ARGUMENT. " + later});
  c.push_back({"rti_int rti_set_control_bounds(rti_solver *s, rti_int stage, const rti_real *lo, "
               "const rti_real *hi)",
               "Bounds of the model's controls on stage 0..N-1 (lo/hi[NU]), every stage for -1.\n"
               "lower > upper: BAD_ARGUMENT. " + later});
  c.push_back({"rti_int rti_set_state_guess(rti_solver *s, rti_int stage, const rti_real *x)",
               "x[NX], the guess of the state at node 0..N (every node for -1): the next\n"
               "linearisation point. Unprepares the solver. BAD_ARGUMENT, NAN_INPUT: nothing changed."});
  c.push_back({"rti_int rti_set_control_guess(rti_solver *s, rti_int stage, const rti_real *u)",
               "u[NU], the guess of the model's controls on stage 0..N-1 (every stage for -1).\n"
               "Unprepares the solver. BAD_ARGUMENT, NAN_INPUT: nothing changed."});
  c.push_back({"rti_int rti_set_threads(rti_solver *s, rti_int threads)",
               "Threads of prepare's parallel regions (OpenMP builds; 1 otherwise has the same\n"
               "result); the intervals' region runs at most THREADS_MAX. threads < 1:\n"
               "BAD_ARGUMENT. Results do not depend on the count."});
  c.push_back({"rti_int rti_set_max_qp_iterations(rti_solver *s, rti_int n)",
               "Any time: the QP's cap on active-set changes per solve (feedback's" +
                   std::string(L.problem->qp_predict && !mhe ? ", and prepare's at the\npredicted state" : "") +
                   "), RTI_QP_MAX_ITERATIONS after init (the file's `qp max_iterations`).\n"
                   "It bounds the worst-case feedback time. When the QP hits it, feedback takes the\n"
                   "QP's last iterate as the step only if it keeps the QP's rows and passes the output\n"
                   "contract (a finite plan, stage 0's controls within their bounds) and returns\n"
                   "QP_ITERATION_LIMIT; else the step is undone, the fallback written and QP_FAILED\n"
                   "returned, the plan and the QP's active set kept for the next sample's solve\n"
                   "(docs/fault_recovery.md). The last solve's count: the host interface's get_stats.\n"
                   "n < 1: BAD_ARGUMENT, nothing changed."});
  c.push_back({"const rti_real *rti_get_state(const rti_solver *s, rti_int stage)",
               "The current plan's state at node 0..N (clamped): NX values, valid until the next\n"
               "call that changes the solver. stage -1: the whole plan, nodes 0..N one after the\n"
               "other ((N + 1) NX values)."});
  c.push_back({"const rti_real *rti_get_control(const rti_solver *s, rti_int stage)",
               "The current plan's controls on stage 0..N-1 (clamped): NU values (then NS slacks).\n"
               "stage -1: every stage's, NU + NS values per stage."});
  if (L.rates) {
    c.push_back({"rti_int rti_set_previous_control(rti_solver *s, const rti_real *u)",
                 "u[NU], the control u_{-1} the rates of stage 0 are taken from: the control applied\n"
                 "at the previous sample. init sets it to the initial control guess; shift sets it to\n"
                 "the control the last feedback wrote; set it for the first sample, and after feedback\n"
                 "(before or after shift) when the plant applied another control (saturation, a\n"
                 "fallback of its own). Takes effect at the next prepare. NAN_INPUT: nothing changed."});
    c.push_back({"const rti_real *rti_get_previous_control(const rti_solver *s)",
                 "u_{-1}, the control the next prepare takes the rates of stage 0 from: NU values."});
  }
  c.push_back({"const char *rti_status_string(rti_int status)",
               "The name of a status (\"solved\", ...), \"unknown\" for other values."});
  if (mhe) {
    c.push_back({"const rti_real *rti_arrival_weight(const rti_solver *s)",
                 "The arrival cost's square-root weight Pa: NX * NX, column-major upper triangular."});
    c.push_back({"const rti_real *rti_arrival_prior(const rti_solver *s)",
                 "The arrival cost's prior xbar: NX values."});
    c.push_back({"const rti_int *rti_get_refused(const rti_solver *s)",
                 "The last feedback's verdict per entry of y (NYN), then per measured control: 0 used,\n"
                 "1 outside its plausibility, 2 far from its prediction, 3 refused with its frame\n"
                 "(after NAN_INPUT or NOT_PREPARED: 3 for y; a control 0 when finite and plausible)."});
    c.push_back({"long rti_refused_samples(const rti_solver *s)",
                 "The count of feedbacks that refused an entry (get_refused not all 0) since init."});
    c.push_back({"const rti_int *rti_get_measurement_weights(const rti_solver *s, rti_int stage)",
                 "The weights (1 used, 0 refused) of stage 0..N-1's (clamped) measurement rows: NY\n"
                 "values (the entries of y, then 1 for the measured controls' and Huber rows)."});
  }
  return c;
}

// The text as a C comment, its words refilled to lines of at most 88 columns.
std::string comment_block(const std::string& text) {
  std::istringstream words(text);
  std::string out = "/*", line, w;
  while (words >> w) {
    if (!line.empty() && line.size() + 1 + w.size() > 85) {
      out += " " + line + "\n *";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  return out + " " + line + " */\n";
}

// A prototype broken after a comma when it is longer than 88 columns, the
// continuation aligned after the opening parenthesis.
std::string wrapped(const std::string& proto) {
  const size_t open = proto.find('(');
  std::string out, line;
  size_t from = 0;
  while (from < proto.size()) {
    size_t comma = proto.find(", ", from);
    std::string piece = proto.substr(from, comma == std::string::npos ? std::string::npos : comma + 2 - from);
    if (!line.empty() && line.size() + piece.size() > 88) {
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out += line + "\n";
      line = std::string(open + 1, ' ');
    }
    line += piece;
    from = comma == std::string::npos ? proto.size() : comma + 2;
  }
  return out + line;
}

// Cuts [begin, end of `end`) out of `text` and returns it; throws if a marker is missing
// (the kernel template and the emitter disagree: a bug, not a user error).
std::string cut(std::string& text, const std::string& begin, const std::string& end) {
  const size_t a = text.find(begin);
  const size_t b = a == std::string::npos ? a : text.find(end, a);
  if (b == std::string::npos) throw std::logic_error("ocp_rti_struct.h lacks '" + begin + "'");
  std::string part = text.substr(a, b + end.size() - a);
  text.erase(a, b + end.size() - a);
  return part;
}

// The input rates' members (ocp_rates.c), only with rates.
std::string rate_members(const SolverLayout& L) {
  if (!L.rates) return "";
  return "\n  rti_real u_prev[RTI_NU];    /* u_{-1} of the rates: the control applied before */\n"
         "  rti_real u_applied[RTI_NU]; /* the control the last feedback wrote (shift: u_prev) */";
}

// The struct template with its status enum cut out (that goes into the public header).
std::string struct_text(const SolverLayout& L, std::string* status_enum) {
  std::string st(kernels::source("ocp_rti_struct.h"));
  std::string status = cut(st, "/* Status of every solver call.", "} rti_status;\n");
  if (status_enum) *status_enum = status;
  auto replace = [&st](const std::string& what, const std::string& by) {
    const size_t k = st.find(what);
    if (k == std::string::npos) throw std::logic_error("ocp_rti_struct.h lacks " + what);
    st.replace(k, what.size(), by);
  };
  replace("RTI_INTEGRATOR_MEMBERS",
          "rti_integrator_ms integ;          /* the N intervals' integrator memory: warm starts */\n"
          "  rti_integrator_scratch integ_scratch[RTI_THREADS_MAX]; /* the integrator's scratch, one\n"
          "                          per thread of the preparation (its slot: omp_get_thread_num) */\n"
          "  rti_int integ_first; /* integ.iv[(integ_first + k) % N] is interval k's: a ring, so\n"
          "                          that a shift moves one warm start (rti_shift_integrators),\n"
          "                          and each memory stays with the thread that shoots it */\n"
          "  rti_real umod[RTI_N * (RTI_NU > 0 ? RTI_NU : 1)]; /* model controls, packed */");
  replace("RTI_MHE_MEMBERS", L.mhe ? R"(rti_real Pa[RTI_NX * RTI_NX];      /* arrival cost: square-root weight, upper triangular */
  rti_real xbar[RTI_NX];             /* arrival cost: prior of x_0 */
  rti_real Wproc[RTI_NX];            /* 1 / process noise standard deviations */
  rti_real Hm[RTI_NZQ * RTI_NZQ];    /* QP in (dx_0, du): Hessian, upper triangle (column-major),
                                        Hc its block from (NX, NX) (RTI_HC); the QP's factor
                                        in the other half */
  rti_real hdiag[RTI_NZ];            /* Hc's diagonal before the parts scale it */
  rti_real gbase[RTI_NZQ], gm[RTI_NZQ];
  rti_real Gy[RTI_NZQ * RTI_NYN];    /* d gradient / d newest measurement */
  rti_real Am[RTI_NCP * RTI_NZQ];    /* rows, row-major */
  rti_real lbzm[RTI_NZQ], ubzm[RTI_NZQ];
  rti_real yN_prep[RTI_NYN];         /* the terminal reference at preparation */
  rti_real x0_lin[RTI_NX], u0_lin[RTI_NV]; /* node 0 at preparation (arrival update) */
  rti_real qr[RTI_QR_IN_PME ? 1 : RTI_QR_REALS]; /* arrival update scratch, unless in PME */
  rti_int qrpiv[2 * RTI_NX + RTI_NV];  /* its pivot rows */
  rti_real xest[RTI_NX];             /* the newest estimate */
  rti_real cs[RTI_NZQ], rs[RTI_NCP]; /* QP scaling: variables z = cs .* zs, rows times rs */
  rti_real lbAm[RTI_NCP], ubAm[RTI_NCP]; /* scaled row bounds */
  rti_int wmask[RTI_N * RTI_NY];     /* the stages' measurement weights, 0 or 1 (mhe_gate.c) */
  rti_int ymask[RTI_NY];             /* the newest frame's (NYN), shifted into stage N-1 */
  rti_int refused[RTI_NY];           /* the last feedback's verdict per entry of y, then per
                                        measured control (REFUSED_*) */
  rti_int streak[RTI_NY], rearm[RTI_NY]; /* per entry of y: refusals in a row; samples
                                        inside the gate until it is armed again (0: armed) */
  rti_int settled[RTI_NY];           /* per entry of y: a sample inside the gate since init */
  long refused_samples;              /* feedbacks that refused an entry, since init */)"
                           : L.problem->precision == model::Precision::Single
                                 ? "rti_real qscale[RTI_NZ]; /* QP scaling: z = qscale .* zs (single precision) */" +
                                       rate_members(L)
                                 : L.rates ? rate_members(L) : "/* none */");
  return st;
}

}  // namespace

std::string public_header(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const std::string& p = L.p;
  const std::string& PU = L.PU;
  std::ostringstream h;
  h << overview(L) << "#ifndef " << PU << "_H\n#define " << PU << "_H\n\n";
  h << unit_preamble(*L.model, p, P.precision) << "\n";
  h << "#define " << PU << "_N " << P.N << " /* intervals */\n#define " << PU << "_NS " << L.ns
    << " /* slacks per stage */\n#define " << PU << "_NSN " << L.nsn
    << " /* slacks at node N (soft terminal rows) */\n#define " << PU << "_NY " << L.ny << " /* stage residual */\n#define "
    << PU << "_NYN " << L.nyn << " /* terminal residual */\n#define " << PU << "_NH " << L.nh
    << " /* path rows per stage */\n#define " << PU << "_NHN " << L.nhn << " /* terminal rows */\n#define "
    << PU << "_QP_MAX_ITERATIONS " << P.qp_max_iterations
    << " /* qp max_iterations: the cap at init */\n"
    << "#define " << PU << "_QP_BASIS_STORED " << (P.qp_basis_stored ? 1 : 0)
    << " /* qp basis: the QP's basis Q1 stored (1) or implicit (0) */\n"
    << "#define " << PU << "_THREADS_MAX " << P.threads_max
    << " /* most threads prepare runs (rtigen --threads-max): asked for more, it runs this many */\n";
  if (L.mhe)
    h << "#define " << PU << "_NUP " << (L.nu - 2 * static_cast<int>(P.hubers.size()))
      << " /* the plant's controls (u_applied) */\n"
      << "#ifndef " << PU << "_PRED_GATE_SIGMAS /* feedback refuses an entry of y this many standard\n"
      << "   deviations of its noise from its prediction (while its gate is armed) */\n#define " << PU
      << "_PRED_GATE_SIGMAS 1e3\n#endif\n#ifndef " << PU << "_GATE_STREAK /* refusals in a row of an "
      << "entry that disarm its gate */\n#define " << PU << "_GATE_STREAK 3\n#endif\n#ifndef " << PU
      << "_JUMP_GATE_SIGMAS /* the gate of an entry while disarmed: no jump is physical\n"
      << "   beyond it */\n#define " << PU << "_JUMP_GATE_SIGMAS 1e4\n#endif\n"
      << "/* get_refused's verdicts: used; outside its plausibility; far from its prediction;\n"
      << "   refused with its frame (more than half of it refused, a NaN, not prepared) */\n#define "
      << PU << "_REFUSED_NONE 0\n#define " << PU << "_REFUSED_RANGE 1\n#define " << PU
      << "_REFUSED_GATE 2\n#define " << PU << "_REFUSED_FRAME 3\n";
  h << row_macros(L) << "\n";
  std::string status;
  struct_text(L, &status);
  h << with_prefix(status, p) << "\n";
  h << "typedef struct " << p << "_solver " << p << "_solver; /* defined in " << p
    << "_internal.h */\n\n";
  h << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  for (const Call& c : api_calls(L))
    h << comment_block(with_prefix(c.doc, p)) << wrapped(with_prefix(c.proto, p)) << ";\n\n";
  h << rounding_header(L);
  h << "/* The host-side descriptor (rtigen_interface.h, in " << p << "_interface.c). */\n"
    << "struct rtigen_solver_interface;\n"
    << "const struct rtigen_solver_interface *" << p << "_interface(void);\n\n";
  h << "#ifdef __cplusplus\n}\n#endif\n\n"
    << "/* The struct's definition, for static allocation; its members are not API. */\n"
    << "#include \"" << p << "_internal.h\"\n\n#endif\n";
  return h.str();
}

std::string internal_header(const SolverLayout& L, const std::string& integrator_types) {
  const ocp::Problem& P = *L.problem;
  const std::string& p = L.p;
  const std::string& PU = L.PU;
  std::ostringstream h;
  h << "/* " << p << "_internal.h: the internals of the solver '" << p
    << "' (QP and integrator types, the solver\n * struct), generated by rtigen. Included at the "
       "end of " << p << ".h, not on its own;\n * nothing here is API: members change between "
       "rtigen versions. */\n"
    << "#ifndef " << PU << "_INTERNAL_H\n#define " << PU << "_INTERNAL_H\n"
    << "#ifndef " << PU << "_H\n#error \"include " << p << ".h, not " << p << "_internal.h\"\n#endif\n\n";
  h << "#define " << PU << "_NROW " << L.nrow << "\n#define " << PU << "_NROWN " << L.nrown
    << "\n#define " << PU << "_FREE_X0 " << (L.mhe ? 1 : 0) << "\n#define " << PU << "_LEVENBERG "
    << c_number(P.levenberg_marquardt) << "\n#define " << PU << "_QP_PREDICT "
    << (P.qp_predict && !L.mhe ? 1 : 0) << "\n#define " << PU << "_LS_CONST " << (L.ls_const ? 1 : 0)
    << "\n" << perstage_macros(L);
  if (L.rates)
    h << "#define " << PU << "_RATES 1 /* input rates (ocp_rates.c) */\n#define " << PU << "_NRATE "
      << L.nrate << " /* rate rows per stage, after the path rows */\n";
  h << "\n";
  h << c_numeric_constants(p, P.precision) << with_prefix(R"(#define rti_fmin(a, b) ((a) < (b) ? (a) : (b))
#define rti_fmax(a, b) ((a) > (b) ? (a) : (b))
#define rti_fabs(a) ((rti_real)fabs(a))
#define rti_is_finite(x) (((x) - (x)) == 0)
)", p);
  h << kernel_text("qp_common.h", p) << kernel_text("qp_dense.h", p) << kernel_text("qp_ipm.h", p);
  h << integrator_types << "\n";
  h << with_prefix(struct_text(L, nullptr), p) << "\n#endif\n";
  return h.str();
}

}  // namespace rtigen::emit
