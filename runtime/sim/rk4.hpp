#pragma once
// The classical fourth-order Runge-Kutta method, for the plant: x' = f(t, x).
// Rk4 owns its stage storage (sized once), so stepping allocates nothing.
#include <cstddef>
#include <vector>

namespace rtigen::sim {

class Rk4 {
 public:
  explicit Rk4(std::size_t n) : n_(n), k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n) {}
  std::size_t size() const { return n_; }

  // One step of length h from (t, x), in place. f(t, const double* x, double* xdot).
  template <class F>
  void step(F&& f, double t, double* x, double h) {
    f(t, x, k1_.data());
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + 0.5 * h * k1_[i];
    f(t + 0.5 * h, tmp_.data(), k2_.data());
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + 0.5 * h * k2_[i];
    f(t + 0.5 * h, tmp_.data(), k3_.data());
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = x[i] + h * k3_[i];
    f(t + h, tmp_.data(), k4_.data());
    for (std::size_t i = 0; i < n_; ++i)
      x[i] += h / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
  }

  // `steps` equal steps over [t, t + T].
  template <class F>
  void integrate(F&& f, double t, double* x, double T, int steps) {
    const double h = T / steps;
    for (int k = 0; k < steps; ++k) step(f, t + k * h, x, h);
  }

 private:
  std::size_t n_;
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace rtigen::sim
