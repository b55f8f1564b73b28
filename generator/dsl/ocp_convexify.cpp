// The constraints of an integer control by outer convexification (docs/dsl.md, "Integer
// controls by outer convexification"): its multipliers are simple bounds in [0, 1] and
// their sum a general QP row with lo = hi = 1, on every stage.
#include "dsl/ocp_statements.hpp"

namespace rtigen::dsl::ocp_detail {

void add_convexification(const ast::Block& b, ocp::Problem& P) {
  const model::Model& m = *P.model;
  if (!m.integer_control) return;
  const model::IntegerControl& ic = *m.integer_control;
  if (P.kind == ocp::Kind::Mhe)
    throw Error(b.loc, "model '" + m.name + "' has the convexified integer control '" + ic.name +
                           "' (at " + to_string(ic.loc) + "): an mhe block does not estimate it");
  sym::Graph& g = *m.graph;
  Expr sum = g.zero();
  for (int k = 0; k < ic.count(); ++k) {
    const model::Symbol& w = m.controls[ic.first + k];
    for (const ocp::Constraint& c : P.constraints)
      if (c.expr == w.var && !c.terminal)
        throw Error(c.loc, "'" + w.name + "' is bounded to [0, 1] by its convexification already");
    ocp::Constraint c;
    c.name = w.name;
    c.expr = w.var;
    c.lo = 0.0;
    c.hi = 1.0;
    c.loc = ic.loc;
    P.constraints.push_back(c);
    sum = g.add(sum, w.var);
  }
  ocp::Constraint c;
  c.name = "w_" + ic.name + "_sum";
  c.expr = sum;
  c.lo = c.hi = 1.0;
  c.loc = ic.loc;
  P.constraints.push_back(c);
}

}  // namespace rtigen::dsl::ocp_detail
