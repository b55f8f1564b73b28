// Bad inputs: every one must give a located, clear error (never a crash). Each test
// pins the exact line:col and a key phrase of the message. model(body) puts `body` at
// line 3, after "model m" and "  state x".
#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

// ---- syntax -------------------------------------------------------------------------
TEST(DslErrors, MissingOperand) {
  EXPECT_DSL_ERROR(model("  der x = x +* 2\n"), 3, 14, "expected an expression, found '*'");
}
TEST(DslErrors, JunkAfterStatement) {
  EXPECT_DSL_ERROR("model m\n  state x y\n", 2, 11, "expected end of line after a declaration");
}
TEST(DslErrors, UnknownStatement) {
  EXPECT_DSL_ERROR(model("  x = 3\n"), 3, 3, "expected a statement");
}
TEST(DslErrors, MissingEnd) {
  EXPECT_DSL_ERROR("\nmodel m\n  state x\n  der x = 1\n", 2, 1, "has no matching 'end'");
}
TEST(DslErrors, ForWithoutEnd) {
  // The loop takes the model's 'end'; the next block start shows what is missing.
  EXPECT_DSL_ERROR(model("  for i in 0..2\n  der x = 1\n") + model(""), 6, 1, "'model' inside a block: is an 'end' missing?");
}
TEST(DslErrors, UnclosedParenthesis) {
  // The open '(' continues the statement over the newline; 'end' is then unexpected.
  EXPECT_DSL_ERROR(model("  der x = (x + 1\n"), 4, 1, "expected ')', found 'end'");
}
TEST(DslErrors, KeywordAsName) {
  EXPECT_DSL_ERROR(model("  let end = 1\n"), 3, 7, "'end' is a keyword");
}
TEST(DslErrors, StrayCharacter) {
  EXPECT_DSL_ERROR(model("  der x = x $ 1\n"), 3, 13, "unexpected character '$'");
}
TEST(DslErrors, Semicolon) {
  EXPECT_DSL_ERROR(model("  der x = x; let a = 1\n"), 3, 12, "statements end at the end of the line");
}
TEST(DslErrors, NonAsciiNameColumnInCodePoints) {
  // 'é' is two bytes; the column of 'θ' counts it as one character.
  EXPECT_DSL_ERROR("# é\nmodel m\n  let é = 1\n", 3, 7, "names are ASCII");
}
TEST(DslErrors, StatementAtTopLevel) {
  EXPECT_DSL_ERROR("state x\n", 1, 1, "expected 'model' at the top level");
}
TEST(DslErrors, OcpOfUnknownModel) {
  EXPECT_DSL_ERROR(model("  der x = 1\n") + "ocp o of mm\nend\n", 5, 10, "unknown model 'mm'");
}
// ---- ocp and mhe blocks -------------------------------------------------------------
// model("  control u\n  der x = u\n") ends at line 5, so a block starts at line 6.
const char* kCtl = "  control u\n  der x = u\n";
TEST(DslErrors, MheWithoutHorizon) {
  EXPECT_DSL_ERROR(model("  der x = 1\n") +
                       "mhe e of m\n  measure x sigma 1\n  arrival prior [0] sigma [1] process [1]\nend\n",
                   5, 1, "has no 'horizon' statement");
}
TEST(DslErrors, MheMeasurementMixesStatesAndControls) {
  EXPECT_DSL_ERROR(model(kCtl) + "mhe e of m\n  horizon 5 intervals over 1\n  measure x + u sigma 1\nend\n",
                   8, 11, "not a mix");
}
TEST(DslErrors, MheHuberOnAState) {
  EXPECT_DSL_ERROR(model(kCtl) + "mhe e of m\n  horizon 5 intervals over 1\n  huber x rho 1 sigma 1\nend\n",
                   8, 9, "applies to a control");
}
TEST(DslErrors, OcpWeightOfTheWrongSize) {
  EXPECT_DSL_ERROR(model(kCtl) + "ocp o of m\n  horizon 5 intervals over 1\n"
                                 "  minimize lsq [x, u] weight diag(1, 2, 3)\nend\n",
                   8, 30, "needs 2 entries");
}
TEST(DslErrors, OcpBoundLowerAboveUpper) {
  EXPECT_DSL_ERROR(model(kCtl) + "ocp o of m\n  horizon 5 intervals over 1\n  bound u in [2, 1]\nend\n",
                   8, 14, "lower bound exceeds");
}
TEST(DslErrors, OcpUnknownStatement) {
  EXPECT_DSL_ERROR(model(kCtl) + "ocp o of m\n  horizon 5 intervals over 1\n  maximize x\nend\n", 8, 3,
                   "unknown ocp statement");
}
TEST(DslErrors, OcpUnknownWarmStart) {
  EXPECT_DSL_ERROR(model(kCtl) + "ocp o of m\n  horizon 5 intervals over 1\n  warmstart cold\nend\n", 8, 13,
                   "expected 'predicted' or 'previous'");
}
TEST(DslErrors, OcpWithoutStageCost) {
  EXPECT_DSL_ERROR(model(kCtl) + "ocp o of m\n  horizon 5 intervals over 1\nend\n", 6, 1,
                   "has no cost: give it a 'minimize lsq' statement or a 'minimize' term");
}
TEST(DslErrors, OcpWithoutEnd) {
  EXPECT_DSL_ERROR(model("  der x = 1\n") + "ocp o of m\n  horizon 10 intervals over 1\n", 5, 1,
                   "has no matching 'end'");
}
TEST(DslErrors, BackslashNotAtEndOfLine) {
  EXPECT_DSL_ERROR(model("  der x = x \\ + 1\n"), 3, 13, "must be the last thing");
}
TEST(DslErrors, UnterminatedString) {
  EXPECT_DSL_ERROR(model("  include \"a.rti\n"), 3, 11, "unterminated string");
}

