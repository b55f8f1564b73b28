// Per-stage data of a solver unit (see solver_perstage.hpp).
#include "emit/solver_perstage.hpp"

#include <sstream>

#include "dsl/diagnostics.hpp"
#include "emit/c_function.hpp"
#include "emit/kernel_text.hpp"

namespace rtigen::emit {

namespace {

int index_of(const std::vector<sym::Expr>& vars, sym::Expr e) {
  for (size_t k = 0; k < vars.size(); ++k)
    if (vars[k] == e) return static_cast<int>(k);
  return -1;
}

}  // namespace

void lay_out_param_bounds(const ocp::Problem& P, SolverLayout& L) {
  const auto u = P.model->u_vars();
  auto add = [&](int target, int index, const std::optional<sym::Expr>& side) {
    if (!side) return;
    L.pb_target.push_back(target);
    L.pb_index.push_back(index);
    L.pb_expr.push_back(*side);
  };
  for (const ocp::Constraint& c : P.constraints) {
    if (!c.lo_param && !c.hi_param) continue;
    if (L.mhe) throw dsl::Error(c.loc, "bounds given by parameters are for ocp blocks, not mhe");
    const int iu = index_of(u, c.expr);
    if (iu >= 0 && !c.soft) {  // a control's simple bound (classify)
      add(0, iu, c.lo_param);
      add(1, iu, c.hi_param);
      continue;
    }
    for (size_t i = 0; i < L.path.size(); ++i)
      if (L.path[i] == &c) {
        add(2, static_cast<int>(i), c.lo_param);
        add(3, static_cast<int>(i), c.hi_param);
      }
    for (size_t i = 0; i < L.terminal.size(); ++i)
      if (L.terminal[i] == &c) {
        add(4, static_cast<int>(i), c.lo_param);
        add(5, static_cast<int>(i), c.hi_param);
      }
  }
}

std::string perstage_macros(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  std::ostringstream s;
  s << "#define " << L.PU << "_W_PER_STAGE " << (P.stage.per_stage ? 1 : 0)
    << " /* a stage weight per stage */\n#define " << L.PU << "_NBP " << L.pb_expr.size()
    << " /* bound sides given by parameters */\n#define " << L.PU << "_SHIFT_YREF "
    << (P.shift_references ? 1 : 0) << "\n#define " << L.PU << "_SHIFT_P "
    << (P.shift_params ? 1 : 0) << "\n";
  return s.str();
}

std::string param_bound_code(const SolverLayout& L, nlohmann::json& ops) {
  if (L.pb_expr.empty()) return "";
  const sym::Graph& g = *L.model->graph;
  CFunction f;
  f.name = L.p + "_param_bounds";
  f.comment = "the bound sides given by parameters, from one node's parameters";
  f.is_static = true;
  f.inputs = {{"p", L.model->p_vars()}};
  f.outputs = {{"v", L.pb_expr, false}};
  EmittedFunction e = emit_c_function(g, f, L.p + "_real");
  ops[f.name] = e.ops.total();
  std::ostringstream s;
  s << e.code << "\nstatic const " << L.p << "_int " << L.p << "_pb_target[" << L.pb_expr.size()
    << "] = {";
  for (size_t i = 0; i < L.pb_target.size(); ++i) s << (i ? ", " : "") << L.pb_target[i];
  s << "};\nstatic const " << L.p << "_int " << L.p << "_pb_index[" << L.pb_expr.size() << "] = {";
  for (size_t i = 0; i < L.pb_index.size(); ++i) s << (i ? ", " : "") << L.pb_index[i];
  s << "};\n\n";
  return s.str();
}

std::string perstage_text(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  std::ostringstream s;
  if (P.stage.per_stage)
    s << " * The stage weight is per stage (`weight ... per stage`): W_k, set for one stage\n"
      << " * with set_weight(s, k, W) or for all with k = -1.\n";
  if (!L.pb_expr.empty()) {
    static const char* const what[] = {"lbu", "ubu", "lbh", "ubh", "lbhN", "ubhN"};
    s << " * Bounds given by parameters, evaluated at each prepare from each node's p_k\n"
      << " * (node N's for the terminal rows), the tighter with the file's constant bound of\n"
      << " * the same entry; they replace what set_control_bounds / set_constraint_bounds\n"
      << " * stored for that entry, and set_params refuses (BAD_ARGUMENT) parameters that\n"
      << " * would order them lower > upper:\n";
    for (size_t i = 0; i < L.pb_expr.size(); ++i) {
      const int t = L.pb_target[i], k = L.pb_index[i];
      s << " *   " << what[t] << "[" << k << "] ("
        << (t < 2 ? "control " + L.model->controls[k].name : row_name(L, t >= 4, k)) << ")\n";
    }
  }
  if (P.shift_references || P.shift_params)
    s << " * shift also moves " << (P.shift_references ? "the stage references" : "")
      << (P.shift_references && P.shift_params ? " and " : "")
      << (P.shift_params ? "the parameters" : "")
      << " one stage ahead (`shift` in the file):\n * the last stage"
      << (P.shift_params ? " (node N's parameters)" : "")
      << " keeps its own until set again.\n";
  return s.str();
}

}  // namespace rtigen::emit
