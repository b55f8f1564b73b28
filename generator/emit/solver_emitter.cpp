#include "emit/solver_emitter.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "dsl/diagnostics.hpp"
#include "emit/c_number.hpp"
#include "emit/integrator_emitter.hpp"
#include "emit/kernel_text.hpp"
#include "kernels/kernel_registry.hpp"
#include "ocp/riccati.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

namespace {

using sym::Expr;

std::string real_array(const std::string& type, const std::string& name,
                       const std::vector<double>& v) {
  std::ostringstream s;
  s << "static const " << type << " " << name << "[" << std::max<size_t>(v.size(), 1) << "] = {";
  if (v.empty()) s << "0";
  for (size_t k = 0; k < v.size(); ++k) {
    double x = v[k];
    s << (k ? ", " : "") << (x >= 1e300 ? "RTI_INF" : x <= -1e300 ? "(-RTI_INF)" : c_number(x));
  }
  s << "};\n";
  return s.str();
}

std::string int_array(const std::string& type, const std::string& name, const std::vector<int>& v) {
  std::ostringstream s;
  s << "static const " << type << " " << name << "[" << std::max<size_t>(v.size(), 1) << "] = {";
  if (v.empty()) s << "0";
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << v[k];
  s << "};\n";
  return s.str();
}

bool depends_on_any(const sym::Graph& g, const std::vector<Expr>& f, const std::vector<Expr>& vars) {
  if (vars.empty() || f.empty()) return false;
  return sym::dependency_pattern(g, f, vars).nnz() > 0;
}

// True when the residual is affine in x and u, its Jacobians constants (acados'
// LINEAR_LS): then Q, S, R = J' W J change only with W, and prepare reuses them.
bool stage_jacobians_constant(sym::Graph& g, const std::vector<Expr>& r, const std::vector<Expr>& x,
                              const std::vector<Expr>& u) {
  for (const std::vector<Expr>* vars : {&x, &u}) {
    if (vars->empty()) continue;
    for (Expr e : sym::jacobian(g, r, *vars).dense_column_major(g))
      if (!g.is_const(e)) return false;
  }
  return true;
}

// Which variable index a Var node is, among a list of Var nodes (-1: none).
int index_in(const std::vector<Expr>& vars, Expr e) {
  for (size_t k = 0; k < vars.size(); ++k)
    if (vars[k] == e) return static_cast<int>(k);
  return -1;
}

std::vector<double> full_weight(const ocp::LeastSquares& ls) {
  const size_t n = ls.residual.size();
  std::vector<double> W(n * n, 0.0);
  if (ls.kind == ocp::WeightKind::Diagonal)
    for (size_t i = 0; i < n; ++i) W[i + n * i] = ls.weight.at(i);
  else
    W = ls.weight;
  return W;
}

struct Classified {
  std::vector<double> lbu, ubu;          // per model control
  std::vector<const ocp::Constraint*> path;      // stage rows
  std::vector<const ocp::Constraint*> terminal;  // state-only: also at N (a soft one
                                                 // with a slack of its own there)
};

Classified classify(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  const sym::Graph& g = *m.graph;
  const auto u = m.u_vars(), x = m.x_vars();
  Classified c;
  c.lbu.assign(m.nu(), -1e300);
  c.ubu.assign(m.nu(), 1e300);
  for (const ocp::Constraint& k : P.constraints) {
    int iu = index_in(u, k.expr);
    if (iu >= 0 && !k.soft) {
      c.lbu[iu] = std::max(c.lbu[iu], k.lo);
      c.ubu[iu] = std::min(c.ubu[iu], k.hi);
      if (c.lbu[iu] > c.ubu[iu])
        throw dsl::Error(k.loc, "the bounds of control " + m.controls[iu].name + " admit no value");
      continue;
    }
    if (!g.depends_on_variables(k.expr))
      throw dsl::Error(k.loc, "this constraint does not depend on any state or control");
    c.path.push_back(&k);
    if (!depends_on_any(g, {k.expr}, u)) c.terminal.push_back(&k);
  }
  return c;
}

// Fields of the MHE's solver struct beyond the NMPC's (sizes in rti_ macros).
std::string mhe_members() {
  return R"(rti_real Pa[RTI_NX * RTI_NX];      /* arrival cost: square-root weight, upper triangular */
  rti_real xbar[RTI_NX];             /* arrival cost: prior of x_0 */
  rti_real Wproc[RTI_NX];            /* 1 / process noise standard deviations */
  rti_real Hm[RTI_NZQ * RTI_NZQ];    /* QP in (dx_0, du): Hessian, upper triangle (column-major) */
  rti_real gbase[RTI_NZQ], gm[RTI_NZQ];
  rti_real Gy[RTI_NZQ * RTI_NYN];    /* d gradient / d newest measurement */
  rti_real Am[RTI_NCP * RTI_NZQ];    /* rows, row-major */
  rti_real lbzm[RTI_NZQ], ubzm[RTI_NZQ];
  rti_real yN_prep[RTI_NYN];         /* the terminal reference at preparation */
  rti_real x0_lin[RTI_NX], u0_lin[RTI_NV]; /* node 0 at preparation (arrival update) */
  rti_real qr[(2 * RTI_NX + RTI_NY) * (2 * RTI_NX + RTI_NV + 1)]; /* arrival update scratch */
  rti_int qrpiv[2 * RTI_NX + RTI_NV];  /* its pivot rows */
  rti_real xest[RTI_NX];             /* the newest estimate */
  rti_real cs[RTI_NZQ], rs[RTI_NCP]; /* QP scaling: variables z = cs .* zs, rows times rs */
  rti_real lbAm[RTI_NCP], ubAm[RTI_NCP]; /* scaled row bounds */)";
}

}  // namespace