// ---- names ----------------------------------------------------------------------------
TEST(DslErrors, UnknownName) {
  EXPECT_DSL_ERROR(model("  der x = x + yy\n"), 3, 15, "unknown name 'yy'");
}
TEST(DslErrors, UnknownNameSuggestion) {
  EXPECT_DSL_ERROR("model m\n  state theta\n  der theta = thta\nend\n", 3, 15, "did you mean 'theta'?");
}
TEST(DslErrors, Redefined) {
  EXPECT_DSL_ERROR(model("  let a = 1\n  let a = 2\n"), 4, 7, "'a' is already defined (as a let at t.rti:3:7)");
}
TEST(DslErrors, RedefinedState) {
  EXPECT_DSL_ERROR(model("  control x\n"), 3, 11, "'x' is already defined (as a state");
}
TEST(DslErrors, BuiltinRedefined) {
  EXPECT_DSL_ERROR(model("  let sin = 1\n"), 3, 7, "'sin' is a built-in function");
}
TEST(DslErrors, UseBeforeDefinition) {
  // This is also how a cycle (a = b, b = a) is reported.
  EXPECT_DSL_ERROR(model("  let a = b\n  let b = a\n  der x = a\n"), 3, 11,
                   "'b' is used before it is defined (at t.rti:4:7)");
}
TEST(DslErrors, LoopLocalNotVisibleAfterLoop) {
  EXPECT_DSL_ERROR(model("  for i in 0..1\n    let t = i\n  end\n  der x = t\n"), 6, 11,
                   "local to the for loop");
}
TEST(DslErrors, OutputInExpression) {
  EXPECT_DSL_ERROR(model("  output y = x\n  der x = y\n"), 4, 11, "output 'y' cannot be used");
}

// ---- states and der -------------------------------------------------------------------
TEST(DslErrors, StateWithoutDer) {
  EXPECT_DSL_ERROR("model m\n  state x, y\n  der x = 1\nend\n", 2, 12, "state y has no der");
}
TEST(DslErrors, StateWithTwoDers) {
  EXPECT_DSL_ERROR(model("  der x = 1\n  der x = 2\n"), 4, 7, "der x is defined twice (first at t.rti:3:7)");
}
TEST(DslErrors, DerOfControl) {
  EXPECT_DSL_ERROR("model m\n  state x\n  control u\n  der u = 1\nend\n", 4, 7, "der needs a state");
}
TEST(DslErrors, VectorStateDerWithoutIndex) {
  EXPECT_DSL_ERROR("model m\n  state v[2]\n  der v = 1\nend\n", 3, 7, "write der v[i]");
}
TEST(DslErrors, EmptyModel) {
  EXPECT_DSL_ERROR("model empty\nend\n", 1, 7, "declares no states");
}
TEST(DslErrors, DuplicateModel) {
  EXPECT_DSL_ERROR(model("  der x = 1\n") + model("  der x = 1\n"), 5, 7,
                   "model 'm' is already defined (at t.rti:1:7)");
}
TEST(DslErrors, NoModelInFile) {
  EXPECT_DSL_ERROR("# nothing here\n", 1, 1, "no model in this file");
}

