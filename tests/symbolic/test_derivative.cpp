// Our symbolic derivatives against Ceres' Jets (forward-mode AD through the
// interpreter, sharing no code with derivative.cpp) on random expressions.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "symbolic/derivative.hpp"
#include "symbolic/interpreter.hpp"

using namespace rtigen::sym;

namespace {

constexpr int kVars = 5;
using Jet = ceres::Jet<double, kVars>;

// Random expressions over well-conditioned operations (arguments kept in domain).
Expr random_expr(Graph& g, std::mt19937& rng, const std::vector<Expr>& vars, int depth) {
  std::uniform_int_distribution<int> pick(0, 13);
  if (depth == 0) {
    std::uniform_int_distribution<int> leaf(0, static_cast<int>(vars.size()));
    int k = leaf(rng);
    return k == static_cast<int>(vars.size()) ? g.constant(0.5 + k * 0.25) : vars[k];
  }
  Expr a = random_expr(g, rng, vars, depth - 1);
  Expr b = random_expr(g, rng, vars, depth - 1);
  Expr pos = g.add(g.constant(1.5), g.sq(b));  // > 0
  switch (pick(rng)) {
    case 0: return g.add(a, b);
    case 1: return g.sub(a, b);
    case 2: return g.mul(a, b);
    case 3: return g.div(a, pos);
    case 4: return g.unary(Op::Sin, a);
    case 5: return g.unary(Op::Cos, a);
    case 6: return g.unary(Op::Atan, a);
    case 7: return g.unary(Op::Exp, g.mul(g.constant(0.1), a));
    case 8: return g.unary(Op::Log, pos);
    case 9: return g.unary(Op::Sqrt, pos);
    case 10: return g.unary(Op::Tanh, a);
    case 11: return g.binary(Op::Atan2, a, pos);
    case 12: return g.powi(a, 3);
    default: return g.pow(pos, g.mul(g.constant(0.3), a));
  }
}

struct Case {
  Graph g;
  std::vector<Expr> vars, f;
};

Case make_case(unsigned seed, int rows) {
  Case c;
  std::mt19937 rng(seed);
  for (int k = 0; k < kVars; ++k) c.vars.push_back(c.g.variable("v" + std::to_string(k)));
  // Each row uses a random subset of the variables, so the Jacobian has real zeros.
  for (int r = 0; r < rows; ++r) {
    std::vector<Expr> subset;
    for (int k = 0; k < kVars; ++k)
      if ((rng() & 1) || subset.empty()) subset.push_back(c.vars[k]);
    c.f.push_back(random_expr(c.g, rng, subset, 4));
  }
  return c;
}

}  // namespace

TEST(Derivative, JacobianMatchesCeresJets) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    Case c = make_case(seed, 4);
    SparseExprMatrix J = jacobian(c.g, c.f, c.vars);
    std::vector<Expr> dense = J.dense_column_major(c.g);
    std::mt19937 rng(seed * 7);
    std::uniform_real_distribution<double> box(-1.5, 1.5);
    for (int point = 0; point < 10; ++point) {
      std::vector<double> xv(kVars);
      std::vector<Jet> xj(kVars);
      for (int k = 0; k < kVars; ++k) {
        xv[k] = box(rng);
        xj[k] = Jet(xv[k], k);
      }
      std::vector<double> ours = evaluate<double>(c.g, dense, xv);
      std::vector<Jet> ref = evaluate<Jet>(c.g, c.f, xj);
      for (int j = 0; j < kVars; ++j)
        for (size_t i = 0; i < c.f.size(); ++i) {
          double want = ref[i].v[j], got = ours[j * c.f.size() + i];
          EXPECT_NEAR(got, want, 1e-10 * (1 + std::fabs(want))) << "seed " << seed;
          // A structural zero of ours must be an exact zero of the Jets.
          if (!J.pattern.has(static_cast<int>(i), j)) EXPECT_EQ(want, 0.0);
        }
    }
  }
}

TEST(Derivative, ForwardAndReverseAgree) {
  for (unsigned seed = 100; seed < 120; ++seed) {
    Case c = make_case(seed, 3);
    std::vector<Expr> w = {c.g.constant(0.3), c.g.constant(-1.2), c.g.constant(2.0)};
    std::vector<Expr> grad = reverse(c.g, c.f, w, c.vars);
    std::vector<double> x = {0.1, -0.4, 0.9, 1.1, -0.7};
    std::vector<double> gv = evaluate<double>(c.g, grad, x);
    for (int j = 0; j < kVars; ++j) {
      std::vector<Expr> seeds(kVars, c.g.zero());
      seeds[j] = c.g.one();
      std::vector<double> col = evaluate<double>(c.g, forward(c.g, c.f, c.vars, seeds), x);
      double want = 0.3 * col[0] - 1.2 * col[1] + 2.0 * col[2];
      EXPECT_NEAR(gv[j], want, 1e-11 * (1 + std::fabs(want)));
    }
  }
}

TEST(Derivative, DerivativesShareSubexpressionsWithTheFunction) {
  Graph g;
  Expr x = g.variable("x");
  Expr s = g.unary(Op::Sin, x);
  Expr f = g.mul(s, s);  // sin(x)^2
  size_t before = g.size();
  SparseExprMatrix J = jacobian(g, {f}, {x});
  // d/dx sin^2 = 2 sin cos: needs cos(x), 2*sin, and one product - no second sin.
  EXPECT_LE(g.size() - before, 4u);
  EXPECT_NEAR(evaluate<double>(g, J.nz, {0.3})[0], std::sin(0.6), 1e-15);
}

