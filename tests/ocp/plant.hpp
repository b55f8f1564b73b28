#pragma once
// The plant of the closed-loop tests: the model's true dynamics integrated with RK4
// and many substeps (finer than any controller's discretisation).
#include <vector>

template <class F>
void rk4_plant(F f, std::vector<double>& x, const std::vector<double>& u, double dt, int substeps) {
  const size_t n = x.size();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), t(n);
  const double h = dt / substeps;
  for (int s = 0; s < substeps; ++s) {
    f(x.data(), u.data(), k1.data());
    for (size_t i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k1[i];
    f(t.data(), u.data(), k2.data());
    for (size_t i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k2[i];
    f(t.data(), u.data(), k3.data());
    for (size_t i = 0; i < n; ++i) t[i] = x[i] + h * k3[i];
    f(t.data(), u.data(), k4.data());
    for (size_t i = 0; i < n; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}
