/* The multiple-shooting call with 2 OpenMP threads under ThreadSanitizer: every
 * interval's scratch memory is its own (inside the caller's struct), so there must be
 * no report. Built with -fsanitize=thread -fopenmp; run by ctest. */
#include <stdio.h>
#include "carms_gl2_integrator.h"

static carms_gl2_integrator_ms ws;

int main(void)
{
    static double X[20 * 15], U[20 * 8], P[20], Xn[20 * 15], A[20 * 225], B[20 * 120], Pd[20 * 15];
    int k, i, call, status = 0;
    const double Re = 0.344, v = 10.0;
    for (k = 0; k < 20; ++k) {
        double x[15] = {0.2, 0.05, 10.0, 0.1, 0.05, 0.01, 0.005, 0, 0, 0, 0, 0, 0, 0.02, 0};
        for (i = 9; i < 13; ++i) x[i] = v / Re * (1.0 + 0.001 * i);
        for (i = 0; i < 15; ++i) X[k * 15 + i] = x[i] * (1 + 0.01 * k);
        U[k * 8 + 0] = 0.05; U[k * 8 + 1] = 300;
        for (i = 2; i < 8; ++i) U[k * 8 + i] = i < 6 ? -10.0 : 0.0;
        P[k] = 0.3;
    }
    carms_gl2_integrator_ms_init(&ws);
    carms_gl2_integrator_ms_set_threads(&ws, 2);
    for (call = 0; call < 5; ++call)
        status |= carms_gl2_integrate_ms(&ws, X, U, P, Xn, A, B, Pd);
    printf("status %d, x_next[0] of interval 19: %.6f\n", status, Xn[19 * 15]);
    return status;
}
