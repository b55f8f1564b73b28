// Data tables (`table kappa(s) = linear|cubic [...] [...]`, or from a CSV file) and the
// independent variable inside expressions: the values and derivatives of the elaborated
// model against values computed here by hand, and each misuse's located error.
#include <cmath>
#include <filesystem>

#include "dsl_test_util.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::dsl::test {
namespace {

// d xdot[row] / d var, evaluated at `at`
double partial(model::Model& m, int row, sym::Expr var, const std::map<std::string, double>& at) {
  sym::SparseExprMatrix J = sym::jacobian(*m.graph, {m.xdot[row]}, {var});
  return eval(m, {J.at(0, 0, *m.graph)}, at)[0];
}

TEST(DslTables, LinearInterpolatesAndClamps) {
  model::Model m = only_model(model("  table k(z) = linear [0, 1, 3] [2, 4, 0]\n  der x = k(x)\n"));
  const sym::Expr x = m.states[0].var;
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 0.5}})[0], 3.0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 2.0}})[0], 2.0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", -5.0}})[0], 2.0);  // clamped (the default)
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 7.0}})[0], 0.0);
  EXPECT_DOUBLE_EQ(partial(m, 0, x, {{"x", 0.5}}), 2.0);
  EXPECT_DOUBLE_EQ(partial(m, 0, x, {{"x", 2.0}}), -2.0);
  EXPECT_DOUBLE_EQ(partial(m, 0, x, {{"x", 7.0}}), 0.0);  // flat outside when clamped
  EXPECT_DOUBLE_EQ(partial(m, 0, x, {{"x", 1.0}}), -2.0);  // a breakpoint: the right segment
}

TEST(DslTables, LinearExtrapolates) {
  model::Model m = only_model(model("  table k(z) = linear [0, 1, 3] [2, 4, 0] extrapolate\n"
                                   "  der x = k(x)\n"));
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", -1.0}})[0], 0.0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 4.0}})[0], -2.0);
  EXPECT_DOUBLE_EQ(partial(m, 0, m.states[0].var, {{"x", 4.0}}), -2.0);
}

// The natural cubic spline through (0,0), (1,1), (2,0): M1 = -3 (6 (-1 - 1) / (2 (1 + 1)) ),
// so on [0, 1] y = 1.5 d - 0.5 d^3 and on [1, 2] y = 1 - 1.5 d^2 + 0.5 d^3.
TEST(DslTables, CubicIsTheNaturalSplineWithItsDerivatives) {
  model::Model m = only_model(model("  table k(z) = cubic [0, 1, 2] [0, 1, 0]\n  der x = k(x)\n"));
  const sym::Expr x = m.states[0].var;
  for (double d : {0.0, 0.25, 0.7}) {
    EXPECT_NEAR(eval(m, m.xdot, {{"x", d}})[0], 1.5 * d - 0.5 * d * d * d, 1e-15);
    EXPECT_NEAR(partial(m, 0, x, {{"x", d}}), 1.5 - 1.5 * d * d, 1e-15);
    EXPECT_NEAR(eval(m, m.xdot, {{"x", 1 + d}})[0], 1 - 1.5 * d * d + 0.5 * d * d * d, 1e-15);
    EXPECT_NEAR(partial(m, 0, x, {{"x", 1 + d}}), -3 * d + 1.5 * d * d, 1e-15);
  }
  // the second derivative, through the derivative table's own derivative
  sym::Graph& g = *m.graph;
  sym::Expr d1 = sym::jacobian(g, m.xdot, {x}).at(0, 0, g);
  sym::Expr d2 = sym::jacobian(g, {d1}, {x}).at(0, 0, g);
  EXPECT_NEAR(eval(m, {d2}, {{"x", 0.5}})[0], -1.5, 1e-15);
  EXPECT_NEAR(eval(m, {d2}, {{"x", 1.5}})[0], -1.5, 1e-15);
}

TEST(DslTables, CsvFileRelativeToTheModel) {
  const std::string dir = temp_dir("dsl_tables_csv");
  std::filesystem::create_directories(dir + "/data");
  write_file(dir + "/data/k.csv", "# s, kappa\ns,kappa\n0, 2\n1 ,4\n\n3,0\r\n");
  write_file(dir + "/m.rti", model("  table k(z) = linear from \"data/k.csv\"\n  der x = k(x)\n"));
  Program p = parse_file(dir + "/m.rti");
  model::Model& m = p.models.at(0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 0.5}})[0], 3.0);
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 2.0}})[0], 2.0);
}

