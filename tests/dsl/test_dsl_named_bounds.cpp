// `bound NAME: expr in [lo, hi]`: the constraint's name (for the solver header's row
// macros), the bounded variable's own name for an unnamed bound, and the errors around.
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel =
    "model m\n  state x, y[2]\n  control u\n  der x = u\n  der y[0] = x\n  der y[1] = u\nend\n";

Program parse(const std::string& ocp_body) {
  return parse_string(std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n" +
                          "  minimize lsq [x, u] weight diag(1)\n" + ocp_body + "end\n",
                      "t.rti");
}

TEST(DslNamedBounds, ALabelNamesTheConstraint) {
  Program p = parse("  bound obstacle: x + u in [-1, 1] soft l1 10\n");
  ASSERT_EQ(p.problems[0].constraints.size(), 1u);
  EXPECT_EQ(p.problems[0].constraints[0].name, "obstacle");
  EXPECT_TRUE(p.problems[0].constraints[0].soft);
  EXPECT_EQ(p.problems[0].constraints[0].loc.line, 11);
  EXPECT_DOUBLE_EQ(p.problems[0].constraints[0].hi, 1);
}

TEST(DslNamedBounds, UnnamedBoundsTakeTheVariablesName) {
  Program p = parse("  bound x in [-1, 1]\n  bound y in [0, 2]\n  bound x*u in [0, 1]\n");
  const auto& c = p.problems[0].constraints;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].name, "x");
  EXPECT_EQ(c[1].name, "y[0]");  // a vector: one row per element
  EXPECT_EQ(c[2].name, "y[1]");
  EXPECT_EQ(c[3].name, "");      // an expression has no name of its own
}

TEST(DslNamedBounds, ALabelOnAVectorNamesEachElement) {
  Program p = parse("  bound level: y in [0, 2]\n");
  ASSERT_EQ(p.problems[0].constraints.size(), 2u);
  EXPECT_EQ(p.problems[0].constraints[1].name, "level[1]");
}

TEST(DslNamedBounds, ErrorsAroundTheLabel) {
  // a label needs an expression after it
  EXPECT_DSL_ERROR(std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n" +
                       "  minimize lsq [x] weight diag(1)\n  bound wall:\nend\n",
                   11, 3, "bounded expression");
  // a colon anywhere else is a stray token
  Error e = error_of(std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n" +
                     "  minimize lsq [x] weight diag(1)\n  bound x in [0, 1] : 3\nend\n");
  EXPECT_EQ(e.loc.line, 11);
  // only `bound` takes a label
  Error h = error_of(std::string(kModel) + "ocp o of m\n  horizon n: 5 intervals over 1\nend\n");
  EXPECT_EQ(h.loc.line, 9);
}

}  // namespace
}  // namespace rtigen::dsl::test
