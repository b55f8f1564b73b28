#include "registry.hpp"

namespace rtigen::sim {

namespace {
template <class Map>
std::string join_keys(const Map& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "" : ", ") + k;
  return out.empty() ? "none" : out;
}
}  // namespace

const rtigen_model_interface* Registry::model(const std::string& name) const {
  auto it = models.find(name);
  return it == models.end() ? nullptr : it->second();
}

const rtigen_solver_interface* Registry::solver(const std::string& name) const {
  auto it = solvers.find(name);
  return it == solvers.end() ? nullptr : it->second();
}

std::string Registry::model_names() const { return join_keys(models); }
std::string Registry::solver_names() const { return join_keys(solvers); }

}  // namespace rtigen::sim
