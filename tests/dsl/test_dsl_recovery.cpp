// Several errors in one run: the parser skips to the next line after a syntax error,
// elaboration goes on with the next statement, a name whose statement failed is not
// reported again, the count stops at diag::kMaxErrors, and misspelt names, functions
// and keywords get the nearest known one suggested.
#include <string>
#include <vector>

#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

struct Found {
  int line, col;
  std::string phrase;
};

// Every error of the run (the first and its `more`), checked against `want` in order.
void expect_errors(const std::string& src, const std::vector<Found>& want) {
  Error e = error_of(src);
  std::vector<Error> all{e};
  all.insert(all.end(), e.more.begin(), e.more.end());
  ASSERT_EQ(all.size(), want.size()) << format_diagnostic(e);
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(all[i].loc.line, want[i].line) << "error " << i << ": " << all[i].message;
    EXPECT_EQ(all[i].loc.col, want[i].col) << "error " << i << ": " << all[i].message;
    EXPECT_NE(all[i].message.find(want[i].phrase), std::string::npos)
        << "error " << i << ": " << all[i].message;
  }
  EXPECT_FALSE(e.too_many);
}

std::string message_of(const std::string& src) { return error_of(src).message; }

// ---- several errors --------------------------------------------------------------------
TEST(DslRecovery, SyntaxErrorsOnSeveralLines) {
  expect_errors("model m\n"
                "  state x\n"
                "  stat y\n"            // 3: unknown keyword
                "  der x = -x +\n"      // 4: expression cut short
                "  let a = (1, 2\n"     // 5: ',' where ')' belongs
                "  let b = 2 ; 3\n"     // 6: stray ';' (lexer)
                "end\n",
                {{3, 3, "found 'stat'; did you mean 'state'?"},
                 {4, 15, "expected an expression, found end of line"},
                 {5, 13, "expected ')'"},
                 {6, 13, "unexpected ';'"}});
}

TEST(DslRecovery, LexerAndParserErrorsInTextOrder) {
  // The lexer reads the whole file before the parser starts; the report is in line order.
  expect_errors("model m\n  state x\n  der x = \n  let a = 2 $ 3\nend\n",
                {{3, 11, "expected an expression"}, {4, 13, "unexpected character '$'"}});
}

TEST(DslRecovery, BrokenLoopHeaderKeepsItsBodyAndEnd) {
  // The body and `end` of the broken `for` are skipped with it, so the model's `end`
  // still closes the model and the second model is read normally.
  expect_errors("model m\n"
                "  state x[2]\n"
                "  for i in 0..\n"
                "    der x[i] = -x[i]\n"
                "  end\n"
                "end\n"
                "model n\n"
                "  state y\n"
                "  der y = * y\n"
                "end\n",
                {{3, 15, "expected an expression"}, {9, 11, "expected an expression, found '*'"}});
}

TEST(DslRecovery, StraysAtTheTopLevelAreOneError) {
  expect_errors("state x\nder x = 1\nmodel m\n  state x\n  der x = -x\nend\nmodle n\nend\n",
                {{1, 1, "expected 'model' at the top level, found 'state'"},
                 {7, 1, "found 'modle'; did you mean 'model'?"}});
}

