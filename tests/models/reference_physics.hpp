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
#include <utility>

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

// ---------------------------------------------------------------------------------------
// Chain of masses (models/chain.rti; Wirsching, Bock, Diehl 2006; acados' layout).
//   n moving masses after an anchor at the origin; x = [pos (3n: x y z of mass 0..n-1,
//   the last the controlled end), vel (3(n-1): the free masses)], u = end velocity (3).
struct ChainConstants {
  static constexpr double mass = 0.033;  // [kg]
  static constexpr double D = 1.0;       // spring constant [N/m]
  static constexpr double L = 0.033;     // rest length [m]
  static constexpr double g = 9.81;      // [m/s^2], along -z
};

template <class T>
void chain_rhs(int n_masses, const T* x, const T* u, T* xdot) {
  using std::sqrt;
  using K = ChainConstants;
  const int n_free = n_masses - 1;
  const T* pos = x;
  const T* vel = x + 3 * n_masses;
  T* acc = xdot + 3 * n_masses;
  for (int i = 0; i < n_free; ++i) {
    acc[3 * i + 0] = T(0.0);
    acc[3 * i + 1] = T(0.0);
    acc[3 * i + 2] = T(-K::g);
  }
  // spring j joins point j-1 (the anchor for j = 0) to mass j; its tension acts on both
  for (int j = 0; j < n_masses; ++j) {
    T d[3];
    for (int k = 0; k < 3; ++k) d[k] = pos[3 * j + k] - (j > 0 ? pos[3 * (j - 1) + k] : T(0.0));
    const T len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const T tension_per_len = K::D * (1.0 - K::L / len);  // force = tension_per_len * d
    for (int k = 0; k < 3; ++k) {
      const T f = tension_per_len * d[k] / K::mass;
      if (j < n_free) acc[3 * j + k] -= f;             // pulls mass j back towards j-1
      if (j > 0) acc[3 * (j - 1) + k] += f;             // pulls mass j-1 towards j
    }
  }
  for (int i = 0; i < 3 * n_free; ++i) xdot[i] = vel[i];
  for (int k = 0; k < 3; ++k) xdot[3 * n_free + k] = u[k];
}

// ---------------------------------------------------------------------------------------
// The paper's four-wheel vehicle (models/vehicle.rti, models/include/vehicle_body.rti),
// written from ../shared/VEHICLE.md with vectors and frames rather than from the DSL
// text. Shares with the DSL file only the parameter values, the state / control order and
// the smoothing choices (which are part of the model's definition).
//   x = [ey, epsi, vx, vy, dpsi, r, p, wx, wy, om_fl, om_fr, om_rl, om_rr, delta, t]
//   u = [ddelta, Ta, Tb_fl, Tb_fr, Tb_rl, Tb_rr],  p = [kappa_r, mu]
struct VehicleConstants {
  static constexpr double g = 9.81;
  static constexpr double m = 1093.3, a = 1.156, b = 1.423, c = (1.387 + 1.364) / 4.0;
  static constexpr double h = 0.575, Ix = 207.3, Iy = 1565.8, Iz = 1791.6;
  static constexpr double kf = 24453, kr = 19636, Df = 1786, Dr = 1649;
  static constexpr double Re = 0.344, Iw = 1.7, CdA = 0.6, rho_air = 1.225;
  static constexpr double Bx = 11.58, Cx = 1.6411, Dx = 1.1739, Ex = 0.46403;
  static constexpr double By = 15.47, Cy = 1.3507, Dy = 1.0489, Ey = -0.0074722;
  static constexpr double rBx1 = 13.276, rBx2 = -13.778, rCx1 = 1.2568;
  static constexpr double rBy1 = 7.1433, rBy2 = 9.1916, rBy3 = -0.027856, rCy1 = 1.0719;
  static constexpr double eps_slip = 0.3, eps_drag = 0.1, om_guard = 1.0, w_om = 1.0;
  static constexpr double w_Fz = 50.0;
};

namespace detail {
template <class T>
T smooth_max(const T& x, double lo, double w) {  // 0.5*(x + lo + sqrt((x - lo)^2 + w^2))
  using std::sqrt;
  const T d = x - lo;
  return 0.5 * (x + lo + sqrt(d * d + w * w));
}
template <class T>
T smooth_abs(const T& x, double eps) {
  using std::sqrt;
  return sqrt(x * x + eps * eps);
}
// Pacejka's pure-slip curve y(s) = sin(C atan(B s - E (B s - atan(B s)))), without D*Fz.
template <class T>
T magic_formula(const T& slip, double B, double C, double E) {
  using std::atan;
  using std::sin;
  const T Bs = B * slip;
  return sin(C * atan(Bs - E * (Bs - atan(Bs))));
}
}  // namespace detail

