/* Closed loop of the crane NMPC (models/crane.rti) on the target: 100 samples of
 * 0.1 s moving the load to the target, the plant an RK4 of the model (50 steps a
 * sample); as tests/ocp/test_closed_loop.cpp on the host. */
#include <math.h>
#include "crane_model.h"
#include "crane_nmpc.h"
#define HARNESS_REAL crane_real
#include "harness.h"

#ifndef SAMPLES
#define SAMPLES 100 /* -DSAMPLES=k: fewer (the callgrind counts) */
#endif

static crane_nmpc_solver solver;

int main(void)
{
    hreal x[CRANE_NX] = {0, 0, 0.8, 0, 0, 0}, u[CRANE_NU] = {0}, max_u = 0;
    unsigned long t0, t1, t2;
    int k, j, prep, fb, failures = 0;
    const hreal dt = (hreal)1.0 / CRANE_NMPC_N;
    platform_init();
    if (crane_nmpc_init(&solver) != 0 || crane_nmpc_set_state_guess(&solver, -1, x) != 0) {
        harness_text("init failed");
        return 1;
    }
    for (k = 0; k < SAMPLES; ++k) {
        t0 = platform_instructions();
        prep = crane_nmpc_prepare(&solver);
        t1 = platform_instructions();
        fb = crane_nmpc_feedback(&solver, x, u);
        t2 = platform_instructions();
        harness_sample(k, prep, fb, x, CRANE_NX, u, CRANE_NU);
        harness_cost(k, t1 - t0, t2 - t1);
        failures += prep != 0 || fb != 0;
        for (j = 0; j < CRANE_NU; ++j) {
            max_u = fabs(u[j]) > max_u ? (hreal)fabs(u[j]) : max_u;
        }
        harness_rk4(crane_f, 0, CRANE_NX, x, u, 0, dt, 50);
        crane_nmpc_shift(&solver);
    }
    harness_text(failures == 0 && fabs(x[0] - 0.5) < 0.01 && fabs(x[2] - 0.8) < 0.01 &&
                         fabs(x[4]) < 0.01 && max_u <= 10 + 1e-9
                     ? "accept 1"
                     : "accept 0");
    return 0;
}
