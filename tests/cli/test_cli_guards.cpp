// The generator's guard rails as a user meets them: each solver's memory in the report
// and on the console, a solver over --max-memory refused at the statement that drives
// its size (before any file is written), and the declared ranges of a model file
// checked by the generated C (set_params, feedback's plausibility) end to end.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_util.hpp"

namespace fs = std::filesystem;
using rtigen_cli_test::slurp;

namespace {

struct Result {
  int status;
  std::string out, err;
};

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("rtigen_guards_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

Result run(const std::string& cmd) {
  fs::path out = scratch("stdout.txt"), err = scratch("stderr.txt");
  int rc = std::system((cmd + " > " + out.string() + " 2> " + err.string()).c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

Result rtigen(const std::string& args) { return run(std::string(RTIGEN_EXE) + " " + args); }

const std::string kModels = std::string(RTIGEN_SOURCE_DIR) + "/models/";

// models/pendulum.rti with its horizon and integrator lines replaced.
fs::path pendulum(const std::string& name, int N, int steps) {
  std::string text = slurp(kModels + "pendulum.rti");
  text = std::regex_replace(text, std::regex("horizon 40 intervals"),
                            "horizon " + std::to_string(N) + " intervals");
  text = std::regex_replace(text, std::regex("integrator gl1 steps 2"),
                            "integrator gl1 steps " + std::to_string(steps));
  fs::path p = scratch(name + ".rti");
  std::ofstream(p) << text;
  return p;
}

// The line:col of `needle` in file `p` ("" if absent), as the diagnostics count them.
std::string where(const fs::path& p, const std::string& needle) {
  std::ifstream f(p);
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    const size_t c = line.find(needle);
    if (c != std::string::npos) return std::to_string(n) + ":" + std::to_string(c + 1);
  }
  return "";
}

}  // namespace

TEST(CliGuards, TheReportAndTheConsoleStateEachSolversMemory) {
  fs::path out = scratch("cart");
  Result r = rtigen(kModels + "cart_friction.rti -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json rep = nlohmann::json::parse(slurp(out / "report.json"));
  ASSERT_EQ(rep["solvers"].size(), 3u);
  for (const auto& s : rep["solvers"]) {
    const long bytes = s["memory_bytes"].get<long>();
    // the figure is the struct on a 64-bit host in the solver's precision, as laid out
    EXPECT_EQ(bytes, s["memory"]["bytes"]["lp64"].get<long>()) << s["name"];
    EXPECT_GT(bytes, 1000);
    EXPECT_NE(r.out.find("solver " + s["name"].get<std::string>() + " ("), std::string::npos);
  }
  EXPECT_NE(r.out.find(", memory "), std::string::npos) << r.out;
  // the header's <P>_MEMORY_BYTES says the same for lp64 double
  const std::string h = slurp(out / "cart_nmpc.h");
  EXPECT_NE(h.find(std::to_string(rep["solvers"][0]["memory_bytes"].get<long>()) + "UL"),
            std::string::npos);
}

TEST(CliGuards, AHugeHorizonFailsFastAtTheHorizonLineAndWritesNothing) {
  fs::path m = pendulum("p10k", 10000, 2), out = scratch("p10k_out");
  const auto t0 = std::chrono::steady_clock::now();
  Result r = rtigen(m.string() + " -o " + out.string());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(s, 30.0);  // (0.2 s of CPU here; the machine may be loaded)
  EXPECT_NE(r.err.find(m.filename().string() + ":" + where(m, "10000") +
                       ": error: solver 'pendulum_swingup' takes "),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("GiB of RAM"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the limit of 64 MiB (rtigen --max-memory)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the horizon's 10000 intervals drive it"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("horizon 10000 intervals over"), std::string::npos) << r.err;  // the line
  EXPECT_FALSE(fs::exists(out));
  // the largest horizon it names fits, one more does not
  std::smatch most;
  ASSERT_TRUE(std::regex_search(r.err, most, std::regex("at most ([0-9]+) intervals fit"))) << r.err;
  const int n = std::stoi(most[1]);
  EXPECT_GT(n, 40);
  EXPECT_LT(n, 10000);
  EXPECT_EQ(rtigen(pendulum("pn", n, 2).string() + " -q -o " + scratch("pn_out").string()).status, 0);
  EXPECT_EQ(rtigen(pendulum("pn1", n + 1, 2).string() + " -q -o " + scratch("pn1_out").string()).status, 2);
}

TEST(CliGuards, TheLimitIsAnOptionAndStepsCanDriveTheSize) {
  fs::path m = pendulum("psteps", 100, 1000);
  // 100 intervals x 1000 steps: the integrators' stage memory dominates
  const fs::path ok = scratch("ps_ok");
  Result big = rtigen(m.string() + " -q -o " + ok.string());
  ASSERT_EQ(big.status, 0) << big.err;
  const long bytes =
      nlohmann::json::parse(slurp(ok / "report.json"))["solvers"][0]["memory_bytes"];
  Result r = rtigen(m.string() + " -q --max-memory " + std::to_string(bytes - 1) + " -o " +
                 scratch("ps_out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(m.filename().string() + ":" + where(m, "1000") + ": error:"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the integrator's 1000 steps per interval drive it"), std::string::npos) << r.err;
  std::smatch most;
  ASSERT_TRUE(std::regex_search(r.err, most, std::regex("at most ([0-9]+) steps fit"))) << r.err;
  EXPECT_EQ(std::stoi(most[1]), 999);
  // exactly at the limit is allowed; suffixes are powers of 1024; 0 lifts the limit
  EXPECT_EQ(rtigen(m.string() + " -q --max-memory " + std::to_string(bytes) + " -o " +
                   scratch("ps_eq").string()).status, 0);
  EXPECT_EQ(rtigen(pendulum("p10k2", 10000, 1).string() + " -q --max-memory 1k -o " +
                   scratch("k").string()).status, 2);
  EXPECT_EQ(rtigen(kModels + "pendulum.rti -q --max-memory 1M -o " + scratch("m1").string()).status, 0);
  Result tiny = rtigen(kModels + "pendulum.rti -q --max-memory 100k -o " + scratch("m0").string());
  EXPECT_EQ(tiny.status, 2);
  EXPECT_NE(tiny.err.find("over the limit of 100 KiB"), std::string::npos) << tiny.err;
}

TEST(CliGuards, ABadMaxMemoryIsAUsageError) {
  for (const char* bad : {"64X", "-5", "M", "1.5M", "99999999999999999999"}) {
    Result r = rtigen(kModels + "pendulum.rti -q --max-memory " + std::string(bad) + " -o " +
                   scratch("bad").string());
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_NE(r.err.find("--max-memory expects a byte count"), std::string::npos) << r.err;
  }
}

// A model with declared ranges, an NMPC and an MHE of it, and a C program that calls the
// generated setters and feedback at and beyond the ranges' ends.
TEST(CliGuards, DeclaredRangesAreCheckedByTheGeneratedC) {
  fs::path dir = scratch("ranges");
  fs::create_directories(dir);
  std::ofstream(dir / "r.rti")
      << "model r\n  state x in [-10, 10], v\n  control u\n  param k in [0.5, 2], c\n"
         "  der x = v\n  der v = -k*x - c*v + u\nend\n"
         "ocp rn of r\n  horizon 10 intervals over 1\n  minimize lsq [x, v, u]\n"
         "  terminal lsq [x, v]\n  bound u in [-5, 5]\n  bound v in [-1, 1]\nend\n"
         "mhe re of r\n  horizon 5 intervals over 0.5\n  measure x sigma 0.1\n"
         "  measure u sigma 1\n  arrival prior [0, 0] sigma [1, 1] process [1, 1]\nend\n";
  std::ofstream(dir / "main.c")
      << "#include <stdio.h>\n#include \"rn.h\"\n#include \"re.h\"\n"
         "static rn_solver n;\nstatic re_solver e;\n"
         "int main(void)\n{\n"
         "  double p[2] = {1, 0.3}, x0[2] = {0, 0}, u[1], y[1], ua[1] = {0}, xe[2];\n"
         "  int st;\n"
         "  rn_init(&n); re_init(&e);\n"
         "  printf(\"init k %g\\n\", n.p[0]);\n"
         "  printf(\"k 1 %d\\n\", rn_set_params(&n, -1, p));\n"
         "  p[0] = 2.5; st = rn_set_params(&n, -1, p);\n"
         "  printf(\"k 2.5 %d kept %g\\n\", st, n.p[0]);\n"
         "  p[0] = 0.4; printf(\"k 0.4 %d\\n\", rn_set_params(&n, 3, p));\n"
         "  p[0] = 2; p[1] = 1e6; printf(\"k 2 c 1e6 %d\\n\", rn_set_params(&n, -1, p));\n"
         "  rn_prepare(&n);\n"
         "  x0[0] = 10.5; printf(\"x 10.5 %d\\n\", rn_feedback(&n, x0, u));\n"
         "  x0[0] = 9.5; printf(\"x 9.5 %d\\n\", rn_feedback(&n, x0, u));\n"
         "  rn_shift(&n); rn_prepare(&n);\n"
         "  x0[0] = 0; x0[1] = -21.5; printf(\"v -21.5 %d\\n\", rn_feedback(&n, x0, u));\n"
         "  x0[1] = -20.5; st = rn_feedback(&n, x0, u);\n"
         "  printf(\"v -20.5 %d\\n\", st);\n"
         "  re_prepare(&e);\n"
         "  y[0] = -10.5; printf(\"y -10.5 %d\\n\", re_feedback(&e, y, ua, xe));\n"
         "  re_shift(&e); re_prepare(&e); /* the refused entry's feedback took its step */\n"
         "  y[0] = 0.5; printf(\"y 0.5 %d\\n\", re_feedback(&e, y, ua, xe));\n"
         "  return 0;\n}\n";
  Result g = rtigen((dir / "r.rti").string() + " -q -o " + (dir / "gen").string());
  ASSERT_EQ(g.status, 0) << g.err;
  Result c = run("gcc -std=c89 -pedantic-errors -Wall -Wextra -Werror -I " + (dir / "gen").string() +
              " " + (dir / "main.c").string() + " " + (dir / "gen" / "rn.c").string() + " " +
              (dir / "gen" / "re.c").string() + " -lm -o " + (dir / "main").string());
  ASSERT_EQ(c.status, 0) << c.err;
  Result r = run((dir / "main").string());
  ASSERT_EQ(r.status, 0);
  const char* expected[] = {
      "init k 0.5\n",         // 0 clamped into k's range
      "k 1 0\n",              // SOLVED
      "k 2.5 5 kept 1\n",     // BAD_ARGUMENT, the previous value kept
      "k 0.4 5\n",            // (one stage alike)
      "k 2 c 1e6 0\n",        // c has no range: any finite value
      "x 10.5 7\n",           // x beyond its declared range: IMPLAUSIBLE_INPUT
      "x 9.5 0\n",            // inside: solved
      "v -21.5 7\n",          // v's hard bound [-1, 1] widened by 10 times its width 2
      "y -10.5 7\n",          // the MHE's measurement of x: x's range
      "y 0.5 0\n"};
  for (const char* want : expected) EXPECT_NE(r.out.find(want), std::string::npos) << want << r.out;
  // v = -20.5 is within [-21, 21]: not refused as implausible
  EXPECT_NE(r.out.find("v -20.5 "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("v -20.5 7\n"), std::string::npos) << r.out;
  // the header lists both ranges with the line they come from
  const std::string h = slurp(dir / "gen" / "rn.h");
  EXPECT_NE(h.find("p[0] k in [0.5, 2]  (model/r.rti:4)"), std::string::npos) << h;
  EXPECT_NE(h.find("x[0] x in [-10, 10]  (declared, model/r.rti:2)"), std::string::npos);
  EXPECT_NE(h.find("x[1] v in [-21, 21]  (its hard bounds widened)"), std::string::npos);
}
