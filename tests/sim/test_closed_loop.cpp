// The loop with fake solvers on the generated oscillator: the ECU order of the phases, what
// each call receives, timing, seeds, held controls, metrics and the output files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "closed_loop.hpp"
#include "fake_solvers.hpp"
#include "summary.hpp"

using namespace rtigen::sim;
using simtest::fake_calls;

namespace {

const char* kLoop = R"(
[scenario]
name = "osc_loop"
model = "sim_oscillator"
controller = "fake_nmpc"
sample_time = 0.05
duration = 6
substeps = 5
seed = 11
[initial]
x = [1.0, 0.0]
u = [0.25]
[reference]
yref = [0.0, 0.0, 0.0]
[limits]
u_lower = [-5]
u_upper = [5]
[success]
target = [0.0, 0.0]
tolerance = [0.01, 0.01]
after = 5.0
)";

struct LoopRun {
  Scenario sc;
  Setup st;
  RunOptions opt;
  RunLog log;
};

LoopRun run(const std::string& text, long long seed = -1, long samples = -1) {
  LoopRun r;
  r.sc = parse_scenario(text, "loop.toml");
  r.st = check_scenario(r.sc, simtest::test_registry());
  r.opt = run_options(r.sc, seed, -1, samples);
  fake_calls().clear();
  r.log = run_closed_loop(r.sc, r.st, r.opt);
  return r;
}

std::string with_estimator(std::string s) {
  s.replace(s.find("seed = 11"), 9, "seed = 11\nestimator = \"fake_mhe\"");
  return s;
}

}  // namespace

TEST(ClosedLoop, ControllerPhasesRunInEcuOrder) {
  LoopRun r = run(kLoop, -1, 3);
  ASSERT_EQ(r.log.samples, 3);
  std::vector<std::string> order;
  for (const auto& c : fake_calls()) order.push_back(c.what);
  EXPECT_EQ(order, (std::vector<std::string>{"ctrl.prepare", "ctrl.feedback", "ctrl.shift",
                                              "ctrl.prepare", "ctrl.feedback", "ctrl.shift",
                                              "ctrl.prepare", "ctrl.feedback", "ctrl.shift"}));
  // feedback(x_k) gets the state at t_k (no sensor noise here); the plant moved between.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(fake_calls()[3 * k + 1].y[0], r.log.x[2 * k]);
    EXPECT_EQ(fake_calls()[3 * k + 1].y[1], r.log.x[2 * k + 1]);
  }
  EXPECT_NE(r.log.x[0], r.log.x[2]);
  EXPECT_DOUBLE_EQ(r.log.u[0], -4.0 * 1.0);  // the fake's law at x0 = [1, 0]
  for (int p : {kCtrlPrepare, kCtrlFeedback, kCtrlShift, kPlant})
    EXPECT_EQ(r.log.ns[p].size(), 3u);
  EXPECT_EQ(r.log.ctrl_status_names[0], "ok");
  EXPECT_EQ(r.log.ctrl[0].qp_iterations, 3);
}

TEST(ClosedLoop, EstimatorRunsBeforeTheControllerWithThePreviousControl) {
  std::string s = with_estimator(kLoop);
  LoopRun r = run(s, -1, 2);
  std::vector<std::string> order;
  for (const auto& c : fake_calls()) order.push_back(c.what);
  EXPECT_EQ(order, (std::vector<std::string>{
                       "est.prepare", "ctrl.prepare", "est.feedback", "ctrl.feedback",
                       "est.shift", "ctrl.shift", "est.prepare", "ctrl.prepare", "est.feedback",
                       "ctrl.feedback", "est.shift", "ctrl.shift"}));
  EXPECT_EQ(fake_calls()[2].u_applied[0], 0.25);         // [initial] u before sample 0
  EXPECT_EQ(fake_calls()[8].u_applied[0], r.log.u[0]);   // then u_0 (commanded)
  EXPECT_EQ(r.log.nxhat, 2);
  EXPECT_EQ(r.log.xhat[2], r.log.x[2]);  // the fake MHE returns its measurement
}