TEST(Sparsity, DependencyPatternIsExactForSeparableFunctions) {
  Graph g;
  Expr x = g.variable("x"), y = g.variable("y"), z = g.variable("z");
  std::vector<Expr> f = {g.mul(x, y), g.unary(Op::Sin, z), g.constant(3.0)};
  Sparsity s = dependency_pattern(g, f, {x, y, z});
  EXPECT_TRUE(s.has(0, 0));
  EXPECT_TRUE(s.has(0, 1));
  EXPECT_FALSE(s.has(0, 2));
  EXPECT_FALSE(s.has(1, 0));
  EXPECT_TRUE(s.has(1, 2));
  EXPECT_FALSE(s.has(2, 0));
  EXPECT_EQ(s.nnz(), 3);
}

// No variables (a model without parameters): an empty pattern, and under make test-asan
// no row of the empty dependency table is touched (UBSan found &dep[0] there).
TEST(Sparsity, DependencyPatternOnNoVariablesIsEmpty) {
  Graph g;
  Expr x = g.variable("x");
  Sparsity s = dependency_pattern(g, {g.mul(x, x), g.constant(1.0)}, {});
  EXPECT_EQ(s.rows, 2);
  EXPECT_EQ(s.cols, 0);
  EXPECT_EQ(s.nnz(), 0);
}

// Tables: the symbolic derivative (the derivative table's node) against the Jet that the
// interpreter carries through the table's own polynomial, inside, at a breakpoint and
// outside (clamped: slope 0; extrapolated: the end polynomial's slope).
TEST(Derivative, TablesMatchCeresJets) {
  for (Outside out : {Outside::Clamp, Outside::Extrapolate}) {
    Graph g;
    Expr x = g.variable("x"), y = g.variable("y");
    const int k = g.add_table(cubic_table("k", {0, 1, 2.5, 4}, {1, -1, 0.5, 2}, out));
    const int l = g.add_table(linear_table("l", {0, 1, 2.5, 4}, {1, -1, 0.5, 2}, out));
    Expr f = g.add(g.mul(g.table(k, g.mul(x, y)), y), g.unary(Op::Sin, g.table(l, x)));
    SparseExprMatrix J = jacobian(g, {f}, {x, y});
    for (double xv : {0.3, 1.0, 1.7, 3.9, 5.0, -2.0}) {
      const double yv = 1.1;
      std::vector<ceres::Jet<double, 2>> in = {ceres::Jet<double, 2>(xv, 0),
                                               ceres::Jet<double, 2>(yv, 1)};
      auto jet = evaluate(g, {f}, in)[0];
      std::vector<Expr> d = J.dense_column_major(g);
      std::vector<double> dv = evaluate<double>(g, d, {xv, yv});
      EXPECT_NEAR(dv[0], jet.v[0], 1e-13) << "x = " << xv;
      EXPECT_NEAR(dv[1], jet.v[1], 1e-13) << "x = " << xv;
    }
  }
  // a constant argument folds; the linear table's second derivative is zero
  Graph g;
  Expr x = g.variable("x");
  const int l = g.add_table(linear_table("l", {0, 1}, {0, 2}, Outside::Clamp));
  EXPECT_TRUE(g.is_const(g.table(l, g.constant(0.25)), 0.5));
  Expr d1 = jacobian(g, {g.table(l, x)}, {x}).at(0, 0, g);
  EXPECT_TRUE(jacobian(g, {d1}, {x}).nz.empty());
}

// Select (if, abs, min, max): the derivative of the chosen branch, forward and reverse,
// against the Jets on both sides of the switch and with a tie (>= takes the first branch).
TEST(Derivative, SelectMatchesCeresJets) {
  Graph g;
  Expr x = g.variable("x"), y = g.variable("y");
  Expr f = g.add(g.select(g.sub(x, y), g.mul(x, g.sq(y)), g.unary(Op::Sin, x)),
                 g.select(g.sub(y, g.constant(1.0)), g.sq(x), y, true));
  SparseExprMatrix J = jacobian(g, {f}, {x, y});
  std::vector<Expr> rev = reverse(g, {f}, {g.one()}, {x, y});
  for (auto [xv, yv] : std::vector<std::pair<double, double>>{{2, 1}, {0.5, 1.5}, {1, 1}, {-1, 0.2}}) {
    std::vector<ceres::Jet<double, 2>> in = {ceres::Jet<double, 2>(xv, 0), ceres::Jet<double, 2>(yv, 1)};
    auto jet = evaluate(g, {f}, in)[0];
    std::vector<double> dv = evaluate<double>(g, J.dense_column_major(g), {xv, yv});
    std::vector<double> rv = evaluate<double>(g, rev, {xv, yv});
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(dv[k], jet.v[k], 1e-14) << xv << ", " << yv;
      EXPECT_NEAR(rv[k], jet.v[k], 1e-14) << xv << ", " << yv;
    }
  }
  EXPECT_TRUE(g.is_const(g.select(g.constant(0.0), x, y, true)) == false);
  EXPECT_EQ(g.select(g.constant(0.0), x, y, true), x);
  EXPECT_EQ(g.select(g.constant(0.0), x, y), y);
  EXPECT_EQ(g.select(x, y, y), y);
}
