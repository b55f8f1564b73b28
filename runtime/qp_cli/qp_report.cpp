#include "qp_report.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

namespace rtigen::qp {
namespace {

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

}  // namespace

std::string result_json(const MarosMeszarosProblem& p, const DenseSolveResult& r) {
  nlohmann::json j;
  j["name"] = p.name;
  j["status"] = status_name(r.status);
  j["solver"] = solver_name(r.solver);
  j["iterations"] = r.iterations;
  j["prox_iterations"] = r.prox_iterations;
  j["objective"] = number(r.objective);
  if (std::isfinite(p.optimal_cost)) {
    j["optimal_cost"] = p.optimal_cost;
    j["relative_gap"] =
        number(std::fabs(r.objective - p.optimal_cost) / std::max(1.0, std::fabs(p.optimal_cost)));
  }
  j["kkt"] = {{"primal", number(r.kkt.primal)},
              {"dual", number(r.kkt.dual)},
              {"complementarity", number(r.kkt.comp)}};
  j["seconds"] = r.seconds;
  nlohmann::json x = nlohmann::json::array();
  for (double v : r.x) x.push_back(number(v));
  j["x"] = x;
  // replace: a name that is not UTF-8 is printed with U+FFFD where its bad bytes were,
  // rather than dump() throwing type_error.316 after the problem was solved.
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace rtigen::qp