// The order of the constraints that set_constraint_bounds takes, for the header.
std::string constraint_list(const ocp::Problem& P, const Classified& cl) {
  std::ostringstream s;
  auto where = [](const dsl::SourceLoc& l) { return "line " + std::to_string(l.line); };
  if (!cl.path.empty()) {
    s << " *\n * Path constraints (set_constraint_bounds, stages 0..N-1), in this order:\n";
    for (size_t i = 0; i < cl.path.size(); ++i)
      s << " *   " << i << ": " << (cl.path[i]->soft ? "soft" : "hard") << ", from "
        << where(cl.path[i]->loc) << " of the model file\n";
  }
  if (!cl.terminal.empty()) {
    s << " * Terminal constraints (set_constraint_bounds with stage N), in this order:\n";
    for (size_t i = 0; i < cl.terminal.size(); ++i)
      s << " *   " << i << ": " << (cl.terminal[i]->soft ? "soft (a slack of its own)" : "hard")
        << ", from " << where(cl.terminal[i]->loc) << "\n";
  }
  (void)P;
  return s.str();
}

// The static adapters of the host-side descriptor (rtigen_interface.h).
std::string interface_text(bool mhe) {
  std::string t = R"(static void *placement(void *buffer) { return buffer; }
static int init(void *s) { return rti_init((rti_solver *)s); }
static int prepare(void *s) { return rti_prepare((rti_solver *)s); }
static int feedback(void *s, const double *y, const double *u_applied, double *out)
{
  RTI_FEEDBACK_CALL
}
static int shift(void *s) { return rti_shift((rti_solver *)s); }
static int set_reference(void *s, int stage, const double *yref)
{
  return rti_set_reference((rti_solver *)s, stage, yref);
}
static int set_params(void *s, int stage, const double *p)
{
  return rti_set_params((rti_solver *)s, stage, p);
}
static int set_threads(void *s, int threads) { return rti_set_threads((rti_solver *)s, threads); }
static int set_state_guess(void *s, int stage, const double *x)
{
  return rti_set_state_guess((rti_solver *)s, stage, x);
}
static int set_constraint_bounds(void *s, int stage, const double *lo, const double *hi)
{
  return rti_set_constraint_bounds((rti_solver *)s, stage, lo, hi);
}
static const double *get_state(const void *s, int stage)
{
  return rti_get_state((const rti_solver *)s, stage);
}
static void get_stats(const void *s, int *qp_iterations, double *kkt, int *qp_status)
{
  const rti_solver *r = (const rti_solver *)s;
  if (qp_iterations) *qp_iterations = r->qp_iterations;
  if (kkt) *kkt = 0;
  if (qp_status) *qp_status = r->qp_status;
}
)";
  const std::string call = mhe ? "return rti_feedback((rti_solver *)s, y, u_applied, out);"
                               : "(void)u_applied;\n  return rti_feedback((rti_solver *)s, y, out);";
  t.replace(t.find("RTI_FEEDBACK_CALL"), 17, call);
  return t;
}

