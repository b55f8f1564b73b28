// Declared ranges of states and parameters (`param mu in [0.05, 1.5]`) and the limits
// of an ocp block's horizon and integrator: the values kept, and a located error for
// every misuse. model(body) puts `body` at line 3.
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

TEST(DslRanges, AParameterKeepsItsRangeAndWhereItIsWritten) {
  Program p = parse_string(model("  param k, mu in [0.05, 1.5]\n  der x = -mu*x + k\n"), "t.rti");
  const model::Model& m = p.models[0];
  ASSERT_EQ(m.params.size(), 2u);
  EXPECT_FALSE(m.params[0].range.has_value());  // k: no range of its own
  ASSERT_TRUE(m.params[1].range.has_value());
  EXPECT_DOUBLE_EQ(m.params[1].range->lo, 0.05);
  EXPECT_DOUBLE_EQ(m.params[1].range->hi, 1.5);
  EXPECT_EQ(m.params[1].range->loc.line, 3);
  EXPECT_EQ(m.params[1].range->loc.col, 18);
}

TEST(DslRanges, RangesAreConstantExpressionsAndCoverEveryElement) {
  Program p = parse_string("model m\n  const vmax = 50\n  state x in [-2*vmax, 2*vmax], om[2] in [0, 1e3]\n"
                           "  der x = 1\n  der om[0] = 1\n  der om[1] = 1\nend\n",
                           "t.rti");
  const model::Model& m = p.models[0];
  ASSERT_EQ(m.states.size(), 3u);
  EXPECT_DOUBLE_EQ(m.states[0].range->lo, -100);
  EXPECT_DOUBLE_EQ(m.states[0].range->hi, 100);
  for (int i : {1, 2}) {
    ASSERT_TRUE(m.states[i].range.has_value()) << m.states[i].name;
    EXPECT_DOUBLE_EQ(m.states[i].range->hi, 1000);
  }
}

TEST(DslRanges, APointRangeIsAllowed) {
  Program p = parse_string(model("  param k in [2, 2]\n  der x = k\n"), "t.rti");
  EXPECT_DOUBLE_EQ(p.models[0].params[0].range->lo, 2);
}

TEST(DslRanges, LowerAboveUpperIsAnError) {
  EXPECT_DSL_ERROR(model("  param k in [2, 1]\n  der x = k\n"), 3, 14,
                   "the range of 'k' is empty: its lower end 2 is above its upper end 1");
}
TEST(DslRanges, ANonConstantEndIsAnError) {
  EXPECT_DSL_ERROR(model("  param k in [x, 1]\n  der x = k\n"), 3, 15, "the range of 'k' is not constant");
}
TEST(DslRanges, AnUnknownNameInARangeIsAnError) {
  EXPECT_DSL_ERROR(model("  param k in [0, kmax]\n  der x = k\n"), 3, 18, "unknown name 'kmax'");
}
TEST(DslRanges, AControlHasNoRange) {
  EXPECT_DSL_ERROR(model("  control u in [-1, 1]\n  der x = u\n"), 3, 16,
                   "a control has no declared range: its limits are a bound of the ocp block "
                   "(bound u in [lo, hi])");
}
TEST(DslRanges, ARangeIsTwoNumbers) {
  EXPECT_DSL_ERROR(model("  param k in 3\n  der x = k\n"), 3, 14, "is written [lo, hi]: two numbers");
  EXPECT_DSL_ERROR(model("  param k in [1, 2, 3]\n  der x = k\n"), 3, 14, "is written [lo, hi]");
  EXPECT_DSL_ERROR(model("  const v = [1, 2]\n  param k in [v, 3]\n  der x = k\n"), 4, 15,
                   "not vectors");
}
TEST(DslRanges, ANonFiniteEndIsAnError) {
  EXPECT_DSL_ERROR(model("  param k in [0, 1e300*1e300]\n  der x = k\n"), 3, 23, "not a finite number");
}
TEST(DslRanges, AMissingRangeIsASyntaxError) {
  EXPECT_DSL_ERROR(model("  param k in\n  der x = k\n"), 3, 13, "expected an expression");
}
TEST(DslRanges, AFailedRangeDoesNotCascade) {
  // k's range fails; its later use is not reported again, the next error is
  try {
    parse_string(model("  param k in [3, 1]\n  der x = k\n  let a = zz\n"), "t.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.line, 3);
    ASSERT_EQ(e.more.size(), 1u) << format_diagnostic(e);
    EXPECT_EQ(e.more[0].loc.line, 5);
  }
}

// ---- limits of an ocp block ----------------------------------------------------------
// A model ending at line 5, so the ocp block's statements start at line 7.
std::string ocp(const std::string& horizon, const std::string& integrator) {
  return model("  control u\n  der x = u\n") + "ocp o of m\n  " + horizon + "\n  " + integrator +
         "\n  minimize lsq [x, u]\nend\n";
}

TEST(DslLimits, HorizonIntervalsHaveAnUpperLimit) {
  EXPECT_DSL_ERROR(ocp("horizon 10001 intervals over 1", "integrator gl1"), 7, 11,
                   "the number of intervals must be an integer in 1..10000");
  Program p = parse_string(ocp("horizon 10000 intervals over 1", "integrator gl1"), "t.rti");
  EXPECT_EQ(p.problems[0].N, 10000);  // (the memory limit is the generator's business)
  EXPECT_EQ(p.problems[0].horizon_loc.line, 7);
  EXPECT_EQ(p.problems[0].horizon_loc.col, 11);
}
TEST(DslLimits, IntegratorStepsHaveAnUpperLimit) {
  EXPECT_DSL_ERROR(ocp("horizon 5 intervals over 1", "integrator gl1 steps 1001"), 8, 24,
                   "the integrator steps must be an integer in 1..1000");
  Program p = parse_string(ocp("horizon 5 intervals over 1", "integrator gl1 steps 1000"), "t.rti");
  EXPECT_EQ(p.problems[0].integrator.steps, 1000);
  EXPECT_EQ(p.problems[0].integrator.steps_loc.col, 24);
}
TEST(DslLimits, NewtonIterationsHaveAnUpperLimit) {
  EXPECT_DSL_ERROR(ocp("horizon 5 intervals over 1", "integrator gl2 newton 101"), 8, 25,
                   "the Newton iterations must be an integer in 1..100");
  EXPECT_DSL_ERROR(ocp("horizon 5 intervals over 1", "integrator gl2 newton 2.5"), 8, 25,
                   "must be an integer");
}

}  // namespace
}  // namespace rtigen::dsl::test
