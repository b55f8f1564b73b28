// [[fault]] tables and what the loop does about a failing solver: every bad fault table is
// a located ScenarioError; a fault corrupts exactly the signal, entry and samples it names;
// an unusable estimate is replaced by the previous one propagated by the estimator's
// model, and counted; the summary counts every status that is not SOLVED, by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "closed_loop.hpp"
#include "fake_solvers.hpp"
#include "plant.hpp"
#include "scenario_errors.hpp"
#include "summary.hpp"

using namespace rtigen::sim;
using simtest::fake_calls;

namespace {

const char* kLoop = R"([scenario]
name = "osc_faults"
model = "sim_oscillator"
controller = "fake_nmpc"
estimator = "fake_mhe"
sample_time = 0.05
duration = 2
substeps = 5
seed = 3
[initial]
x = [1.0, 0.0]
[reference]
yref = [0.0, 0.0, 0.0]
)";

std::string error_of(const std::string& text) { return simtest::scenario_error_of(text, "f.toml"); }

struct FaultRun {
  Scenario sc;
  Setup st;
  RunOptions opt;
  RunLog log;
};

FaultRun run(const std::string& text) {
  FaultRun r;
  r.sc = parse_scenario(text, "f.toml");
  r.st = check_scenario(r.sc, simtest::test_registry());
  r.opt = run_options(r.sc);
  fake_calls().clear();
  r.log = run_closed_loop(r.sc, r.st, r.opt);
  return r;
}

std::vector<std::vector<double>> inputs(const std::string& what) {
  std::vector<std::vector<double>> out;
  for (const auto& c : fake_calls())
    if (c.what == what) out.push_back(c.y);
  return out;
}

}  // namespace

// kLoop's first appended line is line 14.
TEST(FaultTables, BadTablesAreLocatedErrors) {
  const std::string s = kLoop;
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zap\"\nstart = 1\n", "f.toml:15: [fault 0] kind",
               "\"zap\"", "zero_frame");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nchannel = \"gps\"\nstart = 1\n",
               "f.toml:16: [fault 0] channel", "\"gps\"");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"value\"\nvalue = 1\nstart = 1\n", "f.toml:14: [fault 0]",
               "needs the entry");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"value\"\nindex = 0\nstart = 1\n", "[fault 0] value",
               "missing");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"value\"\nindex = 0\nvalue = \"big\"\nstart = 1\n",
               "f.toml:17: [fault 0] value", "expected a number, got a string");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nindex = 1\nstart = 1\n",
               "[fault 0] index", "whole channel");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"stale\"\nvalue = 1\nstart = 1\n", "[fault 0] value",
               "takes no value");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\n", "[fault 0]", "needs `start`");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nstart = 1\ntime = 0.1\n",
               "[fault 0] time", "not both");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nstart = 40\n", "f.toml:16: [fault 0] start",
               "beyond the run's 40 samples");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\ntime = -1\n", "[fault 0] time", ">= 0");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nstart = 1\nsamples = 0\n",
               "[fault 0] samples", "1..");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"stale\"\nstart = 0\n", "[fault 0] start", ">= 1");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nstart = 1\nsampels = 2\n",
               "[fault 0] sampels", "unknown key");
  EXPECT_ERROR(s + "[fault]\nkind = \"zero_frame\"\n", "f.toml:14: [[fault]]",
               "array of tables");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"zero_frame\"\nstart = 1\n[[fault]]\nkind = \"value\"\n"
                   "name = \"y\"\nvalue = 1\nstart = 2\n",
               "f.toml:19: [fault 1] name", "'y' is not an entry of the measurement", "q, dq");
  EXPECT_ERROR(s + "[[fault]]\nkind = \"offset\"\nchannel = \"x0\"\nindex = 2\nvalue = 1\nstart = 2\n",
               "f.toml:17: [fault 0] index", "2: the x0 has 2 entries (q, dq)");
  std::string open_loop = kLoop;
  open_loop.replace(open_loop.find("estimator = \"fake_mhe\"\n"), 23, "");
  EXPECT_ERROR(open_loop + "[[fault]]\nkind = \"zero_frame\"\nchannel = \"u_applied\"\nstart = 1\n",
               "[fault 0] channel", "no estimator");
  // a fault's value may be anything a sensor delivers: NaN and infinities too
  EXPECT_EQ(error_of(s + "[[fault]]\nkind = \"value\"\nindex = 1\nvalue = nan\nstart = 1\n"), "no error");
  EXPECT_EQ(error_of(s + "[[fault]]\nkind = \"value\"\nname = \"dq\"\nvalue = -inf\ntime = 0.5\n"), "no error");
  Scenario sc = parse_scenario(s + "[[fault]]\nkind = \"zero_frame\"\ntime = 0.5\nsamples = 3\n", "f.toml");
  ASSERT_EQ(sc.faults.size(), 1u);
  EXPECT_EQ(sc.faults[0].start, 10);
  EXPECT_EQ(sc.faults[0].samples, 3);
}

