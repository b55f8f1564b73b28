// `external NAME(ARGS) -> N from "file.c"`: the declaration, its calls as graph nodes
// whose derivatives are the user's Jacobian, and the errors of its misuse.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dsl_test_util.hpp"
#include "emit/solver_layout.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::dsl::test {
namespace {

// A C file that exists (the elaborator checks that it does), by absolute path.
std::string c_file() {
  static const std::string path = [] {
    auto p = std::filesystem::temp_directory_path() / "rtigen_test_external.c";
    std::ofstream(p) << "/* a user's external function */\n";
    return p.string();
  }();
  return path;
}

// line 5 is the external's declaration, 6 the body line
std::string ext_model(const std::string& decl, const std::string& body) {
  return "model m\n  state x, y\n  control u\n  param q\n" + decl + "\n" + body +
         "\n  der y = x\nend\n";
}
std::string decl(const std::string& args = "a, b", const std::string& n = "2") {
  return "  external f(" + args + ") -> " + n + " from \"" + c_file() + "\"";
}

TEST(DslExternals, CallsAreNodesWithTheUsersJacobian) {
  Program p = parse_string(ext_model(decl(), "  let r = f(x*y, u)\n  der x = r[0] + 2*r[1]"), "t.rti");
  const model::Model& m = p.models[0];
  ASSERT_EQ(m.externals.size(), 1u);
  EXPECT_EQ(m.externals[0].name, "f");
  EXPECT_EQ(m.externals[0].file, c_file());
  const sym::Graph& g = *m.graph;
  EXPECT_EQ(g.external_data(m.externals[0].index).name, "m_f");
  EXPECT_EQ(g.external_data(0).nargs, 2);
  EXPECT_EQ(g.external_data(0).nout, 2);
  // d xdot_x / d x = (J00 + 2 J10) * y: the user's Jacobian entries times the chain rule
  sym::SparseExprMatrix J = sym::jacobian(*m.graph, {m.xdot[0]}, m.x_vars());
  std::vector<sym::Expr> dx = J.dense_column_major(g);
  EXPECT_TRUE(g.uses({dx[0]}, sym::Op::ExternalJac));
  EXPECT_TRUE(g.uses({dx[1]}, sym::Op::ExternalJac)) << "through x*y";
  EXPECT_FALSE(g.uses({dx[0]}, sym::Op::External)) << "J is linear in the Jacobian here";
  sym::SparseExprMatrix Jp = sym::jacobian(*m.graph, {m.xdot[0]}, m.p_vars());
  EXPECT_EQ(Jp.pattern.nnz(), 0) << "no argument reads q";
  EXPECT_THROW(sym::jacobian(*m.graph, dx, m.x_vars()), std::invalid_argument)
      << "no second derivative of user code";
}

TEST(DslExternals, Misuse) {
  EXPECT_DSL_ERROR(ext_model("  external f(a) -> 1 from \"no_such_file.c\"", "  der x = f(x)"), 5, 27,
                   "cannot find the external function's C file");
  EXPECT_DSL_ERROR(ext_model(decl(), "  let r = f(x)\n  der x = u"), 6, 11, "takes 2 arguments");
  EXPECT_DSL_ERROR(ext_model(decl(), "  der x = f(x, u)"), 6, 11, "a vector is used where a scalar");
  EXPECT_DSL_ERROR(ext_model(decl("a", "1"), "  der x = f(2)"), 6, 11, "every argument");
  EXPECT_DSL_ERROR(ext_model(decl("a", "1.5"), "  der x = u"), 5, 20, "integer constant in 1..1000");
  EXPECT_DSL_ERROR(ext_model(decl("a, a", "1"), "  der x = u"), 5, 17, "appears twice");
  EXPECT_DSL_ERROR(ext_model("  external f(a) 1 from \"x.c\"", "  der x = u"), 5, 17, "'->'");
  EXPECT_DSL_ERROR(ext_model("  external f(a) -> 1 \"x.c\"", "  der x = u"), 5, 22, "expected 'from");
  EXPECT_DSL_ERROR(ext_model(decl("a", "1") + "\n  let f = 2", "  der x = u"), 6, 7, "f");
  // used where it is not supported: in an ocp block's expressions
  EXPECT_DSL_ERROR(ext_model(decl("a", "1"), "  der x = f(u)") +
                       "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, f(u)]\nend\n",
                   11, 20, "is an external function of model 'm'");
}

// What a solver cannot do with user C: another precision than the model's (the file is
// compiled once), a Riccati weight (rtigen would have to run the model).
TEST(DslExternals, SolverMisuse) {
  const std::string m = ext_model(decl("a", "1"), "  der x = f(u) + y");
  auto error_at = [](const std::string& src, int line, const std::string& phrase) {
    Program p = parse_string(src, "t.rti");
    try {
      emit::lay_out_solver(p.problems.at(0));
      ADD_FAILURE() << "no error for: " << src;
    } catch (const Error& e) {
      EXPECT_EQ(e.loc.line, line) << e.message;
      EXPECT_NE(e.message.find(phrase), std::string::npos) << e.message;
    }
  };
  error_at(m + "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
               "  precision single\nend\n",
           9, "must have it too");
  error_at(m + "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, y, u]\n"
               "  terminal lsq [x, y] weight riccati at [0, 0, 0, 0]\nend\n",
           12, "cannot be evaluated by rtigen");
}

}  // namespace
}  // namespace rtigen::dsl::test
