#pragma once
// Hand-written reference physics for the small models in models/, to check the code the
// generator emits from the .rti files against. Derived from the mechanics directly (a
// mass-matrix solve for the pendulum, a projection of the load's acceleration for the
// crane), not transcribed from the DSL files; only the constants and the state, control
// and sign conventions are shared with them (keep them in step with models/*.rti).
//
// Every function is a template on the scalar type, so the same code runs with double,
// long double or an automatic-differentiation type such as ceres::Jet (math functions are
// called unqualified after `using std::sin` etc., so argument-dependent lookup finds the
// Jet overloads).
#include <cmath>

namespace rtigen::reference {

// ---------------------------------------------------------------------------------------
// Inverted pendulum on a cart (models/pendulum.rti).
//   x = [p, theta, v, omega], u = [F]; theta = 0 upright, the bob at
//   (p - l*sin(theta), l*cos(theta)); cart mass M, bob mass m, rod length l.
struct PendulumConstants {
  static constexpr double M = 1.0;   // cart [kg]
  static constexpr double m = 0.1;   // bob [kg]
  static constexpr double l = 0.8;   // rod [m]
  static constexpr double g = 9.81;  // [m/s^2]
};

template <class T>
void pendulum_rhs(const T* x, const T* u, T* xdot) {
  using std::cos;
  using std::sin;
  using K = PendulumConstants;
  const T& theta = x[1];
  const T& v = x[2];
  const T& omega = x[3];
  const T& F = u[0];
  const T s = sin(theta), c = cos(theta);
  // Lagrangian L = T - V with generalised coordinates q = (p, theta):
  //   kinetic T = 1/2 M v^2 + 1/2 m |d/dt (p - l s, l c)|^2
  //             = 1/2 (M + m) v^2 - m l c v omega + 1/2 m l^2 omega^2,
  //   potential V = m g l c.
  // Equations: Mq * qdd = Q - dMq/dt*qd + dT/dq - dV/dq, i.e.
  //   [ M + m   -m l c ] [ dv     ]   [ F - m l s omega^2 ]
  //   [ -m l c   m l^2 ] [ domega ] = [ m g l s           ]
  const T a11 = T(K::M + K::m);
  const T a12 = -K::m * K::l * c;
  const T a22 = T(K::m * K::l * K::l);
  const T b1 = F - K::m * K::l * s * omega * omega;
  const T b2 = K::m * K::g * K::l * s;
  const T det = a11 * a22 - a12 * a12;
  xdot[0] = v;
  xdot[1] = omega;
  xdot[2] = (b1 * a22 - a12 * b2) / det;  // Cramer's rule
  xdot[3] = (a11 * b2 - a12 * b1) / det;
}

// The bob's position (horizontal, height above the hinge) [m] (output `bob`).
template <class T>
void pendulum_bob(const T* x, T* y) {
  using std::cos;
  using std::sin;
  using K = PendulumConstants;
  y[0] = x[0] - K::l * sin(x[1]);
  y[1] = K::l * cos(x[1]);
}

// ---------------------------------------------------------------------------------------
// Overhead crane (models/crane.rti; Vukov et al., ACC 2012, ACADO's crane example).
//   x = [xC, vC, xL, vL, theta, omega], u = [uC, uL] (servo drive inputs [V]);
//   the load at (xC + xL*sin(theta), -xL*cos(theta)) (z up), theta = 0 hanging down.
struct CraneConstants {
  static constexpr double tau1 = 0.012790605943772;  // cart drive time constant [s]
  static constexpr double a1 = 0.047418203070092;    // cart drive gain [m/s/V]
  static constexpr double tau2 = 0.024695192379264;  // winch time constant [s]
  static constexpr double a2 = 0.034087337273386;    // winch gain [m/s/V]
  static constexpr double g = 9.81;                  // [m/s^2]
};

template <class T>
void crane_rhs(const T* x, const T* u, T* xdot) {
  using std::cos;
  using std::sin;
  using K = CraneConstants;
  const T& vC = x[1];
  const T& L = x[2];
  const T& dL = x[3];
  const T& th = x[4];
  const T& om = x[5];
  // Velocity-controlled drives: first-order lags from the input to the velocity.
  const T aC = (K::a1 * u[0] - vC) / K::tau1;
  const T aL = (K::a2 * u[1] - dL) / K::tau2;
  // The cart and the cable length move as the drives prescribe; the load is a point mass
  // and the cable pulls only along itself, so the load's acceleration along the swing
  // direction e_t = (cos th, sin th) equals gravity's component along it.
  // Load position r = (xC + L sin th, -L cos th); its acceleration, split into the part
  // that does not contain th'' and the part L*th''*e_t:
  const T s = sin(th), c = cos(th);
  const T acc0_x = aC + aL * s + T(2.0) * dL * om * c - L * om * om * s;
  const T acc0_z = -aL * c + T(2.0) * dL * om * s + L * om * om * c;
  // e_t . (acc0 + L th'' e_t) = e_t . (0, -g)
  const T grav_t = -K::g * s;
  const T acc0_t = acc0_x * c + acc0_z * s;
  xdot[0] = vC;
  xdot[1] = aC;
  xdot[2] = dL;
  xdot[3] = aL;
  xdot[4] = om;
  xdot[5] = (grav_t - acc0_t) / L;
}

// The load's position: horizontal, depth below the rail [m] (output `load`).
template <class T>
void crane_load(const T* x, T* y) {
  using std::cos;
  using std::sin;
  y[0] = x[0] + x[2] * sin(x[4]);
  y[1] = x[2] * cos(x[4]);
}

}  // namespace rtigen::reference
