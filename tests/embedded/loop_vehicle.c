/* Closed loop of the vehicle NMPC (models/vehicle_nmpc.rti) on the estimate of the MHE
 * (models/vehicle_estimator.rti) on the target: 100 samples of 0.1 s at 10 m/s on a
 * straight road with friction 0.3 (the MHE starts from 0.4 and estimates it; the NMPC
 * takes the estimate as its friction parameter), from 0.5 m beside the lane's centre.
 * The plant is an RK4 of the vehicle model in time (1 ms steps, f times ds/dt: the
 * model is spatial), the MHE's measurements its output functions; the order of the
 * calls is that of rtigen-sim's closed loop (runtime/sim/closed_loop.cpp), without
 * noise. */
#include <math.h>
#include "vehicle_model.h"
#include "vehicle_mhe_model.h"
#include "vehicle_nmpc.h"
#include "vehicle_est.h"
#define HARNESS_REAL vehicle_real
#include "harness.h"

#ifndef SAMPLES
#define SAMPLES 100 /* -DSAMPLES=k: fewer (the callgrind counts) */
#endif
#define MU_TRUE 0.3

static vehicle_nmpc_solver ctrl;
static vehicle_est_solver est;

/* y = the measurement model's outputs imu, position, fz, wheels, steer at the plant's
 * state (with the true friction) and the applied controls */
static void measure(const hreal *x, const hreal *ua, hreal *y)
{
    hreal xm[VEHICLE_MHE_NX], um[VEHICLE_MHE_NU], pm[VEHICLE_MHE_NP] = {0};
    int i;
    for (i = 0; i < VEHICLE_NX; ++i) {
        xm[i] = x[i];
    }
    xm[VEHICLE_NX] = MU_TRUE;
    for (i = 0; i < VEHICLE_MHE_NU; ++i) {
        um[i] = i < VEHICLE_NU ? ua[i] : 0;
    }
    vehicle_mhe_imu(xm, um, pm, y);
    y += VEHICLE_MHE_NY_IMU;
    vehicle_mhe_position(xm, um, pm, y);
    y += VEHICLE_MHE_NY_POSITION;
    vehicle_mhe_fz(xm, um, pm, y);
    y += VEHICLE_MHE_NY_FZ;
    vehicle_mhe_wheels(xm, um, pm, y);
    y += VEHICLE_MHE_NY_WHEELS;
    vehicle_mhe_steer(xm, um, pm, y);
}

int main(void)
{
    hreal x[VEHICLE_NX] = {0.5, 0, 10, 0, 0, 0, 0, 0, 0, 29.0698, 29.0698, 29.0698, 29.0698, 0, 0};
    hreal xhat[VEHICLE_MHE_NX] = {0, 0, 10, 0, 0, 0, 0, 0, 0, 29.0698, 29.0698, 29.0698, 29.0698, 0, 0, 0.4};
    hreal u[VEHICLE_NMPC_NU + VEHICLE_NMPC_NS] = {0, 12.64, 0, 0, 0, 0};
    hreal ue[VEHICLE_MHE_NU] = {0}, y[VEHICLE_EST_NYN], r[VEHICLE_EST_NY] = {0};
    hreal pc[VEHICLE_NP] = {0, 0}, pp[VEHICLE_NP] = {0, MU_TRUE}, pe[VEHICLE_EST_NP] = {0};
    hreal mu_err = 0;
    unsigned long t0, t1, t2, t3, t4, t5;
    int k, i, ep, cp, ef, cf, failures = 0;
    platform_init();
    if (vehicle_nmpc_init(&ctrl) != 0 || vehicle_est_init(&est) != 0) {
        harness_text("init failed");
        return 1;
    }
    vehicle_nmpc_set_state_guess(&ctrl, -1, x);
    vehicle_nmpc_set_control_guess(&ctrl, -1, u);
    vehicle_est_set_state_guess(&est, -1, xhat);
    vehicle_est_set_params(&est, -1, pe);
    for (i = 0; i < VEHICLE_NU; ++i) {
        ue[i] = u[i];
    }
    measure(x, ue, y); /* the window's references: [measurement; applied controls; 0] */
    for (i = 0; i < VEHICLE_EST_NYN; ++i) {
        r[i] = y[i];
    }
    for (i = 0; i < VEHICLE_MHE_NU && VEHICLE_EST_NYN + i < VEHICLE_EST_NY; ++i) {
        r[VEHICLE_EST_NYN + i] = ue[i];
    }
    for (k = 0; k < VEHICLE_EST_N; ++k) {
        vehicle_est_set_reference(&est, k, r);
    }
    for (k = 0; k < SAMPLES; ++k) {
        pc[1] = xhat[VEHICLE_NX]; /* the friction estimate */
        vehicle_nmpc_set_params(&ctrl, -1, pc);
        t0 = platform_instructions();
        ep = vehicle_est_prepare(&est);
        t1 = platform_instructions();
        cp = vehicle_nmpc_prepare(&ctrl);
        t2 = platform_instructions();
        measure(x, ue, y);
        t3 = platform_instructions();
        ef = vehicle_est_feedback(&est, y, ue, xhat);
        t4 = platform_instructions();
        cf = vehicle_nmpc_feedback(&ctrl, xhat, u);
        t5 = platform_instructions();
        harness_sample(k, ep, ef, xhat, VEHICLE_MHE_NX, 0, 0);
        harness_sample(k, cp, cf, x, VEHICLE_NX, u, VEHICLE_NU);
        harness_cost(k, t1 - t0, t4 - t3);
        harness_cost(k, t2 - t1, t5 - t4);
        failures += ep != 0 || ef != 0 || cp != 0 || cf != 0;
        for (i = 0; i < VEHICLE_NU; ++i) {
            ue[i] = u[i];
        }
        harness_rk4(vehicle_f, vehicle_rate, VEHICLE_NX, x, u, pp, (hreal)0.1, 100);
        vehicle_est_shift(&est);
        vehicle_nmpc_shift(&ctrl);
        if (k >= SAMPLES - 10) {
            mu_err = fabs(xhat[VEHICLE_NX] - MU_TRUE) > mu_err ? (hreal)fabs(xhat[VEHICLE_NX] - MU_TRUE) : mu_err;
        }
    }
    /* every call solved, the friction found (within 0.05 over the last second) and the
       car back near the lane's centre at the reference speed */
    harness_text(failures == 0 && mu_err < 0.05 && fabs(x[0]) < 0.2 && fabs(x[2] - 10) < 0.5
                     ? "accept 1"
                     : "accept 0");
    return 0;
}