// Each kind corrupts its channel, entry and samples, and nothing else.
TEST(FaultTables, FaultsCorruptTheirSignalOnly) {
  const FaultRun clean = run(kLoop);
  const auto y0 = inputs("est.feedback");
  const FaultRun r = run(std::string(kLoop) +
                    "[[fault]]\nkind = \"zero_frame\"\nstart = 5\nsamples = 2\n"
                    "[[fault]]\nkind = \"offset\"\nname = \"dq\"\nvalue = 0.5\nstart = 9\n"
                    "[[fault]]\nkind = \"stale\"\nstart = 12\nsamples = 3\n"
                    "[[fault]]\nkind = \"value\"\nchannel = \"x0\"\nindex = 0\nvalue = 7\nstart = 20\n");
  const auto y = inputs("est.feedback"), x0 = inputs("ctrl.feedback");
  ASSERT_EQ(y.size(), 40u);
  ASSERT_EQ(x0.size(), 40u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(y[k], y0[k]) << k;  // the same loop before the first
  EXPECT_EQ(y[5], (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(y[6], (std::vector<double>{0.0, 0.0}));
  EXPECT_NE(y[7], (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(y[9][1], r.log.x[9 * 2 + 1] + 0.5);  // no sensor noise here: y is the state
  EXPECT_EQ(y[9][0], r.log.x[9 * 2]);
  for (int k = 12; k < 15; ++k) EXPECT_EQ(y[k], y[11]) << k;
  EXPECT_NE(y[15], y[11]);
  EXPECT_EQ(x0[20][0], 7.0);
  EXPECT_EQ(x0[20][1], r.log.xhat[20 * 2 + 1]);  // the estimate, but for the faulted entry
  EXPECT_EQ(x0[21][0], r.log.xhat[21 * 2]);
  EXPECT_EQ(r.log.faulted_samples, 2 + 1 + 3 + 1);
  for (int k : {5, 6, 9, 12, 13, 14, 20}) EXPECT_EQ(r.log.faulted[k], 1) << k;
  EXPECT_EQ(r.log.faulted[7], 0);
  const Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  ASSERT_EQ(ev.summary["faults"].size(), 4u);
  EXPECT_EQ(ev.summary["faults"][1]["entry"], "dq");
  EXPECT_EQ(ev.summary["faults"][0]["entry"], "all");
  EXPECT_EQ(ev.summary["faulted_samples"], 7);
}

// An estimate that is not usable (here not finite: the fake MHE returns its measurement)
// is the previous one propagated over the sample by the estimator's model with the
// control applied, and the controller gets that; counted per sample and in the summary.
TEST(FaultTables, UnusableEstimateIsPropagatedByTheModel) {
  const FaultRun r = run(std::string(kLoop) +
                    "[[fault]]\nkind = \"value\"\nname = \"q\"\nvalue = nan\nstart = 10\nsamples = 2\n");
  EXPECT_EQ(r.log.propagated, 2);
  EXPECT_EQ(r.log.est_propagated[9], 0);
  EXPECT_EQ(r.log.est_propagated[10], 1);
  EXPECT_EQ(r.log.est_propagated[11], 1);
  EXPECT_EQ(r.log.est_propagated[12], 0);
  // sample 10: sample 9's estimate through the oscillator with sample 9's control
  Plant p(*r.st.est_model, r.sc.substeps);
  for (int k : {10, 11}) {
    p.reset({r.log.xhat[(k - 1) * 2], r.log.xhat[(k - 1) * 2 + 1]});
    p.step(&r.log.u[k - 1], r.sc.sample_time);
    EXPECT_EQ(r.log.xhat[k * 2], p.x()[0]) << k;
    EXPECT_EQ(r.log.xhat[k * 2 + 1], p.x()[1]) << k;
    EXPECT_EQ(inputs("ctrl.feedback")[k], (std::vector<double>{p.x()[0], p.x()[1]})) << k;
  }
  // it is a prediction: close to the true state (no noise, the same model), unlike a held one
  EXPECT_NEAR(r.log.xhat[11 * 2], r.log.x[11 * 2], 1e-6);
  EXPECT_GT(std::fabs(r.log.x[11 * 2] - r.log.x[9 * 2]), 1e-3);
  const Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  EXPECT_EQ(ev.summary["propagated_estimates"], 2);
  EXPECT_EQ(ev.summary["fallback_controls"], 0);
}

// The summary names every status other than SOLVED (code 0) per solver; the controller's
// failed samples are its fallback controls.
TEST(FaultTables, SummaryCountsEveryNonSolvedStatusByName) {
  simtest::fake_nan_at() = 7;
  const FaultRun r = run(kLoop);
  simtest::fake_nan_at() = -1;
  const Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  const auto& c = ev.summary["status_counts"]["controller"];
  EXPECT_EQ(c["not_solved"].size(), 1u) << c.dump();
  EXPECT_EQ(c["not_solved"].value("nan_u", 0), 1);
  EXPECT_EQ(c["not_solved_total"], 1);
  EXPECT_EQ(c["status"].value("ok", 0), 39);
  EXPECT_TRUE(c["prepare_not_solved"].empty());
  EXPECT_EQ(ev.summary["status_counts"]["estimator"]["not_solved_total"], 0);
  EXPECT_EQ(ev.summary["fallback_controls"], 1);
  EXPECT_EQ(r.log.ctrl_fallback[7], 1);
  EXPECT_EQ(r.log.held, 1);  // its NaN control was not applied either
}

// [scenario] base: a scenario as the changes to another; values from the base are
// located in the base file.
TEST(FaultTables, BaseScenarioMergesAndLocatesItsValues) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RTIGEN_BINARY_DIR) / "sim_base_test";
  fs::create_directories(dir);
  std::ofstream(dir / "base.toml") << kLoop << "[success]\ntarget = [0.0, 0.0]\ntolerance = [1, 1]\n";
  std::ofstream(dir / "derived.toml")
      << "[scenario]\nbase = \"base.toml\"\nname = \"derived\"\n[success]\ntolerance = [2, 3]\n"
         "[[fault]]\nkind = \"zero_frame\"\nstart = 4\n";
  Scenario sc = load_scenario((dir / "derived.toml").string());
  EXPECT_EQ(sc.name, "derived");
  EXPECT_EQ(sc.model, "sim_oscillator");
  EXPECT_EQ(sc.success.tolerance, (std::vector<double>{2, 3}));
  EXPECT_EQ(sc.success.target, (std::vector<double>{0, 0}));
  ASSERT_EQ(sc.faults.size(), 1u);
  EXPECT_NE(sc.as_run.find("sim_oscillator"), std::string::npos) << "as run: the merged tables";
  EXPECT_NO_THROW(check_scenario(sc, simtest::test_registry()));
  // an error in a value from the base names the base's file and line
  std::ofstream(dir / "bad.toml") << "[scenario]\nbase = \"derived.toml\"\nsubsteps = 0\n";
  std::ofstream(dir / "bad_base.toml") << "[scenario]\nbase = \"base.toml\"\n[initial]\nu = [0.0]\n";
  {
    std::ofstream b(dir / "base2.toml");
    b << std::string(kLoop).replace(std::string(kLoop).find("substeps = 5"), 12, "substeps = -5");
  }
  std::ofstream(dir / "uses_bad.toml") << "[scenario]\nbase = \"base2.toml\"\nname = \"x\"\n";
  std::ofstream(dir / "missing.toml") << "[scenario]\nbase = \"nowhere.toml\"\n";
  std::ofstream(dir / "loop.toml") << "[scenario]\nbase = \"loop.toml\"\n";
  auto err = [&](const char* f) {
    try {
      Scenario s = load_scenario((dir / f).string());
      check_scenario(s, simtest::test_registry());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(err("bad.toml").find("bad.toml:3: [scenario] substeps"), std::string::npos) << err("bad.toml");
  EXPECT_NE(err("uses_bad.toml").find("base2.toml:8: [scenario] substeps"), std::string::npos)
      << err("uses_bad.toml");
  EXPECT_NE(err("missing.toml").find("missing.toml:2: [scenario] base: cannot read"), std::string::npos)
      << err("missing.toml");
  EXPECT_NE(err("loop.toml").find("more than 8 deep"), std::string::npos) << err("loop.toml");
  EXPECT_EQ(err("bad_base.toml"), "no error");  // [initial] merged: x from the base, u here
}
