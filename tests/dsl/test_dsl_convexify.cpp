// Integer controls by outer convexification (docs/dsl.md): `control gear in {1..n}
// convexify`, select(i, [...]); the convexified dynamics evaluated numerically, the rows
// an ocp block gains, and a located error for every misuse. model(body) puts `body` at
// line 3 (state x at line 2).
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

const std::string kGear3 = "  control gear in {1..3} convexify\n";

TEST(DslConvexify, TheDynamicsAreTheMultipliersCombinationOfEachGearsModel) {
  model::Model m = only_model(model(kGear3 + "  der x = select(gear, [1, 2, 4])*x\n"));
  ASSERT_TRUE(m.integer_control.has_value());
  EXPECT_EQ(m.integer_control->lo, 1);
  EXPECT_EQ(m.integer_control->hi, 3);
  EXPECT_EQ(m.integer_control->first, 0);
  ASSERT_EQ(m.controls.size(), 3u);
  EXPECT_EQ(m.controls[2].name, "w_gear[2]");
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 1.0}, {"w_gear[0]", 0.2}, {"w_gear[1]", 0.3},
                                    {"w_gear[2]", 0.5}})[0], 0.2 * 1 + 0.3 * 2 + 0.5 * 4);
}

TEST(DslConvexify, TheDynamicsNotTheDataAreConvexified) {
  // sum_i w_i v_i^2, not (sum_i w_i v_i)^2: each f_i is the model with gear i's data
  model::Model m = only_model(model("  control gear in {1..2} convexify\n"
                                    "  let r = select(gear, [1, 2])\n  der x = r^2\n"));
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"w_gear[0]", 0.5}, {"w_gear[1]", 0.5}})[0], 2.5);
}

TEST(DslConvexify, TheGearReadsItsValueAndTheSetMayStartAnywhere) {
  model::Model m = only_model(model("  control u\n  control g in {2..4} convexify dwell 3\n"
                                    "  der x = g + u + select(g, [10, 20, 30])\n"));
  EXPECT_EQ(m.integer_control->first, 1);
  EXPECT_EQ(m.integer_control->dwell, 3);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"u", 0.0}, {"w_g[0]", 0.0}, {"w_g[1]", 1.0}, {"w_g[2]", 0.0}})[0],
                   3 + 20);
}

TEST(DslConvexify, AConstantIndexPicksItsEntry) {
  model::Model m = only_model(model("  der x = select(2, [5, 6, 7])\n"));
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {})[0], 6);
  EXPECT_FALSE(m.integer_control.has_value());
}

TEST(DslConvexify, AnOcpBlockGainsTheBoundsAndTheSumRow) {
  Program p = parse_string(model(kGear3 + "  control u\n  der x = select(gear, [1, 2, 4])*u\n") +
                               "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u, w_gear]\nend\n",
                           "t.rti");
  const ocp::Problem& P = p.problems[0];
  int bounds = 0, sums = 0;
  for (const ocp::Constraint& c : P.constraints) {
    if (c.lo == 0 && c.hi == 1) ++bounds;
    if (c.lo == 1 && c.hi == 1 && c.name == "w_gear_sum") ++sums;
  }
  EXPECT_EQ(bounds, 3);
  EXPECT_EQ(sums, 1);
}

TEST(DslConvexify, Errors) {
  EXPECT_DSL_ERROR(model("  der x = select(4, [1, 2, 3])\n"), 3, 18, "select() index 4 is out of range (1..3)");
  EXPECT_DSL_ERROR(model("  der x = select(1.5, [1, 2, 3])\n"), 3, 18, "must be an integer, but it is 1.5");
  EXPECT_DSL_ERROR(model("  der x = select(x, [1, 2])\n"), 3, 18,
                   "must be an integer constant or the integer control");
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = select(gear, [1, 2])\n"), 4, 24, "needs 3 values");
  EXPECT_DSL_ERROR(model("  control u convexify\n  der x = u\n"), 3, 13, "'convexify' needs a finite integer set");
  EXPECT_DSL_ERROR(model("  control g in {1..3}\n  der x = g\n"), 3, 16, "write control g in {lo..hi} convexify");
  EXPECT_DSL_ERROR(model("  state y in {1..3} convexify\n  der x = 1\n  der y = 1\n"), 3, 14,
                   "for controls only");
  EXPECT_DSL_ERROR(model("  control g in {1..1} convexify\n  der x = g\n"), 3, 16, "2 to 64 values");
  EXPECT_DSL_ERROR(model(kGear3 + "  const c = gear\n  der x = c\n"), 4, 13, "not constant");
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = gear\n") + "ocp o of m\n  horizon 5 intervals over 1\n"
                   "  minimize lsq [x, gear]\nend\n", 8, 20, "is an integer control convexified");
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = gear\n") + "mhe e of m\n  horizon 5 intervals over 1\n"
                   "  measure x sigma 1\n  arrival prior [0] sigma [1] process [1]\nend\n", 6, 1,
                   "an mhe block does not estimate it");
}

// A model whose engine speed `we` reads the gear (line 3 on: gear, u, der, output).
const std::string kEngine = model(kGear3 + "  control u\n  param wmax\n"
                                  "  der x = select(gear, [1, 2, 4])*u\n"
                                  "  output we = x*select(gear, [3, 2, 1])\n");
std::string ocp(const std::string& body) {
  return kEngine + "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n" + body + "end\n";
}

const ocp::Constraint* row(const ocp::Problem& P, const std::string& name) {
  for (const ocp::Constraint& c : P.constraints)
    if (c.name == name) return &c;
  return nullptr;
}

