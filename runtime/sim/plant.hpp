#pragma once
// The true plant: a generated model's right-hand side integrated in time with RK4.
//
// Time models: x' = f(x, u, p). Spatial models (independent variable s, rate = ds/dt):
// the plant integrates the augmented state [x; s] in time, dx/dt = f(x, u, p) * rate and
// ds/dt = rate, so sample times stay in seconds. Parameters: constant values, overridden by
// piecewise-constant profiles over t or s, evaluated at the start of every RK4 step (a jump
// therefore lands on a step boundary, at most one substep late).
#include <functional>
#include <vector>

#include "rk4.hpp"
#include "rtigen_interface.h"
#include "scenario.hpp"

namespace rtigen::sim {

class Plant {
 public:
  Plant(const rtigen_model_interface& model, int substeps, std::vector<double> params = {},
        std::vector<ParamProfile> profiles = {}, std::vector<int> profile_param = {});

  void reset(const std::vector<double>& x0, double t0 = 0.0, double independent0 = 0.0);
  // Holds u (nu values) over [t, t + dt] and advances.
  void step(const double* u, double dt);
  // Called after every RK4 substep with the state and the independent variable (s, or t).
  std::function<void(const double* x, double independent)> observer;

  const rtigen_model_interface& model() const { return model_; }
  bool spatial() const { return spatial_; }
  int nx() const { return model_.nx; }
  const double* x() const { return z_.data(); }
  std::vector<double> state() const { return {z_.begin(), z_.begin() + model_.nx}; }
  double time() const { return t_; }
  // s for a spatial model, t for a time model.
  double independent() const { return spatial_ ? z_[model_.nx] : t_; }
  const std::vector<double>& params() const { return p_; }  // as of the last step
  // New constant parameter values (np; profiles still override theirs).
  void set_params(const std::vector<double>& p);
  bool finite() const;

 private:
  void update_params(double t, double s);

  const rtigen_model_interface& model_;
  int substeps_;
  bool spatial_;
  std::vector<double> p_const_, p_;
  std::vector<ParamProfile> profiles_;
  std::vector<int> profile_param_;
  std::vector<double> z_, u_;
  double t_ = 0.0;
  Rk4 rk4_;
};

}  // namespace rtigen::sim
