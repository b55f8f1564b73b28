/* Runge-Kutta integrator for shooting intervals, with forward sensitivities.
 *
 * One call integrates  x' = f(x, u, p)  over one interval of length RTI_IRK_H (in the
 * model's independent variable: time, or distance for a spatial model) with
 * RTI_IRK_STEPS equal steps of a Runge-Kutta method with RTI_IRK_STAGES stages
 * (Butcher tableau scaled by the step length: rti_irk_hA, rti_irk_hb), u and p
 * constant. Implicit methods (Gauss-Legendre, Radau IIA) solve the stage equations
 * K_i = f(x + sum_j hA_ij K_j, u, p) by RTI_IRK_NEWTON Newton iterations warm-started
 * from the previous call's stage values; the sensitivities
 * A = dx_end/dx, B = dx_end/du, P = dx_end/dp follow from the implicit function theorem
 * with the Newton matrix at the converged stages, whose factorisation is then reused by
 * the Newton iterations of the next step. Explicit methods (RK4) differentiate the
 * scheme exactly. Both give the exact derivative of the discrete map (for implicit
 * ones: of the map with converged stage equations).
 *
 * The unit that includes this text defines the sizes and options before it:
 *   RTI_IRK_NX, RTI_IRK_NU, RTI_IRK_NP   states, controls, parameters
 *   RTI_IRK_STAGES, RTI_IRK_STEPS, RTI_IRK_NEWTON, RTI_IRK_EXPLICIT (0 or 1)
 *   RTI_IRK_N        intervals of the multiple-shooting call
 *   RTI_IRK_REUSE_LU 1: a warm call's first Newton iterations reuse the factorisation
 *                    the previous call left (else: factorise at the first stage guess)
 *   RTI_IRK_OPENMP   1: parallelise the multiple-shooting call when _OPENMP is defined
 *   RTI_IRK_SENS_P   1 (default): sensitivities with respect to p as well; 0: none
 *                    (P is then never touched and may be NULL)
 *   RTI_IRK_API      linkage of the public functions (empty, or static)
 *   RTI_IRK_STATIC   defined: static linkage, no prototypes here (definitions only)
 *   RTI_IRK_WARM_COPY 1: define the static rti_integrator_copy_warm (an embedding unit
 *                    that keeps its intervals' memories in a ring shifts with it)
 *   RTI_IRK_SINGLE_API, RTI_IRK_STATUS_STRING, RTI_IRK_SHIFT_API,
 *   RTI_IRK_HORIZON_API  1: emit rti_integrate/_sens, rti_integrator_status_string,
 *                    rti_integrator_ms_shift, resp. rti_integrate_ms with
 *                    rti_integrator_ms_set_threads (an embedding unit may leave them
 *                    out: one that runs the intervals in its own parallel region calls
 *                    rti_irk_interval on each ws->iv[k], as rti_integrate_ms does)
 *   RTI_IRK_SHARED_SCRATCH 1: the intervals' memories hold their warm starts only;
 *                    the embedding unit passes each rti_irk_interval a scratch of
 *                    its own (one per thread), and emits none of the public calls
 *   RTI_IRK_F, RTI_IRK_F_JAC  the model functions (docs/generated_c.md signatures)
 * Without RTI_IRK_NX this file declares nothing (the host library rti_kernels compiles
 * every kernel as it is). */
#ifndef RTI_IRK_INTEGRATOR_H
#define RTI_IRK_INTEGRATOR_H

#include "rti_types.h"

#ifdef RTI_IRK_NX

#ifndef RTI_IRK_API
#define RTI_IRK_API
#endif

/* Derived sizes; a zero size becomes 1 in array declarations (C89 has no empty arrays). */
#define RTI_IRK_NS (RTI_IRK_STAGES * RTI_IRK_NX)              /* stage unknowns */
/* The Newton system holds the ND states some component of f depends on (the unit
   lists them in rti_irk_dyn[]); the other NQ (rti_irk_quad[]: time, distance, cost
   counters) follow explicitly from those stages. */
