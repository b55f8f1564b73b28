#include "symbolic/graph.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rtigen::sym {

const char* op_name(Op op) {
  switch (op) {
    case Op::Const: return "const";
    case Op::Var: return "var";
    case Op::Add: return "+";
    case Op::Sub: return "-";
    case Op::Mul: return "*";
    case Op::Div: return "/";
    case Op::Neg: return "neg";
    case Op::Pow: return "pow";
    case Op::PowInt: return "powi";
    case Op::Sq: return "sq";
    case Op::Sin: return "sin";
    case Op::Cos: return "cos";
    case Op::Tan: return "tan";
    case Op::Asin: return "asin";
    case Op::Acos: return "acos";
    case Op::Atan: return "atan";
    case Op::Atan2: return "atan2";
    case Op::Exp: return "exp";
    case Op::Log: return "log";
    case Op::Sqrt: return "sqrt";
    case Op::Tanh: return "tanh";
    case Op::Table: return "table";
    case Op::Select: return "select";
    case Op::ExtArg: return "extarg";
    case Op::External: return "external";
    case Op::ExternalJac: return "external_jac";
  }
  return "?";
}

int op_arity(Op op) {
  switch (op) {
    case Op::Const:
    case Op::Var: return 0;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
    case Op::Atan2:
    case Op::ExtArg: return 2;
    case Op::Select: return 3;
    default: return 1;
  }
}

namespace {

std::uint64_t bits_of(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::uint64_t hash_node(const Node& n) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) {
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  };
  mix(static_cast<std::uint64_t>(n.op));
  mix(n.a.id);
  mix(n.b.id);
  mix(n.c.id);
  mix(bits_of(n.value));
  mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(n.ivalue)));
  return h;
}

bool same_node(const Node& x, const Node& y) {
  return x.op == y.op && x.a == y.a && x.b == y.b && x.c == y.c && bits_of(x.value) == bits_of(y.value) &&
         x.ivalue == y.ivalue;
}

double apply_unary(Op op, double a) {
  switch (op) {
    case Op::Neg: return -a;
    case Op::Sq: return a * a;
    case Op::Sin: return std::sin(a);
    case Op::Cos: return std::cos(a);
    case Op::Tan: return std::tan(a);
    case Op::Asin: return std::asin(a);
    case Op::Acos: return std::acos(a);
    case Op::Atan: return std::atan(a);
    case Op::Exp: return std::exp(a);
    case Op::Log: return std::log(a);
    case Op::Sqrt: return std::sqrt(a);
    case Op::Tanh: return std::tanh(a);
    default: throw std::logic_error("apply_unary: not a unary op");
  }
}

}  // namespace

Graph::Graph() {
  constant(0.0);
  constant(1.0);
}

Expr Graph::intern(const Node& n) {
  std::uint64_t h = hash_node(n);
  auto& bucket = table_[h];
  for (std::uint32_t id : bucket)
    if (same_node(nodes_[id], n)) return Expr{id};
  if (nodes_.size() >= 0xFFFFFFF0u) throw std::length_error("expression graph too large");
  std::uint32_t id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(n);
  bucket.push_back(id);
  return Expr{id};
}

Expr Graph::constant(double v) {
  if (v == 0.0) v = 0.0;  // -0 and +0 share one node
  Node n;
  n.op = Op::Const;
  n.value = v;
  return intern(n);
}

Expr Graph::variable(const std::string& name) {
  Node n;
  n.op = Op::Var;
  n.ivalue = static_cast<int>(var_nodes_.size());
  // Variables are never merged: intern would find none with this new index anyway.
  Expr e = intern(n);
  var_nodes_.push_back(e);
  var_names_.push_back(name);
  return e;
}

bool Graph::is_const(Expr e, double v) const {
  const Node& n = nodes_[e.id];
  return n.op == Op::Const && n.value == v;
}

bool Graph::depends_on_variables(Expr e) const { return uses({e}, Op::Var); }

bool Graph::uses(const std::vector<Expr>& roots, Op op) const {
  // Operands precede their users, so one backwards sweep over the cone suffices.
  std::uint32_t top = 0;
  for (Expr e : roots) top = e.id > top ? e.id : top;
  std::vector<char> seen(top + 1, 0);
  for (Expr e : roots) seen[e.id] = 1;
  for (std::uint32_t i = top + 1; i-- > 0;) {
    if (!seen[i]) continue;
    const Node& n = nodes_[i];
    if (n.op == op) return true;
    int ar = op_arity(n.op);
    if (ar >= 1) seen[n.a.id] = 1;
    if (ar >= 2) seen[n.b.id] = 1;
    if (ar >= 3) seen[n.c.id] = 1;
  }
  return false;
}

Expr Graph::add(Expr a, Expr b) {
  if (is_const(a) && is_const(b)) return constant(value(a) + value(b));
  if (is_zero(a)) return b;
  if (is_zero(b)) return a;
  if (node(b).op == Op::Neg) return sub(a, node(b).a);
  if (node(a).op == Op::Neg) return sub(b, node(a).a);
  if (b < a) std::swap(a, b);
  Node n;
  n.op = Op::Add;
  n.a = a;
  n.b = b;
  return intern(n);
}

Expr Graph::sub(Expr a, Expr b) {
  if (is_const(a) && is_const(b)) return constant(value(a) - value(b));
  if (a == b) return zero();
  if (is_zero(b)) return a;
  if (is_zero(a)) return neg(b);
  if (node(b).op == Op::Neg) return add(a, node(b).a);
  Node n;
  n.op = Op::Sub;
  n.a = a;
  n.b = b;
  return intern(n);
}

