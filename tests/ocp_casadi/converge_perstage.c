/* converge.c with per-stage data: the converged real-time iteration of one generated
 * solver of perstage.rti after per-stage weights, parameters and references are set
 * (crosscheck_perstage.py), then the plan and the bounds the parameters gave as JSON.
 *
 * converge_perstage THREADS X0_1 .. X0_NX [w STAGE D_1 .. D_NY | p STAGE P_1 .. P_NP
 *                                          | r STAGE Y_1 .. Y_NY] ...
 * w: set_weight(STAGE, diag(D)); p: set_params(STAGE, P); r: set_reference(STAGE, Y),
 * in the order given, before the first prepare; a call that does not return SOLVED
 * exits with 3. */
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
#define NV DIM(NV)
#define NH DIM(NH)
#define NHN DIM(NHN)

static API(solver) s;

static void print_array(const char *name, const double *v, int n, const char *end)
{
  int i;
  printf("  \"%s\": [", name);
  for (i = 0; i < n; ++i) printf("%s%.17g", i ? ", " : "", v[i]);
  printf("]%s\n", end);
}

/* One `w`, `p` or `r` item at argv[a]: its call's status, a moved past it. */
static int set_item(int argc, char **argv, int *a)
{
  static double W[NY * NY], v[NY > DIM(NP) ? NY : DIM(NP)];
  const char *what = argv[(*a)++];
  int stage, n, i;
  if (*a >= argc) return 2;
  stage = atoi(argv[(*a)++]);
  n = strcmp(what, "p") == 0 ? DIM(NP) : stage == DIM(N) ? DIM(NYN) : NY;
  if (*a + n > argc) return 2;
  for (i = 0; i < n; ++i) v[i] = atof(argv[*a + i]);
  *a += n;
  if (strcmp(what, "p") == 0) return API(set_params)(&s, stage, v);
  if (strcmp(what, "r") == 0) return API(set_reference)(&s, stage, v);
  for (i = 0; i < n * n; ++i) W[i] = 0;
  for (i = 0; i < n; ++i) W[i + n * i] = v[i];
  return API(set_weight)(&s, stage, W);
}

int main(int argc, char **argv)
{
  double x0[NX], u0[DIM(NU)], step = 0;
  int i, a, it, status = -1, prepare_status = -1, iterations = 0;
  if (argc < 2 + NX) {
    fprintf(stderr, "usage: %s THREADS X0 (%d values) [w|p|r STAGE VALUES..]...\n", argv[0], NX);
    return 2;
  }
  API(init)(&s);
  for (i = 0; i < NX; ++i) x0[i] = atof(argv[2 + i]);
  if (API(set_threads)(&s, atoi(argv[1])) != 0 || API(set_state_guess)(&s, -1, x0) != 0) return 2;
  for (a = 2 + NX; a < argc;) {
    int r = set_item(argc, argv, &a);
    if (r != 0) {
      fprintf(stderr, "%s: item before argument %d returned %d\n", argv[0], a, r);
      return 3;
    }
  }
  for (it = 0; it < 500; ++it) {
    prepare_status = API(prepare)(&s);
    status = API(feedback)(&s, x0, u0);
    ++iterations;
    step = 0;
    for (i = 0; i < NZ; ++i) step = fmax(step, fabs(s.qp.z[i]));
    if (prepare_status != 0 || status != 0 || step < 1e-10) break;
  }
  printf("{\n  \"solver\": \"%s\", \"iterations\": %d, \"step\": %.17g,\n", STR(SOLVER),
         iterations, step);
  printf("  \"prepare_status\": %d, \"status\": %d, \"N\": %d, \"nx\": %d, \"nv\": %d,\n",
         prepare_status, status, DIM(N), NX, NV);
  print_array("x", s.x, (DIM(N) + 1) * NX, ",");
  print_array("lbu", s.lbu, NZ, ",");
  print_array("ubu", s.ubu, NZ, ",");
  print_array("lbh", s.lbh, DIM(N) * NH, ",");
  print_array("ubh", s.ubh, DIM(N) * NH, ",");
  print_array("lbhN", s.lbhN, NHN, ",");
  print_array("ubhN", s.ubhN, NHN, ",");
  print_array("u", s.u, NZ, "");
  printf("}\n");
  return 0;
}
