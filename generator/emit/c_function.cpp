#include "emit/c_function.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "emit/c_number.hpp"
#include "emit/external_functions.hpp"
#include "emit/table_functions.hpp"

namespace rtigen::emit {

namespace {

using sym::Expr;
using sym::Graph;
using sym::Node;
using sym::Op;

// Leaves are printed in place (a variable's array entry, a number); every other node
// with more than one user, and every argument of a product expansion, gets a temporary.
bool is_leaf(Op op) { return op == Op::Const || op == Op::Var; }

// The graph's names of its function nodes (sin, atan2, pow, ...) are the <math.h> names.
const char* c_function_name(Op op) { return sym::op_name(op); }

class Printer {
 public:
  Printer(const Graph& g, const CFunction& f) : g_(g), f_(f) {
    for (const CArg& a : f.inputs)
      for (size_t k = 0; k < a.vars.size(); ++k) {
        const Node& n = g.node(a.vars[k]);
        if (n.op != Op::Var) throw std::invalid_argument("emit: input is not a variable");
        var_text_[n.ivalue] = a.name + "[" + std::to_string(k) + "]";
      }
  }

  EmittedFunction run(const std::string& real) {
    real_ = real;
    count_uses();
    std::ostringstream body;
    // Temporaries in topological order: operands are always printed before users.
    std::vector<std::uint32_t> temps;
    limit_inline_depth();
    for (std::uint32_t i = 0; i < uses_.size(); ++i)
      if (uses_[i] > 0 && needs_temp(i)) temps.push_back(i);
    int ntemp = 0;
    for (std::uint32_t i : temps) {
      const Node& n = g_.node(Expr{i});
      if (n.op == Op::External || n.op == Op::ExternalJac) {  // an entry of a call's result
        temp_name_[i] = external_result(i, body);
        continue;
      }
      std::string name = "t" + std::to_string(ntemp++);
      std::string rhs = expr_text(i, /*top=*/true);
      temp_name_[i] = name;
      body << "  " << name << " = " << rhs << ";\n";
    }
    for (const COut& o : f_.outputs)
      for (size_t k = 0; k < o.values.size(); ++k) {
        Expr v = o.values[k];
        if (o.skip_zeros && g_.is_zero(v)) continue;
        body << "  " << o.name << "[" << k << "] = " << ref(v.id) << ";\n";
      }
    EmittedFunction out;
    std::ostringstream proto;
    proto << "void " << f_.name << "(";
    bool first = true;
    for (const CArg& a : f_.inputs) {
      proto << (first ? "" : ", ") << "const " << real << " *" << a.name;
      first = false;
    }
    for (const COut& o : f_.outputs) {
      proto << (first ? "" : ", ") << real << " *" << o.name;
      first = false;
    }
    if (first) proto << "void";
    proto << ")";
    out.prototype = proto.str();
    std::ostringstream code;
    for (int k : tables_) code << table_definition(table_prefix(real), real, g_.table_data(k));
    for (const auto& [k, jac] : externals_) code << external_prototype(g_.external_data(k), real, jac);
    if (!f_.comment.empty()) code << "/* " << f_.comment << " */\n";
    code << (f_.is_static ? "static " : "") << out.prototype << "\n{\n";
    if (ntemp > 0) {
      // C89: all declarations at the top of the block, several per line to stay compact.
      for (int k = 0; k < ntemp; k += 12) {
        code << "  " << real << " ";
        for (int j = k; j < ntemp && j < k + 12; ++j) code << (j > k ? ", " : "") << "t" << j;
        code << ";\n";
      }
    }
    for (size_t k = 0; k < calls_.size(); ++k)  // each external call's arguments and result
      code << "  " << real << " xin" << k << "[" << calls_[k].nin << "], xout" << k << "["
           << calls_[k].nout << "];\n";
    // Silence unused-parameter warnings for inputs no output depends on.
    for (const CArg& a : f_.inputs)
      if (!used_args_.count(a.name)) code << "  (void)" << a.name << ";\n";
    // ... and for outputs of which nothing is written (all structural zeros, or empty).
    for (const COut& o : f_.outputs) {
      bool written = false;
      for (Expr v : o.values) written = written || !(o.skip_zeros && g_.is_zero(v));
      if (!written) code << "  (void)" << o.name << ";\n";
    }
    code << body.str() << "}\n";
    out.code = code.str();
    out.ops = ops_;
    return out;
  }

