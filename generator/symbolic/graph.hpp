#pragma once
// The symbolic core: a hash-consed expression DAG in the spirit of CasADi's SX.
//
// Every node is created through Graph, which returns the existing node when an
// identical one (same op, same operands, same constant bits) already exists, so
// common subexpressions are shared by construction. The builders fold constants
// and apply only simplifications that are exact in IEEE arithmetic for finite
// operands (x*0 -> 0, x*1 -> x, x+0 -> x, x-x -> 0, --x -> x, ...).
//
// Nodes are referenced by Expr, a thin handle (an index into the graph). A node's
// operands always have smaller indices than the node itself, so the node list is a
// topological order: interpreters and emitters walk it front to back.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "symbolic/table.hpp"

namespace rtigen::sym {

enum class Op : std::uint8_t {
  Const,  // value
  Var,    // an input symbol; var = its index in Graph::variables()
  Add, Sub, Mul, Div,
  Neg,
  Pow,    // a ^ b, general real exponent (b not a small integer constant)
  PowInt, // a ^ n, n = integer constant in ivalue (|n| <= 64): emitted as products
  Sq,     // a*a, the most frequent power
  Sin, Cos, Tan, Asin, Acos, Atan, Atan2 /* atan2(a, b) */, Exp, Log, Sqrt, Tanh,
  Table,  // Graph::table_data(ivalue) evaluated at a (a piecewise polynomial)
  Select, // a > 0 ? b : c (ivalue 1: a >= 0 ? b : c); the one node with three operands
  // External C functions (external.cpp): an argument list is a chain of ExtArg links
  // (a: the previous link, the constant 0 for the first; b: the argument), so that the
  // walks over operands see every argument.
  ExtArg,
  External,     // output `value` of external function ivalue at the arguments of chain a
  ExternalJac,  // entry `value` = i + nout j (d out_i / d arg_j) of its Jacobian at chain a
};

const char* op_name(Op op);
int op_arity(Op op);  // 0, 1, 2 or 3 (Select)

struct Expr {
  std::uint32_t id = 0;
  friend bool operator==(Expr a, Expr b) { return a.id == b.id; }
  friend bool operator!=(Expr a, Expr b) { return a.id != b.id; }
  friend bool operator<(Expr a, Expr b) { return a.id < b.id; }
};

struct Node {
  Op op = Op::Const;
  Expr a, b, c;        // operands (unused ones are 0; c: Select only)
  double value = 0.0;  // Const
  int ivalue = 0;      // Var: variable index; PowInt: exponent; Table: table index
};

// A user C function (its name in the C code, its argument and output counts).
struct ExternalFn {
  std::string name;
  int nargs = 0, nout = 0;
};

class Graph {
 public:
  Graph();  // node 0 is the constant 0, node 1 the constant 1

  // Leaves.
  Expr constant(double v);
  Expr variable(const std::string& name);  // always a new variable
  Expr zero() const { return Expr{0}; }
  Expr one() const { return Expr{1}; }

  // Operations (with folding and simplification).
  Expr add(Expr a, Expr b);
  Expr sub(Expr a, Expr b);
  Expr mul(Expr a, Expr b);
  Expr div(Expr a, Expr b);
  Expr neg(Expr a);
  Expr pow(Expr a, Expr b);  // dispatches to sq / powi when b is a small integer constant
  Expr powi(Expr a, int n);
  Expr sq(Expr a);
  Expr unary(Op op, Expr a);          // Neg, Sq, Sin ... Tanh
  Expr binary(Op op, Expr a, Expr b); // Add ... Div, Pow, Atan2

  // Tables: add_table registers one (its name must be unique in the graph) and returns
  // its index; table(k, a) is table k at a (folded when a is constant). The derivative
  // of table k is the table derivative_table(k), made once and kept; it is -1 when that
  // derivative is identically zero.
  // if(a > 0, b, c), or with or_equal if(a >= 0, b, c): piecewise, both branches are
  // evaluated (so both must be finite wherever the other is chosen).
  Expr select(Expr a, Expr b, Expr c, bool or_equal = false);

  int add_table(PiecewisePoly t);
  Expr table(int k, Expr a);
  int derivative_table(int k);
  const PiecewisePoly& table_data(int k) const { return tables_[k]; }
  std::size_t num_tables() const { return tables_.size(); }

  // External functions (external.cpp): add_external registers one and returns its
  // index; external(k, args) is its nout outputs at args (never folded: rtigen cannot
  // run it). An output's derivative is an entry of the user's Jacobian
  // (external_jacobian), whose own derivatives are not available.
  int add_external(ExternalFn f);
  const ExternalFn& external_data(int k) const { return externals_[k]; }
  std::size_t num_externals() const { return externals_.size(); }
  std::vector<Expr> external(int k, const std::vector<Expr>& args);
  Expr external_jacobian(Expr output, int arg);
  std::vector<Expr> external_args(Expr node) const;  // of an External/ExternalJac node

  // Inspection.
  const Node& node(Expr e) const { return nodes_[e.id]; }
  std::size_t size() const { return nodes_.size(); }
  bool is_const(Expr e) const { return nodes_[e.id].op == Op::Const; }
  bool is_const(Expr e, double v) const;  // a constant equal to v
  bool is_zero(Expr e) const { return is_const(e, 0.0); }
  bool is_one(Expr e) const { return is_const(e, 1.0); }
  double value(Expr e) const { return nodes_[e.id].value; }

  // Variables in creation order; variable(i) is the Expr of variable index i.
  std::size_t num_variables() const { return var_nodes_.size(); }
  Expr variable_expr(int index) const { return var_nodes_[index]; }
  const std::string& variable_name(int index) const { return var_names_[index]; }

  // Does `e` depend on any variable (not a constant expression)?
  bool depends_on_variables(Expr e) const;
  // Does a node of kind `op` occur in the expressions `roots`?
  bool uses(const std::vector<Expr>& roots, Op op) const;

 private:
  Expr intern(const Node& n);
  std::vector<Node> nodes_;
  std::vector<Expr> var_nodes_;
  std::vector<std::string> var_names_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> table_;  // hash -> ids
  std::vector<PiecewisePoly> tables_;
  std::vector<int> derivative_of_;  // derivative table per table: -2 not made yet, -1 zero
  std::vector<ExternalFn> externals_;
};

}  // namespace rtigen::sym
