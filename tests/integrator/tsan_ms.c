/* The multiple-shooting call with 2 OpenMP threads under ThreadSanitizer: every
 * interval's scratch memory is its own (inside the caller's struct), so there must be
 * no report. Built with -fsanitize=thread -fopenmp; run by ctest. */
#include <stdio.h>
#include "vehms_gl2_integrator.h"

static vehms_gl2_integrator_ms ws;

int main(void)
{
    static double X[20 * 15], U[20 * 6], P[20 * 2], Xn[20 * 15], A[20 * 225], B[20 * 90], Pd[20 * 30];
    int k, i, call, status = 0;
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
    vehms_gl2_integrator_ms_set_threads(&ws, 2);
    for (call = 0; call < 5; ++call)
        status |= vehms_gl2_integrate_ms(&ws, X, U, P, Xn, A, B, Pd);
    printf("status %d, x_next[0] of interval 19: %.6f\n", status, Xn[19 * 15]);
    return status;
}
