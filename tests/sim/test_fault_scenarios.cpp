// The paper's scenario with a sensor fault at sample 60 (scenarios/icy_obstacles_*.toml):
// an all-zero measurement frame, a GPS glitch of ey = 50 m, and one of 1e6 m. Each run
// must meet the scenario's own criteria (both obstacles cleared, the friction estimate
// settled after its jump), with the fault seen and dealt with: the MHE refuses the
// faulty entries (a non-SOLVED status, counted in refused_samples; they enter its window
// with weight 0, mhe_gate.c) and the NMPC gets the MHE's estimate from the rest of the
// frame (not the previous one propagated: close to the true state), both solvers are
// SOLVED again on every sample from 3 after the fault on, and the friction estimate is
// within the scenario's 0.05 after its jump. A run with the QP capped reports it.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "closed_loop.hpp"
#include "registry.hpp"
#include "summary.hpp"

using namespace rtigen::sim;

namespace {

struct Case {
  const char* file;
  const char* entry;  // the fault's entry in summary.json
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class FaultScenario : public ::testing::TestWithParam<Case> {};

TEST_P(FaultScenario, RefusesTheFrameDeadReckonsAndClearsBothObstacles) {
  const Scenario sc = load_scenario(std::string(RTIGEN_SOURCE_DIR) + "/scenarios/" + GetParam().file);
  const rtigen::sim::Setup st = check_scenario(sc, builtin_registry());
  const RunOptions opt = run_options(sc);
  const RunLog log = run_closed_loop(sc, st, opt);
  const Evaluation ev = evaluate(sc, st, opt, log);
  const auto& j = ev.summary;
  ASSERT_FALSE(log.aborted) << log.abort_reason;
  ASSERT_EQ(log.samples, 190);
  ASSERT_EQ(sc.faults.size(), 1u);
  const long at = sc.faults[0].start;
  EXPECT_EQ(at, 60);
  EXPECT_EQ(j["faults"][0]["entry"], GetParam().entry);
  EXPECT_EQ(j["faulted_samples"], 1);

  // the MHE did not take the frame: a non-SOLVED status at the fault, counted by name
  const auto& e = j["status_counts"]["estimator"];
  EXPECT_GT(e["not_solved_total"].get<long>(), 0) << e.dump();
  EXPECT_EQ(log.est_status_names[at], "implausible_input");
  EXPECT_EQ(e["not_solved"].value("implausible_input", 0), 1) << e.dump();
  EXPECT_EQ(j["refused_samples"].get<long>(), 1);
  // ... and the NMPC got the MHE's estimate from the frame's other entries (no dead
  // reckoning: the MHE's status was never one without an estimate): close to the truth
  EXPECT_EQ(j["propagated_estimates"].get<long>(), 0);
  EXPECT_EQ(log.est_propagated[at], 0);
  const int ey = 0, vx = 2;
  ASSERT_EQ(log.estimate_names[ey], "ey");
  ASSERT_EQ(log.estimate_names[vx], "vx");
  EXPECT_LT(std::fabs(log.xhat[at * log.nxhat + ey] - log.x[at * log.nx + ey]), 0.05);
  EXPECT_LT(std::fabs(log.xhat[at * log.nxhat + vx] - log.x[at * log.nx + vx]), 0.05);
  // both solvers SOLVED again from 3 samples after the fault on
  for (long k = at + 3; k < log.samples; ++k) {
    EXPECT_EQ(log.est_status_names[k], "solved") << k;
    EXPECT_EQ(log.ctrl_status_names[k], "solved") << k;
    EXPECT_EQ(log.est_prepare_names[k], "solved") << k;
  }
  EXPECT_EQ(j["fallback_controls"], 0);

  // the scenario's own criteria: both obstacles on the fine trajectory, the friction
  // estimate within 0.05 within 20 m of its jump, the control bounds
  EXPECT_FALSE(j["collision"].get<bool>());
  ASSERT_EQ(j["min_clearance_m"].size(), 2u);
  for (std::size_t o = 0; o < 2; ++o) {
    ASSERT_FALSE(j["min_clearance_m"][o].is_null()) << "obstacle " << o << " never reached";
    EXPECT_GT(j["min_clearance_m"][o].get<double>(), 0.0) << j["obstacle_names"][o];
  }
  // mu after its jump at 80 m: settled within 20 m, then within the tolerance
  const auto& mu = j["estimation"][0];
  ASSERT_EQ(mu["name"], "mu");
  const auto& after = mu["segments"][1];
  ASSERT_EQ(after["from"].get<double>(), 80.0);
  ASSERT_FALSE(after["settle_distance"].is_null());
  EXPECT_LT(after["settle_distance"].get<double>(), 20.0);
  EXPECT_LT(after["rms_error_after_settling"].get<double>(), mu["tolerance"].get<double>());
  EXPECT_TRUE(ev.success) << j["failed_criteria"].dump();
}

// [scenario] max_qp_iterations (here through --set's override): both solvers' QP stops at
// the cap, the loop reports the capped solves by the status the generated solvers give
// (qp_iteration_limit: the last iterate used) and the cap in summary.json.
TEST(ScenarioQpCap, CappedSolvesReportTheLimit) {
  const std::string file = std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml";
  const Scenario sc = load_scenario(file, {"scenario.max_qp_iterations=1"});
  ASSERT_EQ(sc.max_qp_iterations, 1);
  const rtigen::sim::Setup st = check_scenario(sc, builtin_registry());
  const RunOptions opt = run_options(sc, -1, 1, 70);
  const RunLog log = run_closed_loop(sc, st, opt);
  const Evaluation ev = evaluate(sc, st, opt, log);
  ASSERT_FALSE(log.aborted) << log.abort_reason;
  EXPECT_EQ(ev.summary["max_qp_iterations"], 1);
  long limited = 0;
  for (long k = 0; k < log.samples; ++k)
    for (const auto* calls : {&log.ctrl, &log.est}) {
      const SolverCall& c = (*calls)[k];
      const std::string& name = (calls == &log.ctrl ? log.ctrl_status_names : log.est_status_names)[k];
      if (name == "qp_iteration_limit") {  // the QP stopped at the cap (RTI_QP_MAX_ITER)
        ++limited;
        EXPECT_EQ(c.qp_status, 1) << k;
        EXPECT_GE(c.qp_iterations, 1) << k;
      }
      if (name == "solved") EXPECT_EQ(c.qp_status, 0) << k;
    }
  EXPECT_GT(limited, 0);
  const auto& counts = ev.summary["status_counts"];
  EXPECT_EQ(counts["controller"]["not_solved"].value("qp_iteration_limit", 0L) +
                counts["estimator"]["not_solved"].value("qp_iteration_limit", 0L),
            limited)
      << counts.dump();
  // a scenario that names a cap below 1 is refused
  EXPECT_THROW(load_scenario(file, {"scenario.max_qp_iterations=0"}), ScenarioError);
}

INSTANTIATE_TEST_SUITE_P(
    Paper, FaultScenario,
    ::testing::Values(Case{"icy_obstacles_zero_frame.toml", "all"},
                      Case{"icy_obstacles_gps_glitch.toml", "position"},
                      Case{"icy_obstacles_gps_1e6.toml", "position"}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = i.param.file;
      return n.substr(14, n.size() - 19);  // "icy_obstacles_" ... ".toml"
    });

}  // namespace
