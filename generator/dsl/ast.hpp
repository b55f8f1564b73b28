#pragma once
// The syntax tree: what the parser produces and elaboration consumes. Deliberately
// small: one expression node type, one statement type, one block type; includes are
// already spliced in (their statements carry their own file in SourceLoc).
#include <memory>
#include <string>
#include <vector>

#include "dsl/diagnostics.hpp"

namespace rtigen::dsl::ast {

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
  enum class Kind {
    Number,  // number
    Name,    // name
    Index,   // name[args[0]]
    Call,    // name(args...)
    Neg,     // -args[0]
    Binary,  // args[0] op args[1], op one of + - * / ^
    Vector,  // [args...]
  };
  Kind kind = Kind::Number;
  char op = 0;
  double number = 0.0;
  std::string name;
  std::vector<ExprPtr> args;
  SourceLoc loc;  // the name, the operator or the opening bracket
};

// The left side of a definition or one item of a declaration: `x`, `om[w]`, `pos[nm]`.
struct Target {
  std::string name;
  ExprPtr index;  // null for a scalar; the size in a declaration
  SourceLoc loc;
};

struct Binding {
  Target target;
  ExprPtr value;  // a declaration: its range `in [lo, hi]`, else null
  // An integer control `control gear in {1..5} convexify dwell 3` (docs/dsl.md, "Integer
  // controls by outer convexification"): the set's ends (null: no set), the word
  // `convexify` (line 0: absent) and the dwell (null: none).
  ExprPtr set_lo, set_hi, dwell;
  SourceLoc set_loc, convexify_loc;
};

struct Stmt {
  enum class Kind { Const, State, Control, Param, Let, Der, Output, Independent, Def, For, Precision,
                    Table, External, Algebraic, Residual };
  Kind kind = Kind::Let;
  SourceLoc loc;                  // the keyword
  std::vector<Binding> bindings;  // Independent: {name, rate (null: time)}; Def: {name, body};
                                  // For: {var}; Precision: {the type's name}; Table: {name};
                                  // Residual (`0 = E`): {no name, E}
  std::vector<Target> params;     // Def; Table: the argument, the method, then the options;
                                  // External: the arguments
  ExprPtr lo, hi;                 // For: inclusive range; Table: breakpoints, values;
                                  // External: lo, the number of outputs
  std::string file;               // Table from a CSV file, External: its path (relative: to
                                  // this file)
  SourceLoc file_loc;             // Table, External: the file name's string
  std::vector<Stmt> body;         // For
};

// One statement of an ocp/mhe block: a keyword, then words (identifiers of a fixed
// list, see ocp_words in parser.cpp) and expressions, in the order written. The
// meaning of the sequence is the OCP elaborator's business (ocp_elaborate.cpp).
struct OcpItem {
  std::string word;  // non-empty: a word
  ExprPtr expr;      // otherwise: an expression
  SourceLoc loc;
};
struct OcpStmt {
  std::string keyword;
  std::string label;  // `bound NAME: ...`: the constraint's name ("" if none)
  SourceLoc loc;
  std::vector<OcpItem> items;
};

// A top-level block; `of` names the model an ocp/mhe block refers to.
struct Block {
  enum class Kind { Model, Ocp, Mhe };
  Kind kind = Kind::Model;
  std::string name, of;
  SourceLoc loc, name_loc, of_loc;
  std::vector<Stmt> stmts;          // Model
  std::vector<OcpStmt> ocp_stmts;   // Ocp, Mhe
};

struct File {
  std::vector<Block> blocks;
};

}  // namespace rtigen::dsl::ast