// Time derivatives dx/dt (not divided by sdot), plus, if wanted, the tyre loads and the
// body-frame forces. Returns sdot = ds/dt.
template <class T>
T vehicle_time_rhs(const T* x, const T* u, const T* par, const T& mu, T* xdot,
                   T* Fz_out = nullptr, T* ax_ay_out = nullptr) {
  using std::atan;
  using std::cos;
  using std::sin;
  using K = VehicleConstants;
  using detail::magic_formula;
  using detail::smooth_abs;
  using detail::smooth_max;
  const T &ey = x[0], &epsi = x[1], &vx = x[2], &vy = x[3], &yaw_rate = x[4];
  const T &roll = x[5], &pitch = x[6], &roll_rate = x[7], &pitch_rate = x[8];
  const T* om = x + 9;
  const T& delta = x[13];
  const T& Ta = u[1];
  const T* Tb = u + 2;
  const T& kappa_r = par[0];

  // chassis rotation R = Ry(pitch) Rx(roll); row 3 gives the vertical displacement of a
  // body-fixed point (X, Y, 0): z = -sin(p) X + cos(p) sin(r) Y
  const T R31 = -sin(pitch), R32 = cos(pitch) * sin(roll);
  const double pos_x[4] = {K::a, K::a, -K::b, -K::b};
  const double pos_y[4] = {K::c, -K::c, K::c, -K::c};
  const double spring[4] = {K::kf, K::kf, K::kr, K::kr};
  const double damper[4] = {K::Df, K::Df, K::Dr, K::Dr};
  const double load_f = K::m * K::g * K::b / (K::a + K::b) / 2.0;  // static axle share
  const double load_r = K::m * K::g * K::a / (K::a + K::b) / 2.0;
  const double rest[4] = {load_f, load_f, load_r, load_r};

  // open differential: the axle torque split in the ratio om_rr : om_rl (the guard's
  // excess over om_rl + om_rr shared equally, so the two always add up to Ta)
  const T spin_sum = om[2] + om[3];
  const T den = smooth_max(spin_sum, K::om_guard, K::w_om);
  const T drive[4] = {T(0.0), T(0.0), Ta * (om[3] + 0.5 * (den - spin_sum)) / den,
                      Ta * (om[2] + 0.5 * (den - spin_sum)) / den};

  T Fx_total = T(0.0), Fy_total = T(0.0), yaw_moment = T(0.0);
  for (int w = 0; w < 4; ++w) {
    // suspension
    const T dz = R31 * pos_x[w] + R32 * pos_y[w];
    const T dz_rate = pos_y[w] * roll_rate - pos_x[w] * pitch_rate;  // small-angle rate
    const T Fz = smooth_max(rest[w] - spring[w] * dz - damper[w] * dz_rate, 0.0, K::w_Fz);
    if (Fz_out) Fz_out[w] = Fz;
    // contact point velocity v + (0, 0, yaw_rate) x (X, Y, 0), into the wheel's frame
    const T cvx = vx - yaw_rate * pos_y[w];
    const T cvy = vy + yaw_rate * pos_x[w];
    const T steer = (w < 2) ? delta : T(0.0);
    const T cs = cos(steer), sn = sin(steer);
    const T v_long = cs * cvx + sn * cvy;
    const T v_lat = -sn * cvx + cs * cvy;
    const T v_ref = smooth_abs(v_long, K::eps_slip);
    const T slip_angle = -atan(v_lat / v_ref);
    const T slip_ratio = (K::Re * om[w] - v_long) / v_ref;
    // combined-slip Magic Formula
    const T Fx_pure = mu * K::Dx * Fz * magic_formula(slip_ratio, K::Bx, K::Cx, K::Ex);
    const T Fy_pure = mu * K::Dy * Fz * magic_formula(slip_angle, K::By, K::Cy, K::Ey);
    const T Bxa = K::rBx1 * cos(atan(K::rBx2 * slip_ratio));
    const T Byk = K::rBy1 * cos(atan(K::rBy2 * (slip_angle - K::rBy3)));
    const T F_long = Fx_pure * cos(K::rCx1 * atan(Bxa * slip_angle));
    const T F_lat = Fy_pure * cos(K::rCy1 * atan(Byk * slip_ratio));
    // back into the body frame, forces and the moment about the CoG's z axis
    const T Fbx = cs * F_long - sn * F_lat;
    const T Fby = sn * F_long + cs * F_lat;
    Fx_total += Fbx;
    Fy_total += Fby;
    yaw_moment += pos_x[w] * Fby - pos_y[w] * Fbx;
    // wheel spin
    xdot[9 + w] = (drive[w] + Tb[w] - K::Re * F_long) / K::Iw;
  }
  const T drag = -0.5 * K::rho_air * K::CdA * vx * smooth_abs(vx, K::eps_drag);
  const T roll_torque = -2.0 * ((K::kf + K::kr) * K::c * K::c * sin(roll) +
                                (K::Df + K::Dr) * K::c * K::c * roll_rate) +
                        K::h * Fy_total;
  const T pitch_torque = -2.0 * ((K::kf * K::a * K::a + K::kr * K::b * K::b) * sin(pitch) +
                                 (K::Df * K::a * K::a + K::Dr * K::b * K::b) * pitch_rate) -
                         K::h * Fx_total;
  // Newton in the rotating body frame: m (dv/dt + yaw_rate e_z x v) = F
  const T ax = (Fx_total + drag) / K::m, ay = Fy_total / K::m;
  if (ax_ay_out) {
    ax_ay_out[0] = ax;
    ax_ay_out[1] = ay;
  }
  const T sdot = (vx * cos(epsi) - vy * sin(epsi)) / (1.0 - kappa_r * ey);
  xdot[0] = vx * sin(epsi) + vy * cos(epsi);
  xdot[1] = yaw_rate - kappa_r * sdot;
  xdot[2] = ax + yaw_rate * vy;
  xdot[3] = ay - yaw_rate * vx;
  xdot[4] = yaw_moment / K::Iz;
  xdot[5] = roll_rate;
  xdot[6] = pitch_rate;
  xdot[7] = roll_torque / K::Ix;
  xdot[8] = pitch_torque / K::Iy;
  xdot[13] = u[0];
  xdot[14] = T(1.0);
  return sdot;
}

