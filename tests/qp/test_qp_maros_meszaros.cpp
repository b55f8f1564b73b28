// The 45 Maros-Meszaros problems with n <= 300, solved by the dual active-set kernel
// (proximal variant when P is singular), no interior-point fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mm_reader.hpp"
#include "qp_driver.hpp"

namespace {

struct Entry {
  std::string name;
  int n, m;
  bool pd;
};

std::string data_dir() { return std::string(RTIGEN_SHARED_DIR) + "/data/maros_meszaros"; }

// The data live in shared/ beside the checkout (RTIGEN_SHARED_DIR), not in the
// repository: a clone without it skips these tests and says where it looked.
bool have_data() { return std::ifstream(data_dir() + "/INDEX").good(); }

std::vector<Entry> read_index() {
  std::vector<Entry> out;
  std::ifstream in(data_dir() + "/INDEX");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Entry e;
    std::string pd;
    ls >> e.name >> e.n >> e.m >> pd;
    e.pd = pd == "yes";
    out.push_back(e);
  }
  return out;
}

class MarosMeszaros : public ::testing::TestWithParam<Entry> {};

TEST_P(MarosMeszaros, SolvesToRelativeGap1e6) {
  const Entry e = GetParam();
  auto prob = rtigen::qp::read_maros_meszaros(data_dir() + "/" + e.name + ".qp");
  ASSERT_EQ(prob.n, e.n);
  ASSERT_EQ(prob.m, e.m);
  rtigen::qp::DenseSolveOptions opt;
  opt.allow_fallback = false;
  auto r = rtigen::qp::solve_dense(prob, opt);
  const double gap = std::fabs(r.objective - prob.optimal_cost) / std::max(1.0, std::fabs(prob.optimal_cost));
  std::printf("%-9s n=%3d m=%4d %-20s iter=%5d prox=%4d f=% .10e gap=%.1e kkt: primal %.1e dual %.1e compl %.1e  %.3f s\n",
              e.name.c_str(), e.n, e.m, rtigen::qp::solver_name(r.solver), r.iterations,
              r.prox_iterations, r.objective, gap, r.kkt.primal, r.kkt.dual, r.kkt.comp, r.seconds);
  RecordProperty("relative_gap", std::to_string(gap));
  ASSERT_EQ(r.status, RTI_QP_SOLVED) << rtigen::qp::status_name(r.status);
  EXPECT_LE(gap, 1e-6);
  EXPECT_EQ(r.solver, e.pd ? RTI_QP_SOLVER_ACTIVE_SET : RTI_QP_SOLVER_PROXIMAL);
  const double scale = 1.0 + std::fabs(prob.optimal_cost);
  EXPECT_LE(r.kkt.primal, 1e-6 * scale);
}

std::vector<Entry> entries() {
  auto v = read_index();
  return v;
}

INSTANTIATE_TEST_SUITE_P(All, MarosMeszaros, ::testing::ValuesIn(entries()),
                         [](const ::testing::TestParamInfo<Entry>& i) { return i.param.name; });
// without the data there are no cases; the index test below reports why
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(MarosMeszaros);

TEST(MarosMeszarosIndex, Lists45Problems) {
  if (!have_data())
    GTEST_SKIP() << "no " << data_dir() << "/INDEX: configure with -DRTIGEN_SHARED_DIR=<shared/>";
  EXPECT_EQ(read_index().size(), 45u);
}

}  // namespace
