#include "plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rtigen::sim {

Plant::Plant(const rtigen_model_interface& model, int substeps, std::vector<double> params,
             std::vector<ParamProfile> profiles, std::vector<int> profile_param)
    : model_(model),
      substeps_(substeps),
      spatial_(model.independent && std::string(model.independent) != "t" && model.rate),
      p_const_(std::move(params)),
      profiles_(std::move(profiles)),
      profile_param_(std::move(profile_param)),
      z_(model.nx + (spatial_ ? 1 : 0), 0.0),
      u_(std::max(model.nu, 1), 0.0),
      rk4_(z_.size()) {
  if (substeps < 1) throw std::invalid_argument("Plant: substeps must be >= 1");
  p_const_.resize(std::max(model.np, 1), 0.0);
  p_ = p_const_;
  if (profiles_.size() != profile_param_.size())
    throw std::invalid_argument("Plant: one parameter index per profile");
}

void Plant::reset(const std::vector<double>& x0, double t0, double independent0) {
  if (static_cast<int>(x0.size()) != model_.nx)
    throw std::invalid_argument("Plant::reset: x0 has the wrong size");
  std::copy(x0.begin(), x0.end(), z_.begin());
  if (spatial_) z_[model_.nx] = independent0;
  t_ = t0;
  update_params(t_, independent());
}

void Plant::set_params(const std::vector<double>& p) {
  if (static_cast<int>(p.size()) < model_.np)
    throw std::invalid_argument("Plant::set_params: too few values");
  std::copy(p.begin(), p.begin() + model_.np, p_const_.begin());
  p_ = p_const_;
  update_params(t_, independent());
}

void Plant::update_params(double t, double s) {
  for (std::size_t k = 0; k < profiles_.size(); ++k) {
    const ParamProfile& pr = profiles_[k];
    p_[profile_param_[k]] = pr.value_at(pr.over == "t" ? t : s);
  }
}

void Plant::step(const double* u, double dt) {
  for (int j = 0; j < model_.nu; ++j) u_[j] = u[j];
  const int nx = model_.nx;
  auto rhs = [&](double /*t*/, const double* z, double* zdot) {
    model_.f(z, u_.data(), p_.data(), zdot);
    if (spatial_) {
      double rate = 0.0;
      model_.rate(z, u_.data(), p_.data(), &rate);
      for (int i = 0; i < nx; ++i) zdot[i] *= rate;
      zdot[nx] = rate;
    }
  };
  const double h = dt / substeps_;
  for (int k = 0; k < substeps_; ++k) {
    const double tk = t_ + k * h;
    update_params(tk, spatial_ ? z_[nx] : tk);
    rk4_.step(rhs, tk, z_.data(), h);
    if (observer) observer(z_.data(), spatial_ ? z_[nx] : tk + h);
  }
  t_ += dt;
}

bool Plant::finite() const {
  for (double v : z_)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace rtigen::sim
