// The piecewise functions: if(cond, a, b), abs, min, max (exact, with kinks) and
// smooth_abs: their values and derivatives on both sides of the switch, in model and ocp
// expressions, and the errors of their misuse.
#include <cmath>

#include "dsl_test_util.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::dsl::test {
namespace {

double d_dx(model::Model& m, sym::Expr e, double x) {
  sym::Expr d = sym::jacobian(*m.graph, {e}, {m.states[0].var}).at(0, 0, *m.graph);
  return eval(m, {d}, {{"x", x}})[0];
}

TEST(DslPiecewise, IfSelectsAndDifferentiatesTheChosenBranch) {
  model::Model m = only_model(model("  output y = [if(x > 1, x^2, 3*x), if(x <= 1, 1, 0), "
                                   "if(2*x >= 2, 5, 6), if(x < 1, 7, 8)]\n  der x = 1\n"));
  const auto& y = m.outputs[0].values;
  EXPECT_DOUBLE_EQ(eval(m, {y[0]}, {{"x", 2.0}})[0], 4.0);
  EXPECT_DOUBLE_EQ(eval(m, {y[0]}, {{"x", 0.5}})[0], 1.5);
  EXPECT_DOUBLE_EQ(d_dx(m, y[0], 2.0), 4.0);
  EXPECT_DOUBLE_EQ(d_dx(m, y[0], 0.5), 3.0);
  // at the switch: > and < are strict, >= and <= are not
  EXPECT_DOUBLE_EQ(eval(m, {y[0]}, {{"x", 1.0}})[0], 3.0);
  EXPECT_DOUBLE_EQ(eval(m, {y[1]}, {{"x", 1.0}})[0], 1.0);
  EXPECT_DOUBLE_EQ(eval(m, {y[2]}, {{"x", 1.0}})[0], 5.0);
  EXPECT_DOUBLE_EQ(eval(m, {y[3]}, {{"x", 1.0}})[0], 8.0);
  EXPECT_DOUBLE_EQ(d_dx(m, y[1], 0.3), 0.0);
}

TEST(DslPiecewise, AbsMinMaxAndSmoothAbs) {
  model::Model m = only_model(model("  output y = [abs(x - 1), min(x, 2*x), max(x, 2*x), "
                                   "smooth_abs(x, 0.5)]\n  der x = 1\n"));
  const auto& y = m.outputs[0].values;
  for (double x : {-1.5, 0.5, 3.0}) {
    EXPECT_DOUBLE_EQ(eval(m, {y[0]}, {{"x", x}})[0], std::fabs(x - 1));
    EXPECT_DOUBLE_EQ(d_dx(m, y[0], x), x > 1 ? 1.0 : -1.0);
    EXPECT_DOUBLE_EQ(eval(m, {y[1]}, {{"x", x}})[0], std::fmin(x, 2 * x));
    EXPECT_DOUBLE_EQ(d_dx(m, y[1], x), x > 0 ? 1.0 : 2.0);
    EXPECT_DOUBLE_EQ(eval(m, {y[2]}, {{"x", x}})[0], std::fmax(x, 2 * x));
    EXPECT_DOUBLE_EQ(d_dx(m, y[2], x), x > 0 ? 2.0 : 1.0);
    EXPECT_DOUBLE_EQ(eval(m, {y[3]}, {{"x", x}})[0], std::sqrt(x * x + 0.25));
    EXPECT_DOUBLE_EQ(d_dx(m, y[3], x), x / std::sqrt(x * x + 0.25));
  }
  // constants still fold
  model::Model c = only_model(model("  const k = abs(-3) + max(1, 2) + if(1 > 2, 10, 20)\n  der x = k\n"));
  EXPECT_DOUBLE_EQ(c.constants.at("k"), 25.0);
}

TEST(DslPiecewise, InOcpExpressions) {
  Program p = parse_string(model("  control u\n  der x = u\n") +
                               "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
                               "  bound if(x > 0, x, 0) + abs(u) in [-1, 1]\nend\n",
                           "t.rti");
  ASSERT_EQ(p.problems.at(0).constraints.size(), 1u);
}

TEST(DslPiecewise, Misuse) {
  EXPECT_DSL_ERROR(model("  der x = if(x, 1, 2)\n"), 3, 14, "the condition of if() is a comparison");
  EXPECT_DSL_ERROR(model("  der x = if(x > 0, 1)\n"), 3, 11, "if() takes 3 arguments, but 2 were given");
  EXPECT_DSL_ERROR(model("  der x = sin(x > 0)\n"), 3, 17, "only allowed as the condition of if(cond, a, b)");
  EXPECT_DSL_ERROR(model("  der x = x > 0\n"), 3, 13, "expected end of line after a der equation, found '>'");
  EXPECT_DSL_ERROR(model("  der x = if(x > 0, 1 < 2, 3)\n"), 3, 23, "comparison ('<') is only allowed");
  EXPECT_DSL_ERROR(model("  let if = 3\n  der x = 1\n"), 3, 7, "'if'");
  EXPECT_DSL_ERROR(model("  der x = smooth_abs(x)\n"), 3, 11, "smooth_abs() takes 2 arguments");
  EXPECT_DSL_ERROR(model("  control u\n  der x = u\n") +
                       "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
                       "  bound if(x, 0, 1) in [-1, 1]\nend\n",
                   9, 12, "the condition of if() is a comparison");
}

}  // namespace
}  // namespace rtigen::dsl::test
