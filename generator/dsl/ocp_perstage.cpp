// The per-stage data of an ocp block (see "Per-stage data" in docs/dsl.md): bounds
// given by parameters, a weight per stage, and what rti_shift moves besides the plan.
#include "dsl/ocp_statements.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl::ocp_detail {

namespace {

// The first of `vars` (with its symbol) that e depends on, or nullptr.
const model::Symbol* first_dependency(const sym::Graph& g, Expr e,
                                      const std::vector<model::Symbol>& vars) {
  for (const model::Symbol& s : vars)
    if (!sym::dependency_pattern(g, {e}, {s.var}).rowind.empty()) return &s;
  return nullptr;
}

// One side of a bound's range: a constant, or an expression of the parameters only.
void read_side(const ast::Expr& e, const Scope& sc, const model::Model& m, double& value,
               std::optional<Expr>& param) {
  const sym::Graph& g = *m.graph;
  Expr v = sc.scalar(e);
  if (g.is_const(v)) {
    double x = g.value(v);
    value = x >= 1e300 ? 1e300 : x <= -1e300 ? -1e300 : x;
    return;
  }
  for (const auto* list : {&m.states, &m.controls})
    if (const model::Symbol* s = first_dependency(g, v, *list))
      throw Error(e.loc, "a bound's value may depend on the parameters only, and this one reads " +
                             std::string(list == &m.states ? "the state '" : "the control '") +
                             s->name + "': move it into the bounded expression (bound E - " +
                             s->name + " in [...])");
  param = v;
}

}  // namespace

// `[lo, hi]` of a bound: constants or expressions of the parameters (evaluated per
// stage at prepare); two constants must be ordered.
void read_bound_range(const ast::Expr& re, const Scope& sc, const model::Model& m,
                      ocp::Constraint& c) {
  if (re.kind != ast::Expr::Kind::Vector || re.args.size() != 2)
    throw Error(re.loc, "expected [lower, upper]");
  read_side(*re.args[0], sc, m, c.lo, c.lo_param);
  read_side(*re.args[1], sc, m, c.hi, c.hi_param);
  if (!c.lo_param && !c.hi_param && c.lo > c.hi)
    throw Error(re.loc, "the lower bound exceeds the upper bound");
}

// After `minimize lsq ... weight W`: `per stage` keeps a weight per stage.
bool read_per_stage(Items& it, ocp::LeastSquares& ls, bool terminal) {
  const SourceLoc at = it.loc();
  if (!it.word_name("per")) return false;
  if (terminal) throw Error(at, "'per stage' is for the stage cost: the terminal cost has one weight");
  if (!it.word_name("stage"))
    throw Error(it.done() ? at : it.loc(), "expected 'stage' after 'per'");
  ls.per_stage = true;
  return true;
}

// `shift references`, `shift params`, `shift references params`: what rti_shift moves
// with the plan besides the states, controls and warm starts.
void read_shift(Items& it, ocp::Problem& P) {
  if (it.done()) throw Error(it.loc(), "expected 'references' and/or 'params' after 'shift'");
  while (!it.done()) {
    const SourceLoc at = it.loc();
    if (it.word_name("references"))
      P.shift_references = true;
    else if (it.word_name("params"))
      P.shift_params = true;
    else
      throw Error(at, "expected 'references' or 'params'");
  }
  if (P.shift_params && P.model->np() == 0)
    throw Error(it.loc(), "'shift params': model '" + P.model->name + "' has no parameters");
}

}  // namespace rtigen::dsl::ocp_detail