 private:
  void count_uses() {
    std::uint32_t top = 0;
    for (const COut& o : f_.outputs)
      for (Expr v : o.values) top = v.id > top ? v.id : top;
    uses_.assign(top + 1, 0);
    for (const COut& o : f_.outputs)
      for (Expr v : o.values)
        if (!(o.skip_zeros && g_.is_zero(v))) uses_[v.id] += 2;  // an output: always a temp
    // Reverse topological sweep: a node is needed if a needed node uses it.
    for (std::uint32_t i = top + 1; i-- > 0;) {
      if (uses_[i] == 0) continue;
      const Node& n = g_.node(Expr{i});
      int ar = sym::op_arity(n.op);
      if (n.op == Op::Var) used_args_.insert(arg_of(n.ivalue));
      if (ar >= 1) ++uses_[n.a.id];
      if (ar >= 2) ++uses_[n.b.id];
      if (ar >= 3) ++uses_[n.c.id];
      // Products expanded from powers read their base several times; an external's
      // argument is read by every output and Jacobian entry of the call.
      if (n.op == Op::Sq || n.op == Op::PowInt) uses_[n.a.id] += 2;
      if (n.op == Op::ExtArg) uses_[n.b.id] += 2;
      if (n.op == Op::External || n.op == Op::ExternalJac) forced_temp_.insert(i);
    }
  }

  std::string arg_of(int var_index) const {
    auto it = var_text_.find(var_index);
    if (it == var_text_.end()) return std::string();
    return it->second.substr(0, it->second.find('['));
  }

  bool needs_temp(std::uint32_t i) const {
    const Node& n = g_.node(Expr{i});
    if (is_leaf(n.op) || n.op == Op::ExtArg) return false;  // a chain link has no value
    return uses_[i] > 1 || forced_temp_.count(i) > 0;
  }

  // Single-use nodes are printed inline in their user; a long chain of them would make
  // one unreadable line, so every few levels the chain is cut by a temporary.
  void limit_inline_depth() {
    const int kMaxDepth = 4;
    std::vector<int> depth(uses_.size(), 0);
    for (std::uint32_t i = 0; i < uses_.size(); ++i) {
      if (uses_[i] == 0) continue;
      const Node& n = g_.node(Expr{i});
      if (is_leaf(n.op) || uses_[i] > 1 || n.op == Op::ExtArg) continue;
      int ar = sym::op_arity(n.op);
      int d = 1;
      if (ar >= 1) d = std::max(d, 1 + depth[n.a.id]);
      if (ar >= 2) d = std::max(d, 1 + depth[n.b.id]);
      if (ar >= 3) d = std::max(d, 1 + depth[n.c.id]);
      if (d > kMaxDepth) {
        forced_temp_.insert(i);
        d = 0;
      }
      depth[i] = d;
    }
  }

  // The text that refers to node i's value: a temporary, a variable, a number, or (for a
  // single-use node) its expression inline.
  std::string ref(std::uint32_t i) {
    auto t = temp_name_.find(i);
    if (t != temp_name_.end()) return t->second;
    const Node& n = g_.node(Expr{i});
    if (n.op == Op::Const) return c_number(n.value);
    if (n.op == Op::Var) {
      auto v = var_text_.find(n.ivalue);
      if (v == var_text_.end())
        throw std::invalid_argument("emit: expression uses variable '" +
                                    g_.variable_name(n.ivalue) + "' that is no input of " +
                                    f_.name);
      return v->second;
    }
    return "(" + expr_text(i, false) + ")";
  }

