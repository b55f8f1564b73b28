// Hostile and broken files: binary data, bad encodings, absurd sizes and nesting, and
// include problems. Each must be a located error, never a crash, hang or overflow.
#include <string>

#include "dsl_test_util.hpp"

namespace rtigen::dsl::test {
namespace {

TEST(DslLimits, NulByte) {
  std::string src = model("  der x = 1\n");
  src.insert(src.find("der") + 2, 1, '\0');  // line 3, column 5
  EXPECT_DSL_ERROR(src, 3, 5, "NUL byte");
}
TEST(DslLimits, InvalidUtf8ColumnInCodePoints) {
  // "# éé" is 4 code points (6 bytes); the bad byte is the fifth character.
  EXPECT_DSL_ERROR(model("# \xc3\xa9\xc3\xa9\xff\n"), 3, 5, "invalid UTF-8");
}
TEST(DslLimits, OverlongUtf8) {
  EXPECT_DSL_ERROR("model m \xc0\xaf\n", 1, 9, "invalid UTF-8");
}
TEST(DslLimits, DeepParentheses) {
  std::string deep(100000, '(');
  EXPECT_DSL_ERROR(model("  der x = " + deep.substr(0, 5000) + "\n"), 3, 211, "nesting is too deep");
}
TEST(DslLimits, DeepUnaryMinus) {
  EXPECT_DSL_ERROR(model("  der x = " + std::string(5000, '-') + "x\n"), 3, 210, "nesting is too deep");
}
TEST(DslLimits, DeepPowerChain) {
  std::string chain;
  for (int i = 0; i < 1000; ++i) chain += "x^";
  EXPECT_DSL_ERROR(model("  der x = " + chain + "x\n"), 3, 410, "nesting is too deep");
}
TEST(DslLimits, DeepLoops) {
  std::string body;
  for (int i = 0; i < 250; ++i) body += "for i" + std::to_string(i) + " in 0..0\n";
  // Loop 200 (line 203) opens level 201 while its range "0..0" (column 13) is parsed.
  EXPECT_DSL_ERROR(model(body), 203, 13, "nesting is too deep");
}
TEST(DslLimits, LongLine) {
  EXPECT_DSL_ERROR(model("  der x = 1 " + std::string(20000, ' ') + "\n"), 3, 10001, "line is too long");
}
TEST(DslLimits, FileTooLarge) {
  std::string src = model("  der x = 1\n");
  for (int i = 0; i < 20000; ++i) src += "# padding padding padding padding padding padding padding\n";
  EXPECT_DSL_ERROR(src, 1, 1, "too large");
}
TEST(DslLimits, ExponentialFunctionExpansion) {
  // Every level doubles the distinct expressions: the elaboration budget stops it.
  std::string body = "  def f0(a) = sin(a)\n";
  for (int i = 1; i < 40; ++i)
    body += "  def f" + std::to_string(i) + "(a) = f" + std::to_string(i - 1) + "(sin(a)) + f" +
            std::to_string(i - 1) + "(cos(a))\n";
  body += "  der x = f39(x)\n";
  Error e = error_of(model(body));
  EXPECT_NE(e.message.find("model is too large"), std::string::npos) << e.message;
}
TEST(DslLimits, RepeatedCallsAreExpandedOnce) {
  // Same arguments: memoised, so 2^60 calls cost 60 expansions.
  std::string body = "  def f0(a) = sin(a)\n";
  for (int i = 1; i < 60; ++i)
    body += "  def f" + std::to_string(i) + "(a) = f" + std::to_string(i - 1) + "(a) + f" +
            std::to_string(i - 1) + "(a)\n";
  body += "  der x = f59(x)\n";
  Program p = parse_string(model(body), "t.rti");
  EXPECT_EQ(p.models[0].nx(), 1);
}

TEST(DslLimits, BinaryFileOnDisk) {
  std::string dir = temp_dir("binary");
  write_file(dir + "/b.rti", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10));
  try {
    parse_file(dir + "/b.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.line, 1);
    EXPECT_EQ(e.loc.col, 8);
    EXPECT_NE(e.message.find("NUL byte"), std::string::npos);
  }
}
TEST(DslLimits, MissingTopLevelFile) {
  try {
    parse_file("/nonexistent/x.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.message.find("no such file"), std::string::npos);
  }
}
TEST(DslLimits, IncludeMissingFile) {
  std::string dir = temp_dir("missing");
  write_file(dir + "/m.rti", "model m\n  state x\n  include \"nope.rti\"\nend\n");
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.line, 3);
    EXPECT_EQ(e.loc.col, 11);
    EXPECT_NE(e.message.find("no such file"), std::string::npos);
    EXPECT_NE(format_diagnostic(e).find("  include \"nope.rti\"\n          ^\n"), std::string::npos)
        << format_diagnostic(e);
  }
}
TEST(DslLimits, IncludeCycle) {
  std::string dir = temp_dir("cycle");
  write_file(dir + "/m.rti", "model m\n  state x\n  include \"a.rti\"\nend\n");
  write_file(dir + "/a.rti", "  der x = 1\n  include \"b.rti\"\n");
  write_file(dir + "/b.rti", "# b includes a again\ninclude \"a.rti\"\n");
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.file, dir + "/b.rti");
    EXPECT_EQ(e.loc.line, 2);
    EXPECT_EQ(e.loc.col, 9);
    EXPECT_NE(e.message.find("include cycle"), std::string::npos);
  }
}
TEST(DslLimits, SelfInclude) {
  std::string dir = temp_dir("self");
  write_file(dir + "/m.rti", "include \"m.rti\"\n");
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.line, 1);
    EXPECT_NE(e.message.find("include cycle"), std::string::npos);
  }
}
TEST(DslLimits, BlockMustEndInItsFile) {
  std::string dir = temp_dir("span");
  write_file(dir + "/m.rti", "model m\n  state x\n  include \"a.rti\"\n");
  write_file(dir + "/a.rti", "  der x = 1\nend\n");
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc.file, dir + "/a.rti");
    EXPECT_EQ(e.loc.line, 2);
    EXPECT_NE(e.message.find("same file"), std::string::npos);
  }
}
TEST(DslLimits, ErrorInsideIncludedFileShowsItsLine) {
  std::string dir = temp_dir("inner");
  write_file(dir + "/m.rti", "model m\n  state x\n  include \"a.rti\"\nend\n");
  write_file(dir + "/a.rti", "\n  der x = y\n");
  try {
    parse_file(dir + "/m.rti");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(format_diagnostic(e), dir + "/a.rti:2:11: error: unknown name 'y'\n"
                                          "  der x = y\n          ^\n");
  }
}

}  // namespace
}  // namespace rtigen::dsl::test
