// Benchmark (reports, asserts nothing): preparation and feedback times of the generated
// RTI solvers in closed loop — median, p99, p99.9, max — with the distribution of the QP
// iterations (the plant pushed every 100 samples), solver memory (sizeof the struct),
// the Cortex-M7 code size of each solver's .c (-O2), and how the step grows with N and
// with the state dimension (chain of masses); beside them the instructions per call of
// the solvers instructions.py measures (bench_instructions.hpp: x86 -O2 / -O3, QEMU's
// Cortex-M7 and Cortex-M4F), read from --instructions FILE (default
// bench_instructions.json) and copied into OUT.json's "instructions".
//
//   bench_rti OUT.json [--chain EXE]... [--size NAME=FILE.c]... [--arm-gcc PATH]
//             [--instructions FILE] [--paced] [--period-us P] [--samples K]
//             [--kick-every K] [--only NAME]
//
// The --chain executables (bench_chain.cpp, one per n_masses / N) write one row each;
// their rows are merged into OUT.json and the table (not with --only). The loop options
// are bench_common.hpp's.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "bench_common.hpp"
#include "bench_instructions.hpp"
#include "crane_model.h"
#include "crane_nmpc.h"
#include "crane_nmpc50.h"
#include "pendulum_model.h"
#include "pendulum_swingup.h"
#include "plant.hpp"
#include "vehicle_model.h"
#include "vehicle_nmpc.h"

namespace {

pendulum_swingup_solver pend;
crane_nmpc_solver crane10;
crane_nmpc50_solver crane50;
vehicle_nmpc_solver vehicle;

// The paper's vehicle NMPC (models/vehicle_nmpc.rti, spatial: 1 m per interval) on a
// straight road at 10 m/s, mu = 0.3, starting 1 m left of the centreline with the drive
// torque that holds the speed; the plant is the generated model (RK4, 1 cm steps).
const double vehicle_p[2] = {0.0, 0.3};
std::vector<double> vehicle_x0() {
  const double om = 10 / 0.344;
  return {1.0, 0, 10, 0, 0, 0, 0, 0, 0, om, om, om, om, 0, 0};
}

// text bytes of FILE compiled for a Cortex-M7 (-O2), -1 if the compiler is missing
long cortex_m7_text(const std::string& gcc, const std::string& file) {
  std::string size = gcc.substr(0, gcc.rfind("gcc")) + "size";
  std::string obj = "bench_rti_m7.o";
  std::string cmd = "'" + gcc + "' -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -std=c89 -O2 -c '" +
                    file + "' -o " + obj + " 2>/dev/null && '" + size + "' " + obj + " | tail -1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  long text = -1;
  if (std::fscanf(p, "%ld", &text) != 1) text = -1;
  pclose(p);
  std::remove(obj.c_str());
  return text;
}

// --max-qp-iterations: the QP's cap, after init
template <class Set, class Solver>
void cap(Set set, Solver* s) {
  if (bench::options().max_qp_iterations > 0) set(s, bench::options().max_qp_iterations);
}

// exponent a of t ~ n^a between two points
double exponent(double t0, double t1, double n0, double n1) { return std::log(t1 / t0) / std::log(n1 / n0); }

}  // namespace

