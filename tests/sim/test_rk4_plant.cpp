// The plant integrator: RK4's order on a problem with a known solution (a C++ lambda and
// the generated oscillator), the spatial model's time integration, parameter profiles, and
// the generated pendulum's conserved quantities.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "models/reference_physics.hpp"
#include "plant.hpp"
#include "rk4.hpp"
#include "rtigen_interface.h"

extern "C" {
const struct rtigen_model_interface* sim_oscillator_model_interface(void);
const struct rtigen_model_interface* sim_spatial_model_interface(void);
const struct rtigen_model_interface* pendulum_model_interface(void);
}

using namespace rtigen::sim;

namespace {

// q'' = -w^2 q: the error at T of `steps` RK4 steps.
double lambda_error(int steps) {
  const double w = 2.0, T = 2.0;
  Rk4 rk(2);
  double x[2] = {1.0, 0.5};
  rk.integrate([&](double, const double* z, double* zd) { zd[0] = z[1]; zd[1] = -w * w * z[0]; },
               0.0, x, T, steps);
  const double q = std::cos(w * T) + 0.5 / w * std::sin(w * T);
  const double dq = -w * std::sin(w * T) + 0.5 * std::cos(w * T);
  return std::hypot(x[0] - q, x[1] - dq);
}

double plant_error(int substeps) {
  const rtigen_model_interface& m = *sim_oscillator_model_interface();
  Plant plant(m, substeps);
  plant.reset({1.0, 0.5});
  const double u = 0.0, w = 2.0;
  for (int k = 0; k < 4; ++k) plant.step(&u, 0.5);  // T = 2 in 4 samples
  const double T = 2.0;
  const double q = std::cos(w * T) + 0.5 / w * std::sin(w * T);
  const double dq = -w * std::sin(w * T) + 0.5 * std::cos(w * T);
  return std::hypot(plant.x()[0] - q, plant.x()[1] - dq);
}

double pendulum_energy(const double* x) {
  using K = rtigen::reference::PendulumConstants;
  const double c = std::cos(x[1]), v = x[2], om = x[3];
  return 0.5 * (K::M + K::m) * v * v - K::m * K::l * c * v * om +
         0.5 * K::m * K::l * K::l * om * om + K::m * K::g * K::l * c;
}
double pendulum_momentum(const double* x) {
  using K = rtigen::reference::PendulumConstants;
  return (K::M + K::m) * x[2] - K::m * K::l * std::cos(x[1]) * x[3];
}

}  // namespace

TEST(Rk4, ConvergesWithOrderFourOnALambda) {
  double e1 = lambda_error(20), e2 = lambda_error(40), e3 = lambda_error(80);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.15);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.15);
}

TEST(Rk4, IsExactForCubics) {
  Rk4 rk(1);
  double x = 0.0;
  rk.step([](double t, const double*, double* xd) { xd[0] = 3 * t * t; }, 1.0, &x, 2.0);
  EXPECT_NEAR(x, 27.0 - 1.0, 1e-12);  // t^3 from 1 to 3
}

TEST(Plant, GeneratedOscillatorConvergesWithOrderFour) {
  double e1 = plant_error(5), e2 = plant_error(10), e3 = plant_error(20);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.2);
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.2);
  EXPECT_LT(e3, 1e-6);
}

TEST(Plant, SpatialModelIsIntegratedInTime) {
  const rtigen_model_interface& m = *sim_spatial_model_interface();
  ASSERT_STREQ(m.independent, "s");
  Plant plant(m, 10, {1.0});  // gain = 1
  ASSERT_TRUE(plant.spatial());
  plant.reset({0.0, 2.0}, 0.0, 5.0);  // y, v = 2 m/s, s0 = 5 m
  const double a = 0.5;
  for (int k = 0; k < 10; ++k) plant.step(&a, 0.1);
  EXPECT_NEAR(plant.x()[0], 1.0, 1e-12);          // y counts time
  EXPECT_NEAR(plant.x()[1], 2.5, 1e-12);          // v0 + a t
  EXPECT_NEAR(plant.independent(), 5.0 + 2.0 + 0.25, 1e-12);  // s0 + v0 t + a t^2 / 2
  EXPECT_NEAR(plant.time(), 1.0, 1e-12);
}

