// rtigen-sim's exit codes and files: 0 success, 1 criteria failed, 2 bad file/arguments.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace {

int sim(const std::string& args) {
  std::string cmd = std::string(RTIGEN_SIM_EXE) + " " + args + " > /dev/null 2>&1";
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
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

TEST(SimCli, BadInputExitsTwo) {
  EXPECT_EQ(sim("/nonexistent.toml --out " + kDir + "/x"), 2);
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml"), 2);                      // no --out
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/x --threads 0"), 2);
  EXPECT_EQ(sim(kTests + "/open_loop_pendulum.toml --out " + kDir + "/x --bogus"), 2);
  EXPECT_EQ(sim(kTests + "/oscillator.rti --out " + kDir + "/x"), 2);         // not TOML
  EXPECT_EQ(sim("--help"), 0);
}
