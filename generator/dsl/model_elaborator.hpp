#pragma once
// The elaboration of one model block, shared by the files that implement it:
//   elaborate.cpp               the driver with its error recovery, names and scopes
//                               (lookup, suggestions, definitions), elaborate();
//   elaborate_expressions.cpp   expressions: constants, calls, user functions;
//   elaborate_declarations.cpp  const, state/control/param, def and independent;
//   elaborate_equations.cpp     let, output, der and the for loops that build them.
// Private to generator/dsl (the interface is elaborate.hpp).
#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "dsl/ast.hpp"
#include "dsl/builtins.hpp"
#include "dsl/diagnostics.hpp"
#include "diagnostics/error_list.hpp"
#include "dsl/limits.hpp"
#include "model/model.hpp"

namespace rtigen::dsl::elab {

using ast::Stmt;
using sym::Expr;
using Kind = Stmt::Kind;

// A value during elaboration: a scalar or a vector of scalar expressions.
struct Value {
  std::vector<Expr> elems;
  bool vec = false;
};

// What a name stands for.
struct Entry {
  // Failed: a name whose defining statement had an error; its uses are not reported
  // again (they would only repeat that error).
  enum class What { Const, State, Control, Param, Let, LoopVar, Output, Def, Independent, Table,
                    External, Failed, Algebraic };
  What what = What::Let;
  Value value;
  SourceLoc loc;
  // Vectors defined element by element inside a loop: the place each element was
  // defined (line 0 = not yet); `open` until the outermost loop ends.
  std::vector<SourceLoc> elem_locs;
  bool open = false;
  int first = 0;                // State: index in model.states; Output: in model.outputs;
                                // Table: the graph's table index; External: its
                                // external function's
  const Stmt* def = nullptr;    // Def
};

using Scope = std::map<std::string, Entry>;

// Thrown where a statement uses a Failed name: the statement is given up without a
// message of its own.
struct Cascade {};

// "a const", "a state", ... for messages.
const char* what_name(Entry::What w);
// Where an expression starts (a binary node's own loc is its operator).
const SourceLoc& start_loc(const ast::Expr& x);
// "name[i]"
std::string elem_name(const std::string& n, long i);

// Where the body of a user function is being expanded: its parameters, then the model
// scope (a def sees only what was defined before it, and defs are model-level).
struct Frame {
  const Scope* params = nullptr;
};

class ModelElaborator {
 public:
  // Errors go to `errors`: after one, elaboration goes on with the next statement of
  // the block (the model is then incomplete and only good for finding more errors).
  ModelElaborator(const ast::Block& b, const std::map<std::string, double>& overrides,
                  std::set<std::string>& used_overrides, long& loop_iterations,
                  diag::ErrorList& errors)
      : block_(b), overrides_(overrides), used_overrides_(used_overrides),
        iterations_(loop_iterations), errors_(errors) {}

  model::Model run();

 private:
  // names and scopes (elaborate.cpp)
  void recover(const Stmt& s);
  void mark_failed(const Stmt& s, bool in_loop);
  void prescan(const std::vector<Stmt>& stmts, bool in_loop);
  Entry* find(const std::string& n, const Frame& f);
  // "; did you mean ...?" for an unknown name (`call`: an unknown function).
  std::string suggestion(const std::string& n, const Frame& f, bool call = false) const;
  Entry& lookup(const std::string& n, const SourceLoc& loc, const Frame& f);
  void check_new_name(const std::string& n, const SourceLoc& loc);
  Entry& define(const std::string& n, const SourceLoc& loc, Entry::What w, Value v,
                bool model_scope = false);

