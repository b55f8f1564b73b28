// `qp max_iterations K` and `qp basis stored|implicit` in ocp and mhe blocks: the value
// reaches the problem (and the generated <P>_QP_MAX_ITERATIONS, <P>_QP_BASIS_STORED),
// the defaults are the QP's own cap and a stored basis, and bad values are located
// errors.
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel = "model m\n  state x\n  control u\n  der x = u\nend\n";

std::string ocp(const std::string& body) {
  return std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n" + body +
         "end\n";
}

TEST(DslQpOptions, MaxIterationsReachesTheProblem) {
  EXPECT_EQ(parse_string(ocp("  qp max_iterations 7\n"), "t.rti").problems[0].qp_max_iterations, 7);
  EXPECT_EQ(parse_string(ocp(""), "t.rti").problems[0].qp_max_iterations, 10000);
  const std::string mhe = std::string(kModel) +
                          "mhe e of m\n  horizon 5 intervals over 1\n  measure x sigma 1\n"
                          "  arrival prior [0] sigma [1] process [1]\n  qp max_iterations 3*4\nend\n";
  EXPECT_EQ(parse_string(mhe, "t.rti").problems[0].qp_max_iterations, 12);
}

TEST(DslQpOptions, BadCountsAreLocatedErrors) {
  EXPECT_DSL_ERROR(ocp("  qp max_iterations 0\n"), 9, 21, "an integer in 1..1000000");
  EXPECT_DSL_ERROR(ocp("  qp max_iterations 2.5\n"), 9, 21, "an integer in 1..1000000");
  EXPECT_DSL_ERROR(ocp("  qp max_iterations 2 3\n"), 9, 23, "unexpected text at the end of 'qp'");
  EXPECT_DSL_ERROR(ocp("  qp iterations 5\n"), 9, 6, "max_iterations");
}

TEST(DslQpOptions, BasisReachesTheProblem) {
  EXPECT_TRUE(parse_string(ocp(""), "t.rti").problems[0].qp_basis_stored);
  EXPECT_TRUE(parse_string(ocp("  qp basis stored\n"), "t.rti").problems[0].qp_basis_stored);
  EXPECT_FALSE(parse_string(ocp("  qp basis implicit\n"), "t.rti").problems[0].qp_basis_stored);
  const std::string mhe = std::string(kModel) +
                          "mhe e of m\n  horizon 5 intervals over 1\n  measure x sigma 1\n"
                          "  arrival prior [0] sigma [1] process [1]\n  qp basis implicit\n"
                          "  qp max_iterations 9\nend\n";
  const auto P = parse_string(mhe, "t.rti").problems[0];
  EXPECT_FALSE(P.qp_basis_stored);
  EXPECT_EQ(P.qp_max_iterations, 9);
}

TEST(DslQpOptions, BadBasisIsALocatedError) {
  EXPECT_DSL_ERROR(ocp("  qp basis dense\n"), 9, 12, "expected 'stored' or 'implicit'");
  EXPECT_DSL_ERROR(ocp("  qp basis\n"), 9, 3, "expected 'stored' or 'implicit'");
  EXPECT_DSL_ERROR(ocp("  qp basis implicit now\n"), 9, 21, "unexpected text at the end of 'qp'");
}

}  // namespace
}  // namespace rtigen::dsl::test
