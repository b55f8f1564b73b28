// rtigen-sim as a batch job: --no-timing runs equal byte for byte at any thread count,
// --set on the command line, a killed run leaves no finished-looking folder, --progress,
// --plot.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(RTIGEN_BINARY_DIR) + "/sim-batch-test";
// The paper's scenario, cut short by --samples: it ends before an obstacle is reached, so
// the criteria fail (exit 1) but the run is complete.
const std::string kIcy = std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml";

int sim(const std::string& args, const std::string& err = "/dev/null") {
  std::string cmd = std::string(RTIGEN_SIM_EXE) + " " + args + " > /dev/null 2> " + err;
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Everything in `parent`, hidden entries included.
std::vector<std::string> entries(const std::string& parent) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(parent)) out.push_back(e.path().filename().string());
  return out;
}

// rtigen-sim started with `args` (and --progress 5); once it has reported `lines` progress
// lines on stderr it gets `sig`. Returns its wait status.
int kill_after_progress(const std::string& args, int lines, int sig) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  pid_t pid = fork();
  if (pid == 0) {
    dup2(fd[1], STDERR_FILENO);
    close(fd[0]);
    std::string cmd = std::string("exec ") + RTIGEN_SIM_EXE + " " + args + " --progress 5 -q";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fd[1]);
  FILE* err = fdopen(fd[0], "r");
  char buf[512];
  int seen = 0;
  while (seen < lines && std::fgets(buf, sizeof buf, err))
    if (std::string(buf).find("rtigen-sim: icy_obstacles sample") == 0) ++seen;
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  std::fclose(err);
  return seen == lines ? status : -1;
}

}  // namespace

// A run is a function of scenario, seed and options: byte-equal files at 1 and 2 threads.
TEST(SimBatch, NoTimingRunsAreByteEqualAtAnyThreadCount) {
  const std::string run = kIcy + " --samples 40 --no-timing -q --seed 3 --out " + kDir;
  ASSERT_EQ(sim(run + "/t1 --threads 1"), 1);
  ASSERT_EQ(sim(run + "/t2 --threads 2"), 1);
  for (const char* f : {"log.csv", "summary.json", "scenario.toml"}) {
    EXPECT_FALSE(slurp(kDir + "/t1/" + f).empty()) << f;
    EXPECT_EQ(slurp(kDir + "/t1/" + f), slurp(kDir + "/t2/" + f)) << f;
  }
  EXPECT_EQ(slurp(kDir + "/t1/log.csv").find("_us"), std::string::npos);
  // with timing, the wall-clock columns are there
  ASSERT_EQ(sim(kIcy + " --samples 5 -q --out " + kDir + "/timed"), 1);
  EXPECT_NE(slurp(kDir + "/timed/log.csv").find("controller_feedback_us"), std::string::npos);
}

// --set: the run has the value (summary.json lists the overrides, scenario.toml holds the
// scenario as run); a bad one is a bad scenario (exit 2) whose message names it.
TEST(SimBatch, SetOverridesTheScenario) {
  ASSERT_EQ(sim(kIcy + " --samples 60 --no-timing -q --out " + kDir + "/wide "
                "--set obstacle[0].width=2.5 --set 'param_profile[0].value[0]=0.35'"), 1);
  nlohmann::json j = nlohmann::json::parse(slurp(kDir + "/wide/summary.json"));
  EXPECT_EQ(j["overrides"], (std::vector<std::string>{"obstacle[0].width=2.5",
                                                       "param_profile[0].value[0]=0.35"}));
  EXPECT_EQ(j["metrics"]["obstacles"][0]["extent"], (std::vector<double>{-1.25, 1.25}));
  EXPECT_DOUBLE_EQ(j["metrics"]["obstacles"][0]["lower"].get<double>(), 1.25 + 0.9);
  // the friction before the jump is the estimate's truth: the log's true_mu column
  EXPECT_NE(slurp(kDir + "/wide/log.csv").find(",0.35,"), std::string::npos);
  // the scenario as run, run again, gives the same files
  ASSERT_EQ(sim(kDir + "/wide/scenario.toml --samples 60 --no-timing -q --out " + kDir + "/again"), 1);
  EXPECT_EQ(slurp(kDir + "/wide/log.csv"), slurp(kDir + "/again/log.csv"));

  const std::string err = kDir + "/set-error.txt";
  EXPECT_EQ(sim(kIcy + " --out " + kDir + "/bad --set obstacle[0].width=-1", err), 2);
  EXPECT_NE(slurp(err).find("--set obstacle[0].width=-1: [obstacle 0] width: must be >= 0"),
            std::string::npos) << slurp(err);
  EXPECT_EQ(sim(kIcy + " --out " + kDir + "/bad --set obstacle[3].width=1", err), 2);
  EXPECT_NE(slurp(err).find("obstacle has 2 entries"), std::string::npos) << slurp(err);
  EXPECT_FALSE(fs::exists(kDir + "/bad"));
}