TEST(DslConvexify, AnOutputThatReadsTheGearIsKeptApartFromTheEmittedOnes) {
  model::Model m = only_model(kEngine);
  EXPECT_EQ(m.find_output("we"), nullptr);
  ASSERT_EQ(m.gear_outputs.size(), 1u);
  EXPECT_EQ(m.gear_outputs[0].name, "we");
}

TEST(DslConvexify, ABoundOnTheGearIsOneVanishingRowPerValueAndSide) {
  Program p = parse_string(ocp("  bound we in [0.5, 2] soft l1 10 backoff 0.1\n"), "t.rti");
  const ocp::Problem& P = p.problems[0];
  const model::Model& m = p.models[0];
  // x = 1.5, w = (0.2, 0.7, 0.1): w_k (c_k - hi + b) and w_k (lo + b - c_k), c_k = 1.5 r_k
  const double r[3] = {3, 2, 1}, w[3] = {0.2, 0.7, 0.1};
  const std::map<std::string, double> at = {{"x", 1.5}, {"w_gear[0]", w[0]}, {"w_gear[1]", w[1]},
                                            {"w_gear[2]", w[2]}, {"gear", 99}};
  int rows = 0;
  for (int k = 0; k < 3; ++k)
    for (const char* side : {"hi", "lo"}) {
      const ocp::Constraint* c = row(P, std::string("we_") + side + "_gear" + std::to_string(k + 1));
      ASSERT_NE(c, nullptr) << side << k;
      ++rows;
      EXPECT_EQ(c->hi, 1e-4);
      EXPECT_LE(c->lo, -1e300);
      EXPECT_TRUE(c->soft);
      EXPECT_EQ(c->l1, 10);
      EXPECT_EQ(c->backoff, 0);  // (inside the row, in the units of we)
      const double want = side[0] == 'h' ? w[k] * (1.5 * r[k] - 2 + 0.1) : w[k] * (0.5 + 0.1 - 1.5 * r[k]);
      EXPECT_NEAR(eval(m, {c->expr}, at)[0], want, 1e-14) << c->name;
    }
  EXPECT_EQ(rows, 6);
  for (const ocp::Constraint& c : P.constraints) EXPECT_NE(c.name, "we");  // replaced
}

TEST(DslConvexify, AVanishingRowTakesItsRelaxationAndAParameterSide) {
  Program p = parse_string(ocp("  bound spin: we in [-inf, wmax] relax 0.01\n"), "t.rti");
  const ocp::Problem& P = p.problems[0];
  EXPECT_EQ(row(P, "spin_lo_gear1"), nullptr);  // no lower side
  const ocp::Constraint* c = row(P, "spin_hi_gear3");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->hi, 0.01);
  EXPECT_FALSE(c->hi_param.has_value());  // the parameter is inside the row
  EXPECT_NEAR(eval(p.models[0], {c->expr}, {{"x", 2.0}, {"w_gear[2]", 0.5}, {"wmax", 1.5}})[0],
              0.5 * (2.0 * 1 - 1.5), 1e-14);
  // relax 0: the exact product form
  Program q = parse_string(ocp("  bound we in [-inf, 3] relax 0\n"), "t.rti");
  EXPECT_EQ(row(q.problems[0], "we_hi_gear2")->hi, 0.0);
}

TEST(DslConvexify, AGearThatSitsOnAConstantBoundHasNoRow) {
  // select(gear, [1, 2, 3]) <= 2: gear 2 is exactly on it (the row would be 0 <= e)
  Program p = parse_string(model(kGear3 + "  control u\n  der x = u\n"
                                          "  output r = select(gear, [1, 2, 3])\n") +
                               "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
                               "  bound r in [-inf, 2]\nend\n",
                           "t.rti");
  EXPECT_NE(row(p.problems[0], "r_hi_gear1"), nullptr);
  EXPECT_EQ(row(p.problems[0], "r_hi_gear2"), nullptr);
  EXPECT_NE(row(p.problems[0], "r_hi_gear3"), nullptr);
}

TEST(DslConvexify, WhatReadsTheGearBeyondBoundsIsAnError) {
  // lines: 1 model, 2 x, 3 gear, 4 u, 5 wmax, 6 der, 7 we, 8 end, 9 ocp, 10 horizon, 11 lsq, 12 ..
  EXPECT_DSL_ERROR(kEngine + "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, we]\nend\n",
                   11, 16, "the least-squares residual reads the integer control 'gear'");
  EXPECT_DSL_ERROR(ocp("  terminal lsq [we]\n"), 12, 16, "the terminal residual reads the integer control");
  EXPECT_DSL_ERROR(ocp("  minimize we^2\n"), 12, 12, "this cost term reads the integer control");
  EXPECT_DSL_ERROR(ocp("  terminal bound we in [0, 1]\n"), 12, 18, "has no multipliers at x_N");
  EXPECT_DSL_ERROR(ocp("  bound x in [0, 1] relax 0.1\n"), 12, 27, "'relax' is for a bound that reads");
  EXPECT_DSL_ERROR(ocp("  bound we in [0, 1] relax -1\n"), 12, 28, "a number >= 0");
  EXPECT_DSL_ERROR(ocp("  terminal bound x in [0, 1] relax 1\n"), 12, 30, "expected 'soft', 'l1', 'l2', 'backoff'");
  EXPECT_DSL_ERROR(model("  control u\n  der x = u\n") + "ocp o of m\n  horizon 5 intervals over 1\n"
                   "  minimize lsq [x, u]\n  bound x in [0, 1] relax 0.1\nend\n", 9, 27,
                   "'relax' is for a bound that reads an integer control");
}

}  // namespace
}  // namespace rtigen::dsl::test