// ---- functions ------------------------------------------------------------------------
TEST(DslErrors, WrongArgumentCount) {
  EXPECT_DSL_ERROR(model("  der x = sin(x, x)\n"), 3, 11, "sin() takes 1 argument, but 2 were given");
}
TEST(DslErrors, UnknownFunction) {
  EXPECT_DSL_ERROR(model("  der x = foo(x)\n"), 3, 11, "unknown function 'foo'");
}
TEST(DslErrors, FmodNotDifferentiable) {
  EXPECT_DSL_ERROR(model("  der x = 1 + fmod(x, 2)\n"), 3, 15, "fmod is not differentiable");
}
TEST(DslErrors, SignNotDifferentiable) {
  EXPECT_DSL_ERROR(model("  der x = sign(x)\n"), 3, 11, "use tanh(x/eps)");
}
TEST(DslErrors, FloorNotDifferentiable) {
  EXPECT_DSL_ERROR(model("  der x = floor(x)\n"), 3, 11, "floor is not differentiable");
}
TEST(DslErrors, UserFunctionArity) {
  EXPECT_DSL_ERROR(model("  def f(a, b) = a*b\n  der x = f(x)\n"), 4, 11,
                   "f() takes 2 arguments, but 1 was given");
}
TEST(DslErrors, UserFunctionBodyUnknownName) {
  // Checked where the function is defined, even if it is never called.
  EXPECT_DSL_ERROR(model("  def f(a) = a*k\n  der x = 1\n"), 3, 16, "unknown name 'k'");
}
TEST(DslErrors, UserFunctionDuplicateParameter) {
  EXPECT_DSL_ERROR(model("  def f(a, a) = a\n"), 3, 12, "parameter 'a' appears twice");
}
TEST(DslErrors, CallOfNonFunction) {
  EXPECT_DSL_ERROR(model("  der x = x(2)\n"), 3, 11, "'x' is a state, not a function");
}
TEST(DslErrors, SumOfScalar) {
  EXPECT_DSL_ERROR(model("  der x = sum(x)\n"), 3, 15, "sum() needs a vector");
}

// ---- numbers and constants -------------------------------------------------------------
TEST(DslErrors, NumberOverflows) {
  EXPECT_DSL_ERROR(model("  der x = 1e999*x\n"), 3, 11, "out of range (it overflows a double)");
}
TEST(DslErrors, NumberUnderflows) {
  EXPECT_DSL_ERROR(model("  der x = 1e-999*x\n"), 3, 11, "underflows");
}
TEST(DslErrors, MalformedExponent) {
  EXPECT_DSL_ERROR(model("  der x = 1e+x\n"), 3, 11, "exponent has no digits");
}
TEST(DslErrors, NonConstantConst) {
  EXPECT_DSL_ERROR(model("  const c = 2*x\n"), 3, 13, "the value of const 'c' is not constant");
}
TEST(DslErrors, ConstDivisionByZero) {
  EXPECT_DSL_ERROR(model("  const a = 0, c = 1/a\n"), 3, 21, "division by zero");
}
TEST(DslErrors, ConstOverflowsToInfinity) {
  EXPECT_DSL_ERROR(model("  const c = 1e300*1e300\n"), 3, 18, "not a finite number (infinite)");
}
TEST(DslErrors, UnknownOverride) {
  Error e = error_of(model("  const n = 1\n  der x = n\n"), {{"nn", 2}});
  EXPECT_EQ(e.loc.file, "<command line>");
  EXPECT_NE(e.message.find("no const named 'nn'"), std::string::npos) << e.message;
  EXPECT_EQ(format_diagnostic(e), "<command line>: error: " + e.message + "\n");
}

