// `terminal bound [NAME:] E in [lo, hi] [soft ...]`: a row of hN at node N only, hard or
// soft (a slack of its own at N), its layout in the solver beside the path bounds, and
// the errors of its misuse.
#include "dsl_test_util.hpp"
#include "emit/solver_layout.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel =
    "model m\n  state x, y\n  control u\n  param q\n  der x = u\n  der y = x\nend\n";

// kModel is 7 lines and the ocp's own statements 3: a body line is line 11
std::string with_ocp(const std::string& body) {
  return std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n"
                               "  minimize lsq [x, u] weight diag(1)\n" + body + "end\n";
}

TEST(DslTerminalBounds, RowsAtNodeNOnly) {
  Program p = parse_string(with_ocp("  bound x in [-2, 2]\n  bound x*u in [-1, 1]\n"
                                    "  terminal bound goal: x^2 + q*sin(y) in [0, 0.5]\n"
                                    "  terminal bound y in [-1, 1] soft l1 2 l2 10\n"),
                           "t.rti");
  const auto& c = p.problems[0].constraints;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_TRUE(c[2].terminal);
  EXPECT_EQ(c[2].name, "goal");
  EXPECT_EQ(c[2].loc.line, 13);
  EXPECT_EQ(c[2].loc.col, 24);
  EXPECT_TRUE(c[3].soft && c[3].terminal);
  EXPECT_EQ(c[3].name, "y");
  emit::SolverLayout L = emit::lay_out_solver(p.problems[0]);
  EXPECT_EQ(L.nh, 2);   // x and x*u on the stages
  EXPECT_EQ(L.nhn, 3);  // x (state-only: also at N), goal, y
  EXPECT_EQ(L.ns, 0);
  EXPECT_EQ(L.nsn, 1);  // y's slack at N
  EXPECT_EQ(emit::row_name(L, true, 1), "goal");
  EXPECT_DOUBLE_EQ(L.ubhN[1], 0.5);
  EXPECT_EQ(L.slackN[2], 0);
}

TEST(DslTerminalBounds, Misuse) {
  EXPECT_DSL_ERROR(with_ocp("  terminal bound x + u in [-1, 1]\n"),
                   11, 18, "must not depend on the controls");
  EXPECT_DSL_ERROR(with_ocp("  terminal bound 2*q in [-1, 1]\n"),
                   11, 18, "must depend on the states");
  EXPECT_DSL_ERROR(with_ocp("  terminal bound x in [1, -1]\n"),
                   11, 23, "lower bound exceeds the upper bound");
  EXPECT_DSL_ERROR(with_ocp("  terminal bound x in [-1, 1] l1 3\n"),
                   11, 18, "l1, l2 and backoff need 'soft'");
  EXPECT_DSL_ERROR(with_ocp("  terminal x in [-1, 1]\n"),
                   11, 12, "expected 'lsq' or 'bound' after 'terminal'");
}

}  // namespace
}  // namespace rtigen::dsl::test
