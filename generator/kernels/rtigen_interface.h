/* A solver-independent view of a generated solver, so host programs (rtigen-sim, the
 * benchmarks) can drive any generated NMPC or MHE through one table of functions.
 * Embedded code does not need it: it calls the prefixed functions directly.
 * This header is copied unchanged into every output folder; its names carry no solver
 * prefix on purpose, and identical copies may be included together. */
#ifndef RTIGEN_INTERFACE_H
#define RTIGEN_INTERFACE_H

/* A model's right-hand side, for plant simulation on the host (real must be double). */
typedef struct rtigen_model_interface {
  const char *name;
  int nx, nu, np;
  const char *const *state_names;    /* nx names ("om[2]" for vector elements) */
  const char *const *control_names;  /* nu names */
  const char *const *param_names;    /* np names */
  const char *independent;           /* "t", or the name of the spatial variable */
  void (*f)(const double *x, const double *u, const double *p, double *xdot);
  /* spatial models: *rate = d(independent)/dt, so dx/dt = f * rate; 0 for time models */
  void (*rate)(const double *x, const double *u, const double *p, double *rate);
} rtigen_model_interface;

/* The kind of problem a solver solves. */
#define RTIGEN_KIND_NMPC 1
#define RTIGEN_KIND_MHE 2

typedef struct rtigen_solver_interface {
  const char *name;      /* the ocp or mhe block's name, e.g. "swingup" */
  const char *model;     /* the model's name */
  int kind;              /* RTIGEN_KIND_* */
  int nx, nu, np, N;     /* states, controls, parameters, intervals */
  int ny, nyN;           /* stage / terminal residual sizes (set_reference's stage k < N / N);
                            an MHE's measurement (feedback's y) is its terminal residual: nyN */
  double horizon;        /* length of the horizon in the independent variable */
  unsigned long memory_bytes; /* sizeof the solver struct */
  void *(*placement)(void *buffer); /* the solver struct lives in caller memory of memory_bytes */
  int (*init)(void *solver);
  int (*prepare)(void *solver);
  /* NMPC: y = x0 (nx), out = u0 (nu). MHE: y = newest measurement (ny) with the control
     applied before it in u_applied (nu), out = the state estimate at the end (nx). */
  int (*feedback)(void *solver, const double *y, const double *u_applied, double *out);
  int (*shift)(void *solver);
  int (*set_reference)(void *solver, int stage, const double *yref); /* stage N: terminal */
  int (*set_params)(void *solver, int stage, const double *p);       /* stage -1: all */
  int (*set_threads)(void *solver, int threads);
  const char *(*status_string)(int status);
  void (*get_stats)(const void *solver, int *qp_iterations, double *kkt, int *qp_status);
  /* initial guess of the state trajectory: stage 0..N, or every stage for -1 */
  int (*set_state_guess)(void *solver, int stage, const double *x);
  /* bounds of the path constraints (nh values, the order the solver's header lists) of
     stage 0..N-1, N: the terminal constraints, -1: every stage; nh = 0: none */
  int nh, nhN;
  int (*set_constraint_bounds)(void *solver, int stage, const double *lo, const double *hi);
  /* the current plan or window: state of stage 0..N */
  const double *(*get_state)(const void *solver, int stage);
} rtigen_solver_interface;

#endif
