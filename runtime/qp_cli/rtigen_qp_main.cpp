// rtigen-qp FILE.qp: solve a QP in the Maros-Meszaros text format with rtigen's dense
// solver and print one JSON object. Exit 0 solved, 1 not solved, 2 unreadable/malformed.
#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>

#include "mm_reader.hpp"
#include "qp_driver.hpp"
#include "version/version.hpp"

namespace {
nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Solve a dense QP (Maros-Meszaros text format) with rtigen's dual active-set solver"};
  app.set_version_flag("--version", "rtigen-qp " + rtigen::version_string());
  std::string file;
  bool ipm = false, no_fallback = false;
  int max_iter = 0;
  app.add_option("file", file, "problem file (.qp)")->required();
  app.add_flag("--ipm", ipm, "use the interior-point method only");
  app.add_flag("--no-fallback", no_fallback, "do not fall back to the interior-point method");
  app.add_option("--max-iter", max_iter, "iteration cap (0: default)")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  rtigen::qp::MarosMeszarosProblem prob;
  try {
    prob = rtigen::qp::read_maros_meszaros(file);
  } catch (const std::exception& e) {
    std::cerr << "rtigen-qp: " << e.what() << "\n";
    return 2;
  }
  try {
    rtigen::qp::DenseSolveOptions opt;
    opt.force_ipm = ipm;
    opt.allow_fallback = !no_fallback;
    opt.max_iter = max_iter;
    auto r = rtigen::qp::solve_dense(prob, opt);
    nlohmann::json j;
    j["name"] = prob.name;
    j["status"] = rtigen::qp::status_name(r.status);
    j["solver"] = rtigen::qp::solver_name(r.solver);
    j["iterations"] = r.iterations;
    j["prox_iterations"] = r.prox_iterations;
    j["objective"] = number(r.objective);
    if (std::isfinite(prob.optimal_cost)) {
      j["optimal_cost"] = prob.optimal_cost;
      j["relative_gap"] =
          number(std::fabs(r.objective - prob.optimal_cost) / std::max(1.0, std::fabs(prob.optimal_cost)));
    }
    j["kkt"] = {{"primal", number(r.kkt.primal)},
                {"dual", number(r.kkt.dual)},
                {"complementarity", number(r.kkt.comp)}};
    j["seconds"] = r.seconds;
    nlohmann::json x = nlohmann::json::array();
    for (double v : r.x) x.push_back(number(v));
    j["x"] = x;
    std::cout << j.dump() << "\n";
    return r.status == RTI_QP_SOLVED ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "rtigen-qp: " << e.what() << "\n";
    return 1;
  }
}