// The MHE's constant tables (see mhe_phases.c); nothing for an NMPC.
std::string mhe_tables(const ocp::Problem& P) {
  if (P.kind != ocp::Kind::Mhe) return "";
  std::ostringstream s;
  const model::Model& m = *P.model;
  const int nup = m.nu() - 2 * static_cast<int>(P.hubers.size());
  s << "#define RTI_NMC " << P.measured_controls.size() << " /* applied controls measured */\n"
    << "#define RTI_NUP " << nup << " /* controls of the plant */\n";
  s << int_array("rti_int", "rti_meas_ctrl", P.measured_controls)
    << real_array("rti_real", "rti_init_xbar", P.arrival->x_prior)
    << real_array("rti_real", "rti_init_sigma_prior", P.arrival->sigma_prior)
    << real_array("rti_real", "rti_init_sigma_process", P.arrival->sigma_process);
  return s.str();
}

SolverUnit solver_unit(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  sym::Graph& g = *m.graph;
  const std::string p = P.name, PU = upper(p), real = p + "_real", ity = p + "_int";
  const auto x = m.x_vars(), u = m.u_vars(), pv = m.p_vars();
  const int nx = m.nx(), nu = m.nu(), np = m.np();

  const bool mhe = P.kind == ocp::Kind::Mhe;
  if (P.N < 1) throw dsl::Error(P.loc, "the horizon needs at least one interval");
  if (mhe && P.N < 2) throw dsl::Error(P.loc, "an estimation window needs at least two intervals");
  if (P.stage.residual.empty()) throw dsl::Error(P.loc, "the problem has no stage residual");
  const int ny = static_cast<int>(P.stage.residual.size());
  const int nyn = P.terminal ? static_cast<int>(P.terminal->residual.size()) : 0;
  if (P.terminal && depends_on_any(g, P.terminal->residual, u))
    throw dsl::Error(P.terminal->loc, "the terminal residual must not depend on the controls");

  Classified cl = classify(P);
  const int nh = static_cast<int>(cl.path.size()), nhn = static_cast<int>(cl.terminal.size());
  int ns = 0;
  std::vector<int> slack(std::max(nh, 1), -1), uses_u(std::max(nh, 1), 0);
  std::vector<double> l1(std::max(nh, 1), 0.0), l2(std::max(nh, 1), 0.0), backoff(std::max(nh, 1), 0.0);
  std::vector<double> lbh, ubh, lbhN, ubhN;
  int nrow = 0;
  for (int i = 0; i < nh; ++i) {
    const ocp::Constraint& k = *cl.path[i];
    if (k.soft) {
      slack[i] = ns++;
      l1[i] = k.l1;
      l2[i] = k.l2;
      backoff[i] = k.backoff;
      nrow += 2;
    } else {
      ++nrow;
    }
    uses_u[i] = depends_on_any(g, {k.expr}, u) ? 1 : 0;
    lbh.push_back(k.lo);
    ubh.push_back(k.hi);
  }
  // The terminal constraints: a soft one has a slack of its own at node N (the last
  // NSN QP variables) and two rows, as on the stages.
  int nsn = 0, nrown = 0;
  std::vector<int> slackN(std::max(nhn, 1), -1);
  std::vector<double> l1N(std::max(nhn, 1), 0.0), l2N(std::max(nhn, 1), 0.0),
      backoffN(std::max(nhn, 1), 0.0);
  for (int i = 0; i < nhn; ++i) {
    const ocp::Constraint& k = *cl.terminal[i];
    if (k.soft) {
      slackN[i] = nsn++;
      l1N[i] = k.l1;
      l2N[i] = k.l2;
      backoffN[i] = k.backoff;
    }
    nrown += k.soft ? 2 : 1;
    lbhN.push_back(k.lo);
    ubhN.push_back(k.hi);
  }
  const int nv = nu + ns;

  // Linear cost: constant gradient over the controls.
  std::vector<double> lin(std::max(nv, 1), 0.0);
  for (const ocp::LinearCost& lc : P.linear_costs) {
    if (depends_on_any(g, {lc.expr}, x))
      throw dsl::Error(lc.loc, "a linear cost term must not depend on the states");
    sym::SparseExprMatrix J = sym::jacobian(g, {lc.expr}, u);
    for (int j = 0; j < nu; ++j) {
      Expr d = J.at(0, j, g);
      if (g.depends_on_variables(d))
        throw dsl::Error(lc.loc, "this cost term is not linear in the controls");
      lin[j] += g.value(d);
    }
  }

  // Weights; the terminal one may come from the Riccati equation.
  std::vector<double> W = full_weight(P.stage), WN;
  nlohmann::json riccati_report;
  if (P.terminal) {
    if (P.terminal->kind == ocp::WeightKind::Riccati) {
      ocp::RiccatiResult rr = ocp::terminal_weight_from_riccati(P);
      WN = rr.WN;
      riccati_report = {{"iterations", rr.iterations}, {"residual", rr.residual}};
    } else {
      WN = full_weight(*P.terminal);
    }
  }
  std::vector<double> yref = P.stage.yref, yrefN = P.terminal ? P.terminal->yref : std::vector<double>{};
  yref.resize(ny, 0.0);
  yrefN.resize(nyn, 0.0);
  std::vector<double> lbu = cl.lbu, ubu = cl.ubu;
  for (int i = 0; i < ns; ++i) {
    lbu.push_back(0.0);
    ubu.push_back(1e300);
  }

  // ---- the header ----
  std::ostringstream h;
  h << "/* " << p << ".h: real-time iteration NMPC solver '" << p << "' for the model '" << m.name
    << "', generated by rtigen.\n"
    << " *\n"
    << " * minimise over x_0..x_N, u_0..u_{N-1} (N = " << P.N << ", horizon " << c_number(P.horizon)
    << " in " << (m.independent ? m.independent->name : std::string("t")) << "):\n"
    << " *   sum_k 1/2 |r(x_k, u_k) - yref_k|^2_W + 1/2 |rN(x_N) - yrefN|^2_WN\n"
    << " *   + sum_k (l1' s_k + 1/2 s_k' diag(l2) s_k) + l1N' s_N + 1/2 s_N' diag(l2N) s_N\n"
    << " *   + linear cost\n"
    << " * subject to x_0 = x0 (the measured state), x_{k+1} = F(x_k, u_k, p_k) (integrator),\n"
    << " *   lbu <= u_k <= ubu, lbh - s_k <= h(x_k, u_k) <= ubh + s_k (soft rows), s_k >= 0,\n"
    << " *   lbhN - s_N <= hN(x_N) <= ubhN + s_N (the state-only path constraints at node N,\n"
    << " *   soft ones with slacks s_N >= 0 of their own; soft bounds tightened by their backoff).\n"
    << " * One Gauss-Newton step per sample: prepare() before the measurement, feedback(x0).\n"
    << " * Sizes: nx " << nx << ", nu " << nu << ", np " << np << ", slacks " << ns << " per stage and " << nsn << " at N, ny " << ny
    << ", nyN " << nyn << ", path constraints " << nh << ", terminal constraints " << nhn << ".\n"
    << constraint_list(P, cl)
    << " */\n"
    << "#ifndef " << PU << "_H\n#define " << PU << "_H\n\n";
  h << unit_preamble(m, p) << "\n";
  h << "#define " << PU << "_N " << P.N << "\n#define " << PU << "_NS " << ns << "\n#define " << PU
    << "_NY " << ny << "\n#define " << PU << "_NYN " << nyn << "\n#define " << PU << "_NH " << nh
    << "\n#define " << PU << "_NHN " << nhn << "\n#define " << PU << "_NROW " << nrow << "\n#define "
    << PU << "_NROWN " << nrown << "\n#define " << PU << "_NSN " << nsn << "\n#define " << PU << "_FREE_X0 " << (P.kind == ocp::Kind::Mhe ? 1 : 0)
    << "\n#define " << PU << "_LEVENBERG " << c_number(P.levenberg_marquardt)
    << "\n#define " << PU << "_QP_PREDICT " << (P.qp_predict && !mhe ? 1 : 0)
    << "\n#define " << PU << "_LS_CONST " << (stage_jacobians_constant(g, P.stage.residual, x, u) ? 1 : 0)
    << "\n\n";
  h << with_prefix(R"(#ifndef RTI_INF
#ifdef RTI_SINGLE
#define RTI_INF 3.0e38f
#define RTI_EPS 1.1920929e-07f
#else
#define RTI_INF 1.0e300
#define RTI_EPS 2.220446049250313e-16
#endif
#endif
#define rti_fmin(a, b) ((a) < (b) ? (a) : (b))
#define rti_fmax(a, b) ((a) > (b) ? (a) : (b))
#define rti_fabs(a) ((rti_real)fabs(a))
#define rti_is_finite(x) (((x) - (x)) == 0)
)", p);
  h << kernel_text("qp_common.h", p) << kernel_text("qp_dense.h", p) << kernel_text("qp_ipm.h", p);

  IntegratorOptions io;
  switch (P.integrator.method) {
    case ocp::IntegratorMethod::GL1: io.method = IntegratorMethod::GaussLegendre1; break;
    case ocp::IntegratorMethod::GL2: io.method = IntegratorMethod::GaussLegendre2; break;
    case ocp::IntegratorMethod::Radau3: io.method = IntegratorMethod::RadauIIA3; break;
    case ocp::IntegratorMethod::RK4: io.method = IntegratorMethod::RK4; break;
  }
  io.steps = P.integrator.steps;
  io.newton = P.integrator.newton;
  io.interval_length = P.horizon / P.N;
  io.intervals = P.N;
  io.openmp = true;
  io.param_sens = false;  // the parameters are data of the OCP, not unknowns
  IntegratorNaming naming;
  naming.prefix = naming.model_prefix = p;
  naming.static_linkage = true;
  naming.single_interval_api = false;
  naming.horizon_api = false;  // the condensing's parallel region runs the intervals
  naming.shift_api = false;    // the solver's memories are a ring (integ_first)
  naming.warm_copy = true;
  naming.status_string = false;
  EmittedIntegrator integ = emit_integrator(integrator_dims(m), io, naming);
  h << integ.types << "\n";

  std::string st(kernels::source("ocp_rti_struct.h"));
  auto replace = [](std::string& s, const std::string& what, const std::string& by) {
    for (size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + by.size()))
      s.replace(k, what.size(), by);
  };
  replace(st, "RTI_INTEGRATOR_MEMBERS",
          "rti_integrator_ms integ;          /* the N intervals' integrator memory */\n"
          "  rti_int integ_first; /* integ.iv[(integ_first + k) % N] is interval k's: a ring, so\n"
          "                          that a shift moves one warm start (rti_shift_integrators),\n"
          "                          and each memory stays with the thread that shoots it */\n"
          "  rti_real umod[RTI_N * (RTI_NU > 0 ? RTI_NU : 1)]; /* model controls, packed */");
  replace(st, "RTI_MHE_MEMBERS", P.kind == ocp::Kind::Mhe ? mhe_members() : std::string("/* none */"));
  h << with_prefix(st, p) << "\n";
  h << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n";
  const char* api[] = {
      "rti_int rti_init(rti_solver *s)",
      "rti_int rti_prepare(rti_solver *s)",
      mhe ? "rti_int rti_feedback(rti_solver *s, const rti_real *y, const rti_real *u_applied, rti_real *x_est)"
          : "rti_int rti_feedback(rti_solver *s, const rti_real *x0, rti_real *u0)",
      "rti_int rti_shift(rti_solver *s)",
      "rti_int rti_reset(rti_solver *s)",
      "rti_int rti_set_fallback_control(rti_solver *s, const rti_real *u)",
      "rti_int rti_set_reference(rti_solver *s, rti_int stage, const rti_real *yref)",
      "rti_int rti_set_weight(rti_solver *s, rti_int terminal, const rti_real *W)",
      "rti_int rti_set_params(rti_solver *s, rti_int stage, const rti_real *p)",
      "rti_int rti_set_constraint_bounds(rti_solver *s, rti_int stage, const rti_real *lo, const rti_real *hi)",
      "rti_int rti_set_control_bounds(rti_solver *s, rti_int stage, const rti_real *lo, const rti_real *hi)",
      "rti_int rti_set_state_guess(rti_solver *s, rti_int stage, const rti_real *x)",
      "rti_int rti_set_control_guess(rti_solver *s, rti_int stage, const rti_real *u)",
      "rti_int rti_set_threads(rti_solver *s, rti_int threads)",
      "const rti_real *rti_get_state(const rti_solver *s, rti_int stage)",
      "const rti_real *rti_get_control(const rti_solver *s, rti_int stage)",
      "const char *rti_status_string(rti_int status)"};
  for (const char* a : api) h << with_prefix(a, p) << ";\n";
  if (mhe)
    h << with_prefix("const rti_real *rti_arrival_weight(const rti_solver *s);\n"
                     "const rti_real *rti_arrival_prior(const rti_solver *s);\n", p);
  h << "struct rtigen_solver_interface;\n"
    << "const struct rtigen_solver_interface *" << p << "_interface(void);\n";
  h << "#ifdef __cplusplus\n}\n#endif\n\n#endif\n";

  // ---- the C file ----
  std::ostringstream c;
  c << "/* " << p << ".c: generated by rtigen; do not edit. */\n#include <math.h>\n#include \"" << p
    << ".h\"\n\n";
  EmittedModelFunctions mf = emit_model_functions(m, p, true, false);
  c << mf.definitions;

  // Residuals and constraints with their Jacobians (dense column-major, zeros skipped).
  nlohmann::json fn_ops = nlohmann::json::object();
  auto emit_fn = [&](const std::string& name, const std::string& comment, bool with_u,
                     const std::vector<Expr>& values) {
    sym::SparseExprMatrix Jx = sym::jacobian(g, values, x);
    CFunction f;
    f.name = p + "_" + name;
    f.comment = comment;
    f.is_static = true;
    f.inputs = {{"x", x}};
    if (with_u) f.inputs.push_back({"u", u});
    f.inputs.push_back({"p", pv});
    f.outputs = {{"r", values, false}, {"drdx", Jx.dense_column_major(g), true}};
    if (with_u) {
      sym::SparseExprMatrix Ju = sym::jacobian(g, values, u);
      f.outputs.push_back({"drdu", Ju.dense_column_major(g), true});
    }
    EmittedFunction e = emit_c_function(g, f, real);
    c << e.code << "\n";
    fn_ops[f.name] = e.ops.total();
  };
  emit_fn("stage_res", "stage residual and its Jacobians", true, P.stage.residual);
  if (nyn > 0) emit_fn("term_res", "terminal residual and its Jacobian", false, P.terminal->residual);
  std::vector<Expr> hx, hnx;
  for (const ocp::Constraint* k : cl.path) hx.push_back(k->expr);
  for (const ocp::Constraint* k : cl.terminal) hnx.push_back(k->expr);
  if (nh > 0) emit_fn("path", "path constraints and their Jacobians", true, hx);
  if (nhn > 0) emit_fn("term_path", "terminal constraints and their Jacobian", false, hnx);

  c << with_prefix(real_array("rti_real", "rti_init_W", W) + real_array("rti_real", "rti_init_WN", WN) +
                       real_array("rti_real", "rti_init_yref", yref) +
                       real_array("rti_real", "rti_init_yrefN", yrefN) +
                       real_array("rti_real", "rti_init_lbu", lbu) +
                       real_array("rti_real", "rti_init_ubu", ubu) +
                       real_array("rti_real", "rti_init_lbh", lbh) +
                       real_array("rti_real", "rti_init_ubh", ubh) +
                       real_array("rti_real", "rti_init_lbhN", lbhN) +
                       real_array("rti_real", "rti_init_ubhN", ubhN) +
                       real_array("rti_real", "rti_soft_l1", l1) +
                       real_array("rti_real", "rti_soft_l2", l2) +
                       real_array("rti_real", "rti_backoff", backoff) +
                       real_array("rti_real", "rti_soft_l1N", l1N) +
                       real_array("rti_real", "rti_soft_l2N", l2N) +
                       real_array("rti_real", "rti_backoffN", backoffN) +
                       int_array("rti_int", "rti_soft_slackN", slackN) +
                       real_array("rti_real", "rti_lin_cost", lin) + mhe_tables(P) +
                       int_array("rti_int", "rti_soft_slack", slack) +
                       int_array("rti_int", "rti_h_uses_u", uses_u),
                   p)
    << "\n";
  c << kernel_text("qp_common.c", p) << kernel_text("qp_dense.c", p) << kernel_text("qp_ipm.c", p);
  c << integ.definitions << "\n";
  c << with_prefix(R"(/* Interval k's integrator memory: the solver keeps them in a ring the shift turns. */
static rti_integrator *rti_interval_memory(rti_solver *s, rti_int k)
{
  return &s->integ.iv[(s->integ_first + k) % RTI_N];
}

/* Interval k: xend_k, A_k, B_k from x_k and the model's controls of u_k (a task
 * of the condensing's first round, which runs the intervals in parallel). 0: ok. */
static rti_int rti_shoot_interval(rti_solver *s, rti_int k)
{
  rti_int i;
  rti_real *um = s->umod + k * RTI_NU; /* one entry when NU = 0: not read then */
  for (i = 0; i < RTI_NU; ++i) um[i] = s->u[k * RTI_NV + i];
  /* no P: the integrator is generated without parameter sensitivities */
  s->integ.status[k] =
      rti_irk_interval(rti_interval_memory(s, k), s->x + k * RTI_NX, um, s->p + k * RTI_NPP,
                       s->xend + k * RTI_NX, s->A + k * RTI_NX * RTI_NX,
                       s->B + k * RTI_NX * RTI_NU, 0);
  return s->integ.status[k] != RTI_IRK_OK;
}

/* The warm starts shifted by one interval with the trajectory: interval k's memory is
 * interval k+1's, and the last interval's goes to the memory interval 0 leaves, which
 * becomes the last's (as rti_integrator_ms_shift, which copies N - 1 of them). Each
 * memory then stays with the thread that owns its interval's block but for one per
 * block boundary, instead of coming from the thread that ran the shift. */
static void rti_shift_integrators(rti_solver *s)
{
  rti_integrator_copy_warm(&s->integ.iv[s->integ_first],
                           &s->integ.iv[(s->integ_first + RTI_N - 1) % RTI_N]);
  s->integ_first = (s->integ_first + 1) % RTI_N;
}
)",
                   p);
  std::string kern = kernel_text("ocp_rti.c", p);
  replace(kern, PU + "_INTEGRATOR_INIT", p + "_integrator_ms_init(&s->integ);\n  s->integ_first = 0;");
  replace(kern, PU + "_EXTRA_INIT", mhe ? p + "_mhe_init(s);" : std::string());
  std::string phases = kernel_text(mhe ? "mhe_phases.c" : "nmpc_phases.c", p);
  replace(phases, PU + "_INTEGRATOR_SHIFT", p + "_shift_integrators(s);");
  if (mhe) c << "static void " << p << "_mhe_init(" << p << "_solver *s);\n";
  c << kernel_text("rti_linalg.c", p) << kernel_text("ocp_recovery.c", p) << kern << kernel_text("interval_claims.c", p)
    << kernel_text("ocp_condense.c", p) << phases;

  // ---- the host-side descriptor ----
  std::ostringstream ic;
  ic << "/* " << p << "_interface.c: host-side descriptor of the solver '" << p
     << "' (rtigen_interface.h); generated by rtigen. */\n"
     << "#include \"rtigen_interface.h\"\n#include \"" << p << ".h\"\n\n"
     << with_prefix(interface_text(mhe), p)
     << "static const rtigen_solver_interface descriptor = {\n  \"" << p << "\", \"" << m.name
     << "\", " << (mhe ? "RTIGEN_KIND_MHE" : "RTIGEN_KIND_NMPC") << ",\n  " << nx << ", " << nu << ", " << np << ", " << P.N << ", "
     << ny
     << ", " << nyn << ", " << c_number(P.horizon) << ",\n  (unsigned long)sizeof(" << p
     << "_solver),\n  placement, init, prepare, feedback, shift, set_reference, set_params,\n  "
     << "set_threads, " << p << "_status_string, get_stats, set_state_guess,\n  " << nh << ", " << nhn
     << ", set_constraint_bounds, get_state\n};\n\n"
     << "const rtigen_solver_interface *" << p << "_interface(void)\n{\n  return &descriptor;\n}\n";

  SolverUnit out;
  out.files.push_back({p + ".h", h.str()});
  out.files.push_back({p + ".c", c.str()});
  out.files.push_back({p + "_interface.c", ic.str()});
  out.report = {{"name", p},
                {"model", m.name},
                {"kind", mhe ? "mhe" : "nmpc"},
                {"N", P.N},
                {"horizon", P.horizon},
                {"nx", nx},
                {"nu", nu},
                {"np", np},
                {"slacks", ns},
                {"ny", ny},
                {"nyN", nyn},
                {"path_constraints", nh},
                {"terminal_constraints", nhn},
                {"qp_variables", P.N * nv + (mhe ? nx : 0)},
                {"qp_rows", P.N * nrow + nhn},
                {"integrator", integrator_method_name(io.method)},
                // the names count stages (acados's num_stages); ACADO's count the order
                // (its INT_IRK_GL2 is gl1): both stated, so a report is unambiguous
                {"integrator_stages", butcher_tableau(io.method).stages},
                {"integrator_order", butcher_tableau(io.method).order},
                {"integrator_steps", io.steps},
                {"newton", io.newton},
                {"function_ops", fn_ops},
                {"integrator_ops_per_interval", integ.cost_sens.total_ops()}};
  if (!riccati_report.is_null()) out.report["riccati"] = riccati_report;
  return out;
}

}  // namespace rtigen::emit
