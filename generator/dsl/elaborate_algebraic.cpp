// Elaboration of the algebraic part of an index-1 DAE: the equations `0 = g(x, z, u, p)`
// and the checks that pair them with the `algebraic` declarations (see
// model_elaborator.hpp; the integration is emit/algebraic.hpp's).
#include "dsl/model_elaborator.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::dsl::elab {

namespace {
// Whether e depends on some algebraic state.
bool uses_algebraic(const sym::Graph& g, Expr e, const std::vector<Expr>& z) {
  return !z.empty() && sym::dependency_pattern(g, {e}, z).nnz() > 0;
}
}  // namespace

// `0 = E`: one equation per element of E (a vector gives one per element).
void ModelElaborator::residual(const ast::Binding& b) {
  const SourceLoc& loc = b.target.loc;
  Value v = value(*b.value, Frame{});
  const std::vector<Expr> z = m_.z_vars();
  for (Expr e : v.elems) {
    check_finite(e, b.value->loc, "the equation");
    if (!uses_algebraic(*g_, e, z))
      throw Error(start_loc(*b.value),
                  z.empty() ? std::string("an equation 0 = ... needs an algebraic state "
                                          "(declare it with 'algebraic z' before the equation)")
                            : std::string("this equation does not depend on an algebraic state: "
                                          "an index-1 DAE's 0 = g(x, z, u, p) determines z "
                                          "(a condition on the states alone is not index 1)"));
    m_.alg.push_back(e);
    m_.alg_loc.push_back(loc);
  }
}

// The pairing of equations and algebraic states (as many of each, each algebraic state
// in some equation), then the placeholders of dz/d(x, u, p) for the total Jacobians.
// Runs after the clock state is added (it is one of the x the placeholders cover).
void ModelElaborator::finish_algebraic() {
  const int nz = m_.nz(), ng = static_cast<int>(m_.alg.size());
  if (nz == 0 && ng == 0) return;
  if (alg_failed_) return;  // the counts would only repeat that error
  const std::vector<Expr> z = m_.z_vars();
  const sym::Sparsity used = sym::dependency_pattern(*g_, m_.alg, z);
  for (int k = 0; k < nz; ++k)
    if (used.colptr[k] == used.colptr[k + 1])
      errors_.add(Error(m_.algebraics[k].loc, "algebraic state " + m_.algebraics[k].name +
                                                  " has no equation (no 0 = ... depends on it)"));
  if (ng > nz)
    errors_.add(Error(m_.alg_loc[nz], "more algebraic equations (" + std::to_string(ng) +
                                          ") than algebraic states (" + std::to_string(nz) + ")"));
  else if (ng < nz && used.nnz() > 0)
    errors_.add(Error(m_.algebraics[ng].loc,
                      "fewer algebraic equations (" + std::to_string(ng) + ") than algebraic states (" +
                          std::to_string(nz) + "): " + m_.algebraics[ng].name + " has no equation of its own"));
  if (nz > 0 && sym::dependency_pattern(*g_, m_.xdot, z).nnz() == 0 && used.nnz() > 0)
    errors_.add(Error(m_.algebraics[0].loc, "no der equation uses the algebraic states: a DAE's "
                                            "dynamics der x = f(x, z, u, p) depend on z"));
  const int nw = m_.nx() + m_.nu() + m_.np();
  for (int c = 0; c < nw; ++c)
    for (int k = 0; k < nz; ++k)
      m_.dz_vars.push_back(g_->variable("dz[" + std::to_string(k + nz * c) + "]"));
}

}  // namespace rtigen::dsl::elab
