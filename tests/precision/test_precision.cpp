// The single-precision dialect (emit/c_number.hpp) and the DSL's `precision` statement.
#include <gtest/gtest.h>

#include <cfloat>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "dsl/diagnostics.hpp"
#include "dsl/frontend.hpp"
#include "emit/c_number.hpp"
#include "emit/model_emitter.hpp"
#include "emit/solver_emitter.hpp"

namespace {

using rtigen::emit::c_dialect;
using rtigen::emit::Precision;

TEST(CDialect, DoubleIsTheIdentity) {
  const std::string t = "x = 0.5 * sqrt(y) + 1e-300; /* 2.0 */";
  EXPECT_EQ(c_dialect(t, Precision::Double), t);
}

TEST(CDialect, SingleSuffixesFloatingConstantsAndCallsTheFloatFunctions) {
  EXPECT_EQ(c_dialect("x = 0.5 * sqrt (y) + 1e-3 + 3 + fabs(z) / 2.0 + atan2(a, b);", Precision::Single),
            "x = 0.5f * sqrtf (y) + 0.001f + 3 + fabsf(z) / 2.0f + atan2f(a, b);");
  // the nearest float, in its shortest form
  EXPECT_EQ(c_dialect("0.10000000000000001 3.141592653589793 (-2.5e+10)", Precision::Single),
            "0.1f 3.1415927f (-2.5e+10f)");
  // integers, hex, float constants, names that only contain a function's name, comments
  // and strings stay
  EXPECT_EQ(c_dialect("a[12] = 0x1F; b = 2.0f; sqrt_n = x12 + my_sin(1); /* 0.5 sin( */ \"1.5\"",
                      Precision::Single),
            "a[12] = 0x1F; b = 2.0f; sqrt_n = x12 + my_sin(1); /* 0.5 sin( */ \"1.5\"");
  EXPECT_EQ(c_dialect("y = HUGE_VAL;", Precision::Single), "y = ((float)HUGE_VAL);");
}

TEST(CDialect, SingleIsIdempotent) {
  const std::string once = c_dialect("y = -HUGE_VAL + 0.25 * cos(x);", Precision::Single);
  EXPECT_EQ(c_dialect(once, Precision::Single), once);
}

TEST(CDialect, SingleRejectsWhatFloatCannotHold) {
  EXPECT_THROW(c_dialect("x = 1e300;", Precision::Single), std::invalid_argument);
  EXPECT_THROW(c_dialect("x = 1e-60;", Precision::Single), std::invalid_argument);
  EXPECT_THROW(c_dialect("x = 1.0L;", Precision::Single), std::invalid_argument);
  EXPECT_THROW(c_dialect("double x;", Precision::Single), std::invalid_argument);
  EXPECT_NO_THROW(c_dialect("/* double */ x = 0.0;", Precision::Single));
}

// #define <P>_<NAME> <value> lines of a text.
std::map<std::string, double> defines(const std::string& text) {
  std::map<std::string, double> d;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kw, name, value;
    ls >> kw >> name >> value;
    if (kw != "#define" || value.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end != value.c_str()) d[name] = v;
  }
  return d;
}

// The kernels compiled on their own (rti_types.h) use the generator's constants.
TEST(NumericConstants, KernelHeaderHoldsTheGeneratorsValues) {
  std::ifstream f(std::string(RTIGEN_SOURCE_DIR) + "/generator/kernels/rti_types.h");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const size_t single_at = text.find("#ifdef RTI_SINGLE"), else_at = text.find("#else", single_at);
  ASSERT_NE(else_at, std::string::npos);
  const auto single_k = defines(text.substr(single_at, else_at - single_at));
  const auto double_k = defines(text.substr(else_at));
  const auto single_g = defines(rtigen::emit::c_numeric_constants("rti", Precision::Single));
  const auto double_g = defines(rtigen::emit::c_numeric_constants("rti", Precision::Double));
  EXPECT_GE(single_g.size(), 12u);
  for (const auto& [name, v] : double_g) EXPECT_EQ(double_k.at(name), v) << name;
  for (const auto& [name, v] : single_g) EXPECT_EQ(single_k.at(name), v) << name;
}

