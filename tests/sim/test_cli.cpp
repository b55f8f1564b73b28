// rtigen-sim's exit codes and files: 0 success, 1 criteria failed, 2 bad file/arguments.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace {

// rtigen-sim with args, in the environment `env` sets (a command prefix, or empty)
int sim_env(const std::string& env, const std::string& args) {
  std::string cmd = env + " " + RTIGEN_SIM_EXE + " " + args + " > /dev/null 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
int sim(const std::string& args) { return sim_env("", args); }
const std::string kDir = std::string(RTIGEN_BINARY_DIR) + "/sim-cli-test";
const std::string kTests = SIM_TEST_DIR;

}  // namespace

TEST(SimCli, SuccessWritesFilesAndExitsZero) {
  EXPECT_EQ(sim(kTests + "/open_loop_hanging.toml --out " + kDir + "/hang"), 0);
  std::ifstream js(kDir + "/hang/summary.json");
  ASSERT_TRUE(js.good());
  nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["success"], true);
  EXPECT_EQ(j["samples"], 50);
  EXPECT_TRUE(std::ifstream(kDir + "/hang/log.csv").good());
}

TEST(SimCli, FailedCriteriaExitOne) {
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/fall"), 1);
  std::ifstream js(kDir + "/fall/summary.json");
  nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["success"], false);
}

TEST(SimCli, OverridesSeedAndSamples) {
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/ov --seed 99 --samples 7"), 1);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(kDir + "/ov/summary.json"));
  EXPECT_EQ(j["seed"], 99);
  EXPECT_EQ(j["samples"], 7);
}

// --paced starts sample k at k * sample_time of the wall clock: 50 samples of 0.02 s take
// at least 0.98 s (the open loop's own work is microseconds); the summary says so.
TEST(SimCli, PacedRunStartsEachSampleAtItsTick) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(sim(kTests + "/open_loop_hanging.toml --out " + kDir + "/paced --paced"), 0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(wall, 49 * 0.02);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(kDir + "/paced/summary.json"));
  EXPECT_EQ(j["paced"], true);
  EXPECT_EQ(j["samples"], 50);
  EXPECT_EQ(sim(kTests + "/open_loop_hanging.toml --out " + kDir + "/unpaced"), 0);
  j = nlohmann::json::parse(std::ifstream(kDir + "/unpaced/summary.json"));
  EXPECT_EQ(j["paced"], false);
}

// Paced at more than one thread, rtigen-sim runs with OMP_WAIT_POLICY=active (it starts
// itself again with it set), so that the solvers' threads do not sleep between samples; a
// policy set by the user is kept. summary.json records the policy the run had.
TEST(SimCli, PacedRunKeepsTheThreadsSpinningUnlessTheUserChose) {
  const std::string run = kTests + "/open_loop_hanging.toml --samples 3 --paced --out " + kDir;
  EXPECT_EQ(sim_env("env -u OMP_WAIT_POLICY", run + "/spin --threads 2"), 0);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(kDir + "/spin/summary.json"))["omp_wait_policy"],
            "active");
  EXPECT_EQ(sim_env("env OMP_WAIT_POLICY=passive", run + "/kept --threads 2"), 0);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(kDir + "/kept/summary.json"))["omp_wait_policy"],
            "passive");
  EXPECT_EQ(sim_env("env -u OMP_WAIT_POLICY", run + "/one --threads 1"), 0);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(kDir + "/one/summary.json"))["omp_wait_policy"], "");
}

TEST(SimCli, BadInputExitsTwo) {
  EXPECT_EQ(sim("/nonexistent.toml --out " + kDir + "/x"), 2);
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml"), 2);                      // no --out
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/x --threads 0"), 2);
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/x --bogus"), 2);
  EXPECT_EQ(sim(kTests + "/oscillator.rti --out " + kDir + "/x"), 2);         // not TOML
  EXPECT_EQ(sim("--help"), 0);
}