TEST(DslRecovery, ErrorsInAnIncludedFileAndInTheIncluder) {
  std::string dir = temp_dir("recovery_include");
  write_file(dir + "/part.rti", "  der x = ) \n  let q = 1 +\n");
  write_file(dir + "/main.rti",
             "model m\n  state x\n  include \"part.rti\"\n  let a = 2 +\n  let b = 1\nend\n");
  try {
    parse_file(dir + "/main.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    ASSERT_EQ(e.more.size(), 2u) << format_diagnostic(e);
    // in the order of the text: the included file stands at line 3 of main.rti
    EXPECT_EQ(to_string(e.loc), dir + "/part.rti:1:11");
    EXPECT_EQ(to_string(e.more[0].loc), dir + "/part.rti:2:14");
    EXPECT_EQ(to_string(e.more[1].loc), dir + "/main.rti:4:14");
    EXPECT_EQ(e.source_line, "  der x = ) ");  // each error shows its own line
    EXPECT_EQ(e.more[1].source_line, "  let a = 2 +");
  }
}

TEST(DslRecovery, ElaborationGoesOnAfterAnError) {
  expect_errors("model m\n"
                "  state theta, omega, z\n"
                "  control u\n"
                "  let a = sinn(theta)\n"            // 4
                "  der theta = omega + a\n"          // uses a: not reported again
                "  der omega = -sin(thetaa) + u\n"   // 6
                "  let c = omegaa * 2\n"             // 7
                "  output y = c + a\n"               // uses c and a: not reported
                "end\n",
                {{4, 11, "unknown function 'sinn'; did you mean 'sin'?"},
                 {6, 20, "unknown name 'thetaa'; did you mean 'theta'?"},
                 {7, 11, "unknown name 'omegaa'; did you mean 'omega'?"},
                 {2, 23, "state z has no der equation"}});
}

TEST(DslRecovery, FailedDeclarationsAndLoopsAreNotReportedAgain) {
  // A failed vector declaration: its ders and uses stay quiet. A loop that fails
  // half-way: the vector it was building stays quiet too, and a later loop may reuse
  // its loop-local names.
  expect_errors("model m\n"
                "  const n = 3\n"
                "  state x[n + q]\n"                       // 3: q unknown
                "  state v[3]\n"
                "  for i in 0..2\n"
                "    let w[i] = v[i] / (i - 1) * x[0]\n"   // x failed: quiet
                "    der v[i] = w[i]\n"
                "  end\n"
                "  for i in 0..2\n"
                "    let t = v[i]\n"
                "    der v[i] = 1 / 0\n"                   // 11: division by zero
                "  end\n"
                "  for j in 0..1\n"
                "    let t = v[j] + dummy\n"               // 14: dummy unknown
                "  end\n"
                "end\n",
                {{3, 15, "unknown name 'q'"}, {11, 18, "division by zero"},
                 {14, 20, "unknown name 'dummy'"}});
}

TEST(DslRecovery, EveryStateWithoutDerIsReported) {
  expect_errors("model m\n  state a, b\n  state c[2]\n  der b = 1\nend\n",
                {{2, 9, "state a has no der"}, {3, 9, "state c[0] has no der"},
                 {3, 9, "state c[1] has no der"}});
}

TEST(DslRecovery, ErrorsInSeveralModels) {
  expect_errors("model m\n  state x\n  der x = y\nend\nmodel n\n  state z\n  der z = w\nend\n",
                {{3, 11, "unknown name 'y'"}, {7, 11, "unknown name 'w'"}});
}

TEST(DslRecovery, FirstErrorOfEachOcpBlock) {
  expect_errors("model m\n  state x\n  control u\n  der x = u\nend\n"
                "ocp a of m\n  horizon 10 intervals over 1.0\n  minimize lsq [x, u] weight diag(1, 1)\n"
                "  bound u in [-1, 1] sofft\nend\n"                       // 9: unknown word
                "ocp b of mm\n  horizon 10 intervals over 1.0\nend\n"      // 11: unknown model
                "ocp c of m\n  horizon 10 intervals over 1.0\n  minimize lsq [x, u] weight diag(1, 1)\nend\n",
                {{9, 22, "expected 'soft'"}, {11, 10, "unknown model 'mm'"}});
}

// ---- the cap ---------------------------------------------------------------------------
std::string with_unknown_functions(int n) {
  std::string src = "model m\n  state x\n  der x = -x\n";
  for (int i = 0; i < n; ++i) src += "  let a" + std::to_string(i) + " = f" + std::to_string(i) + "(x)\n";
  return src + "end\n";
}

TEST(DslRecovery, TwentyErrorsAreAllReported) {
  Error e = error_of(with_unknown_functions(20));
  EXPECT_EQ(e.more.size(), 19u);
  EXPECT_FALSE(e.too_many);
  EXPECT_EQ(e.more.back().loc.line, 23);
  EXPECT_EQ(format_diagnostic(e).find("too many errors"), std::string::npos);
}

TEST(DslRecovery, MoreThanTwentyStopsWithTooManyErrors) {
  Error e = error_of(with_unknown_functions(50));
  ASSERT_EQ(e.more.size(), 19u);
  EXPECT_TRUE(e.too_many);
  EXPECT_EQ(e.loc.line, 4);
  EXPECT_EQ(e.more.back().loc.line, 23);  // the 20th, f19
  std::string text = format_diagnostic(e);
  int count = 0;
  for (std::size_t p = text.find(": error: unknown function"); p != std::string::npos;
       p = text.find(": error: unknown function", p + 1))
    ++count;
  EXPECT_EQ(count, 20);
  const std::string last = "t.rti: error: too many errors; stopped after the first 20\n";
  ASSERT_GE(text.size(), last.size());
  EXPECT_EQ(text.substr(text.size() - last.size()), last);
}

TEST(DslRecovery, TooManySyntaxErrors) {
  std::string src = "model m\n  state x\n";
  for (int i = 0; i < 40; ++i) src += "  der x = @\n";
  Error e = error_of(src + "end\n");
  EXPECT_EQ(e.more.size(), 19u);
  EXPECT_TRUE(e.too_many);
}

TEST(DslRecovery, EachErrorHasItsCaretLine) {
  Error e = error_of("model m\n  state x\n  der x = sinn(x)\n  let a = x * 2 * bb\nend\n");
  EXPECT_EQ(format_diagnostic(e),
            "t.rti:3:11: error: unknown function 'sinn'; did you mean 'sin'?\n"
            "  der x = sinn(x)\n"
            "          ^\n"
            "t.rti:4:19: error: unknown name 'bb'\n"
            "  let a = x * 2 * bb\n"
            "                  ^\n");
}

// ---- suggestions -----------------------------------------------------------------------
TEST(DslSuggestions, Functions) {
  EXPECT_NE(message_of(model("  der x = sinn(x)\n")).find("did you mean 'sin'?"), std::string::npos);
  EXPECT_NE(message_of(model("  der x = sqr(x)\n")).find("did you mean 'sqrt'?"), std::string::npos);
  EXPECT_NE(message_of(model("  der x = atn2(x, 1)\n")).find("did you mean 'atan2'?"), std::string::npos);
  // a function, not a variable of the same spelling
  EXPECT_NE(message_of(model("  let cost = 1\n  der x = cosh(x)\n")).find("did you mean 'cos'?"),
            std::string::npos);
  // user functions, and inside a def body
  EXPECT_NE(message_of(model("  def friction(v) = v^2\n  der x = -fricton(x)\n")).find("did you mean 'friction'?"),
            std::string::npos);
  EXPECT_NE(message_of(model("  def f(v) = expp(v)\n  der x = f(x)\n")).find("did you mean 'exp'?"),
            std::string::npos);
}

TEST(DslSuggestions, Names) {
  EXPECT_NE(message_of("model m\n  state theta\n  der theta = -thetaa\nend\n").find("did you mean 'theta'?"),
            std::string::npos);
  EXPECT_NE(message_of(model("  const gravity = 9.81\n  der x = -gravty\n")).find("did you mean 'gravity'?"),
            std::string::npos);
}

TEST(DslSuggestions, Keywords) {
  EXPECT_NE(message_of(model("  contrl u\n  der x = -x\n")).find("did you mean 'control'?"), std::string::npos);
  EXPECT_NE(message_of(model("  outptu y = x\n  der x = -x\n")).find("did you mean 'output'?"), std::string::npos);
  EXPECT_NE(message_of("modell m\n  state x\n  der x = -x\nend\n").find("did you mean 'model'?"),
            std::string::npos);
}

TEST(DslSuggestions, NothingCloseNothingSuggested) {
  // more than two edits away, and names too short to be told from a typo
  EXPECT_EQ(message_of(model("  der x = frobnicate(x)\n")).find("did you mean"), std::string::npos);
  EXPECT_EQ(message_of("model m\n  state theta\n  der theta = -zzzzta\nend\n").find("did you mean"),
            std::string::npos);
  EXPECT_EQ(message_of(model("  der x = q\n")).find("did you mean"), std::string::npos);
  EXPECT_EQ(message_of(model("  xx y\n  der x = -x\n")).find("did you mean"), std::string::npos);
}

}  // namespace
}  // namespace rtigen::dsl::test
