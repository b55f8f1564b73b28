// Scenario files: every way a file can be wrong gives a ScenarioError naming the file, the
// line and the key, never a crash or another exception.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fake_solvers.hpp"
#include "scenario_errors.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"

using namespace rtigen::sim;

namespace {

const char* kGood = R"(
[scenario]
name = "osc"
model = "sim_oscillator"
controller = "fake_nmpc"
sample_time = 0.05
duration = 2
substeps = 4
seed = 5

[initial]
x = [1.0, 0.0]

[reference]
yref = [0.0, 0.0, 0.0]
yref_terminal = [0.0, 0.0]

[limits]
u_lower = [-inf]
u_upper = [10]

[success]
target = [0.0, 0.0]
tolerance = [0.05, 0.05]
)";

// The message of the ScenarioError that loading (and checking) `text` throws.
std::string error_of(const std::string& text) { return simtest::scenario_error_of(text, "t.toml"); }

std::string replace(std::string s, const std::string& from, const std::string& to) {
  auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST(ScenarioLoader, GoodFileParses) {
  Scenario sc = parse_scenario(kGood, "t.toml");
  EXPECT_EQ(sc.name, "osc");
  EXPECT_EQ(sc.samples(), 40);
  EXPECT_EQ(sc.substeps, 4);
  EXPECT_EQ(sc.seed, 5u);
  EXPECT_TRUE(std::isinf(sc.u_lower[0]));
  rtigen::sim::Setup st = check_scenario(sc, simtest::test_registry());
  EXPECT_NE(st.controller, nullptr);
  EXPECT_EQ(st.estimator, nullptr);
  EXPECT_EQ(st.ctrl_x_from, (std::vector<int>{0, 1}));
}

TEST(ScenarioLoader, MissingKeyNamesFileLineAndKey) {
  EXPECT_ERROR(replace(kGood, "sample_time = 0.05\n", ""), "t.toml", "[scenario] sample_time",
               "missing");
  EXPECT_ERROR(replace(kGood, "x = [1.0, 0.0]", "u = [0.0]"), "[initial] x", "missing");
  EXPECT_ERROR(replace(kGood, "[initial]\nx = [1.0, 0.0]", ""), "[initial]", "missing");
}

TEST(ScenarioLoader, WrongTypeNamesTheKeyAndLine) {
  EXPECT_ERROR(replace(kGood, "sample_time = 0.05", "sample_time = \"fast\""),
               "t.toml:6: [scenario] sample_time", "expected a number, got a string");
  EXPECT_ERROR(replace(kGood, "substeps = 4", "substeps = 4.5"), "[scenario] substeps",
               "expected an integer");
  EXPECT_ERROR(replace(kGood, "x = [1.0, 0.0]", "x = [1.0, \"a\"]"), "[initial] x",
               "at index 1");
  EXPECT_ERROR(replace(kGood, "x = [1.0, 0.0]", "x = 1.0"), "[initial] x",
               "expected an array of numbers");
  EXPECT_ERROR(replace(kGood, "model = \"sim_oscillator\"", "model = 3"), "[scenario] model",
               "expected a string");
  EXPECT_ERROR(replace(kGood, "x = [1.0, 0.0]", "x = [1.0, nan]"), "finite");
  EXPECT_ERROR(replace(kGood, "[initial]", "[[initial]]"), "[initial]", "expected a table");
}

TEST(ScenarioLoader, BadValues) {
  EXPECT_ERROR(replace(kGood, "sample_time = 0.05", "sample_time = -1"), "sample_time", "> 0");
  EXPECT_ERROR(replace(kGood, "substeps = 4", "substeps = 0"), "substeps", "1..100000");
  EXPECT_ERROR(replace(kGood, "seed = 5", "seed = -5"), "seed", ">= 0");
  EXPECT_ERROR(replace(kGood, "tolerance = [0.05, 0.05]", "tolerance = [0.05, -1]"),
               "[success] tolerance", ">= 0");
  EXPECT_ERROR(replace(kGood, "u_upper = [10]", "u_upper = [10, 1]"), "[limits] u_upper");
}

TEST(ScenarioLoader, UnknownKeysAndTablesAreErrors) {
  EXPECT_ERROR(replace(kGood, "seed = 5", "seed = 5\nsubstep = 3"), "[scenario] substep",
               "unknown key", "substeps");
  EXPECT_ERROR(kGood + std::string("\n[frobnicate]\na = 1\n"), "[frobnicate]", "unknown table");
}

TEST(ScenarioLoader, UnknownNamesListTheKnownOnes) {
  EXPECT_ERROR(replace(kGood, "model = \"sim_oscillator\"", "model = \"pendulm\""),
               "t.toml:4: [scenario] model", "unknown model 'pendulm'", "pendulum");
  EXPECT_ERROR(replace(kGood, "controller = \"fake_nmpc\"", "controller = \"nope\""),
               "[scenario] controller", "unknown controller 'nope'", "fake_nmpc");
  EXPECT_ERROR(replace(kGood, "controller = \"fake_nmpc\"", "controller = \"fake_mhe\""),
               "not an NMPC");
  EXPECT_ERROR(replace(kGood, "seed = 5", "seed = 5\nestimator = \"fake_nmpc\""), "not an MHE");
}

TEST(ScenarioLoader, SizesAreCheckedAgainstTheModelAndSolvers) {
  EXPECT_ERROR(replace(kGood, "x = [1.0, 0.0]", "x = [1.0, 0.0, 2.0]"), "[initial] x",
               "has 3 values, expected 2", "q, dq");
  EXPECT_ERROR(replace(kGood, "yref = [0.0, 0.0, 0.0]", "yref = [0.0]"), "[reference] yref",
               "expected 3");
  EXPECT_ERROR(replace(kGood, "target = [0.0, 0.0]", "target = [0.0]"), "[success] target");
  EXPECT_ERROR(kGood + std::string("[noise]\nactuator_sigma = [1, 2]\n"),
               "[noise] actuator_sigma", "expected 1");
  EXPECT_ERROR(kGood + std::string("[params]\nmu = 0.3\n"), "[params] mu",
               "not a parameter", "it has none");
  EXPECT_ERROR(kGood + std::string("[[param_profile]]\nname = \"mu\"\nat = [0]\nvalue = [1]\n"),
               "t.toml:26: [param_profile 0] name", "'mu' is not a parameter");
  EXPECT_ERROR(kGood + std::string("[success.x]\n"), "[success] x", "unknown key");
}

TEST(ScenarioLoader, ProfilesAndObstacles) {
  std::string sp = replace(kGood, "model = \"sim_oscillator\"", "model = \"sim_spatial\"");
  sp = replace(sp, "controller = \"fake_nmpc\"", "controller = \"none\"");
  sp = replace(sp, "[reference]\nyref = [0.0, 0.0, 0.0]\nyref_terminal = [0.0, 0.0]\n", "");
  std::string ok = sp +
                   "[[param_profile]]\nname = \"gain\"\nover = \"s\"\nat = [0, 1]\nvalue = [1, 2]\n"
                   "[[obstacle]]\nstate = \"y\"\nover = \"s\"\nfrom = 0\nto = 1\nlower = -1\n";
  EXPECT_EQ(error_of(ok), "no error");
  EXPECT_ERROR(replace(ok, "at = [0, 1]", "at = [1, 0]"), "strictly increasing");
  EXPECT_ERROR(replace(ok, "value = [1, 2]", "value = [1]"), "[param_profile 0] value");
  EXPECT_ERROR(replace(ok, "over = \"s\"\nat", "over = \"x\"\nat"), "expected \"t\" or \"s\"");
  EXPECT_ERROR(replace(ok, "lower = -1", ""), "[obstacle 0]", "needs `lower` or `upper`");
  EXPECT_ERROR(replace(ok, "state = \"y\"", "state = \"ey\""), "'ey' is not a state");
  Scenario sc = parse_scenario(ok, "t.toml");
  EXPECT_EQ(sc.param_profiles[0].value_at(-1.0), 1.0);
  EXPECT_EQ(sc.param_profiles[0].value_at(0.999), 1.0);
  EXPECT_EQ(sc.param_profiles[0].value_at(1.0), 2.0);
  EXPECT_EQ(sc.param_profiles[0].value_at(50.0), 2.0);
}

TEST(ScenarioLoader, SyntaxErrorHasLineAndColumn) {
  EXPECT_ERROR("[scenario]\nname = \"x\nmodel = 1\n", "t.toml:2:", "TOML syntax error");
  EXPECT_ERROR("", "[scenario]", "missing");
}

TEST(ScenarioLoader, BadFiles) {
  EXPECT_THROW(load_scenario("/nonexistent/x.toml"), ScenarioError);
  EXPECT_THROW(load_scenario(RTIGEN_SOURCE_DIR "/tests"), ScenarioError);  // a directory
  std::string bin = std::string(RTIGEN_BINARY_DIR) + "/sim_binary.toml";
  {
    std::ofstream f(bin, std::ios::binary);
    f << std::string("\0\xff\xfe garbage", 12);
  }
  EXPECT_THROW(load_scenario(bin), ScenarioError);
  try {
    load_scenario("/nonexistent/x.toml");
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.toml"), std::string::npos);
  }
}

// The repository's scenario files are valid against the generated models and solvers.
TEST(ScenarioLoader, RepositoryScenariosParse) {
  for (const char* f : {"pendulum_swingup", "crane"}) {
    Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/" + f + ".toml");
    EXPECT_EQ(sc.name, f);
    EXPECT_NO_THROW(check_scenario(sc, simtest::test_registry())) << f;
  }
}

// [integer] (a controller with an integer control) and the reach criterion.
TEST(ScenarioLoader, IntegerTableAndReach) {
  EXPECT_ERROR(kGood + std::string("[integer]\nupper = 3\n"), "[integer] upper", "name it");
  EXPECT_ERROR(kGood + std::string("[integer]\noutput = \"engine_speed\"\nmax_violation = -1\n"),
               "[integer] max_violation", ">= 0");
  EXPECT_ERROR(kGood + std::string("[integer]\noutput = \"engine_speed\"\n"), "[integer] output",
               "needs a controller with an integer control");
  EXPECT_ERROR(replace(kGood, "[success]\n", "[success]\nreach_within = 3\n"), "[success] reach_within",
               "needs reach_state");
  EXPECT_ERROR(replace(kGood, "[success]\n", "[success]\nreach_state = \"v\"\n"), "[success] reach_state",
               "'v' is not a state", "q, dq");
  const std::string hill = std::string(RTIGEN_SOURCE_DIR) + "/scenarios/gear_hill.toml";
  auto checked = [&](const std::vector<std::string>& set) {
    try {
      check_scenario(load_scenario(hill, set), simtest::test_registry());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(checked({}), "no error");
  EXPECT_NE(checked({"integer.output=wheels"}).find("'wheels' is not a registered output of 'vehicle_powertrain'"),
            std::string::npos);
}

TEST(ScenarioLoader, GearScenariosResolve) {
  for (const char* f : {"gear_hill", "gear_obstacle"}) {
    Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/" + f + ".toml");
    rtigen::sim::Setup st;
    ASSERT_NO_THROW(st = check_scenario(sc, simtest::test_registry())) << f;
    EXPECT_EQ(st.ctrl_extras.integer_count, 5) << f;
    EXPECT_EQ(st.ctrl_extras.integer_dwell, 5) << f;
    EXPECT_NE(st.ctrl_extras.round_integer, nullptr) << f;
    EXPECT_EQ(st.integer_output.ny, 5) << f;
  }
}