TEST(DslTables, CsvErrorsNameTheFilesLine) {
  const std::string dir = temp_dir("dsl_tables_csv_bad");
  write_file(dir + "/k.csv", "s,kappa\n0, 2\n1; 4\n");
  write_file(dir + "/m.rti", model("  table k(z) = linear from \"k.csv\"\n  der x = k(x)\n"));
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.loc.file.find("k.csv"), std::string::npos) << e.loc.file;
    EXPECT_EQ(e.loc.line, 3);
    EXPECT_EQ(e.loc.col, 2);
    EXPECT_NE(e.message.find("two finite numbers"), std::string::npos) << e.message;
  }
  EXPECT_DSL_ERROR(model("  table k(z) = linear from \"missing.csv\"\n  der x = k(x)\n"), 3, 28,
                   "cannot read the table file");
}

TEST(DslTables, UsableInOcpExpressions) {
  Program p = parse_string(model("  control u\n  table k(z) = linear [0, 1] [0, 2]\n  der x = u\n") +
                           "ocp o of m\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n"
                           "  bound k(x) in [-1, 1]\nend\n", "t.rti");
  ASSERT_EQ(p.problems.size(), 1u);
}

// The independent variable in an expression: the last state, derivative 1 (after the
// division by the rate for a spatial model), named as declared.
TEST(DslTables, IndependentVariableBecomesTheClockState) {
  model::Model m = only_model(model("  control u\n  table k(z) = linear [0, 10] [0, 1]\n"
                                   "  independent s\n  let sdot = 2 + x^2 + k(s)\n"
                                   "  independent s rate sdot\n  der x = u*s\n"));
  ASSERT_EQ(m.nx(), 2);
  EXPECT_EQ(m.clock, 1);
  EXPECT_EQ(m.states[1].name, "s");
  EXPECT_EQ(m.states[1].loc.line, 5);
  const std::map<std::string, double> at = {{"x", 1.0}, {"u", 3.0}, {"s", 5.0}};
  const std::vector<double> f = eval(m, m.xdot, at);
  EXPECT_DOUBLE_EQ(f[0], 3.0 * 5.0 / (2 + 1 + 0.5));
  EXPECT_DOUBLE_EQ(f[1], 1.0);
  ASSERT_TRUE(m.independent.has_value());
  EXPECT_DOUBLE_EQ(eval(m, {m.independent->rate}, at)[0], 3.5);
}

TEST(DslTables, TimeByNameAndAutonomousModelsUnchanged) {
  model::Model m = only_model(model("  independent t\n  der x = -x + sin(t)\n"));
  EXPECT_EQ(m.nx(), 2);
  EXPECT_FALSE(m.independent.has_value());
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 1.0}, {"t", 0.5}})[0], -1.0 + std::sin(0.5));
  model::Model a = only_model(model("  independent t\n  der x = -x\n"));
  EXPECT_EQ(a.nx(), 1);  // t unused: no clock state
  EXPECT_EQ(a.clock, -1);
}

TEST(DslTablesErrors, Misuse) {
  EXPECT_DSL_ERROR(model("  table k(z) = quadratic [0, 1] [0, 1]\n  der x = 1\n"), 3, 16,
                   "expected 'linear' or 'cubic'");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1] [0, 1] clamped\n  der x = 1\n"), 3, 37,
                   "unknown table option 'clamped'");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1] [0, 1] clamp extrapolate\n  der x = 1\n"), 3, 43,
                   "already given");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1, 1] [0, 1, 2]\n  der x = 1\n"), 3, 30,
                   "must increase strictly");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1] [0, 1, 2]\n  der x = 1\n"), 3, 30,
                   "2 breakpoints but 3 values");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0] [1]\n  der x = 1\n"), 3, 9, "at least two points");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, x] [0, 1]\n  der x = 1\n"), 3, 27, "must be constants");
  EXPECT_DSL_ERROR(model("  table k(z) = linear 3 [0, 1]\n  der x = 1\n"), 3, 23, "expected the breakpoints");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1] [0, 1]\n  der x = k(x, x)\n"), 3 + 1, 11,
                   "k() takes 1 argument, but 2 were given");
  EXPECT_DSL_ERROR(model("  table k(z) = linear [0, 1] [0, 1]\n  der x = k\n"), 4, 11,
                   "'k' is a table; call it as k(...)");
  EXPECT_DSL_ERROR(model("  table kappa(z) = linear [0, 1] [0, 1]\n  der x = kapa(x)\n"), 4, 11,
                   "did you mean 'kappa'");
  EXPECT_DSL_ERROR(model("  let k = 1\n  table k(z) = linear [0, 1] [0, 1]\n  der x = 1\n"), 4, 9,
                   "'k'");
  EXPECT_DSL_ERROR(model("  for i in 0..1\n    table k(z) = linear [0, 1] [0, 1]\n  end\n  der x = 1\n"),
                   4, 5, "a table is not allowed inside a for loop");
}

}  // namespace
}  // namespace rtigen::dsl::test
