// Elaboration of external C functions (`external f(a, b) -> n from "f.c"`) and of their
// calls (see "External functions" in docs/dsl.md).
#include <cmath>
#include <filesystem>
#include <set>

#include "dsl/model_elaborator.hpp"

namespace rtigen::dsl::elab {

void ModelElaborator::external(const Stmt& s) {
  const ast::Target& n = s.bindings[0].target;
  check_new_name(n.name, n.loc);
  std::set<std::string> seen;
  for (const ast::Target& a : s.params)
    if (!seen.insert(a.name).second)
      throw Error(a.loc, "argument '" + a.name + "' appears twice in " + n.name + "()");
  Expr c = scalar(*s.lo, Frame{});
  if (!fold(c) || g_->value(c) != std::floor(g_->value(c)) || g_->value(c) < 1 || g_->value(c) > 1000)
    throw Error(start_loc(*s.lo), "the number of outputs must be an integer constant in 1..1000");
  if (s.params.size() > 1000) throw Error(s.params[1000].loc, "more than 1000 arguments");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(s.file, ec))
    throw Error(s.file_loc, "cannot find the external function's C file '" + s.file + "'");
  sym::ExternalFn fn;
  fn.name = m_.name + "_" + n.name;  // the C name the user defines (and <name>_jac)
  fn.nargs = static_cast<int>(s.params.size());
  fn.nout = static_cast<int>(g_->value(c));
  const int k = g_->add_external(fn);
  m_.externals.push_back({n.name, s.file, k, n.loc});
  define(n.name, n.loc, Entry::What::External, {}).first = k;
}

// A call: the external's outputs (a vector when it has several), never folded; rtigen
// cannot run the user's C, so at least one argument must vary.
Value ModelElaborator::external_call(const Entry& e, const ast::Expr& x, const Frame& f) {
  const sym::ExternalFn& fn = g_->external_data(e.first);
  arity(x, fn.nargs);
  std::vector<Expr> args;
  bool varies = false;
  for (const auto& a : x.args) {
    args.push_back(scalar(*a, f));
    varies = varies || g_->depends_on_variables(args.back());
  }
  if (!varies)
    throw Error(x.loc, "every argument of external function '" + x.name +
                           "' is a constant: rtigen cannot evaluate the user's C code, so its "
                           "value cannot be a constant (pass a state, control or param)");
  Value v;
  v.elems = g_->external(e.first, args);
  v.vec = fn.nout > 1;
  return v;
}

}  // namespace rtigen::dsl::elab
