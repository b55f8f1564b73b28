/* Closed loop of the pendulum swing-up NMPC (models/pendulum.rti) on the target: 200
 * samples of 50 ms from hanging down, the plant an RK4 of the model (20 steps a
 * sample); as tests/ocp/test_closed_loop.cpp on the host. */
#include <math.h>
#include "pendulum_model.h"
#include "pendulum_swingup.h"
#define HARNESS_REAL pendulum_real
#include "harness.h"

#ifndef SAMPLES
#define SAMPLES 200 /* -DSAMPLES=k: fewer (the callgrind counts) */
#endif

static pendulum_swingup_solver solver; /* static storage, as on an ECU */

int main(void)
{
    hreal x[PENDULUM_NX] = {0, 3.14159265358979323846, 0, 0}, u[PENDULUM_NU] = {0};
    hreal max_f = 0, max_p = 0, theta;
    unsigned long t0, t1, t2;
    int k, prep, fb, failures = 0;
    const hreal dt = (hreal)2.0 / PENDULUM_SWINGUP_N;
    platform_init();
    if (pendulum_swingup_init(&solver) != 0 || pendulum_swingup_set_state_guess(&solver, -1, x) != 0) {
        harness_text("init failed");
        return 1;
    }
    for (k = 0; k < SAMPLES; ++k) {
        t0 = platform_instructions();
        prep = pendulum_swingup_prepare(&solver);
        t1 = platform_instructions();
        fb = pendulum_swingup_feedback(&solver, x, u);
        t2 = platform_instructions();
        harness_sample(k, prep, fb, x, PENDULUM_NX, u, PENDULUM_NU);
        harness_cost(k, t1 - t0, t2 - t1);
        failures += prep != 0 || fb != 0;
        max_f = fabs(u[0]) > max_f ? (hreal)fabs(u[0]) : max_f;
        harness_rk4(pendulum_f, 0, PENDULUM_NX, x, u, 0, dt, 20);
        max_p = fabs(x[0]) > max_p ? (hreal)fabs(x[0]) : max_p;
        pendulum_swingup_shift(&solver);
    }
    theta = (hreal)fmod(x[1], 2 * 3.14159265358979323846);
    theta = theta > 3.14159265358979323846 ? theta - (hreal)(2 * 3.14159265358979323846) : theta;
    theta = theta < -3.14159265358979323846 ? theta + (hreal)(2 * 3.14159265358979323846) : theta;
    /* the host test's criteria: upright and at rest near p = 0, within the bounds */
    harness_text(failures == 0 && fabs(theta) < 0.02 && fabs(x[0]) < 0.05 &&
                         fabs(x[2]) + fabs(x[3]) < 0.05 && max_f <= 40 + 1e-9 && max_p <= 2.05
                     ? "accept 1"
                     : "accept 0");
    return 0;
}
