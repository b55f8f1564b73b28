/* The closed-loop harnesses' common part (one loop program includes it once, after
 * defining HARNESS_REAL as its solver's real type): the log, whose numbers are the
 * hexadecimal bits of each value (exact, and no printf: newlib's stdio would bring
 * malloc into the image), and the plant, a plain RK4 of the model's f. A log line is
 *   s <sample> <prepare status> <feedback status> <x...> <u...>   (the closed loop)
 *   c <sample> <prepare instructions> <feedback instructions> ... (target cost only) */
#ifndef HARNESS_H
#define HARNESS_H

#include <string.h>
#include "platform.h"

typedef HARNESS_REAL hreal;
typedef void (*harness_f)(const hreal *x, const hreal *u, const hreal *p, hreal *xdot);

static char harness_line[4096];
static unsigned harness_len;

static void harness_put(const char *s)
{
    while (*s && harness_len + 1 < sizeof harness_line) {
        harness_line[harness_len++] = *s++;
    }
}

static void harness_end_line(void)
{
    harness_put("\n");
    harness_line[harness_len] = 0;
    platform_write(harness_line);
    harness_len = 0;
}

static void harness_int(long v)
{
    char b[24];
    int i = 23;
    unsigned long m = v < 0 ? (unsigned long)-v : (unsigned long)v;
    b[i] = 0;
    do {
        b[--i] = (char)('0' + m % 10);
        m /= 10;
    } while (m);
    if (v < 0) {
        b[--i] = '-';
    }
    harness_put(" ");
    harness_put(b + i);
}

static void harness_reals(const hreal *v, int n)
{
    static const char digits[] = "0123456789abcdef";
    unsigned char bytes[sizeof(hreal)];
    char b[2 * sizeof(hreal) + 2];
    int i, k, j;
    for (i = 0; i < n; ++i) {
        memcpy(bytes, v + i, sizeof(hreal));
        j = 0;
        b[j++] = ' ';
        for (k = (int)sizeof(hreal) - 1; k >= 0; --k) { /* little-endian both */
            b[j++] = digits[bytes[k] >> 4];
            b[j++] = digits[bytes[k] & 15];
        }
        b[j] = 0;
        harness_put(b);
    }
}

static void harness_sample(int k, int prep, int fb, const hreal *x, int nx, const hreal *u, int nu)
{
    harness_put("s");
    harness_int(k);
    harness_int(prep);
    harness_int(fb);
    harness_reals(x, nx);
    harness_reals(u, nu);
    harness_end_line();
}

static void harness_cost(int k, unsigned long prep, unsigned long fb)
{
    if (platform_instructions() == 0) {
        return; /* the host has no instruction clock */
    }
    harness_put("c");
    harness_int(k);
    harness_int((long)prep);
    harness_int((long)fb);
    harness_end_line();
}

static void harness_text(const char *s)
{
    harness_put(s);
    harness_end_line();
}

/* x(t + dt) by `steps` RK4 steps of xdot = rate * f(x, u, p) (rate = 1 unless rate_f:
 * a spatial model's ds/dt, which turns it back into time); nx <= 32 */
static void harness_rk4(harness_f f, harness_f rate_f, int nx, hreal *x, const hreal *u,
                        const hreal *p, hreal dt, int steps)
{
    hreal k[4][32], xs[32], h = dt / (hreal)steps, r;
    int s, j, i;
    static const hreal c[4] = {0.5, 0.5, 1, 0};
    for (s = 0; s < steps; ++s) {
        for (j = 0; j < nx; ++j) {
            xs[j] = x[j];
        }
        for (i = 0; i < 4; ++i) {
            f(xs, u, p, k[i]);
            r = 1;
            if (rate_f) {
                rate_f(xs, u, p, &r);
            }
            for (j = 0; j < nx; ++j) {
                k[i][j] *= r;
                xs[j] = x[j] + c[i] * h * k[i][j];
            }
        }
        for (j = 0; j < nx; ++j) {
            x[j] += h / 6 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
        }
    }
}

#endif
