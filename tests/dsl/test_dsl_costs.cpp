// Costs beyond least squares (`minimize [terminal] [linear] E`): where each term goes in
// the solver's layout (the constant control gradient, the stage or terminal cost with its
// gradient and the Hessian's support), and the errors of their misuse.
#include "dsl_test_util.hpp"
#include "emit/solver_emitter.hpp"
#include "emit/solver_layout.hpp"

namespace rtigen::dsl::test {
namespace {

const char* kModel =
    "model m\n  state x, y\n  control u, w\n  param q\n  der x = u\n  der y = x + w\nend\n";

// kModel is 7 lines and the ocp's own statements 3: a body line is line 11
std::string with_ocp(const std::string& body) {
  return std::string(kModel) + "ocp o of m\n  horizon 5 intervals over 1\n"
                               "  minimize lsq [x, u, w] weight diag(1)\n" + body + "end\n";
}

emit::SolverLayout layout(const std::string& body) {
  static std::vector<Program> keep;  // the layout points into its program
  keep.push_back(parse_string(with_ocp(body), "t.rti"));
  return emit::lay_out_solver(keep.back().problems.at(0));
}

// The error the layout of `body` throws.
Error layout_error(const std::string& body) {
  try {
    layout(body);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << body;
  return Error({}, "(no error)");
}

#define EXPECT_LAYOUT_ERROR(body, want_line, want_col, phrase)        \
  do {                                                               \
    Error e_ = layout_error(body);                                   \
    EXPECT_EQ(e_.loc.line, (want_line)) << format_diagnostic(e_);    \
    EXPECT_EQ(e_.loc.col, (want_col)) << format_diagnostic(e_);      \
    EXPECT_NE(e_.message.find(phrase), std::string::npos) << e_.message; \
  } while (0)

TEST(DslCosts, ParsedForms) {
  Program p = parse_string(with_ocp("  minimize linear 2*x\n  minimize terminal linear y\n"
                                    "  minimize exp(x) + u^2\n  minimize terminal -log(2 - y)\n"),
                           "t.rti");
  const auto& c = p.problems[0].cost_terms;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_TRUE(c[0].linear && !c[0].terminal);
  EXPECT_TRUE(c[1].linear && c[1].terminal);
  EXPECT_TRUE(!c[2].linear && !c[2].terminal);
  EXPECT_TRUE(!c[3].linear && c[3].terminal);
  EXPECT_EQ(c[1].loc.line, 12);
  EXPECT_EQ(c[1].loc.col, 28);
  EXPECT_EQ(c[3].loc.col, 21);  // the unary minus after `terminal`: not `terminal - log`
}

TEST(DslCosts, Layout) {
  // in the controls alone with a constant gradient: the constant table, as before
  emit::SolverLayout a = layout("  minimize linear 0.5*u - w\n");
  EXPECT_FALSE(a.cost.present);
  EXPECT_DOUBLE_EQ(a.lin[0], 0.5);
  EXPECT_DOUBLE_EQ(a.lin[1], -1.0);
  EXPECT_TRUE(a.ls_const);
  // on a state, or with a parameter's coefficient: a gradient function, no Hessian
  emit::SolverLayout b = layout("  minimize linear 3*x + q*u\n  minimize terminal linear y\n");
  EXPECT_TRUE(b.cost.present && b.costN.present);
  EXPECT_EQ(b.cost.grad.size(), 4u);  // [x, y, u, w]
  EXPECT_TRUE(b.cost.support.empty());
  EXPECT_TRUE(b.costN.support.empty());
  EXPECT_TRUE(b.ls_const);  // the blocks Q, S, R stay the least squares' own
  // general: the Hessian on the variables it touches
  emit::SolverLayout c = layout("  minimize exp(x*w)\n  minimize terminal (y - 1)^4\n");
  EXPECT_EQ(c.cost.support, (std::vector<int>{0, 3}));  // x and w
  EXPECT_EQ(c.cost.hess.size(), 4u);
  EXPECT_EQ(c.costN.support, (std::vector<int>{1}));
  EXPECT_FALSE(c.ls_const);
}

// The header's problem statement names each term with its file line; the Hessian's
// clipping only where a general term is.
TEST(DslCosts, HeaderStatesTheTerms) {
  auto header = [](const std::string& body) {
    Program p = parse_string(with_ocp(body), "t.rti");
    return emit::solver_unit(p.problems.at(0)).files.at(0).content;
  };
  const std::string lin = header("  minimize linear 3*x\n  minimize terminal linear y\n");
  EXPECT_NE(lin.find("stage    linear  model/t.rti:11"), std::string::npos) << lin;
  EXPECT_NE(lin.find("terminal linear  model/t.rti:12"), std::string::npos);
  EXPECT_EQ(lin.find("eigenvalues raised"), std::string::npos);
  const std::string gen = header("  minimize exp(x)\n");
  EXPECT_NE(gen.find("stage    general model/t.rti:11"), std::string::npos) << gen;
  EXPECT_NE(gen.find("eigenvalues raised to at least 1.5e-8"), std::string::npos);
  EXPECT_EQ(header("").find("beyond least"), std::string::npos);
}

TEST(DslCosts, Misuse) {
  EXPECT_LAYOUT_ERROR("  minimize linear x*u\n", 11, 19, "not linear in the states and controls");
  EXPECT_LAYOUT_ERROR("  minimize linear sin(x)\n", 11, 19, "`minimize E` (without `linear`)");
  EXPECT_LAYOUT_ERROR("  minimize terminal linear y^2\n", 11, 28, "not linear in the states");
  EXPECT_LAYOUT_ERROR("  minimize terminal x + u\n", 11, 21, "terminal cost must not depend on the controls");
  EXPECT_LAYOUT_ERROR("  minimize terminal linear w\n", 11, 28, "must not depend on the controls");
  EXPECT_LAYOUT_ERROR("  minimize 3*q\n", 11, 12, "depends on no state or control");
  EXPECT_LAYOUT_ERROR("  minimize terminal linear 2\n", 11, 28, "depends on no state");
  // a time-domain model's clock: its value at every node is fixed by the horizon
  const std::string timed = "model c\n  state x\n  control u\n  independent t\n  der x = u*t\nend\n"
                            "ocp o of c\n  horizon 5 intervals over 1\n  minimize lsq [x, u]\n";
  for (const char* term : {"  minimize terminal linear 2*t\n", "  minimize t^2\n"}) {
    Program p = parse_string(timed + term + "end\n", "t.rti");
    try {
      emit::lay_out_solver(p.problems.at(0));
      ADD_FAILURE() << "no error for " << term;
    } catch (const Error& e) {
      EXPECT_EQ(e.loc.line, 10);
      EXPECT_NE(e.message.find("the clock state t is fixed by the horizon"), std::string::npos)
          << e.message;
    }
  }
  Program moving = parse_string(timed + "  minimize terminal x*t\nend\n", "t.rti");
  EXPECT_TRUE(emit::lay_out_solver(moving.problems.at(0)).costN.present);  // x moves
  EXPECT_DSL_ERROR(with_ocp("  minimize terminal\n"), 11, 3, "or a cost expression");
  EXPECT_DSL_ERROR(with_ocp("  minimize linear x y\n"), 11, 21, "unexpected text");
  // an estimator's costs are its measurements' least squares
  EXPECT_DSL_ERROR(std::string(kModel) + "mhe e of m\n  horizon 5 intervals over 1\n"
                                         "  minimize exp(x)\nend\n",
                   10, 3, "'minimize' is an ocp statement");
}

}  // namespace
}  // namespace rtigen::dsl::test
