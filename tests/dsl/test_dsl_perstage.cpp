// Per-stage data in the language: bounds given by parameters (their layout as sides
// evaluated at prepare), `weight ... per stage`, `shift references params`, and the
// errors of their misuse.
#include "dsl_test_util.hpp"
#include "emit/solver_layout.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel =
    "model m\n  state x, y\n  control u\n  param q, umax\n  der x = u\n  der y = x\n"
    "  output lim = 2*x\nend\n";

// kModel is 8 lines, the ocp's own 2: a body line is line 11
std::string with_ocp(const std::string& body) {
  return std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n" + body + "end\n";
}
const std::string kLsq = "  minimize lsq [x, u] weight diag(1)\n";

TEST(DslPerstage, BoundsGivenByParameters) {
  Program p = parse_string(with_ocp(kLsq + "  bound u in [-umax, umax]\n  bound u in [-3, 3]\n"
                                           "  bound x in [q, 2]\n  bound x*u in [-inf, q*umax]\n"),
                           "t.rti");
  const auto& c = p.problems[0].constraints;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_TRUE(c[0].lo_param && c[0].hi_param);
  EXPECT_FALSE(c[1].lo_param || c[1].hi_param);
  EXPECT_TRUE(c[2].lo_param && !c[2].hi_param);
  EXPECT_DOUBLE_EQ(c[2].hi, 2.0);
  emit::SolverLayout L = emit::lay_out_solver(p.problems[0]);
  // the control's constant bound is the other bound's; umax tightens it at prepare
  EXPECT_DOUBLE_EQ(L.lbu[0], -3.0);
  EXPECT_DOUBLE_EQ(L.ubu[0], 3.0);
  // rows: x (also at node N), x*u; the sides by parameters start unbounded
  ASSERT_EQ(L.nh, 2);
  EXPECT_LE(L.lbh[0], -1e300);
  EXPECT_DOUBLE_EQ(L.ubh[0], 2.0);
  EXPECT_GE(L.ubh[1], 1e300);
  EXPECT_EQ(L.pb_target, (std::vector<int>{0, 1, 2, 4, 3}));
  EXPECT_EQ(L.pb_index, (std::vector<int>{0, 0, 0, 0, 1}));
}

TEST(DslPerstage, WeightPerStageAndShift) {
  Program p = parse_string(
      with_ocp("  minimize lsq [x, u] weight diag(1, 2) per stage\n  shift references params\n"),
      "t.rti");
  EXPECT_TRUE(p.problems[0].stage.per_stage);
  EXPECT_TRUE(p.problems[0].shift_references && p.problems[0].shift_params);
  EXPECT_FALSE(emit::lay_out_solver(p.problems[0]).ls_const)
      << "a weight per stage: the blocks differ between stages";
  Program q = parse_string(with_ocp(kLsq + "  shift references\n"), "t.rti");
  EXPECT_FALSE(q.problems[0].stage.per_stage);
  EXPECT_TRUE(q.problems[0].shift_references && !q.problems[0].shift_params);
}

TEST(DslPerstage, Misuse) {
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  bound u in [-x, x]\n"), 12, 15, "reads the state 'x'");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  bound x in [0, u*q]\n"), 12, 19, "reads the control 'u'");
  // an output looks like a parameter but is a function of the state
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  bound u in [-1, lim]\n"), 12, 19, "reads the state 'x'");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  bound u in [-umax]\n"), 12, 14, "expected [lower, upper]");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  bound u in [2, 1]\n"), 12, 14, "lower bound exceeds");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  terminal lsq [y] weight diag(1) per stage\n"), 12, 35,
                   "'per stage' is for the stage cost");
  EXPECT_DSL_ERROR(with_ocp("  minimize lsq [x, u] weight diag(1) per\n"), 11, 38,
                   "expected 'stage' after 'per'");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  shift\n"), 12, 3, "expected 'references' and/or 'params'");
  EXPECT_DSL_ERROR(with_ocp(kLsq + "  shift weights\n"), 12, 9, "expected 'references' or 'params'");
  EXPECT_DSL_ERROR("model n\n  state x\n  control u\n  der x = u\nend\n"
                   "ocp o of n\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
                   "  shift params\nend\n",
                   9, 3, "has no parameters");
}

}  // namespace
}  // namespace rtigen::dsl::test