Expr Graph::mul(Expr a, Expr b) {
  if (is_const(a) && is_const(b)) return constant(value(a) * value(b));
  if (is_zero(a) || is_zero(b)) return zero();
  if (is_one(a)) return b;
  if (is_one(b)) return a;
  if (is_const(a, -1.0)) return neg(b);
  if (is_const(b, -1.0)) return neg(a);
  if (a == b) return sq(a);
  if (node(a).op == Op::Neg && node(b).op == Op::Neg) return mul(node(a).a, node(b).a);
  if (b < a) std::swap(a, b);
  Node n;
  n.op = Op::Mul;
  n.a = a;
  n.b = b;
  return intern(n);
}

Expr Graph::div(Expr a, Expr b) {
  if (is_const(a) && is_const(b) && value(b) != 0.0) return constant(value(a) / value(b));
  if (is_zero(a) && !is_zero(b)) return zero();
  if (is_one(b)) return a;
  if (is_const(b, -1.0)) return neg(a);
  if (a == b && !is_const(a)) return one();
  Node n;
  n.op = Op::Div;
  n.a = a;
  n.b = b;
  return intern(n);
}

Expr Graph::neg(Expr a) {
  if (is_const(a)) return constant(-value(a));
  if (node(a).op == Op::Neg) return node(a).a;
  if (node(a).op == Op::Sub) return sub(node(a).b, node(a).a);
  Node n;
  n.op = Op::Neg;
  n.a = a;
  return intern(n);
}

Expr Graph::sq(Expr a) {
  if (is_const(a)) return constant(value(a) * value(a));
  if (node(a).op == Op::Neg) a = node(a).a;
  Node n;
  n.op = Op::Sq;
  n.a = a;
  return intern(n);
}

Expr Graph::powi(Expr a, int k) {
  if (k == 0) return one();
  if (k == 1) return a;
  if (k == 2) return sq(a);
  if (k == -1) return div(one(), a);
  if (is_const(a)) return constant(std::pow(value(a), k));
  Node n;
  n.op = Op::PowInt;
  n.a = a;
  n.ivalue = k;
  return intern(n);
}

Expr Graph::pow(Expr a, Expr b) {
  if (is_const(a) && is_const(b)) return constant(std::pow(value(a), value(b)));
  if (is_const(b)) {
    double e = value(b);
    if (e == std::floor(e) && std::fabs(e) <= 64.0) return powi(a, static_cast<int>(e));
    if (e == 0.5) return unary(Op::Sqrt, a);
  }
  Node n;
  n.op = Op::Pow;
  n.a = a;
  n.b = b;
  return intern(n);
}

Expr Graph::unary(Op op, Expr a) {
  if (op == Op::Neg) return neg(a);
  if (op == Op::Sq) return sq(a);
  if (op_arity(op) != 1 || op == Op::PowInt || op == Op::Table) throw std::logic_error("unary: not a unary op");
  if (is_const(a)) return constant(apply_unary(op, value(a)));
  Node n;
  n.op = op;
  n.a = a;
  return intern(n);
}

Expr Graph::binary(Op op, Expr a, Expr b) {
  switch (op) {
    case Op::Add: return add(a, b);
    case Op::Sub: return sub(a, b);
    case Op::Mul: return mul(a, b);
    case Op::Div: return div(a, b);
    case Op::Pow: return pow(a, b);
    case Op::Atan2: {
      if (is_const(a) && is_const(b)) return constant(std::atan2(value(a), value(b)));
      Node n;
      n.op = Op::Atan2;
      n.a = a;
      n.b = b;
      return intern(n);
    }
    default: throw std::logic_error("binary: not a binary op");
  }
}

}  // namespace rtigen::sym

namespace rtigen::sym {

int Graph::add_table(PiecewisePoly t) {
  for (const PiecewisePoly& o : tables_)
    if (o.name == t.name) throw std::invalid_argument("table '" + t.name + "' exists");
  if (t.segments() < 1 || t.c.size() != static_cast<size_t>(t.segments()) * (t.degree + 1))
    throw std::invalid_argument("table '" + t.name + "': malformed");
  tables_.push_back(std::move(t));
  derivative_of_.push_back(-2);
  return static_cast<int>(tables_.size()) - 1;
}

Expr Graph::select(Expr a, Expr b, Expr c, bool or_equal) {
  if (is_const(a)) return (or_equal ? value(a) >= 0.0 : value(a) > 0.0) ? b : c;
  if (b == c) return b;
  Node n;
  n.op = Op::Select;
  n.a = a;
  n.b = b;
  n.c = c;
  n.ivalue = or_equal ? 1 : 0;
  return intern(n);
}

Expr Graph::table(int k, Expr a) {
  if (k < 0 || k >= static_cast<int>(tables_.size())) throw std::out_of_range("table index");
  if (is_const(a)) return constant(tables_[k].eval(value(a)));
  Node n;
  n.op = Op::Table;
  n.a = a;
  n.ivalue = k;
  return intern(n);
}

int Graph::derivative_table(int k) {
  if (derivative_of_.at(k) != -2) return derivative_of_[k];
  PiecewisePoly d = tables_[k].derivative();
  int r = -1;
  if (!d.is_zero()) {
    // a unique name: the table's own plus "_d", numbered on the (unlikely) clash with a
    // user's table of that name
    std::string base = d.name;
    for (int i = 2;; ++i) {
      bool clash = false;
      for (const PiecewisePoly& o : tables_) clash = clash || o.name == d.name;
      if (!clash) break;
      d.name = base + std::to_string(i);
    }
    r = add_table(std::move(d));
  }
  derivative_of_[k] = r;
  return r;
}

}  // namespace rtigen::sym