  // expressions (elaborate_expressions.cpp)
  bool fold(Expr& e);
  void check_finite(Expr e, const SourceLoc& loc, const std::string& what);
  long integer(const ast::Expr& x, const Frame& f, const char* what);
  Expr scalar(const ast::Expr& x, const Frame& f);
  const Entry& readable(const std::string& n, const SourceLoc& loc, const Frame& f);
  Value value(const ast::Expr& x, const Frame& f);
  void arity(const ast::Expr& x, int n);
  Value call(const ast::Expr& x, const Frame& f);
  Value builtin(const Builtin& b, const ast::Expr& x, const Frame& f);
  Value nonsmooth(const NonSmooth& n, const ast::Expr& x, const Frame& f);
  Value expand(const Entry& d, const ast::Expr& x, const Frame& f);
  void check_body(const ast::Expr& x, const Scope& params);

  class Guard {
   public:
    Guard(ModelElaborator& m, const SourceLoc& loc) : m_(m) {
      if (++m_.depth_ > limits::kMaxExpansionDepth)
        throw Error(loc, "expression is nested too deeply after expanding user functions");
      if (++m_.steps_ > limits::kMaxElaborationSteps && (m_.give_up_ = true))
        throw Error(loc, "model is too large: expanding loops and functions takes more than "
                         "4,000,000 operations");
    }
    ~Guard() { --m_.depth_; }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;

   private:
    ModelElaborator& m_;
  };

  static Value one(Expr e) { return Value{{e}, false}; }

  // declarations (elaborate_declarations.cpp)
  void not_in_loop(const Stmt& s, int loop_depth, const char* what);
  void stmt(const Stmt& s, int loop_depth);
  void const_def(const ast::Binding& b, int loop_depth);
  void declare(Kind k, const ast::Target& t, const ast::Expr* range);
  model::Range declared_range(Kind k, const ast::Target& t, const ast::Expr& r);
  void independent(const Stmt& s);
  // integer controls by outer convexification (elaborate_convexify.cpp)
  void integer_control(Kind k, const ast::Binding& b);
  Value select_call(const ast::Expr& x, const Frame& f);
  void convexify_dynamics();
  // tables and the independent variable in expressions (elaborate_tables.cpp)
  void table(const Stmt& s);
  // external C functions (elaborate_externals.cpp)
  void external(const Stmt& s);
  Value external_call(const Entry& e, const ast::Expr& x, const Frame& f);
  Expr clock(const SourceLoc& loc);
  void add_clock_state();

  // equations and loops (elaborate_equations.cpp)
  void let_def(const ast::Binding& b, int loop_depth, Entry::What w);
  void der(const ast::Binding& b);
  void residual(const ast::Binding& b);  // `0 = g` (elaborate_algebraic.cpp)
  void finish_algebraic();
  void loop(const Stmt& s, int loop_depth);
  void close_vectors();
  void finish();

  const ast::Block& block_;
  const std::map<std::string, double>& overrides_;
  std::set<std::string>& used_overrides_;
  long& iterations_;
  diag::ErrorList& errors_;
  model::Model m_;
  sym::Graph* g_ = nullptr;
  std::deque<Scope> scopes_;  // front: the model; then one per loop iteration
  std::map<std::string, std::pair<SourceLoc, bool>> later_;  // name -> (loc, loop-local)
  std::vector<std::string> open_;
  std::vector<SourceLoc> der_loc_;
  std::vector<Expr> der_;
  bool alg_failed_ = false;           // a `0 = g` statement had an error
  std::map<std::pair<const Stmt*, std::vector<std::uint32_t>>, Value> memo_;
  int depth_ = 0;
  long steps_ = 0;
  bool failed_ = false;               // a statement of this block had an error
  bool give_up_ = false;              // a size limit was hit: no further statement
  std::set<std::string> der_failed_;  // states whose der statement had an error
  std::string clock_name_;            // the independent variable's name ("" if none)
  SourceLoc clock_loc_;
  Expr clock_;                        // its Var once an expression used it (id 0: not yet)
  Expr gear_;                         // the integer control's placeholder Var (id 0: none);
                                      // replaced by each value of its set in the dynamics
};

}  // namespace rtigen::dsl::elab
