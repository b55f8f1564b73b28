// The paper's scenario in closed loop (scenarios/icy_obstacles.toml; and a bend, below): the NMPC on the MHE's
// estimate, the MHE's friction estimate as the NMPC's friction parameter, on the finely
// integrated plant with sensor and actuator noise. Over 20 noise seeds, every run must
//   - complete with every solver call solved (no QP failure, no integrator failure),
//   - clear both obstacles against their true geometry on the fine plant trajectory (the
//     bounds are on the centre of gravity: the obstacle's edge plus the car's half width),
//   - keep the speed within 0.5 m/s of the 10 m/s reference on every sample,
//   - bring the friction estimate within 0.05 of the new value within 20 m of the jump.
// One seed per test case, so ctest spreads them over the cores (about 1.5 s each).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "closed_loop.hpp"
#include "registry.hpp"
#include "scenario.hpp"
#include "scenario_check.hpp"
#include "summary.hpp"

using namespace rtigen::sim;

namespace {

const std::string kScenario = std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_obstacles.toml";
const std::string kBend = std::string(RTIGEN_SOURCE_DIR) + "/scenarios/icy_bend.toml";

struct VehicleRun {
  Scenario sc;
  Setup st;
  RunOptions opt;
  RunLog log;
  Evaluation ev;
};

VehicleRun run(long long seed, const std::string& file = kScenario) {
  VehicleRun r;
  r.sc = load_scenario(file);
  r.st = check_scenario(r.sc, builtin_registry());
  r.opt = run_options(r.sc, seed);
  r.log = run_closed_loop(r.sc, r.st, r.opt);
  r.ev = evaluate(r.sc, r.st, r.opt, r.log);
  return r;
}

class PaperScenario : public ::testing::TestWithParam<int> {};

TEST_P(PaperScenario, ClearsBothObstaclesKeepsSpeedAndTracksTheFrictionJump) {
  const VehicleRun r = run(GetParam());
  const auto& j = r.ev.summary;
  ASSERT_FALSE(r.log.aborted) << r.log.abort_reason;
  ASSERT_EQ(r.log.samples, 190);
  // every call solved
  for (const char* who : {"controller", "estimator"}) {
    const auto& c = j["status_counts"][who];
    EXPECT_EQ(c["status"].size(), 1u) << who << ": " << c["status"].dump();
    EXPECT_EQ(c["status"].value("solved", 0), 190) << who << ": " << c["status"].dump();
    EXPECT_EQ(c["prepare_status"].value("solved", 0), 190) << who;
  }
  // obstacles: clearance on every plant substep inside [from, to]
  EXPECT_FALSE(j["collision"].get<bool>());
  ASSERT_EQ(j["min_clearance_m"].size(), 2u);
  for (std::size_t o = 0; o < 2; ++o) {
    ASSERT_FALSE(j["min_clearance_m"][o].is_null()) << "obstacle " << o << " never reached";
    EXPECT_GT(j["min_clearance_m"][o].get<double>(), 0.0) << j["obstacle_names"][o];
  }
  // speed
  const int ivx = 2;
  ASSERT_EQ(r.log.state_names[ivx], "vx");
  double worst = 0;
  for (long k = 0; k < r.log.samples; ++k)
    worst = std::max(worst, std::fabs(r.log.x[k * r.log.nx + ivx] - 10.0));
  EXPECT_LT(worst, 0.5) << "largest |vx - 10| over the run";
  // friction: within 0.05 of 0.5 within 20 m after the jump at s = 80 m
  ASSERT_FALSE(j["mu_settle_distance_m"].is_null()) << "never within 0.05 after the jump";
  EXPECT_LE(j["mu_settle_distance_m"].get<double>(), 20.0);
  EXPECT_TRUE(r.ev.success) << j["failed_criteria"].dump();
}

INSTANTIATE_TEST_SUITE_P(Seeds, PaperScenario, ::testing::Range(1, 21));

// Beyond the paper (scenarios/icy_bend.toml): a bend on ice at 94 % of the friction
// limit, the curvature as the solvers' parameter. Every call solved, the car stays in its
// lane (|ey| <= 1 m through the bend) and within 1 m/s of 10 m/s, and the friction
// estimate stays within 0.03 RMS of 0.3 (the bend excites the lateral tyre forces).
class Bend : public ::testing::TestWithParam<int> {};

TEST_P(Bend, KeepsItsLaneNearTheFrictionLimit) {
  const VehicleRun r = run(GetParam(), kBend);
  const auto& j = r.ev.summary;
  ASSERT_FALSE(r.log.aborted) << r.log.abort_reason;
  for (const char* who : {"controller", "estimator"}) {
    EXPECT_EQ(j["status_counts"][who]["status"].value("solved", 0), r.log.samples) << who;
    EXPECT_EQ(j["status_counts"][who]["prepare_status"].value("solved", 0), r.log.samples) << who;
  }
  EXPECT_FALSE(j["collision"].get<bool>());
  EXPECT_GT(j["min_clearance_m"][0].get<double>(), 0.0);
  ASSERT_EQ(j["estimation"].size(), 1u);
  EXPECT_LT(j["estimation"][0]["segments"][0]["rms_error"].get<double>(), 0.03);
  EXPECT_TRUE(r.ev.success) << j["failed_criteria"].dump();
}

INSTANTIATE_TEST_SUITE_P(Seeds, Bend, ::testing::Range(1, 6));

// The same seed gives the same run (the noise comes only from the seeded generator).
TEST(PaperScenarioDeterminism, SameSeedSameTrajectory) {
  const VehicleRun a = run(3), b = run(3);
  ASSERT_EQ(a.log.x.size(), b.log.x.size());
  for (std::size_t i = 0; i < a.log.x.size(); ++i) ASSERT_EQ(a.log.x[i], b.log.x[i]) << i;
}

// One and two solver threads give bitwise the same run: the parallel integration and
// condensing split the work into tasks whose arithmetic does not depend on the schedule
// (NMPC and MHE both run multi-threaded here).
TEST(PaperScenarioDeterminism, OneAndTwoThreadsGiveBitwiseTheSameRun) {
  const Scenario sc = load_scenario(kScenario);
  const rtigen::sim::Setup st = check_scenario(sc, builtin_registry());
  const RunLog a = run_closed_loop(sc, st, run_options(sc, 3, 1));
  const RunLog b = run_closed_loop(sc, st, run_options(sc, 3, 2));
  ASSERT_EQ(a.x.size(), b.x.size());
  ASSERT_EQ(a.u.size(), b.u.size());
  ASSERT_EQ(a.xhat.size(), b.xhat.size());
  ASSERT_FALSE(a.xhat.empty());
  for (std::size_t i = 0; i < a.u.size(); ++i) ASSERT_EQ(a.u[i], b.u[i]) << "u " << i;
  for (std::size_t i = 0; i < a.xhat.size(); ++i) ASSERT_EQ(a.xhat[i], b.xhat[i]) << "xhat " << i;
  for (std::size_t i = 0; i < a.x.size(); ++i) ASSERT_EQ(a.x[i], b.x[i]) << "x " << i;
}

}  // namespace
