#pragma once
// Independent references for the integrator tests: the test models' f and f_jac by
// name, and a fine fixed-step classical RK4 (in C++, no shared code with the kernels)
// of the state and of the variational equations S' = J S + [0 | df/du | df/dp].
#include <string>
#include <vector>

struct ModelFns {
  int nx = 0, nu = 0, np = 0;
  void (*f)(const double*, const double*, const double*, double*) = nullptr;
  void (*f_jac)(const double*, const double*, const double*, double*, double*, double*,
                double*) = nullptr;
};
ModelFns model_fns(const std::string& name);

// A test point of each model: x, u, p.
struct TestPoint { std::vector<double> x, u, p; };
TestPoint test_point(const std::string& model);

// x(H) by `steps` RK4 steps.
std::vector<double> reference_end(const ModelFns& m, const TestPoint& t, double H, int steps);
// x(H) and S(H) = [dx/dx0 dx/du dx/dp] (nx x (nx+nu+np), column-major) by RK4 on the
// variational equations.
void reference_sens(const ModelFns& m, const TestPoint& t, double H, int steps,
                    std::vector<double>& x_end, std::vector<double>& S);