// ---- vectors and loops ------------------------------------------------------------------
TEST(DslErrors, VectorSizeZero) {
  EXPECT_DSL_ERROR("model m\n  const n = 0\n  state v[n]\nend\n", 3, 11, "vector size 0 of 'v' is out of range");
}
TEST(DslErrors, VectorSizeNotInteger) {
  EXPECT_DSL_ERROR("model m\n  state v[3/2]\nend\n", 2, 11, "must be an integer, but it is 1.5");
}
TEST(DslErrors, VectorSizeNotConstant) {
  EXPECT_DSL_ERROR(model("  control u[x]\n"), 3, 13, "integer constant expression");
}
TEST(DslErrors, IndexOutOfRange) {
  EXPECT_DSL_ERROR("model m\n  state v[3]\n  der v[0] = v[3]\nend\n", 3, 16,
                   "index 3 is out of range for 'v' (elements 0..2)");
}
TEST(DslErrors, IndexOfScalar) {
  EXPECT_DSL_ERROR(model("  der x = x[0]\n"), 3, 11, "'x' is not a vector");
}
TEST(DslErrors, IndexNotExact) {
  EXPECT_DSL_ERROR("model m\n  state v[3]\n  for w in 0..2\n    der v[w/2] = 1\n  end\nend\n", 4, 11,
                   "must be an integer, but it is 0.5");
}
TEST(DslErrors, ElementDefinedTwice) {
  EXPECT_DSL_ERROR(model("  for i in 0..2\n    let q[0] = i\n  end\n"), 4, 9,
                   "element q[0] is defined twice (first at t.rti:4:9)");
}
TEST(DslErrors, ElementMissing) {
  EXPECT_DSL_ERROR(model("  for i in 0..2\n    let q[i+1] = i\n  end\n"), 4, 9,
                   "element q[0] of 'q' is never defined");
}
TEST(DslErrors, ElementReadBeforeDefined) {
  EXPECT_DSL_ERROR(model("  for i in 0..2\n    let q[i] = q[i+1]\n  end\n"), 4, 18,
                   "element q[1] is used before it is defined");
}
TEST(DslErrors, VectorUsedWholeInsideItsLoop) {
  EXPECT_DSL_ERROR(model("  for i in 0..2\n    let q[i] = i\n    let t = sum(q)\n  end\n"), 5, 17,
                   "still being defined");
}
TEST(DslErrors, VectorAsScalar) {
  EXPECT_DSL_ERROR(model("  let v = [1, 2]\n  der x = 1 + v\n"), 4, 15, "a vector is used where a scalar");
}
TEST(DslErrors, ElementOutsideLoop) {
  EXPECT_DSL_ERROR(model("  let q[0] = 1\n"), 3, 7, "only allowed inside a for loop");
}
TEST(DslErrors, StateInsideLoop) {
  EXPECT_DSL_ERROR(model("  for i in 0..1\n    state y\n  end\n"), 4, 5, "not allowed inside a for loop");
}
TEST(DslErrors, LoopRangeBackwards) {
  EXPECT_DSL_ERROR(model("  for i in 3..0\n  end\n"), 3, 15, "runs backwards");
}
TEST(DslErrors, TooManyLoopIterations) {
  EXPECT_DSL_ERROR(model("  for i in 0..999\n    for j in 0..999\n      for k in 0..1\n      end\n"
                         "    end\n  end\n"),
                   4, 5, "too many loop iterations");
}

// ---- independent ------------------------------------------------------------------------
TEST(DslErrors, IndependentTwice) {
  EXPECT_DSL_ERROR(model("  independent s rate 2\n  independent q rate 3\n"), 4, 3,
                   "already declared (at t.rti:3:3)");
}
TEST(DslErrors, IndependentRateZero) {
  EXPECT_DSL_ERROR(model("  independent s rate x - x\n"), 3, 22, "identically zero");
}
TEST(DslErrors, IndependentIndexed) {
  EXPECT_DSL_ERROR(model("  independent s rate 1 + x^2\n  der x = s[0]\n"), 4, 11,
                   "'s' is not a vector");
}
TEST(DslErrors, IndependentWithoutRate) {
  EXPECT_DSL_ERROR(model("  independent s sdot\n"), 3, 17, "expected 'rate' or the end of the line");
}
TEST(DslErrors, IndependentRateForAnotherName) {
  EXPECT_DSL_ERROR(model("  independent s\n  independent q rate 2\n"), 4, 3,
                   "already declared (at t.rti:3:15)");
}
TEST(DslErrors, DerOfIndependent) {
  EXPECT_DSL_ERROR(model("  independent t\n  der t = 1\n  der x = t\n"), 4, 7,
                   "der needs a state, but 't' is the independent variable");
}

}  // namespace
}  // namespace rtigen::dsl::test
