/* The same intervals as the OpenMP call, run by two POSIX threads on one shared
 * multiple-shooting struct (thread t integrates intervals k = t, t+2, ... through
 * the single-interval call on ws.iv[k]), built without OpenMP under ThreadSanitizer,
 * which sees pthread synchronisation exactly: any shared mutable state between
 * intervals would be reported. */
#include <pthread.h>
#include <stdio.h>
#include "vehms_gl2_integrator.h"

static vehms_gl2_integrator_ms ws;
static double X[20 * 15], U[20 * 6], P[20 * 2], Xn[20 * 15], A[20 * 225], B[20 * 90], Pd[20 * 30];

static void *worker(void *arg)
{
    int t = *(int *)arg, k, call;
    for (call = 0; call < 3; ++call)
        for (k = t; k < 20; k += 2)
            ws.status[k] = vehms_gl2_integrate_sens(&ws.iv[k], X + 15 * k, U + 6 * k, P + 2 * k,
                                                    Xn + 15 * k, A + 225 * k, B + 90 * k,
                                                    Pd + 30 * k);
    return 0;
}

int main(void)
{
    pthread_t th[2];
    int id[2] = {0, 1}, k, i, status = 0;
    const double Re = 0.344, v = 10.0;
    for (k = 0; k < 20; ++k) {
        double x[15] = {0.2, 0.05, 10.0, 0.1, 0.05, 0.01, 0.005, 0, 0, 0, 0, 0, 0, 0.02, 0};
        for (i = 9; i < 13; ++i) x[i] = v / Re * (1.0 + 0.001 * i);
        for (i = 0; i < 15; ++i) X[k * 15 + i] = x[i] * (1 + 0.01 * k);
        U[k * 6 + 0] = 0.05; U[k * 6 + 1] = 300;
        for (i = 2; i < 6; ++i) U[k * 6 + i] = -10.0;
        P[2 * k] = 0.0; P[2 * k + 1] = 0.3;
    }
    vehms_gl2_integrator_ms_init(&ws);
    for (i = 0; i < 2; ++i) pthread_create(&th[i], 0, worker, &id[i]);
    for (i = 0; i < 2; ++i) pthread_join(th[i], 0);
    for (k = 0; k < 20; ++k) status |= ws.status[k];
    printf("status %d, x_next[0] of interval 19: %.6f\n", status, Xn[19 * 15]);
    return status;
}
