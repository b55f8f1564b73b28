// Good inputs: the elaborated model has the right symbols and expressions. Expressions
// are checked by evaluating them (symbolic/interpreter.hpp) against values computed by
// hand from the model's equations.
#include <cmath>
#include <filesystem>

#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

model::Model one_model(const std::string& src, const std::map<std::string, double>& ov = {}) {
  Program p = parse_string(src, "t.rti", ov);
  EXPECT_EQ(p.models.size(), 1u);
  return std::move(p.models.at(0));
}

TEST(DslModels, PendulumFromDocs) {
  model::Model m = one_model(R"(
# models/pendulum.rti: inverted pendulum on a cart
model pendulum
  const M = 1.0, m = 0.1, l = 0.8, g = 9.81
  state   p, theta, v, omega
  control F
  let s = sin(theta), c = cos(theta), den = M + m - m*c^2
  der p     = v
  der theta = omega
  der v     = (-m*l*s*omega^2 + m*g*c*s + F) / den
  der omega = (-m*l*c*s*omega^2 + F*c + (M + m)*g*s) / (l*den)
  output pos = [p, theta]
end
)");
  EXPECT_EQ(m.name, "pendulum");
  EXPECT_EQ(m.nx(), 4);
  EXPECT_EQ(m.nu(), 1);
  EXPECT_EQ(m.np(), 0);
  EXPECT_EQ(m.states[1].name, "theta");
  EXPECT_EQ(m.states[1].loc.line, 5);
  EXPECT_EQ(m.states[1].loc.col, 14);
  EXPECT_DOUBLE_EQ(m.constants.at("g"), 9.81);
  const double M = 1.0, mm = 0.1, l = 0.8, g = 9.81, th = 0.3, om = -0.7, F = 2.0;
  std::vector<double> f = eval(m, m.xdot, {{"p", 0.1}, {"theta", th}, {"v", 0.5}, {"omega", om}, {"F", F}});
  double s = std::sin(th), c = std::cos(th), den = M + mm - mm * c * c;
  EXPECT_DOUBLE_EQ(f[0], 0.5);
  EXPECT_DOUBLE_EQ(f[1], om);
  EXPECT_NEAR(f[2], (-mm * l * s * om * om + mm * g * c * s + F) / den, 1e-14);
  EXPECT_NEAR(f[3], (-mm * l * c * s * om * om + F * c + (M + mm) * g * s) / (l * den), 1e-14);
  const model::Output* pos = m.find_output("pos");
  ASSERT_NE(pos, nullptr);
  EXPECT_EQ(pos->values.size(), 2u);
  EXPECT_EQ(pos->values[1], m.x_vars()[1]);
  EXPECT_EQ(m.find_output("nope"), nullptr);
  EXPECT_EQ(m.u_vars().size(), 1u);
}

TEST(DslModels, ConstantsAreFolded) {
  model::Model m = one_model(model("  const a = 2, b = a^3 + sin(0), c = sqrt(b*2)\n  der x = b*x\n"));
  EXPECT_DOUBLE_EQ(m.constants.at("b"), 8.0);
  EXPECT_DOUBLE_EQ(m.constants.at("c"), 4.0);
  // der x = 8*x: one multiplication by the folded constant, nothing else.
  const sym::Node& n = m.graph->node(m.xdot[0]);
  ASSERT_EQ(n.op, sym::Op::Mul);
  const sym::Expr other = n.a == m.states[0].var ? n.b : n.a;
  EXPECT_TRUE(m.graph->is_const(other, 8.0));
}

TEST(DslModels, PrecedenceAndAssociativity) {
  model::Model m = one_model(model("  output y = [-x^2, 2^3^2, 2^-1, 8/4/2, 1 - 2 - 3, -2^2]\n  der x = 0\n"));
  std::vector<double> v = eval(m, m.outputs[0].values, {{"x", 3.0}});
  EXPECT_DOUBLE_EQ(v[0], -9.0);
  EXPECT_DOUBLE_EQ(v[1], 512.0);
  EXPECT_DOUBLE_EQ(v[2], 0.5);
  EXPECT_DOUBLE_EQ(v[3], 1.0);
  EXPECT_DOUBLE_EQ(v[4], -4.0);
  EXPECT_DOUBLE_EQ(v[5], -4.0);
}

