/* The converged real-time iteration of one generated NMPC solver, for the independent
 * cross-checks (crosscheck.py): prepare and feedback repeated at a fixed x0 without a
 * shift (SQP with full Gauss-Newton steps on one problem) until the QP's step is below
 * 1e-10, then the plan as JSON on stdout. Built once per solver with SOLVER (its prefix)
 * and SOLVER_UC (the prefix's macros) defined.
 *
 * converge THREADS X0_1 .. X0_NX [STAGE LO_1 .. LO_NH HI_1 .. HI_NH | w STAGE D_1 .. D_NY
 *                                 | p STAGE P_1 .. P_NP | r STAGE Y_1 .. Y_NY
 *                                 | x STAGE X_1 .. X_NX | u STAGE U_1 .. U_NU] ...
 * STAGE -1..N: set_constraint_bounds(STAGE, LO, HI) before the first prepare; the
 * per-stage data of crosscheck_perstage.py: w, set_weight(STAGE, diag(D)); p,
 * set_params(STAGE, P); r, set_reference(STAGE, Y); the initial guess of
 * crosscheck_gears.py: x, set_state_guess(STAGE, X); u, set_control_guess(STAGE, U); in
 * the order given. The JSON has the
 * bounds the solver held at the end (those given by parameters evaluated).
 * Built with WITH_PREVIOUS_CONTROL (a solver with input rates), `prev U_1 .. U_NU` among
 * them sets u_{-1} (set_previous_control), which the loop keeps (no shift). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define STR2(a) #a
#define STR(a) STR2(a)
#define API(name) CAT(SOLVER, CAT(_, name))
#define DIM(name) CAT(SOLVER_UC, CAT(_, name))
#include STR(SOLVER.h)

#define NX DIM(NX)
#define NY DIM(NY)
#define NZ DIM(NZ)
#define NH DIM(NH)
#define NHN DIM(NHN)
#define NMAX (NH > NHN ? NH : NHN)

static API(solver) s;

static void print_array(const char *name, const double *v, int n, const char *end)
{
  int i;
  printf("  \"%s\": [", name);
  for (i = 0; i < n; ++i) printf("%s%.17g", i ? ", " : "", v[i]);
  printf("]%s\n", end);
}

/* One `w`, `p`, `r`, `x` or `u` item at argv[*a] (its letter): the call's status, *a moved past it;
 * 2 for a short item. */
static int set_item(int argc, char **argv, int *a)
{
  static double W[NY * NY], v[NY + NX + DIM(NU) + DIM(NP) + 1];
  const char *what = argv[(*a)++];
  int stage, n, i;
  if (*a >= argc) return 2;
  stage = atoi(argv[(*a)++]);
  n = strcmp(what, "p") == 0 ? DIM(NP) : strcmp(what, "x") == 0 ? NX : strcmp(what, "u") == 0 ? DIM(NU)
      : stage == DIM(N) ? DIM(NYN) : NY;
  if (*a + n > argc) return 2;
  for (i = 0; i < n; ++i) v[i] = atof(argv[*a + i]);
  *a += n;
  if (strcmp(what, "p") == 0) return API(set_params)(&s, stage, v);
  if (strcmp(what, "r") == 0) return API(set_reference)(&s, stage, v);
  if (strcmp(what, "x") == 0) return API(set_state_guess)(&s, stage, v);
  if (strcmp(what, "u") == 0) return API(set_control_guess)(&s, stage, v);
  for (i = 0; i < n * n; ++i) W[i] = 0;
  for (i = 0; i < n; ++i) W[i + n * i] = v[i];
  return API(set_weight)(&s, stage, W);
}

int main(int argc, char **argv)
{
  double x0[NX], u0[DIM(NU) > 0 ? DIM(NU) : 1], lo[NMAX > 0 ? NMAX : 1], hi[NMAX > 0 ? NMAX : 1];
  double step = 0;
  int i, a, n, it, status = -1, prepare_status = -1, threads, iterations = 0;
  if (argc < 2 + NX) {
    fprintf(stderr, "usage: %s THREADS X0 (%d values) [STAGE LO.. HI..]...\n", argv[0], NX);
    return 2;
  }
  threads = atoi(argv[1]);
  for (i = 0; i < NX; ++i) x0[i] = atof(argv[2 + i]);
  API(init)(&s);
  if (API(set_threads)(&s, threads) != 0) return 2;
  if (API(set_state_guess)(&s, -1, x0) != 0) return 2;
  for (a = 2 + NX; a < argc;) {
    int stage, n;
#ifdef WITH_PREVIOUS_CONTROL
    if (strcmp(argv[a], "prev") == 0 && a + DIM(NU) < argc) {
      for (i = 0; i < DIM(NU); ++i) u0[i] = atof(argv[a + 1 + i]);
      a += 1 + DIM(NU);
      if (API(set_previous_control)(&s, u0) != 0) return 2;
      continue;
    }
#endif
    if (strchr("wprxu", argv[a][0]) && argv[a][0] != 0) {
      if (set_item(argc, argv, &a) != 0) return 3;
      continue;
    }
    stage = atoi(argv[a++]);
    n = stage == DIM(N) ? NHN : NH;
    if (a + 2 * n > argc) {
      fprintf(stderr, "%s: stage %d needs %d lower and %d upper bounds\n", argv[0], stage, n, n);
      return 2;
    }
    for (i = 0; i < n; ++i) lo[i] = atof(argv[a + i]);
    for (i = 0; i < n; ++i) hi[i] = atof(argv[a + n + i]);
    a += 2 * n;
    if (API(set_constraint_bounds)(&s, stage, lo, hi) != 0) return 2;
  }
  for (it = 0; it < 500; ++it) {
    prepare_status = API(prepare)(&s);
    status = API(feedback)(&s, x0, u0);
    ++iterations;
    step = 0;
    for (i = 0; i < NZ; ++i) step = fmax(step, fabs(s.qp.z[i]));
    if (prepare_status != 0 || status != 0 || step < 1e-10) break;
  }
  printf("{\n  \"solver\": \"%s\", \"threads\": %d, \"iterations\": %d, \"step\": %.17g,\n",
         STR(SOLVER), threads, iterations, step);
  printf("  \"prepare_status\": %d, \"status\": %d, \"N\": %d, \"nx\": %d, \"nu\": %d,\n",
         prepare_status, status, DIM(N), NX, DIM(NU));
  printf("  \"nv\": %d, \"nsn\": %d,\n", DIM(NV), DIM(NSN));
  print_array("x", s.x, (DIM(N) + 1) * NX, ",");
  print_array("lbu", s.lbu, NZ, ",");
  print_array("ubu", s.ubu, NZ, ",");
  print_array("lbh", s.lbh, NH > 0 ? DIM(N) * NH : 0, ",");
  print_array("ubh", s.ubh, NH > 0 ? DIM(N) * NH : 0, ",");
  print_array("lbhN", s.lbhN, NHN, ",");
  print_array("ubhN", s.ubhN, NHN, ",");
  print_array("u", s.u, NZ, "");
  printf("}\n");
  return 0;
}
