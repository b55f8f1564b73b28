// rtigen-qp end to end: exit 0 solved, 1 not solved (infeasible), 2 malformed/unreadable.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "mm_reader.hpp"

namespace {

std::string tmp(const std::string& name) { return std::string(RTIGEN_BINARY_DIR) + "/qp_cli_" + name; }

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// The outputs go beside the input (ctest runs these tests as parallel processes, so a
// shared output file would be overwritten under a reader).
int run(const std::string& file, std::string* out, std::string* err) {
  const std::string o_path = file + ".out", e_path = file + ".err";
  std::string cmd = std::string(RTIGEN_QP_EXE) + " " + file + " > " + o_path + " 2> " + e_path;
  int rc = std::system(cmd.c_str());
  std::ifstream o(o_path), e(e_path);
  std::stringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  *out = so.str();
  *err = se.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const char* kHs21 =
    "name HS21\nn 2\nm 1\nobjective_constant -100\noptimal_cost -9.9960000e+01\n"
    "P\n0.02 0\n0 2\nq\n0 0\nA\n10 -1\nl\n10\nu\ninf\nlb\n2 -50\nub\n50 50\n";

TEST(RtigenQpCli, SolvedExitsZero) {
  write(tmp("hs21.qp"), kHs21);
  std::string out, err;
  EXPECT_EQ(run(tmp("hs21.qp"), &out, &err), 0) << err;
  EXPECT_NE(out.find("\"status\":\"solved\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"objective\":-99.96"), std::string::npos) << out;
  EXPECT_NE(out.find("\"kkt\""), std::string::npos);
  EXPECT_NE(out.find("\"solver\":\"active_set\""), std::string::npos);
}

TEST(RtigenQpCli, InfeasibleExitsOne) {
  // x1 + x2 >= 3 with 0 <= x <= 1
  write(tmp("infeasible.qp"),
        "name INF\nn 2\nm 1\nobjective_constant 0\nP\n1 0\n0 1\nq\n0 0\nA\n1 1\nl\n3\nu\ninf\n"
        "lb\n0 0\nub\n1 1\n");
  std::string out, err;
  EXPECT_EQ(run(tmp("infeasible.qp"), &out, &err), 1) << out << err;
  EXPECT_NE(out.find("\"status\":\"infeasible\""), std::string::npos) << out;
}

TEST(RtigenQpCli, MalformedExitsTwoWithLine) {
  std::string bad = kHs21;
  bad.replace(bad.find("10 -1"), 5, "10 x1");  // line 12
  write(tmp("bad.qp"), bad);
  std::string out, err;
  EXPECT_EQ(run(tmp("bad.qp"), &out, &err), 2);
  EXPECT_NE(err.find("bad.qp:12:"), std::string::npos) << err;

  std::string shortrow = kHs21;
  shortrow.replace(shortrow.find("0 2\n"), 4, "0\n");  // line 8: one number in a row of P
  write(tmp("short.qp"), shortrow);
  EXPECT_EQ(run(tmp("short.qp"), &out, &err), 2);
  EXPECT_NE(err.find("short.qp:8:"), std::string::npos) << err;

  write(tmp("trunc.qp"), std::string(kHs21).substr(0, 60));
  EXPECT_EQ(run(tmp("trunc.qp"), &out, &err), 2);
  EXPECT_FALSE(err.empty());

  write(tmp("empty.qp"), "");
  EXPECT_EQ(run(tmp("empty.qp"), &out, &err), 2);

  EXPECT_EQ(run(tmp("does_not_exist.qp"), &out, &err), 2);
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

TEST(MarosMeszarosReader, RejectsGarbageWithoutThrowingOther) {
  const char* cases[] = {"n -1\nm 0\n", "n 2\nm 1\nP\n1 0\n0 1\nP\n", "n 2\nm 0\nP\n1 nan\n0 1\n",
                         "n 1e9\nm 1\nP\n", "name x\nn 2\nm 0\nq\n1 2\n", "\xff\xfe\x00garbage"};
  for (const char* c : cases) EXPECT_THROW(rtigen::qp::parse_maros_meszaros(c), rtigen::qp::ParseError) << c;
}

// A name that is not UTF-8 is taken as bytes: the problem is solved and the output is
// valid JSON, the bad byte replaced by U+FFFD (before, dump() threw type_error.316).
TEST(RtigenQpCli, NonUtf8NameIsSolvedWithValidJson) {
  std::string text = kHs21;
  text.replace(text.find("HS21"), 4, "HS\xff" "21");
  write(tmp("latin.qp"), text);
  std::string out, err;
  ASSERT_EQ(run(tmp("latin.qp"), &out, &err), 0) << err;
  nlohmann::json j = nlohmann::json::parse(out);  // throws on invalid UTF-8
  EXPECT_EQ(j["name"], "HS\xef\xbf\xbd" "21");
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NEAR(j["objective"].get<double>(), -99.96, 1e-6);
  EXPECT_TRUE(err.empty()) << err;
}

// Every malformed file is reported as FILE:LINE: what, on the line that is wrong.
TEST(MarosMeszarosReader, EveryErrorNamesItsLine) {
  struct Case {
    const char* text;
    int line;
    const char* what;
  };
  const Case cases[] = {
      {"n 0\nm 0\nP\n", 1, "n must be at least 1"},
      {"m 0\nn 8000\nP\n", 2, "too large"},
      {"n 2\nm 0\nP\n1 2\n3 1\nq\n0 0\nlb\n0 0\nub\n1 1\n", 5, "not symmetric"},
      {"n 2\nm 0\nP\n1 0\n", 4, "unexpected end of file in block P"},
      {"n 2\nm 0\nP\n1 0\n0 1\nq\n0 0\nlb\n0 0\n", 9, "missing block ub"},
      {"n 2\nm 0\nfoo\n", 3, "unknown block 'foo'"},
      {"n 2\nm 0\nwhat 3\n", 3, "unknown key 'what'"},
      {"name a b\n", 1, "expected 'key value'"},
      {"n 2\nm 1\nP\n1 0\n0 1\nA\n1 inf\n", 7, "infinite entry"},
      {"n 2\n\n\nm 1e400\n", 4, "bad size"},
  };
  for (const Case& c : cases) {
    try {
      rtigen::qp::parse_maros_meszaros(c.text, "f.qp");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const rtigen::qp::ParseError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      const std::string prefix = "f.qp:" + std::to_string(c.line) + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
}

// Sizes the header claims but the file does not hold are refused before any memory is
// taken for them: a 20-byte file cannot ask for 400 MB.
TEST(MarosMeszarosReader, ClaimedSizesDoNotAllocate) {
  EXPECT_THROW(rtigen::qp::parse_maros_meszaros("n 7000\nm 0\nP\n1\n"), rtigen::qp::ParseError);
}

}  // namespace