TEST(ClosedLoop, RegulatesAndMeetsTheCriteria) {
  LoopRun r = run(kLoop);
  EXPECT_EQ(r.log.samples, 120);
  Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  EXPECT_TRUE(ev.success) << ev.summary.dump(2);
  EXPECT_EQ(ev.summary["samples"], 120);
  EXPECT_EQ(ev.summary["status_counts"]["controller"]["status"]["ok"], 120);
  EXPECT_TRUE(ev.summary["timing_us"].contains("controller_feedback"));
  EXPECT_FALSE(ev.summary["timing_us"].contains("estimator_feedback"));
  EXPECT_DOUBLE_EQ(ev.summary["max_control_bound_violation"].get<double>(), 0.0);
  EXPECT_NEAR(ev.summary["final_time"].get<double>(), 6.0, 1e-12);
}

TEST(ClosedLoop, CriteriaFailWhenViolated) {
  std::string s = kLoop;
  s.replace(s.find("u_lower = [-5]"), 14, "u_lower = [-1]");  // the fake asks for -4
  s.replace(s.find("after = 5.0"), 11, "after = 0.0");      // and x0 is off target
  LoopRun r = run(s);
  Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  EXPECT_FALSE(ev.success);
  EXPECT_DOUBLE_EQ(ev.summary["max_control_bound_violation"].get<double>(), 3.0);
  EXPECT_EQ(ev.summary["failed_criteria"].size(), 2u) << ev.summary["failed_criteria"].dump();
}

TEST(ClosedLoop, SameSeedSameRunOtherSeedOtherRun) {
  std::string s = std::string(kLoop) + "[noise]\nactuator_sigma = [0.1]\nsensor_sigma = [1e-3, 1e-3]\n";
  LoopRun a = run(s), b = run(s), c = run(s, 12);
  EXPECT_EQ(a.log.x, b.log.x);
  EXPECT_EQ(a.log.u_applied, b.log.u_applied);
  EXPECT_NE(a.log.x, c.log.x);
  EXPECT_EQ(c.opt.seed, 12u);
  EXPECT_NE(a.log.u, a.log.u_applied);
}

TEST(ClosedLoop, NonFiniteControlIsHeldNotApplied) {
  simtest::fake_nan_at() = 2;
  LoopRun r = run(kLoop, -1, 5);
  simtest::fake_nan_at() = -1;
  EXPECT_EQ(r.log.held, 1);
  EXPECT_EQ(r.log.ctrl[2].status, 1);
  EXPECT_EQ(r.log.ctrl_status_names[2], "nan_u");
  EXPECT_EQ(r.log.u[2], r.log.u[1]);
  for (double v : r.log.x) EXPECT_TRUE(std::isfinite(v));
}

TEST(ClosedLoop, InitFailureIsReported) {
  std::string s = kLoop;
  s.replace(s.find("\"fake_nmpc\""), 11, "\"fake_broken\"");
  try {
    run(s);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("init failed: init_failed"), std::string::npos) << e.what();
  }
}

TEST(ClosedLoop, OpenLoopAppliesTheInitialControl) {
  std::string s = kLoop;
  s.replace(s.find("\"fake_nmpc\""), 11, "\"none\"");
  s.replace(s.find("[reference]\nyref = [0.0, 0.0, 0.0]\n"), 35, "");
  LoopRun r = run(s, -1, 4);
  EXPECT_TRUE(fake_calls().empty());
  for (double u : r.log.u) EXPECT_EQ(u, 0.25);
}

TEST(ClosedLoop, CsvAndSummaryFiles) {
  std::string s = with_estimator(kLoop);
  LoopRun r = run(s, -1, 10);
  Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  const std::string dir = RTIGEN_BINARY_DIR;
  write_csv(r.log, dir + "/sim_test_log.csv");
  write_json(ev.summary, dir + "/sim_test_summary.json");
  std::ifstream in(dir + "/sim_test_log.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t,x_q,x_dq,u_u,ua_u,xhat_q,xhat_dq,ctrl_prepare_status,ctrl_status,ctrl_qp_status,ctrl_qp_iter,ctrl_kkt,"
            "ctrl_fallback,est_prepare_status,est_status,est_qp_status,est_qp_iter,est_kkt,est_propagated,"
            "estimator_prepare_us,"
            "estimator_feedback_us,estimator_shift_us,controller_prepare_us,"
            "controller_feedback_us,controller_shift_us,plant_us");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 10);
  std::ifstream js(dir + "/sim_test_summary.json");
  nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["scenario"], "osc_loop");
  EXPECT_EQ(j["estimator"], "fake_mhe");
  for (const char* k : {"median", "p99", "max"})
    EXPECT_TRUE(j["timing_us"]["estimator_feedback"].contains(k));
  // the Table-3 block, with both solvers' shifts beside their prepare and feedback
  for (const char* k : {"nmpc_prepare_us", "nmpc_feedback_us", "nmpc_shift_us", "mhe_prepare_us",
                        "mhe_feedback_us", "mhe_shift_us"})
    EXPECT_TRUE(j["timing"].contains(k) && j["timing"][k].contains("p99")) << k;
  EXPECT_TRUE(j.contains("final_state"));
  EXPECT_TRUE(j.contains("success"));
}