#ifndef RTI_IRK_ND
#define RTI_IRK_ND RTI_IRK_NX
#endif
#define RTI_IRK_NQ (RTI_IRK_NX - RTI_IRK_ND)
#define RTI_IRK_NSD (RTI_IRK_STAGES * RTI_IRK_ND)            /* Newton unknowns */
#ifndef RTI_IRK_SENS_P
#define RTI_IRK_SENS_P 1
#endif
#define RTI_IRK_NPS (RTI_IRK_SENS_P ? RTI_IRK_NP : 0)          /* p columns */
/* Sensitivity columns: the ND states of the Newton system (the column of a quadrature
   state is its unit vector, as nothing depends on it: it is not carried), the controls,
   the parameters when wanted. */
#define RTI_IRK_NV (RTI_IRK_ND + RTI_IRK_NU + RTI_IRK_NPS)
/* row length of the sensitivity arrays: nv rounded up to a multiple of 4, so row
   updates vectorise without remainder loops (the padding stays zero) */
#define RTI_IRK_NVR ((RTI_IRK_NV + 3) / 4 * 4)
/* the state of sensitivity column c < ND */
#if RTI_IRK_ND == RTI_IRK_NX
#define RTI_IRK_DYN(c) (c)
#else
#define RTI_IRK_DYN(c) rti_irk_dyn[c]
#endif
#define RTI_IRK_NUD (RTI_IRK_NU > 0 ? RTI_IRK_NU : 1)
#define RTI_IRK_NPD (RTI_IRK_NP > 0 ? RTI_IRK_NP : 1)
#define RTI_IRK_NM (RTI_IRK_EXPLICIT ? 1 : RTI_IRK_NSD * RTI_IRK_NSD)

/* Status of every integrator call. */
typedef enum {
    RTI_IRK_OK = 0,         /* integrated; outputs written */
    RTI_IRK_BAD_INPUT = 1,  /* NaN/Inf in x, u or p, or a bad argument; nothing changed */
    RTI_IRK_SINGULAR = 2,   /* Newton matrix singular to working precision */
    RTI_IRK_NOT_FINITE = 3, /* the model returned NaN/Inf (or the result overflowed) */
    RTI_IRK_STATUS_COUNT
} rti_irk_status;

/* RTI_IRK_SHARED_SCRATCH 1: an interval's memory holds its warm start only, and the
   caller hands each call a scratch of its own (one per thread: an embedding solver);
   0 (default): each interval's memory has its own scratch (the public calls). */
#ifndef RTI_IRK_SHARED_SCRATCH
#define RTI_IRK_SHARED_SCRATCH 0
#endif

/* The scratch of one call: rewritten by every call before it is read (the Jacobians'
 * structural zeros, never written by the model, are the same in every interval's), so
 * the intervals a thread shoots one after another may share one. */
typedef struct rti_integrator_scratch {
    rti_real x[RTI_IRK_NX];                 /* current state within the interval */
    rti_real S[RTI_IRK_NX * RTI_IRK_NVR];   /* sensitivities [A_D B P], by rows (nvr each;
                                               A_D: A's columns of the Newton states) */
    rti_real xs[RTI_IRK_NX];                /* a stage's state */
    rti_real g[RTI_IRK_NS];                 /* stage function values / Newton residual */
    rti_real gd[RTI_IRK_NSD];               /* the Newton system's part of it / step */
    rti_real jx[RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NX];  /* df/dx at each stage */
    rti_real ju[RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NUD]; /* df/du at each stage */
    rti_real jp[RTI_IRK_STAGES * RTI_IRK_NX * RTI_IRK_NPD]; /* df/dp at each stage */
    rti_real R[RTI_IRK_NS * RTI_IRK_NVR];   /* stage sensitivities dK, by rows: the
                                               Newton system's (stage-major), then the
                                               quadrature states' */
    rti_real dX[RTI_IRK_NX * RTI_IRK_NVR];  /* a stage state's sensitivities, by rows
                                               (explicit methods); the block solve's
                                               scratch (two-stage implicit ones) */
} rti_integrator_scratch;

/* Memory of one shooting interval: what a call leaves for the next one to start from
 * (and, without RTI_IRK_SHARED_SCRATCH, the scratch space). Initialise with
 * rti_integrator_init; plain data, so it may sit inside any other struct. After a
 * failed call the outputs are untouched and the warm start is discarded. */
