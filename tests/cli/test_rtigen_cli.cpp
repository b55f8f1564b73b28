#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int status;
  std::string err;
};

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("rtigen_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

CommandResult rtigen(const std::string& args) {
  fs::path err = scratch("stderr.txt");
  std::string cmd = std::string(RTIGEN_EXE) + " " + args + " > /dev/null 2> " + err.string();
  int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(err)};
}

const std::string kModels = std::string(RTIGEN_SOURCE_DIR) + "/models/";

}  // namespace

TEST(RtigenCli, GeneratesModelIntegratorAndSolverWithAReport) {
  fs::path out = scratch("pendulum");
  ASSERT_EQ(rtigen(kModels + "pendulum.rti -o " + out.string()).status, 0);
  for (const char* f : {"pendulum_model.h", "pendulum_model.c", "pendulum_integrator.h",
                        "pendulum_integrator.c", "pendulum_swingup.h", "pendulum_swingup.c",
                        "rtigen_interface.h", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  nlohmann::json r = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(r["nx"], 4);
  EXPECT_EQ(r["nu"], 1);
  EXPECT_EQ(r["np"], 0);
  EXPECT_GT(r["models"][0]["functions"][0]["ops"].get<int>(), 0);
  EXPECT_EQ(r["solvers"][0]["name"], "pendulum_swingup");
  // gl1 (models/pendulum.rti): one stage, order 2, whatever a reader's naming habit
  EXPECT_EQ(r["solvers"][0]["integrator"], "gl1");
  EXPECT_EQ(r["solvers"][0]["integrator_stages"], 1);
  EXPECT_EQ(r["solvers"][0]["integrator_order"], 2);
  // Every C file compiles with the strict flags.
  for (const char* f : {"pendulum_model.c", "pendulum_integrator.c", "pendulum_swingup.c"}) {
    std::string cmd = "gcc -std=c89 -pedantic-errors -Wall -Wextra -Werror -c " + (out / f).string() +
                      " -o " + (out / "x.o").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << f;
  }
}

TEST(RtigenCli, OutputIsDeterministic) {
  fs::path a = scratch("det_a"), b = scratch("det_b");
  ASSERT_EQ(rtigen(kModels + "vehicle_nmpc.rti -q -o " + a.string()).status, 0);
  ASSERT_EQ(rtigen(kModels + "vehicle_nmpc.rti -q -o " + b.string()).status, 0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    EXPECT_EQ(slurp(e.path()), slurp(b / e.path().filename())) << e.path().filename();
    ++files;
  }
  EXPECT_GT(files, 5);
}

TEST(RtigenCli, ModelErrorGivesLocatedDiagnosticExit2AndNoOutput) {
  fs::path bad = scratch("bad.rti");
  std::ofstream(bad) << "model m\n  state x\n  der x = y + 1\nend\n";
  fs::path out = scratch("bad_out");
  CommandResult r = rtigen(bad.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.rti:3:11: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("^"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RtigenCli, EveryErrorOfAFileInOneRunStillExit2AndNoOutput) {
  fs::path bad = scratch("bad2.rti");
  std::ofstream(bad) << "model m\n  state theta\n  der theta = sinn(theta)\n  let a = thetaa\nend\n";
  fs::path out = scratch("bad2_out");
  CommandResult r = rtigen(bad.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad2.rti:3:15: error: unknown function 'sinn'; did you mean 'sin'?"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad2.rti:4:11: error: unknown name 'thetaa'; did you mean 'theta'?"),
            std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RtigenCli, UsageErrorsExit2AndHelpExits0) {
  EXPECT_EQ(rtigen("").status, 2);
  EXPECT_EQ(rtigen(kModels + "pendulum.rti").status, 2);  // no -o
  EXPECT_EQ(rtigen(kModels + "pendulum.rti -o /tmp/x --steps 0").status, 2);
  EXPECT_EQ(rtigen(kModels + "pendulum.rti -o /tmp/x --integrator euler").status, 2);
  EXPECT_EQ(rtigen("--help").status, 0);
  CommandResult d = rtigen(kModels + "chain.rti -o " + scratch("chain").string() + " -D nope=3");
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("nope"), std::string::npos) << d.err;
  EXPECT_EQ(rtigen(kModels + "chain.rti -o " + scratch("chain").string() + " -D n_masses=abc").status, 2);
  EXPECT_EQ(rtigen("/nonexistent/model.rti -o " + scratch("none").string()).status, 2);
}

TEST(RtigenCli, OverrideChangesTheModelSize) {
  fs::path out = scratch("chain7");
  ASSERT_EQ(rtigen(kModels + "chain.rti -D n_masses=7 -o " + out.string()).status, 0);
  nlohmann::json r = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(r["models"][0]["nx"], 6 * 7 - 3);
}