TEST(Plant, ParameterProfileOverTheIndependentVariable) {
  const rtigen_model_interface& m = *sim_spatial_model_interface();
  ParamProfile gain{"gain", "s", {0.0, 1.0}, {1.0, 2.0}};
  Plant plant(m, 1000, {0.0}, {gain}, {0});
  plant.reset({0.0, 2.0});
  const double a = 0.5;
  plant.step(&a, 1.0);
  const double t1 = (-2.0 + std::sqrt(4.0 + 2.0 * a * 1.0)) / a;  // s(t1) = 1
  const double v = 2.0 + a * t1 + 2.0 * a * (1.0 - t1);
  EXPECT_NEAR(plant.x()[1], v, 2e-3);  // the jump lands on a 1 ms step boundary
  EXPECT_DOUBLE_EQ(plant.params()[0], 2.0);

  ParamProfile over_t{"gain", "t", {0.0, 0.5}, {0.0, 1.0}};
  Plant p2(m, 10, {0.0}, {over_t}, {0});
  p2.reset({0.0, 2.0});
  for (int k = 0; k < 10; ++k) p2.step(&a, 0.1);
  EXPECT_NEAR(p2.x()[1], 2.0 + a * 0.5, 1e-12);  // gain 0 before t = 0.5, 1 after
}

TEST(Plant, GeneratedPendulumMatchesTheReferencePhysics) {
  const rtigen_model_interface& m = *pendulum_model_interface();
  ASSERT_EQ(m.nx, 4);
  ASSERT_EQ(m.nu, 1);
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    double x[4] = {d(gen), d(gen), d(gen), d(gen)}, u = 10 * d(gen), f[4], r[4];
    m.f(x, &u, nullptr, f);
    rtigen::reference::pendulum_rhs(x, &u, r);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i], r[i], 1e-12 * (1 + std::abs(r[i])));
  }
}

// Unforced, frictionless: energy and horizontal momentum are conserved over an open-loop
// run of 2 s at the scenario's plant resolution (20 ms samples, 20 RK4 substeps).
TEST(Plant, OpenLoopPendulumConservesEnergyAndMomentum) {
  const rtigen_model_interface& m = *pendulum_model_interface();
  for (double theta0 : {0.3, 3.0}) {  // falling from near upright; swinging near hanging
    Plant plant(m, 20);
    plant.reset({0.0, theta0, 0.2, -0.5});
    const double E0 = pendulum_energy(plant.x()), P0 = pendulum_momentum(plant.x());
    const double F = 0.0;
    double drift = 0.0, theta_min = 1e9, theta_max = -1e9;
    for (int k = 0; k < 100; ++k) {
      plant.step(&F, 0.02);
      drift = std::max(drift, std::abs(pendulum_energy(plant.x()) - E0));
      EXPECT_NEAR(pendulum_momentum(plant.x()), P0, 1e-10);
      theta_min = std::min(theta_min, plant.x()[1]);
      theta_max = std::max(theta_max, plant.x()[1]);
    }
    EXPECT_LT(drift, 1e-7 * std::abs(E0) + 1e-9) << "theta0 " << theta0;
    if (theta0 == 3.0) {  // near hanging (pi): a bounded swing about pi
      EXPECT_GT(theta_min, 3.14159 - 1.0);
      EXPECT_LT(theta_max, 3.14159 + 1.0);
    } else {  // from near upright it falls through the bottom
      EXPECT_GT(std::abs(plant.x()[1] - theta0), 1.0);
    }
  }
}

// Pushing the cart: the work done by F equals the energy gained.
TEST(Plant, PendulumEnergyBalanceUnderForce) {
  const rtigen_model_interface& m = *pendulum_model_interface();
  Plant plant(m, 50);
  plant.reset({0.0, 3.14159, 0.0, 0.0});
  const double F = 2.0;
  const double E0 = pendulum_energy(plant.x());
  double p0 = plant.x()[0];
  for (int k = 0; k < 50; ++k) plant.step(&F, 0.02);
  EXPECT_NEAR(pendulum_energy(plant.x()) - E0, F * (plant.x()[0] - p0), 1e-8);
}
