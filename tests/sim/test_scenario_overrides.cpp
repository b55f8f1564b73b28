// --set KEY=VALUE (scenario_overrides.hpp) and the obstacle forms a campaign varies:
// an override changes the parsed table before it is read, so it meets the file's checks,
// and its errors name the override instead of a line of the file.
#include <gtest/gtest.h>

#include "fake_solvers.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"

using namespace rtigen::sim;

namespace {

const char* kSpatial = R"(
[scenario]
name = "sp"
model = "sim_spatial"
controller = "none"
sample_time = 0.05
duration = 2
[initial]
x = [1.0, 0.0]
[[param_profile]]
name = "gain"
over = "s"
at = [0, 1]
value = [1, 2]
[[obstacle]]
state = "y"
over = "s"
from = 0
to = 1
lower = -1
[[obstacle]]
state = "y"
over = "s"
from = 2
to = 3
center = 0.5
width = 0.4
side = "below"
margin = 0.25
)";

Scenario load(const std::vector<std::string>& sets, const std::string& text = kSpatial) {
  Scenario sc = parse_scenario(text, "t.toml", sets);
  check_scenario(sc, simtest::test_registry());
  return sc;
}

std::string error_of(const std::vector<std::string>& sets, const std::string& text = kSpatial) {
  try {
    load(sets, text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

// The error of `sets` on `text` names `part`.
void expect_error(const std::vector<std::string>& sets, const std::string& part,
                  const std::string& text = kSpatial) {
  const std::string msg = error_of(sets, text);
  EXPECT_NE(msg.find(part), std::string::npos) << "expected '" << part << "' in: " << msg;
}

}  // namespace

TEST(ScenarioOverrides, ReplaceValuesElementsAndTableArrayEntries) {
  Scenario sc = load({"scenario.duration=3", "initial.x[1]=0.5", "param_profile[0].value[1]=2.5",
                      "param_profile[0].at=[0, 4]", "obstacle[1].width=0.8",
                      "scenario.name=renamed", "noise.dropout=0.25"});
  EXPECT_EQ(sc.samples(), 60);
  EXPECT_EQ(sc.x0, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(sc.param_profiles[0].value, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(sc.param_profiles[0].at, (std::vector<double>{0.0, 4.0}));
  EXPECT_EQ(sc.name, "renamed");  // a bare word is a string
  EXPECT_EQ(sc.dropout, 0.25);    // [noise] did not exist: created
  // the width moves the extent about its center, and with it the bound (side, margin)
  ASSERT_EQ(sc.obstacles[1].extent.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.obstacles[1].extent[0], 0.1);
  EXPECT_DOUBLE_EQ(sc.obstacles[1].extent[1], 0.9);
  EXPECT_DOUBLE_EQ(*sc.obstacles[1].upper, 0.1 - 0.25);
  EXPECT_EQ(sc.overrides.size(), 7u);
  // the scenario as run says so, and reads back to the same scenario
  EXPECT_NE(sc.as_run.find("--set obstacle[1].width=0.8"), std::string::npos) << sc.as_run;
  Scenario again = parse_scenario(sc.as_run, "as_run.toml");
  EXPECT_EQ(again.obstacles[1].extent, sc.obstacles[1].extent);
  EXPECT_EQ(again.param_profiles[0].value, sc.param_profiles[0].value);
  EXPECT_EQ(again.dropout, 0.25);
  // without overrides, the file's own text
  EXPECT_EQ(load({}).as_run, kSpatial);
}

TEST(ScenarioOverrides, ErrorsNameTheOverride) {
  // the file's checks, with the override in place of FILE:LINE
  expect_error({"scenario.duration=-2"}, "--set scenario.duration=-2: [scenario] duration: must be > 0");
  expect_error({"initial.x=[1, \"a\"]"}, "--set initial.x=[1, \"a\"]: [initial] x");
  expect_error({"scenario.sede=3"}, "[scenario] sede: unknown key");
  expect_error({"noise.dropout=1.5"}, "[noise] dropout: a probability");
  expect_error({"obstacle[1].width=-1"}, "[obstacle 1] width: must be >= 0");
  // the check against the model (scenario_check), also after an override
  expect_error({"obstacle[0].state=ey"}, "--set obstacle[0].state=ey: [obstacle 0] state");
  // the path itself
  expect_error({"obstacle[2].width=1"}, "--set obstacle[2].width=1: obstacle has 2 entries (index 2)");
  expect_error({"initial.x[7]=1"}, "initial.x has 2 entries");
  expect_error({"scenario.name[0]=1"}, "scenario.name is not an array");
  expect_error({"initial.x.y=1"}, "initial.x is not a table");
  expect_error({"noise"}, "expected KEY=VALUE");
  expect_error({"a..b=1"}, "expected a key name");
  expect_error({"obstacle[x].width=1"}, "expected [INDEX]");
  expect_error({"scenario.name=[1,"}, "not a TOML value");
}

TEST(ScenarioOverrides, ObstacleExtentForms) {
  std::string both = kSpatial;
  both.replace(both.find("margin = 0.25"), 13, "margin = 0.25\nextent = [0, 1]");
  expect_error({}, "either `extent` or `center` and `width`", both);
  expect_error({"obstacle[1].side=left"}, "expected \"above\" or \"below\"");
  expect_error({"obstacle[0].side=above"}, "either `side`");
  expect_error({"obstacle[0].margin=1"}, "goes with `side`");
  expect_error({"obstacle[1].margin=-1"}, "[obstacle 1] margin: must be >= 0");
  Scenario sc = load({"obstacle[1].side=above"});
  EXPECT_DOUBLE_EQ(*sc.obstacles[1].lower, 0.7 + 0.25);
  EXPECT_FALSE(sc.obstacles[1].upper);
}
