// Hash-consing and the safe simplifications of the expression graph.
#include <gtest/gtest.h>

#include <cmath>

#include "symbolic/graph.hpp"
#include "symbolic/interpreter.hpp"

using namespace rtigen::sym;

TEST(Graph, IdenticalExpressionsShareOneNode) {
  Graph g;
  Expr x = g.variable("x"), y = g.variable("y");
  Expr a = g.mul(g.add(x, y), g.unary(Op::Sin, x));
  size_t n = g.size();
  Expr b = g.mul(g.unary(Op::Sin, x), g.add(y, x));  // commuted operands
  EXPECT_EQ(a, b);
  EXPECT_EQ(g.size(), n);
}

TEST(Graph, VariablesAreDistinctEvenWithOneName) {
  Graph g;
  EXPECT_NE(g.variable("x"), g.variable("x"));
  EXPECT_EQ(g.num_variables(), 2u);
}

TEST(Graph, SafeSimplifications) {
  Graph g;
  Expr x = g.variable("x");
  EXPECT_EQ(g.mul(x, g.zero()), g.zero());
  EXPECT_EQ(g.mul(g.one(), x), x);
  EXPECT_EQ(g.add(x, g.zero()), x);
  EXPECT_EQ(g.sub(x, x), g.zero());
  EXPECT_EQ(g.neg(g.neg(x)), x);
  EXPECT_EQ(g.div(x, g.one()), x);
  EXPECT_EQ(g.div(x, x), g.one());
  EXPECT_EQ(g.mul(x, x), g.sq(x));
  EXPECT_EQ(g.pow(x, g.constant(2.0)), g.sq(x));
  EXPECT_EQ(g.pow(x, g.constant(1.0)), x);
  EXPECT_EQ(g.pow(x, g.constant(0.5)), g.unary(Op::Sqrt, x));
  EXPECT_EQ(g.node(g.pow(x, g.constant(3.0))).op, Op::PowInt);
  EXPECT_EQ(g.node(g.pow(x, g.constant(2.5))).op, Op::Pow);
  EXPECT_EQ(g.add(x, g.neg(x)), g.zero());
}

TEST(Graph, ConstantFolding) {
  Graph g;
  Expr c = g.mul(g.add(g.constant(2.0), g.constant(3.0)), g.unary(Op::Cos, g.zero()));
  ASSERT_TRUE(g.is_const(c));
  EXPECT_DOUBLE_EQ(g.value(c), 5.0);
  EXPECT_TRUE(g.is_const(g.binary(Op::Atan2, g.one(), g.one())));
  EXPECT_DOUBLE_EQ(g.value(g.binary(Op::Atan2, g.one(), g.one())), std::atan2(1.0, 1.0));
  EXPECT_FALSE(g.depends_on_variables(c));
  EXPECT_TRUE(g.depends_on_variables(g.add(c, g.variable("x"))));
}

TEST(Graph, DivisionByConstantZeroIsNotFolded) {
  Graph g;
  Expr d = g.div(g.one(), g.zero());
  EXPECT_EQ(g.node(d).op, Op::Div);  // stays a node: evaluating it gives inf, as in C
  EXPECT_TRUE(std::isinf(evaluate<double>(g, {d}, {})[0]));
}

TEST(Interpreter, EvaluatesEveryOperation) {
  Graph g;
  Expr x = g.variable("x"), y = g.variable("y");
  std::vector<Expr> f = {
      g.add(x, y), g.sub(x, y), g.mul(x, y), g.div(x, y), g.neg(x), g.sq(x),
      g.powi(x, 3), g.powi(x, -2), g.pow(x, y), g.unary(Op::Sin, x), g.unary(Op::Cos, x),
      g.unary(Op::Tan, x), g.unary(Op::Asin, g.mul(g.constant(0.5), x)),
      g.unary(Op::Acos, g.mul(g.constant(0.5), x)), g.unary(Op::Atan, x),
      g.binary(Op::Atan2, y, x), g.unary(Op::Exp, x), g.unary(Op::Log, x),
      g.unary(Op::Sqrt, x), g.unary(Op::Tanh, x)};
  double X = 0.7, Y = 1.3;
  std::vector<double> want = {X + Y, X - Y, X * Y, X / Y, -X, X * X, X * X * X, 1 / (X * X),
                              std::pow(X, Y), std::sin(X), std::cos(X), std::tan(X),
                              std::asin(0.5 * X), std::acos(0.5 * X), std::atan(X),
                              std::atan2(Y, X), std::exp(X), std::log(X), std::sqrt(X),
                              std::tanh(X)};
  std::vector<double> got = evaluate<double>(g, f, {X, Y});
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-15) << k;
}
