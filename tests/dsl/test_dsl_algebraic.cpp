// Algebraic states (`algebraic z`, `0 = g(x, z, u, p)`): what the elaborated model holds,
// and each misuse's located error (docs/dsl.md, "Algebraic states").
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

const char* const kDae =
    "model m\n"
    "  state x\n"
    "  control u\n"
    "  algebraic z\n"
    "  der x = -z + u\n"
    "  0 = z^3 + z - x\n"
    "end\n";

TEST(DslAlgebraic, ModelHoldsTheEquations) {
  model::Model m = only_model(kDae);
  ASSERT_EQ(m.nz(), 1);
  EXPECT_EQ(m.algebraics[0].name, "z");
  ASSERT_EQ(m.alg.size(), 1u);
  EXPECT_EQ(m.alg_loc[0].line, 6);
  // g at x = 2, z = 1: 1 + 1 - 2
  EXPECT_DOUBLE_EQ(eval(m, m.alg, {{"x", 2.0}, {"z", 1.0}})[0], 0.0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"z", 1.0}, {"u", 0.5}})[0], -0.5);
  // one placeholder of dz/dw per entry of the nz x (nx + nu + np) matrix
  EXPECT_EQ(m.dz_vars.size(), 2u);
}

TEST(DslAlgebraic, VectorsAndLoops) {
  model::Model m = only_model(
      "model m\n  state x[2]\n  algebraic z[2]\n"
      "  for i in 0..1\n    der x[i] = z[i]\n    0 = z[i] - (i + 1)*x[i]\n  end\nend\n");
  EXPECT_EQ(m.nz(), 2);
  EXPECT_EQ(m.alg.size(), 2u);
  model::Model v = only_model(
      "model m\n  state x\n  algebraic z[2]\n  der x = z[0] + z[1]\n  0 = [z[0] - x, z[1] + x]\nend\n");
  EXPECT_EQ(v.alg.size(), 2u);  // a vector equation: one per element
}

TEST(DslAlgebraic, AnOdeHasNone) {
  model::Model m = only_model(model("  der x = -x\n"));
  EXPECT_EQ(m.nz(), 0);
  EXPECT_TRUE(m.alg.empty());
  EXPECT_TRUE(m.dz_vars.empty());
}

TEST(DslAlgebraic, Errors) {
  // an algebraic state no equation determines
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z, w\n  der x = z + w\n  0 = z - x\nend\n", 3, 16,
                   "algebraic state w has no equation");
  // fewer equations than algebraic states (both in the one there is)
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z, w\n  der x = z\n  0 = z + w - x\nend\n", 3, 16,
                   "fewer algebraic equations (1) than algebraic states (2)");
  // more equations than algebraic states
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z\n  der x = z\n  0 = z - x\n  0 = z^2 - 1\nend\n",
                   6, 3, "more algebraic equations (2) than algebraic states (1)");
  // an equation of the states alone (not index 1), and one with no algebraic state at all
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z\n  der x = z\n  0 = z - x\n  0 = x - 1\nend\n",
                   6, 7, "does not depend on an algebraic state");
  EXPECT_DSL_ERROR("model m\n  state x\n  der x = -x\n  0 = x - 1\nend\n", 4, 7,
                   "needs an algebraic state");
  // der of an algebraic state
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z\n  der x = z\n  der z = 1\n  0 = z - x\nend\n",
                   5, 7, "'z' is an algebraic state: it has no der equation");
  // a declared range, a declaration inside a loop, dynamics that ignore z
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z in [0, 1]\n  der x = z\n  0 = z - x\nend\n", 3, 18,
                   "an algebraic state has no declared range");
  EXPECT_DSL_ERROR("model m\n  state x\n  for i in 0..1\n    algebraic z\n  end\n  der x = -x\nend\n", 4, 5,
                   "an algebraic declaration is not allowed inside a for loop");
  EXPECT_DSL_ERROR("model m\n  state x\n  algebraic z\n  der x = -x\n  0 = z - x\nend\n", 3, 13,
                   "no der equation uses the algebraic states");
}

const std::string kOcpHead = std::string(kDae) +
                             "ocp o of m\n  horizon 10 intervals over 1.0\n";

TEST(DslAlgebraic, OcpErrors) {
  // an explicit integrator cannot integrate a DAE
  EXPECT_DSL_ERROR(kOcpHead + "  integrator rk4 steps 2\n  minimize lsq [x, u] weight diag(1, 1)\nend\n",
                   10, 14, "use an implicit integrator");
  // z of an equation with u: not a function of x_N
  EXPECT_DSL_ERROR("model m\n  state x\n  control u\n  algebraic z\n  der x = -z\n  0 = z - x - u\nend\n"
                   "ocp o of m\n  horizon 10 intervals over 1.0\n"
                   "  minimize lsq [x, u] weight diag(1, 1)\n  terminal bound z in [-1, 1]\nend\n",
                   11, 18, "must not use algebraic states whose equations depend on the controls");
  // no estimator on a DAE
  EXPECT_DSL_ERROR(std::string(kDae) + "mhe e of m\n  horizon 10 intervals over 1.0\nend\n", 8, 1,
                   "an mhe block on a DAE is not supported");
}

}  // namespace
}  // namespace rtigen::dsl::test