  std::string expr_text(std::uint32_t i, bool top) {
    (void)top;
    const Node& n = g_.node(Expr{i});
    switch (n.op) {
      case Op::Add: ++ops_.add; return ref(n.a.id) + " + " + ref(n.b.id);
      case Op::Sub: ++ops_.add; return ref(n.a.id) + " - " + ref(n.b.id);
      case Op::Mul: ++ops_.mul; return ref(n.a.id) + " * " + ref(n.b.id);
      case Op::Div: ++ops_.div; return ref(n.a.id) + " / " + ref(n.b.id);
      case Op::Neg: ++ops_.add; return "-" + ref(n.a.id);
      case Op::Sq: {
        ++ops_.mul;
        std::string a = ref(n.a.id);
        return a + " * " + a;
      }
      case Op::PowInt: {
        int k = n.ivalue < 0 ? -n.ivalue : n.ivalue;
        std::string a = ref(n.a.id), prod = a;
        for (int j = 1; j < k; ++j) prod += " * " + a;
        ops_.mul += k - 1;
        if (n.ivalue < 0) {
          ++ops_.div;
          return "1.0 / (" + prod + ")";
        }
        return prod;
      }
      case Op::Atan2:
      case Op::Pow:
        ++ops_.fun;
        return std::string(c_function_name(n.op)) + "(" + ref(n.a.id) + ", " + ref(n.b.id) + ")";
      case Op::Select:
        ++ops_.add;
        return ref(n.a.id) + (n.ivalue ? " >= 0.0 ? " : " > 0.0 ? ") + ref(n.b.id) + " : " + ref(n.c.id);
      case Op::Table:
        ++ops_.fun;
        tables_.insert(n.ivalue);
        return table_function_name(table_prefix(real_), g_.table_data(n.ivalue)) + "(" +
               ref(n.a.id) + ")";
      case Op::External:
      case Op::ExternalJac:  // always a temporary (external_result)
      case Op::ExtArg: throw std::logic_error("emit: an external node printed as an expression");
      case Op::Const:
      case Op::Var: return ref(i);
      default:
        ++ops_.fun;
        return std::string(c_function_name(n.op)) + "(" + ref(n.a.id) + ")";
    }
  }

  // Entry `value` of the result of the user's call that node i reads: the call itself,
  // into xout<k>, the first time its argument list and kind (values or Jacobian) is read.
  std::string external_result(std::uint32_t i, std::ostringstream& body) {
    const Node& n = g_.node(Expr{i});
    const bool jac = n.op == Op::ExternalJac;
    const sym::ExternalFn& fn = g_.external_data(n.ivalue);
    const auto key = std::make_tuple(n.a.id, n.ivalue, jac);
    auto it = call_index_.find(key);
    if (it == call_index_.end()) {
      const int k = static_cast<int>(calls_.size());
      calls_.push_back({fn.nargs, jac ? fn.nout * fn.nargs : fn.nout});
      it = call_index_.emplace(key, k).first;
      externals_.insert({n.ivalue, jac});
      ++ops_.fun;
      const std::vector<Expr> args = g_.external_args(Expr{i});
      for (size_t j = 0; j < args.size(); ++j)
        body << "  xin" << k << "[" << j << "] = " << ref(args[j].id) << ";\n";
      body << "  " << fn.name << (jac ? "_jac" : "") << "(xin" << k << ", xout" << k << ");\n";
    }
    return "xout" + std::to_string(it->second) + "[" + std::to_string(static_cast<int>(n.value)) + "]";
  }

  // Tables are named after the unit's prefix, the real type's name without "_real".
  static std::string table_prefix(const std::string& real) {
    const std::string suffix = "_real";
    if (real.size() > suffix.size() && real.compare(real.size() - suffix.size(), suffix.size(), suffix) == 0)
      return real.substr(0, real.size() - suffix.size());
    return real;
  }

  const Graph& g_;
  const CFunction& f_;
  std::string real_;
  std::set<int> tables_;  // the tables the function calls
  std::set<std::pair<int, bool>> externals_;  // the user's functions it calls (jac: true)
  struct Call {
    int nin, nout;
  };
  std::vector<Call> calls_;  // the external calls, in order: xin<k>, xout<k>
  std::map<std::tuple<std::uint32_t, int, bool>, int> call_index_;  // (chain, external, jac)
  std::map<int, std::string> var_text_;
  std::map<std::uint32_t, std::string> temp_name_;
  std::vector<int> uses_;
  std::set<std::string> used_args_;
  std::set<std::uint32_t> forced_temp_;
  OpCount ops_;
};

}  // namespace

EmittedFunction emit_c_function(const Graph& g, const CFunction& f, const std::string& real) {
  Printer p(g, f);
  return p.run(real);
}

}  // namespace rtigen::emit