TEST(Metrics, WrappedAngleError) {
  double x[2] = {2 * M_PI + 0.01, 0.0};
  auto e = state_error(x, {0.0, 0.0}, {0});
  EXPECT_NEAR(e[0], 0.01, 1e-12);
  auto raw = state_error(x, {0.0, 0.0}, {});
  EXPECT_NEAR(raw[0], 2 * M_PI + 0.01, 1e-12);
}

// [noise] dropout: a lost measurement is not new; the estimator gets the last one that
// arrived again, about p of the samples are lost, and the noise sequences stay the same.
TEST(ClosedLoop, DroppedMeasurementsHoldTheLastOne) {
  const std::string noisy = with_estimator(kLoop) + "[noise]\nsensor_sigma = [1e-3, 1e-3]\n";
  LoopRun r = run(noisy + "dropout = 0.3\n", -1, 400);
  std::vector<std::vector<double>> y;
  for (const auto& c : fake_calls())
    if (c.what == "est.feedback") y.push_back(c.y);
  ASSERT_EQ(y.size(), 400u);
  ASSERT_EQ(r.log.dropped.size(), 400u);
  EXPECT_EQ(r.log.dropped[0], 0);  // the first always arrives
  long lost = 0;
  for (std::size_t k = 1; k < y.size(); ++k) {
    lost += r.log.dropped[k];
    if (r.log.dropped[k]) EXPECT_EQ(y[k], y[k - 1]) << k;
    else EXPECT_NE(y[k], y[k - 1]) << k;
  }
  EXPECT_GT(lost, 80);   // binomial(399, 0.3): mean 120, sd 9
  EXPECT_LT(lost, 160);
  Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  EXPECT_EQ(ev.summary["dropped_measurements"], lost);
  // the noise is drawn on lost samples too: the sensor noise of a sample that arrives
  // is the one a run without dropout has (the fake MHE returns y: y - x is the noise)
  LoopRun none = run(noisy, -1, 400);
  EXPECT_TRUE(none.log.dropped.empty());
  for (std::size_t k = 1; k < 400; ++k)
    if (!r.log.dropped[k])
      EXPECT_NEAR(r.log.xhat[2 * k] - r.log.x[2 * k], none.log.xhat[2 * k] - none.log.x[2 * k], 1e-15) << k;
  // p = 1: nothing after the first sample arrives
  LoopRun all = run(noisy + "dropout = 1.0\n", -1, 20);
  for (int k2 = 1; k2 < 20; ++k2) EXPECT_EQ(all.log.xhat[2 * k2], all.log.xhat[0]);
}

// --no-timing: neither the summary nor the log has a wall-clock figure (nor the thread
// count), so two runs are equal byte for byte; with timing, both have them.
TEST(ClosedLoop, NoTimingLeavesEveryClockFigureOut) {
  LoopRun r = run(with_estimator(kLoop), -1, 10);
  r.opt.timing = false;
  Evaluation ev = evaluate(r.sc, r.st, r.opt, r.log);
  for (const char* k : {"timing_us", "timing", "timing_paper_ms", "threads", "omp_wait_policy"})
    EXPECT_FALSE(ev.summary.contains(k)) << k;
  EXPECT_EQ(ev.summary["timing_recorded"], false);
  const std::string dir = RTIGEN_BINARY_DIR;
  write_csv(r.log, dir + "/sim_test_log_nt.csv", false);
  std::ifstream in(dir + "/sim_test_log_nt.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.find("_us"), std::string::npos) << header;
  EXPECT_NE(header.find("est_kkt"), std::string::npos) << header;
  LoopRun again = run(with_estimator(kLoop), -1, 10);
  again.opt.timing = false;
  again.opt.threads = 4;
  EXPECT_EQ(evaluate(again.sc, again.st, again.opt, again.log).summary.dump(), ev.summary.dump());
}