TEST(DslModels, SmoothStandInsAndBuiltins) {
  model::Model m = one_model(model(
      "  output y = [sabs(x, 0.1), smax(x, 1, 0.5), smin(x, 1, 0.5), atan2(x, 2), pi, tanh(x)]\n"
      "  const k = abs(-3) + max(1, 2) + floor(2.5)\n"  // non-smooth functions fold on constants
      "  der x = k\n"));
  const double x = -0.4;
  std::vector<double> v = eval(m, m.outputs[0].values, {{"x", x}});
  EXPECT_NEAR(v[0], std::sqrt(x * x + 0.01), 1e-15);
  EXPECT_NEAR(v[1], 0.5 * (x + 1 + std::sqrt((x - 1) * (x - 1) + 0.25)), 1e-15);
  EXPECT_NEAR(v[2], 0.5 * (x + 1 - std::sqrt((x - 1) * (x - 1) + 0.25)), 1e-15);
  EXPECT_NEAR(v[3], std::atan2(x, 2.0), 1e-15);
  EXPECT_NEAR(v[4], M_PI, 1e-15);
  EXPECT_NEAR(v[5], std::tanh(x), 1e-15);
  EXPECT_DOUBLE_EQ(m.constants.at("k"), 7.0);
}

TEST(DslModels, UserFunctionsExpandInline) {
  model::Model m = one_model(model(
      "  const w = 2\n"
      "  def sq3(a, b) = (a - b)^2 * w\n"
      "  def f(a) = sq3(a, 1) + sq3(a, 1) + sum([a, a])\n"
      "  der x = f(x) - sq3(3, 1)\n"));
  const double x = 0.25;
  double expected = 2 * (x - 1) * (x - 1) * 2 + 2 * x - 8;
  EXPECT_NEAR(eval(m, m.xdot, {{"x", x}})[0], expected, 1e-14);
}

TEST(DslModels, VectorsAndLoops) {
  model::Model m = one_model(R"(model wheels
  const n = 4
  const xw = [1, 1, -1, -1], k = [10, 20, 30, 40]
  state om[n], y
  control Tb[n]
  param mu
  for w in 0..n-1
    let Fz[w] = k[w]*(1 + xw[w]*y)
    der om[w] = mu*Fz[w] + Tb[w] - om[3-w]
  end
  let total = sum(Fz)
  der y = total
  for w in 0..1
    output pair[w] = om[2*w] + om[2*w+1]
  end
end
)");
  EXPECT_EQ(m.nx(), 5);
  EXPECT_EQ(m.nu(), 4);
  EXPECT_EQ(m.np(), 1);
  EXPECT_EQ(m.states[2].name, "om[2]");
  EXPECT_EQ(m.controls[3].name, "Tb[3]");
  EXPECT_DOUBLE_EQ(m.constants.at("xw[2]"), -1.0);
  std::map<std::string, double> at = {{"om[0]", 1}, {"om[1]", 2}, {"om[2]", 3}, {"om[3]", 4},
                                      {"y", 0.5}, {"Tb[0]", 0.1}, {"Tb[1]", 0.2}, {"Tb[2]", 0.3},
                                      {"Tb[3]", 0.4}, {"mu", 0.9}};
  std::vector<double> f = eval(m, m.xdot, at);
  const double k[4] = {10, 20, 30, 40}, xw[4] = {1, 1, -1, -1}, om[4] = {1, 2, 3, 4};
  double total = 0;
  for (int w = 0; w < 4; ++w) {
    double Fz = k[w] * (1 + xw[w] * 0.5);
    total += Fz;
    EXPECT_NEAR(f[w], 0.9 * Fz + 0.1 * (w + 1) - om[3 - w], 1e-13) << w;
  }
  EXPECT_NEAR(f[4], total, 1e-13);
  const model::Output* pair = m.find_output("pair");
  ASSERT_NE(pair, nullptr);
  std::vector<double> pv = eval(m, pair->values, at);
  ASSERT_EQ(pv.size(), 2u);
  EXPECT_DOUBLE_EQ(pv[0], 3.0);
  EXPECT_DOUBLE_EQ(pv[1], 7.0);
}

TEST(DslModels, NestedLoopsAndLoopLocals) {
  model::Model m = one_model(R"(model grid
  state z[6]
  for i in 0..1
    for j in 0..2
      let t = 10*i + j
      der z[3*i + j] = t*z[3*i + j]
    end
  end
end
)");
  std::map<std::string, double> at;
  for (int e = 0; e < 6; ++e) at["z[" + std::to_string(e) + "]"] = 1.0;
  std::vector<double> f = eval(m, m.xdot, at);
  EXPECT_EQ(f, (std::vector<double>{0, 1, 2, 10, 11, 12}));
}

