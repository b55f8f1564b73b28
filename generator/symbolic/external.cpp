// External C functions in the graph (see graph.hpp's Op::ExtArg, External, ExternalJac):
// the nodes, the argument chains, and their derivative rules (external.hpp).
#include "symbolic/external.hpp"

#include <stdexcept>

namespace rtigen::sym {

namespace {

[[noreturn]] void no_second_derivative(const Graph& g, const Node& n) {
  throw std::invalid_argument("the derivative of the Jacobian of external function '" +
                              g.external_data(n.ivalue).name +
                              "' is needed (a second derivative), and the user gives none");
}

}  // namespace

int Graph::add_external(ExternalFn f) {
  for (const ExternalFn& e : externals_)
    if (e.name == f.name) throw std::invalid_argument("external function '" + f.name + "' exists");
  if (f.nargs < 1 || f.nout < 1) throw std::invalid_argument("external function without arguments or outputs");
  externals_.push_back(std::move(f));
  return static_cast<int>(externals_.size()) - 1;
}

std::vector<Expr> Graph::external(int k, const std::vector<Expr>& args) {
  const ExternalFn& f = externals_.at(k);
  if (static_cast<int>(args.size()) != f.nargs) throw std::invalid_argument("external: argument count");
  Expr chain = zero();
  for (Expr a : args) {
    Node n;
    n.op = Op::ExtArg;
    n.a = chain;
    n.b = a;
    chain = intern(n);
  }
  std::vector<Expr> out;
  for (int i = 0; i < f.nout; ++i) {
    Node n;
    n.op = Op::External;
    n.a = chain;
    n.ivalue = k;
    n.value = i;
    out.push_back(intern(n));
  }
  return out;
}

Expr Graph::external_jacobian(Expr output, int arg) {
  const Node o = node(output);
  if (o.op != Op::External) throw std::invalid_argument("external_jacobian: not an external output");
  const ExternalFn& f = externals_.at(o.ivalue);
  Node n;
  n.op = Op::ExternalJac;
  n.a = o.a;
  n.ivalue = o.ivalue;
  n.value = o.value + f.nout * arg;
  return intern(n);
}

std::vector<Expr> Graph::external_args(Expr e) const {
  std::vector<Expr> rev;
  for (Expr c = node(e).a; node(c).op == Op::ExtArg; c = node(c).a) rev.push_back(node(c).b);
  return std::vector<Expr>(rev.rbegin(), rev.rend());
}

Expr external_forward(Graph& g, Expr e, const std::vector<Expr>& dot, const std::vector<char>& active) {
  const Node n = g.node(e);
  if (n.op == Op::ExternalJac) no_second_derivative(g, n);
  const std::vector<Expr> args = g.external_args(e);
  Expr t = g.zero();
  for (size_t j = 0; j < args.size(); ++j)
    if (active[args[j].id])
      t = g.add(t, g.mul(g.external_jacobian(e, static_cast<int>(j)), dot[args[j].id]));
  return t;
}

void external_reverse(Graph& g, Expr e, std::vector<Expr>& bar) {
  const Node n = g.node(e);
  if (n.op == Op::ExternalJac) no_second_derivative(g, n);
  const std::vector<Expr> args = g.external_args(e);
  for (size_t j = 0; j < args.size(); ++j) {
    Expr d = g.external_jacobian(e, static_cast<int>(j));
    bar[args[j].id] = g.add(bar[args[j].id], g.mul(d, bar[e.id]));
  }
}

}  // namespace rtigen::sym
