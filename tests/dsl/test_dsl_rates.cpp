// `rate u weight w` and `bound rate u in [lo, hi]`: what they elaborate to, their layout
// in the solver (a weight per control, rate rows after each stage's path rows), and the
// errors of their misuse.
#include "dsl_test_util.hpp"
#include "emit/solver_layout.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel =
    "model m\n  state x, y\n  control u, w[2]\n  param q\n  der x = u\n  der y = x + w[0] - w[1]\nend\n";

// kModel is 7 lines and the ocp's own statements 3: a body line is line 11
std::string with_ocp(const std::string& body) {
  return std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n"
                               "  minimize lsq [x, u] weight diag(1)\n" + body + "end\n";
}

TEST(DslRates, WeightsAndRows) {
  Program p = parse_string(with_ocp("  bound x in [-2, 2] soft l1 1\n  rate u weight 0.5\n"
                                    "  bound rate w in [-1, inf]\n  rate w weight [2, 3]\n"
                                    "  bound rate u in [-0.2, 0.3]\n"),
                           "t.rti");
  const auto& r = p.problems[0].rates;
  ASSERT_EQ(r.size(), 3u);  // u, w[0], w[1], in the order first written
  EXPECT_EQ(r[0].control, 0);
  EXPECT_TRUE(r[0].penalised && r[0].bounded);
  EXPECT_DOUBLE_EQ(r[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(r[0].lo, -0.2);
  EXPECT_DOUBLE_EQ(r[0].hi, 0.3);
  EXPECT_EQ(r[0].bound_loc.line, 15);
  EXPECT_EQ(r[2].control, 2);
  EXPECT_DOUBLE_EQ(r[2].weight, 3);
  EXPECT_EQ(r[2].hi, 1e300);
  emit::SolverLayout L = emit::lay_out_solver(p.problems[0]);
  EXPECT_TRUE(L.rates);
  EXPECT_EQ(L.nh, 1);
  EXPECT_EQ(L.nrate, 3);
  EXPECT_EQ(L.nrow, 2 + 3);  // the soft row twice, then the rate rows
  EXPECT_EQ(L.rate_w, (std::vector<double>{0.5, 2, 3}));
  EXPECT_EQ(L.rate_u, (std::vector<int>{0, 1, 2}));  // in the order of P.rates
  EXPECT_DOUBLE_EQ(L.rate_lo[0], -0.2);
  EXPECT_DOUBLE_EQ(L.rate_lo[1], -1);
  EXPECT_EQ(L.rate_hi[1], 1e300);
}

TEST(DslRates, NoneWithoutStatements) {
  Program p = parse_string(with_ocp(""), "t.rti");
  emit::SolverLayout L = emit::lay_out_solver(p.problems[0]);
  EXPECT_FALSE(L.rates);
  EXPECT_EQ(L.nrate, 0);
}

TEST(DslRates, Misuse) {
  EXPECT_DSL_ERROR(with_ocp("  rate x weight 1\n"), 11, 8, "'x' is a state of model 'm'");
  EXPECT_DSL_ERROR(with_ocp("  bound rate y in [-1, 1]\n"), 11, 14, "'y' is a state");
  EXPECT_DSL_ERROR(with_ocp("  rate v weight 1\n"), 11, 8, "unknown control 'v' of model 'm'");
  EXPECT_DSL_ERROR(with_ocp("  rate q weight 1\n"), 11, 8, "'q' is not one");
  EXPECT_DSL_ERROR(with_ocp("  rate 2*u weight 1\n"), 11, 9, "a name, not an expression");
  EXPECT_DSL_ERROR(with_ocp("  bound rate u in [1, -1]\n"), 11, 19,
                   "lower bound exceeds the upper bound");
  EXPECT_DSL_ERROR(with_ocp("  bound rate u in [-inf, inf]\n"), 11, 19, "needs a finite side");
  EXPECT_DSL_ERROR(with_ocp("  rate u weight 1\n  rate u weight 2\n"), 12, 8,
                   "the rate of u already has a weight (line 11)");
  EXPECT_DSL_ERROR(with_ocp("  bound rate u in [-1, 1]\n  bound rate u in [-2, 2]\n"), 12, 14,
                   "the rate of u is already bounded (line 11)");
  EXPECT_DSL_ERROR(with_ocp("  bound rate u in [-1, 1] soft\n"), 11, 27, "a rate bound is hard");
  EXPECT_DSL_ERROR(with_ocp("  rate u weight 0\n"), 11, 17, "must be positive");
  EXPECT_DSL_ERROR(with_ocp("  rate w weight [1, 2, 3]\n"), 11, 17, "needs 2 weights");
  EXPECT_DSL_ERROR(with_ocp("  rate u 1\n"), 11, 10, "expected 'weight' here");
  EXPECT_DSL_ERROR(with_ocp("  bound lim: rate u in [-1, 1]\n"), 11, 3, "takes no name");
  EXPECT_DSL_ERROR(std::string(kModel) + "mhe e of m\n  horizon 5 intervals over 1\n"
                                         "  measure x sigma 1\n  rate u weight 1\nend\n",
                   11, 3, "rates are for ocp blocks");
}

}  // namespace
}  // namespace rtigen::dsl::test
