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
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = gear\n  output y = [x*gear]\n"), 5, 10,
                   "depends on the integer control 'gear'");
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = gear\n") + "ocp o of m\n  horizon 5 intervals over 1\n"
                   "  minimize lsq [x, gear]\nend\n", 8, 20, "is an integer control convexified");
  EXPECT_DSL_ERROR(model(kGear3 + "  der x = gear\n") + "mhe e of m\n  horizon 5 intervals over 1\n"
                   "  measure x sigma 1\n  arrival prior [0] sigma [1] process [1]\nend\n", 6, 1,
                   "an mhe block does not estimate it");
}

}  // namespace
}  // namespace rtigen::dsl::test