TEST(DslModels, SpatialDivisionByRate) {
  model::Model m = one_model(R"(model spatial
  state ey, v
  control a
  let sdot = v*cos(ey)
  independent s rate sdot
  der ey = v*sin(ey)
  der v = a
end
)");
  ASSERT_TRUE(m.independent.has_value());
  EXPECT_EQ(m.independent->name, "s");
  EXPECT_EQ(m.independent->loc.line, 5);
  const double ey = 0.2, v = 3.0, a = 0.5;
  std::vector<double> f = eval(m, m.xdot, {{"ey", ey}, {"v", v}, {"a", a}});
  EXPECT_NEAR(f[0], v * std::sin(ey) / (v * std::cos(ey)), 1e-15);
  EXPECT_NEAR(f[1], a / (v * std::cos(ey)), 1e-15);
  EXPECT_NEAR(eval(m, {m.independent->rate}, {{"ey", ey}, {"v", v}})[0], v * std::cos(ey), 1e-15);
}

TEST(DslModels, ContinuationLines) {
  model::Model m = one_model(model("  der x = 1 + \\\n    2*x\n  let v = [1,\n    2]\n  output o = v\n"));
  EXPECT_DOUBLE_EQ(eval(m, m.xdot, {{"x", 2}})[0], 5.0);
  EXPECT_EQ(m.outputs[0].values.size(), 2u);
}

TEST(DslModels, OverridesReplaceConsts) {
  const std::string src = model("  const n = 3, twice = 2*n\n  state v[twice]\n"
                                "  for i in 0..twice-1\n    der v[i] = i\n  end\n  der x = n\n");
  model::Model m = one_model(src, {{"n", 5}});
  EXPECT_EQ(m.nx(), 11);
  EXPECT_DOUBLE_EQ(m.constants.at("twice"), 10.0);
  EXPECT_DOUBLE_EQ(eval(m, {m.xdot[0]}, {})[0], 5.0);
}

TEST(DslModels, IncludesAtTopLevelAndInBlocks) {
  std::string dir = temp_dir("include_ok");
  write_file(dir + "/main.rti", "include \"lib/other.rti\"\nmodel a\n  state x\n  include \"lib/body.rti\"\nend\n");
  write_file(dir + "/lib/body.rti", "");  // replaced below (directory first)
  std::filesystem::create_directories(dir + "/lib");
  write_file(dir + "/lib/body.rti", "  const k = 3\n  der x = -k*x\n");
  write_file(dir + "/lib/other.rti", "model b\n  state y\n  include \"body_b.rti\"\nend\n");
  write_file(dir + "/lib/body_b.rti", "  der y = 1\n");
  Program p = parse_file(dir + "/main.rti");
  ASSERT_EQ(p.models.size(), 2u);
  EXPECT_EQ(p.models[0].name, "b");
  EXPECT_EQ(p.models[1].name, "a");
  EXPECT_NE(p.find_model("a"), nullptr);
  const model::Model& a = *p.find_model("a");
  EXPECT_DOUBLE_EQ(eval(a, a.xdot, {{"x", 2}})[0], -6.0);
}

TEST(DslModels, DiagnosticFormat) {
  Error e = error_of("model m\n\tstate x\n\tder x = é + y\nend\n");
  // Columns count code points; the tab is copied so the caret lines up.
  EXPECT_EQ(format_diagnostic(e), "t.rti:3:10: error: unexpected character 'é': names are ASCII "
                                  "letters, digits and '_'\n\tder x = é + y\n\t        ^\n");
}

TEST(DslModels, OverrideParsing) {
  std::map<std::string, double> ov;
  add_override("n_masses=5", ov);
  EXPECT_DOUBLE_EQ(ov.at("n_masses"), 5.0);
  EXPECT_THROW(add_override("n_masses=6", ov), Error);
  EXPECT_THROW(add_override("k=abc", ov), Error);
  EXPECT_THROW(add_override("=1", ov), Error);
}

// The models of the repository parse, and the chain's size follows its const.
TEST(DslModels, RepositoryModels) {
  for (const char* f : {"pendulum", "crane", "chain", "vehicle", "vehicle_mhe"}) {
    SCOPED_TRACE(f);
    try {
      Program p = parse_file(std::string(RTIGEN_SOURCE_DIR) + "/models/" + f + ".rti");
      EXPECT_EQ(p.models.size(), 1u);
    } catch (const Error& e) {
      ADD_FAILURE() << format_diagnostic(e);
    }
  }
  Program chain5 = parse_file(std::string(RTIGEN_SOURCE_DIR) + "/models/chain.rti", {{"n_masses", 5}});
  EXPECT_EQ(chain5.models[0].nx(), 6 * 5 - 3);
  EXPECT_EQ(chain5.models[0].nu(), 3);
}

}  // namespace
}  // namespace rtigen::dsl::test
