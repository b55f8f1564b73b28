// Costs beyond least squares: lay_out_costs and cost_functions (see solver_costs.hpp).
#include "emit/solver_costs.hpp"

#include <sstream>

#include "dsl/diagnostics.hpp"
#include "emit/c_function.hpp"
#include "emit/kernel_text.hpp"
#include "emit/solver_layout.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

namespace {

using sym::Expr;

// A `minimize linear` term: affine in vars (its gradient may depend on the parameters).
void check_linear(sym::Graph& g, const ocp::CostTerm& c, const std::vector<Expr>& vars) {
  for (Expr d : sym::jacobian(g, {c.expr}, vars).dense_column_major(g))
    if (depends_on_any(g, {d}, vars))
      throw dsl::Error(c.loc, std::string("this cost term is not linear in the ") +
                                  (c.terminal ? "states" : "states and controls") +
                                  "; `minimize " + (c.terminal ? "terminal " : "") +
                                  "E` (without `linear`) takes a general smooth cost");
}

// The control-only linear stage terms with a constant gradient: L.lin, as before the
// general terms existed (the same generated code for them).
bool constant_control_gradient(sym::Graph& g, const ocp::CostTerm& c, const model::Model& m,
                               std::vector<double>& lin) {
  if (c.terminal || !c.linear || depends_on_any(g, {c.expr}, m.x_vars())) return false;
  const std::vector<Expr> J = sym::jacobian(g, {c.expr}, m.u_vars()).dense_column_major(g);
  for (Expr d : J)
    if (!g.is_const(d)) return false;
  for (size_t j = 0; j < J.size(); ++j) lin[j] += g.value(J[j]);
  return true;
}

// Gradient and Hessian of `sum` over vars, the Hessian on its support only.
CostLayout derivatives(sym::Graph& g, Expr sum, const std::vector<Expr>& vars) {
  CostLayout c;
  c.present = true;
  c.grad = sym::jacobian(g, {sum}, vars).dense_column_major(g);
  const int n = static_cast<int>(vars.size());
  const std::vector<Expr> H = sym::jacobian(g, c.grad, vars).dense_column_major(g);
  for (int j = 0; j < n; ++j) {
    bool used = false;
    for (int i = 0; i < n; ++i) used = used || !g.is_const(H[i + n * j], 0.0);
    if (used) c.support.push_back(j);
  }
  for (int j : c.support)
    for (int i : c.support) c.hess.push_back(H[i + n * j]);
  return c;
}

std::string int_list(const std::string& name, const std::vector<int>& v) {
  std::ostringstream s;
  s << "static const rti_int " << name << "[" << v.size() << "] = {";
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << v[k];
  s << "};\n";
  return s.str();
}

}  // namespace

void lay_out_costs(const ocp::Problem& P, SolverLayout& L) {
  const model::Model& m = *P.model;
  sym::Graph& g = *m.graph;
  const std::vector<Expr> x = m.x_vars(), u = m.u_vars();
  std::vector<Expr> xu = x;
  xu.insert(xu.end(), u.begin(), u.end());
  // what a term may move: not a time-domain model's clock state, which the horizon fixes
  std::vector<Expr> x_free, xu_free;
  for (size_t i = 0; i < x.size(); ++i)
    if (static_cast<int>(i) != m.clock) x_free.push_back(x[i]);
  xu_free = x_free;
  xu_free.insert(xu_free.end(), u.begin(), u.end());
  const std::string clock = m.clock >= 0 ? " (the clock state " + m.states[m.clock].name +
                                               " is fixed by the horizon)" : "";
  Expr stage = g.zero(), term = g.zero();
  bool any_stage = false, any_term = false;
  for (const ocp::CostTerm& c : P.cost_terms) {
    if (L.mhe) throw dsl::Error(c.loc, "an mhe block takes least-squares costs only");
    if (c.terminal && depends_on_any(g, {c.expr}, u))
      throw dsl::Error(c.loc, "a terminal cost must not depend on the controls (x_N has none)");
    if (!depends_on_any(g, {c.expr}, c.terminal ? x_free : xu_free))
      throw dsl::Error(c.loc, std::string("this cost term depends on no ") +
                                  (c.terminal ? "state" : "state or control") + clock +
                                  ": it cannot change the solution");
    if (c.linear) check_linear(g, c, c.terminal ? x : xu);
    if (constant_control_gradient(g, c, m, L.lin)) continue;
    (c.terminal ? term : stage) = g.add(c.terminal ? term : stage, c.expr);
    (c.terminal ? any_term : any_stage) = true;
  }
  if (any_stage) L.cost = derivatives(g, stage, xu);
  if (any_term) L.costN = derivatives(g, term, x);
}

std::string cost_functions(const SolverLayout& L, nlohmann::json& ops) {
  const model::Model& m = *L.model;
  sym::Graph& g = *m.graph;
  std::ostringstream c;
  c << "#define RTI_STAGE_COST " << (L.cost.present ? 1 : 0)
    << " /* cost terms beyond least squares on the stages (ocp_costs.c) */\n"
    << "#define RTI_TERM_COST " << (L.costN.present ? 1 : 0) << " /* ... at node N */\n"
    << "#define RTI_NCS " << L.cost.support.size()
    << " /* the variables of [x; u] their Hessian touches */\n"
    << "#define RTI_NCSN " << L.costN.support.size() << " /* ... of x_N */\n";
  if (!L.cost.support.empty()) c << int_list("rti_cost_support", L.cost.support);
  if (!L.costN.support.empty()) c << int_list("rti_cost_supportN", L.costN.support);
  std::string out = with_prefix(c.str(), L.p);
  auto emit = [&](const std::string& name, const CostLayout& cl, bool with_u) {
    if (!cl.present) return;
    CFunction f;
    f.name = L.p + "_" + name;
    f.comment = std::string(with_u ? "stage" : "terminal") +
                " cost terms: gradient g, Hessian H on the support (column-major)";
    f.is_static = true;
    f.inputs = {{"x", m.x_vars()}};
    if (with_u) f.inputs.push_back({"u", m.u_vars()});
    f.inputs.push_back({"p", m.p_vars()});
    f.outputs = {{"g", cl.grad, false}};
    if (!cl.support.empty()) f.outputs.push_back({"H", cl.hess, false});
    EmittedFunction e = emit_c_function(g, f, L.p + "_real");
    out += e.code + "\n";
    ops[f.name] = e.ops.total();
  };
  emit("stage_cost", L.cost, true);
  emit("term_cost", L.costN, false);
  return out;
}

std::string cost_text(const ocp::Problem& P,
                      const std::function<std::string(const diag::SourceLoc&)>& where) {
  if (P.cost_terms.empty()) return "";
  bool general = false;
  for (const ocp::CostTerm& c : P.cost_terms) general = general || !c.linear;
  std::ostringstream s;
  s << " *     + sum_k c(x_k, u_k, p_k) + cN(x_N, p_N): the `minimize` terms beyond least\n"
    << " *     squares (stage terms on k = 0..N-1), with their exact gradient";
  if (general)
    s << "; a general\n"
      << " *     term's exact Hessian, its eigenvalues raised to at least 1.5e-8 (single\n"
      << " *     precision: 3.5e-4), joins the Gauss-Newton Hessian: the iteration converges\n"
      << " *     to the problem's own optimum, at a linear rate";
  s << ":\n";
  for (const ocp::CostTerm& c : P.cost_terms)
    s << " *       " << (c.terminal ? "terminal " : "stage    ") << (c.linear ? "linear  " : "general ")
      << where(c.loc) << "\n";
  return s.str();
}

}  // namespace rtigen::emit