int main(int argc, char** argv) {
  std::string out_file = argc > 1 ? argv[1] : "", arm_gcc, instructions_file = "bench_instructions.json";
  std::vector<std::string> chains;
  std::string loop_args;  // the loop options, passed on to the chain executables
  std::map<std::string, std::string> sources;
  for (int i = 2; i < argc; ++i) {
    const int at = i;
    if (bench::parse_option(i, argc, argv)) {
      for (int j = at; j <= i; ++j) loop_args += std::string(" '") + argv[j] + "'";
      continue;
    }
    if (i + 1 >= argc) break;
    std::string opt = argv[i], val = argv[++i];
    if (opt == "--chain") chains.push_back(val);
    else if (opt == "--arm-gcc") arm_gcc = val;
    else if (opt == "--instructions") instructions_file = val;
    else if (opt == "--size" && val.find('=') != std::string::npos)
      sources[val.substr(0, val.find('='))] = val.substr(val.find('=') + 1);
  }

  nlohmann::json out = nlohmann::json::array();
  auto pend_plant = [](std::vector<double>& x, const std::vector<double>& u) {
    rk4_plant([](const double* a, const double* b, double* f) { pendulum_f(a, b, nullptr, f); }, x, u,
              2.0 / PENDULUM_SWINGUP_N, 20);
  };
  if (bench::wanted("pendulum_swingup")) out.push_back(bench::run(
      "pendulum_swingup", PENDULUM_SWINGUP_N, PENDULUM_NX, PENDULUM_SWINGUP_NZ, PENDULUM_SWINGUP_NC, sizeof pend,
      {0, M_PI, 0, 0}, 1, 400,
      [](std::vector<double>& x) { pendulum_swingup_init(&pend); cap(pendulum_swingup_set_max_qp_iterations, &pend); pendulum_swingup_set_state_guess(&pend, -1, x.data()); },
      [] { pendulum_swingup_prepare(&pend); },
      [](std::vector<double>& x, std::vector<double>& u) { pendulum_swingup_feedback(&pend, x.data(), u.data()); },
      [] { pendulum_swingup_shift(&pend); }, pend_plant, &pend.qp_iterations,
      {2.0 / PENDULUM_SWINGUP_N, {0, 0, 0, 2.0}}));
  auto crane_plant = [](double dt) {
    return [dt](std::vector<double>& x, const std::vector<double>& u) {
      rk4_plant([](const double* a, const double* b, double* f) { crane_f(a, b, nullptr, f); }, x, u, dt, 50);
    };
  };
  // the crane's push: the load swinging at 0.5 rad/s
  if (bench::wanted("crane_nmpc")) out.push_back(bench::run(
      "crane_nmpc", CRANE_NMPC_N, CRANE_NX, CRANE_NMPC_NZ, CRANE_NMPC_NC, sizeof crane10, {0, 0, 0.8, 0, 0, 0}, 2, 400,
      [](std::vector<double>& x) { crane_nmpc_init(&crane10); cap(crane_nmpc_set_max_qp_iterations, &crane10); crane_nmpc_set_state_guess(&crane10, -1, x.data()); },
      [] { crane_nmpc_prepare(&crane10); },
      [](std::vector<double>& x, std::vector<double>& u) { crane_nmpc_feedback(&crane10, x.data(), u.data()); },
      [] { crane_nmpc_shift(&crane10); }, crane_plant(0.1), &crane10.qp_iterations,
      {0.1, {0, 0, 0, 0, 0, 0.5}}));
  if (bench::wanted("crane_nmpc50")) out.push_back(bench::run(
      "crane_nmpc50", CRANE_NMPC50_N, CRANE_NX, CRANE_NMPC50_NZ, CRANE_NMPC50_NC, sizeof crane50, {0, 0, 0.8, 0, 0, 0},
      2, 400,
      [](std::vector<double>& x) { crane_nmpc50_init(&crane50); cap(crane_nmpc50_set_max_qp_iterations, &crane50); crane_nmpc50_set_state_guess(&crane50, -1, x.data()); },
      [] { crane_nmpc50_prepare(&crane50); },
      [](std::vector<double>& x, std::vector<double>& u) { crane_nmpc50_feedback(&crane50, x.data(), u.data()); },
      [] { crane_nmpc50_shift(&crane50); }, crane_plant(0.05), &crane50.qp_iterations,
      {0.05, {0, 0, 0, 0, 0, 0.5}}));

  // the vehicle's push: 0.5 m sideways and 0.05 rad of heading (a gust)
  if (bench::wanted("vehicle_nmpc")) out.push_back(bench::run(
      "vehicle_nmpc", VEHICLE_NMPC_N, VEHICLE_NX, VEHICLE_NMPC_NZ, VEHICLE_NMPC_NC, sizeof vehicle, vehicle_x0(),
      VEHICLE_NU, 400,
      [](std::vector<double>& x) {
        const double u[VEHICLE_NU] = {0, 12.64, 0, 0, 0, 0};
        vehicle_nmpc_init(&vehicle); cap(vehicle_nmpc_set_max_qp_iterations, &vehicle);
        vehicle_nmpc_set_params(&vehicle, -1, vehicle_p);
        vehicle_nmpc_set_state_guess(&vehicle, -1, x.data());
        vehicle_nmpc_set_control_guess(&vehicle, -1, u);
      },
      [] { vehicle_nmpc_prepare(&vehicle); },
      [](std::vector<double>& x, std::vector<double>& u) { vehicle_nmpc_feedback(&vehicle, x.data(), u.data()); },
      [] { vehicle_nmpc_shift(&vehicle); },
      [](std::vector<double>& x, const std::vector<double>& u) {
        rk4_plant([](const double* a, const double* b, double* f) { vehicle_f(a, b, vehicle_p, f); }, x, u,
                  20.0 / VEHICLE_NMPC_N, 100);
      },
      &vehicle.qp_iterations, {20.0 / VEHICLE_NMPC_N / 10.0, {0.5, 0.05}, &vehicle.qp_predict_iterations}));

  for (size_t c = 0; c < chains.size() && bench::options().only.empty(); ++c) {
    std::string tmp = "bench_chain_row_" + std::to_string(c) + ".json";
    if (std::system(("'" + chains[c] + "' " + tmp + loop_args).c_str()) != 0) continue;
    std::ifstream in(tmp);
    nlohmann::json rows = nlohmann::json::parse(in, nullptr, false);
    std::remove(tmp.c_str());
    if (rows.is_array())
      for (auto& r : rows) out.push_back(r);
  }
  for (auto& r : out) {
    std::string name = r["solver"], key = r.contains("n_masses") ? name : name;
    auto it = sources.find(key);
    r["cortex_m7_text_bytes"] = it != sources.end() && !arm_gcc.empty() ? cortex_m7_text(arm_gcc, it->second) : -1;
  }

  std::printf("%s, %s; times in us\n", bench::options().paced ? "paced (each sample at its tick)" : "back to back",
              std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "OMP_WAIT_POLICY unset");
  std::printf("%-18s %4s %3s %4s %4s | %-35s | %-35s | %-14s | %8s | %8s\n", "solver", "N", "nx", "nz", "nc",
              "prepare median p99 p99.9 max", "feedback median p99 p99.9 max", "QP it med/max", "memory B",
              "M7 text");
  for (auto& r : out) {
    // -1: no size asked for (the sources and arm-none-eabi-gcc come from ctest's arguments)
    const long m7 = r["cortex_m7_text_bytes"].get<long>();
    const std::string m7s = m7 < 0 ? "-" : std::to_string(m7);
    const nlohmann::json &p = r["prepare_us"], &f = r["feedback_us"], &it = r["qp_iterations"];
    std::printf("%-18s %4d %3d %4d %4d | %8.1f %8.1f %8.1f %8.1f | %8.1f %8.1f %8.1f %8.1f | %6.0f %6.0f | %8zu | %8s\n",
                r["solver"].get<std::string>().c_str(), r["N"].get<int>(), r["nx"].get<int>(),
                r["qp_variables"].get<int>(), r["qp_rows"].get<int>(), p["median"].get<double>(),
                p["p99"].get<double>(), p["p99.9"].get<double>(), p["max"].get<double>(),
                f["median"].get<double>(), f["p99"].get<double>(), f["p99.9"].get<double>(),
                f["max"].get<double>(), it["median"].get<double>(), it["max"].get<double>(),
                r["memory_bytes"].get<size_t>(), m7s.c_str());
  }
  std::printf("p99.9 / median: prepare, feedback; QP iterations per feedback (all samples | the 10 after each push),\n"
              "histogram count by iterations\n");
  for (auto& r : out) {
    std::printf("%-18s %5.2f %5.2f |", r["solver"].get<std::string>().c_str(),
                r["prepare_us"]["p99.9_over_median"].get<double>(), r["feedback_us"]["p99.9_over_median"].get<double>());
    const char* keys[3][2] = {{"qp_iterations", "all"}, {"qp_iterations_after_kick", "after"},
                              {"prepare_qp_iterations", "prepare"}};
    for (auto& k : keys) {
      if (!r.contains(k[0])) continue;
      const nlohmann::json& it = r[k[0]];
      std::printf(" %s p50 %.0f p99 %.0f max %.0f [", k[1],
                  it["median"].get<double>(), it["p99"].get<double>(), it["max"].get<double>());
      std::printf("%s ]", bench::histogram_text(it).c_str());
    }
    std::printf("\n");
  }

  // growth: the step (prepare + feedback medians) against N at n_masses 4, and against
  // nx at N = 20; exponents between neighbouring points (O(N^2) condensing, O(N^3) factor)
  nlohmann::json growth = {{"with_N", nlohmann::json::array()}, {"with_nx", nlohmann::json::array()}};
  std::vector<const nlohmann::json*> byN, byNx;
  for (auto& r : out)
    if (r.contains("n_masses")) {
      if (r["n_masses"] == 4) byN.push_back(&r);
      if (r["N"] == 20) byNx.push_back(&r);
    }
  auto by = [](const char* k) {
    return [k](const nlohmann::json* a, const nlohmann::json* b) { return (*a)[k].get<int>() < (*b)[k].get<int>(); };
  };
  std::sort(byN.begin(), byN.end(), by("N"));
  std::sort(byNx.begin(), byNx.end(), by("nx"));
  auto report = [&](const std::vector<const nlohmann::json*>& v, const char* k, nlohmann::json& dst) {
    for (size_t i = 0; i + 1 < v.size(); ++i) {
      const nlohmann::json &a = *v[i], &b = *v[i + 1];
      double e = exponent(a["step_us_median"].get<double>(), b["step_us_median"].get<double>(), a[k].get<double>(),
                          b[k].get<double>()),
             ep = exponent(a["prepare_us"]["median"].get<double>(), b["prepare_us"]["median"].get<double>(),
                           a[k].get<double>(), b[k].get<double>()),
             ef = exponent(a["feedback_us"]["median"].get<double>(), b["feedback_us"]["median"].get<double>(),
                           a[k].get<double>(), b[k].get<double>());
      std::printf("growth with %-2s %3d -> %3d: step ~ %s^%.2f (prepare ^%.2f, feedback ^%.2f)\n", k,
                  a[k].get<int>(), b[k].get<int>(), k, e, ep, ef);
      dst.push_back({{"from", a[k]}, {"to", b[k]}, {"step_exponent", e}, {"prepare_exponent", ep},
                     {"feedback_exponent", ef}});
    }
  };
  report(byN, "N", growth["with_N"]);
  report(byNx, "nx", growth["with_nx"]);
  std::vector<std::string> timed;
  for (auto& r : out) timed.push_back(r["solver"]);
  const nlohmann::json instructions = bench::instruction_report(instructions_file, timed);
  if (!out_file.empty())
    std::ofstream(out_file) << nlohmann::json({{"solvers", out}, {"growth", growth}, {"instructions", instructions}})
                                   .dump(2)
                            << "\n";
  return 0;
}