// The single tolerances sit between float's epsilon and its square root, as the double ones
// between double's; the double ones are the kernels' long-standing values.
TEST(NumericConstants, SingleTolerancesScaleWithTheTypesEpsilon) {
  const auto s = defines(rtigen::emit::c_numeric_constants("rti", Precision::Single));
  const auto d = defines(rtigen::emit::c_numeric_constants("rti", Precision::Double));
  EXPECT_EQ(d.at("RTI_QP_TOL_PRIMAL"), 1e-9);
  EXPECT_EQ(d.at("RTI_QP_TOL_SINGULAR"), 1e-12);
  EXPECT_FLOAT_EQ(s.at("RTI_EPS"), FLT_EPSILON);
  EXPECT_NEAR(s.at("RTI_QP_TOL_PRIMAL"), 1.0e-4, 1e-6);
  for (const char* n : {"RTI_QP_TOL_PRIMAL", "RTI_QP_TOL_DUAL", "RTI_QP_TOL_DEP", "RTI_QP_TOL_SINGULAR",
                        "RTI_QP_IPM_TOL", "RTI_QR_TOL_DEP"}) {
    EXPECT_GT(s.at(n), 10 * FLT_EPSILON) << n;
    EXPECT_LT(s.at(n), 1e-2) << n;
    EXPECT_GT(s.at(n), d.at(n)) << n;
  }
  EXPECT_GT(s.at("RTI_QP_TINY"), FLT_MIN);
}

const char* kModel = R"(model m
  state x
  control u
  der x = -sin(x) + u
end
ocp c of m
  horizon 10 intervals over 1.0
  minimize lsq [x, u] weight diag(1, 0.1)
  PRECISION
end
)";

std::string with_precision(const std::string& line) {
  std::string t = kModel;
  t.replace(t.find("PRECISION"), 9, line);
  return t;
}

TEST(PrecisionStatement, ChoosesTheSolversRealType) {
  auto prog = rtigen::dsl::parse_string(with_precision("precision single"), "t.rti");
  ASSERT_EQ(prog.problems.size(), 1u);
  EXPECT_EQ(prog.problems[0].precision, Precision::Single);
  const auto unit = rtigen::emit::solver_unit(prog.problems[0]);
  EXPECT_NE(unit.files[0].content.find("typedef float c_real;"), std::string::npos);
  EXPECT_NE(unit.files[1].content.find("sinf("), std::string::npos);
  EXPECT_EQ(unit.files[1].content.find(" sin("), std::string::npos);
  EXPECT_EQ(unit.report["precision"], "single");
  auto dflt = rtigen::dsl::parse_string(with_precision(""), "t.rti");
  EXPECT_EQ(dflt.problems[0].precision, Precision::Double);
  EXPECT_NE(rtigen::emit::solver_unit(dflt.problems[0]).files[0].content.find("typedef double c_real;"),
            std::string::npos);
}

TEST(PrecisionStatement, AnUnknownTypeIsAnErrorAtItsPosition) {
  try {
    rtigen::dsl::parse_string(with_precision("precision half"), "t.rti");
    FAIL() << "no error";
  } catch (const rtigen::dsl::Error& e) {
    EXPECT_EQ(e.loc.line, 9);
    EXPECT_EQ(e.loc.col, 13);
    EXPECT_NE(e.message.find("'single' or 'double'"), std::string::npos) << e.message;
  }
}

}  // namespace

namespace {

TEST(PrecisionStatement, AModelsPrecisionIsItsSolversDefault) {
  std::string t = with_precision("");
  t.replace(t.find("  state x"), 0, "  precision single\n");
  auto prog = rtigen::dsl::parse_string(t, "t.rti");
  EXPECT_EQ(prog.models[0].precision, Precision::Single);
  EXPECT_EQ(prog.problems[0].precision, Precision::Single);
  const auto unit = rtigen::emit::model_unit(prog.models[0]);
  EXPECT_NE(unit.files[0].content.find("typedef float m_real;"), std::string::npos);
  EXPECT_NE(unit.files[1].content.find("sinf("), std::string::npos);
  // the host-side descriptor keeps the double signature
  EXPECT_NE(unit.files[2].content.find("static void f_double(const double *x"), std::string::npos);
  std::string d = with_precision("precision double");
  d.replace(d.find("  state x"), 0, "  precision single\n");
  EXPECT_EQ(rtigen::dsl::parse_string(d, "t.rti").problems[0].precision, Precision::Double);
}

TEST(PrecisionStatement, InsideALoopOrWithAnUnknownTypeIsAnError) {
  std::string t = with_precision("");
  t.replace(t.find("  state x"), 0, "  precision quad\n");
  try {
    rtigen::dsl::parse_string(t, "t.rti");
    FAIL() << "no error";
  } catch (const rtigen::dsl::Error& e) {
    EXPECT_EQ(e.loc.line, 2);
    EXPECT_EQ(e.loc.col, 13);
  }
  std::string l = with_precision("");
  l.replace(l.find("  state x"), 0, "  for i in 0..1\n  precision single\n  end\n");
  EXPECT_THROW(rtigen::dsl::parse_string(l, "t.rti"), rtigen::dsl::Error);
}

}  // namespace