// The NMPC model's right-hand side: dx/ds for x (15), u (6), p = [kappa_r, mu].
template <class T>
void vehicle_rhs(const T* x, const T* u, const T* p, T* xprime) {
  const T sdot = vehicle_time_rhs(x, u, p, p[1], xprime);
  for (int i = 0; i < 15; ++i) xprime[i] /= sdot;
}

// The MHE model's right-hand side: x (16, mu last), u (7, u_mu last), p = [kappa_r].
template <class T>
void vehicle_mhe_rhs(const T* x, const T* u, const T* p, T* xprime) {
  const T sdot = vehicle_time_rhs(x, u, p, x[15], xprime);
  xprime[15] = u[6];
  for (int i = 0; i < 16; ++i) xprime[i] /= sdot;
}

// Straight-line trim at speed vx on a straight road with friction mu: the state and
// controls where every derivative but t's is zero (Newton on the rear slip, the pitch and
// Ta; front wheels free-rolling). x has 15 entries, u 6. Returns the final residual norm.
inline double vehicle_straight_trim(double vx, double mu, double* x, double* u) {
  using K = VehicleConstants;
  for (int i = 0; i < 15; ++i) x[i] = 0.0;
  for (int i = 0; i < 6; ++i) u[i] = 0.0;
  x[2] = vx;
  for (int w = 0; w < 4; ++w) x[9 + w] = vx / K::Re;
  const double p[2] = {0.0, mu};
  // unknowns z = [om_rear (both), pitch, Ta, om_front (both)]; residuals: d(om_rl),
  // d(wy), d(vx), d(om_fl) (the right wheels mirror the left ones)
  auto residual = [&](const double* z, double* res) {
    double xx[15], f[15];
    for (int i = 0; i < 15; ++i) xx[i] = x[i];
    xx[9] = xx[10] = z[3];
    xx[11] = xx[12] = z[0];
    xx[6] = z[1];
    double uu[6] = {0.0, z[2], 0.0, 0.0, 0.0, 0.0};
    vehicle_time_rhs(xx, uu, p, p[1], f);
    res[0] = f[11];
    res[1] = f[8];
    res[2] = f[2];
    res[3] = f[9];
  };
  double z[4] = {vx / K::Re, 0.0, 0.0, vx / K::Re};
  double r[4], norm = 0.0;
  for (int it = 0; it < 50; ++it) {
    residual(z, r);
    norm = 0.0;
    for (double ri : r) norm += ri * ri;
    norm = std::sqrt(norm);
    if (norm < 1e-13) break;
    double J[4][4];
    for (int j = 0; j < 4; ++j) {
      double zp[4] = {z[0], z[1], z[2], z[3]}, rp[4];
      const double hstep = 1e-7 * (1.0 + std::fabs(z[j]));
      zp[j] += hstep;
      residual(zp, rp);
      for (int i = 0; i < 4; ++i) J[i][j] = (rp[i] - r[i]) / hstep;
    }
    // solve J dz = -r (Gaussian elimination with partial pivoting)
    double A[4][5];
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) A[i][j] = J[i][j];
      A[i][4] = -r[i];
    }
    for (int k = 0; k < 4; ++k) {
      int piv = k;
      for (int i = k + 1; i < 4; ++i)
        if (std::fabs(A[i][k]) > std::fabs(A[piv][k])) piv = i;
      for (int j = 0; j < 5; ++j) std::swap(A[k][j], A[piv][j]);
      for (int i = k + 1; i < 4; ++i) {
        const double f = A[i][k] / A[k][k];
        for (int j = k; j < 5; ++j) A[i][j] -= f * A[k][j];
      }
    }
    double dz[4];
    for (int i = 3; i >= 0; --i) {
      double acc = A[i][4];
      for (int j = i + 1; j < 4; ++j) acc -= A[i][j] * dz[j];
      dz[i] = acc / A[i][i];
    }
    for (int i = 0; i < 4; ++i) z[i] += dz[i];
  }
  x[9] = x[10] = z[3];
  x[11] = x[12] = z[0];
  x[6] = z[1];
  u[1] = z[2];
  return norm;
}

}  // namespace rtigen::reference
