// Adapters of the two generated friction MHEs (friction.rti) for friction_loop.hpp.
#pragma once

#include "fric_huber.h"
#include "fric_l2.h"

namespace mheref {

// fric_huber: stage residual [p; v; F; u_mu - wp + wm; (any further penalty rows of the
// split, with reference 0)], controls [F, u_mu, wp, wm].
struct HuberMhe {
  static constexpr int N = FRIC_HUBER_N;
  static constexpr const char* name = "huber";
  fric_huber_solver s;
  void init() { fric_huber_init(&s); }
  void set_reference(int k, double yp, double yv, double F) {
    double r[FRIC_HUBER_NY] = {yp, yv, F};  // the remaining (penalty) rows: 0
    fric_huber_set_reference(&s, k, r);
  }
  void set_state_guess(int k, double p, double v, double mu) {
    double x[3] = {p, v, mu};
    fric_huber_set_state_guess(&s, k, x);
  }
  int prepare() { return fric_huber_prepare(&s); }
  int feedback(double yp, double yv, double F, double* est) {
    double ua[FRIC_HUBER_NU - 2] = {F, 0.0};  // the model's controls, before the split
    const double y[2] = {yp, yv};
    return fric_huber_feedback(&s, y, ua, est);
  }
  int shift() { return fric_huber_shift(&s); }
  const double* arrival_weight() const { return fric_huber_arrival_weight(&s); }
};

// fric_l2: stage residual [p; v; F; u_mu], controls [F, u_mu].
struct L2Mhe {
  static constexpr int N = FRIC_L2_N;
  static constexpr const char* name = "L2";
  fric_l2_solver s;
  void init() { fric_l2_init(&s); }
  void set_reference(int k, double yp, double yv, double F) {
    double r[FRIC_L2_NY] = {yp, yv, F};  // the remaining (penalty) rows: 0
    fric_l2_set_reference(&s, k, r);
  }
  void set_state_guess(int k, double p, double v, double mu) {
    double x[3] = {p, v, mu};
    fric_l2_set_state_guess(&s, k, x);
  }
  int prepare() { return fric_l2_prepare(&s); }
  int feedback(double yp, double yv, double F, double* est) {
    double ua[FRIC_L2_NU] = {F, 0.0};  // u_mu's "measurement" is 0 (L2 penalty)
    const double y[2] = {yp, yv};
    return fric_l2_feedback(&s, y, ua, est);
  }
  int shift() { return fric_l2_shift(&s); }
  const double* arrival_weight() const { return fric_l2_arrival_weight(&s); }
};

static_assert(FRIC_HUBER_NY >= 4 && FRIC_L2_NY == 4 && FRIC_HUBER_NX == 3 && FRIC_HUBER_NU == 4 && FRIC_L2_NU == 2,
              "friction.rti changed");

}  // namespace mheref