// A run killed half-way (SIGKILL: nothing can clean up) leaves no folder under its name,
// and an earlier complete run's folder stays as it was; SIGTERM stops it cleanly (nothing
// left at all, exit 128 + 15).
TEST(SimBatch, KilledRunLeavesNothingThatLooksFinished) {
  const std::string parent = kDir + "/killed";
  fs::remove_all(parent);
  fs::create_directories(parent);
  const std::string run = kIcy + " --no-timing --out " + parent + "/run";
  int st = kill_after_progress(run, 3, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL) << st;
  EXPECT_FALSE(fs::exists(parent + "/run"));
  for (const std::string& e : entries(parent)) EXPECT_EQ(e.rfind(".run.partial-", 0), 0u) << e;

  ASSERT_EQ(sim(kIcy + " --samples 20 --no-timing -q --out " + parent + "/run"), 1);
  const std::string before = slurp(parent + "/run/summary.json");
  st = kill_after_progress(run, 3, SIGTERM);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 128 + SIGTERM) << st;
  EXPECT_EQ(slurp(parent + "/run/summary.json"), before);  // the earlier run, untouched
  for (const std::string& e : entries(parent))
    EXPECT_TRUE(e == "run" || e.rfind(".run.partial-", 0) == 0) << e;  // only the SIGKILL's
  // a complete run replaces it
  ASSERT_EQ(sim(kIcy + " --samples 30 --no-timing -q --out " + parent + "/run"), 1);
  EXPECT_EQ(nlohmann::json::parse(slurp(parent + "/run/summary.json"))["samples"], 30);
}

TEST(SimBatch, ProgressLinesEveryNSamples) {
  const std::string err = kDir + "/progress.txt";
  ASSERT_EQ(sim(kIcy + " --samples 30 -q --progress 10 --out " + kDir + "/progress", err), 1);
  std::istringstream in(slurp(err));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u) << slurp(err);
  EXPECT_EQ(lines[0].rfind("rtigen-sim: icy_obstacles sample 10/30 (33%) at ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[2].rfind("rtigen-sim: icy_obstacles sample 30/30 (100%)", 0), 0u) << lines[2];
  // not a terminal, no --progress: nothing
  ASSERT_EQ(sim(kIcy + " --samples 30 -q --out " + kDir + "/progress", err), 1);
  EXPECT_EQ(slurp(err), "");
}

// --plot: the figures are in the folder (PNG files), for a vehicle run and any other.
TEST(SimBatch, PlotWritesTheFigures) {
  const std::string png = std::string("\x89PNG", 4);
  ASSERT_EQ(sim(kIcy + " --samples 40 -q --plot --out " + kDir + "/plot"), 1);
  for (const char* f : {"figure2_trajectory.png", "figure3_errors.png"})
    EXPECT_EQ(slurp(kDir + "/plot/" + f).substr(0, 4), png) << f;
  ASSERT_EQ(sim(std::string(SIM_TEST_DIR) + "/open_loop_hanging.toml -q --plot --out " + kDir + "/plot2"), 0);
  EXPECT_EQ(slurp(kDir + "/plot2/states.png").substr(0, 4), png);
}