typedef struct rti_integrator {
    rti_real K[RTI_IRK_STEPS * RTI_IRK_NS]; /* stage slopes of every step (warm start) */
    rti_int warm;                           /* 1: K holds the previous call's stages */
    rti_int lu_valid;                       /* 1: M holds a factorised Newton matrix */
    rti_int lu_block;                       /* 1: M holds it in two-stage block form
                                               (irk_implicit.c), 0: as the LU of M */
    rti_int status;                         /* status of the last call */
    rti_real newton_step;                   /* max-norm of the last Newton update */
    rti_real M[RTI_IRK_NM];                 /* Newton matrix, then its LU factors */
    rti_int piv[RTI_IRK_NSD];               /* LU row swaps */
    /* the quadrature states' rows of df/dx over the Newton system's states at each stage
       (jq[(i * NQ + q) * ND + d]), of the Jacobians M was built from: the quadrature
       states' Newton update takes them, also on a warm call that reuses M (one unused
       entry without quadrature states) */
    rti_real jq[RTI_IRK_NQ > 0 ? RTI_IRK_STAGES * RTI_IRK_NQ * RTI_IRK_ND : 1];
#if !RTI_IRK_SHARED_SCRATCH
    rti_integrator_scratch w;               /* the calls' scratch */
#endif
} rti_integrator;

/* Multiple shooting: the memory of RTI_IRK_N intervals, each its own (no data shared
 * between intervals, so they run in parallel without races). */
typedef struct rti_integrator_ms {
    rti_integrator iv[RTI_IRK_N]; /* interval k's memory */
    rti_int status[RTI_IRK_N];    /* interval k's status of the last call */
    rti_int threads;              /* OpenMP threads of the multiple-shooting call */
} rti_integrator_ms;

#if RTI_IRK_SHARED_SCRATCH && (RTI_IRK_SINGLE_API || RTI_IRK_HORIZON_API)
#error "the public integrator calls need the intervals' own scratch"
#endif

#ifndef RTI_IRK_STATIC
/* Clears the memory (cold start). */
RTI_IRK_API void rti_integrator_init(rti_integrator *ws);

#if RTI_IRK_SINGLE_API
/* x_next = the state after one interval from x with controls u and parameters p. */
RTI_IRK_API rti_int rti_integrate(rti_integrator *ws, const rti_real *x, const rti_real *u,
                                  const rti_real *p, rti_real *x_next);

/* The same and the sensitivities A (nx x nx), B (nx x nu), P (nx x np), column-major
 * (A[i + nx*j] = d x_next_i / d x_j). B (P) is not touched when nu (np) is 0,
 * P neither when RTI_IRK_SENS_P is 0. */
RTI_IRK_API rti_int rti_integrate_sens(rti_integrator *ws, const rti_real *x,
                                       const rti_real *u, const rti_real *p,
                                       rti_real *x_next, rti_real *A, rti_real *B,
                                       rti_real *P);
#endif

/* Clears every interval's memory and sets one thread. */
RTI_IRK_API void rti_integrator_ms_init(rti_integrator_ms *ws);

#if RTI_IRK_SHIFT_API
/* Shifts the warm starts by one interval, as an RTI solver shifts its trajectory:
 * interval k takes interval k+1's stages and factorisation, the last keeps its own. */
RTI_IRK_API void rti_integrator_ms_shift(rti_integrator_ms *ws);
#endif

#if RTI_IRK_HORIZON_API
/* Threads used by rti_integrate_ms (>= 1; ignored without OpenMP). */
RTI_IRK_API rti_int rti_integrator_ms_set_threads(rti_integrator_ms *ws, rti_int threads);

/* All intervals k = 0 .. RTI_IRK_N-1 at once: from x + k*nx with u + k*nu, p + k*np to
 * x_next + k*nx, and (when A is not NULL) A + k*nx*nx, B + k*nx*nu, P + k*nx*np.
 * Returns RTI_IRK_OK, or the status of the first interval that failed (ws->status
 * holds each interval's); failed intervals leave their outputs untouched. The results
 * do not depend on the number of threads, bit for bit. */
RTI_IRK_API rti_int rti_integrate_ms(rti_integrator_ms *ws, const rti_real *x,
                                     const rti_real *u, const rti_real *p, rti_real *x_next,
                                     rti_real *A, rti_real *B, rti_real *P);
#endif

#if RTI_IRK_STATUS_STRING
/* A short English name of a status (a string constant). */
RTI_IRK_API const char *rti_integrator_status_string(rti_int status);
#endif
#endif /* RTI_IRK_STATIC */

#endif /* RTI_IRK_NX */
#endif
