#include "emit/host_adapters.hpp"

namespace rtigen::emit {

namespace {

void replace(std::string& t, const std::string& what, const std::string& by) {
  t.replace(t.find(what), what.size(), by);
}

// The adapters that pass no reals, in both precisions.
const char* kCommon = R"(static void *placement(void *buffer) { return buffer; }
static int init(void *s) { return rti_init((rti_solver *)s); }
static int prepare(void *s) { return rti_prepare((rti_solver *)s); }
static int shift(void *s) { return rti_shift((rti_solver *)s); }
static int set_threads(void *s, int threads) { return rti_set_threads((rti_solver *)s, threads); }
static void get_stats(const void *s, int *qp_iterations, double *kkt, int *qp_status)
{
  const rti_solver *r = (const rti_solver *)s;
  if (qp_iterations) *qp_iterations = r->qp_iterations;
  if (kkt) *kkt = 0;
  if (qp_status) *qp_status = r->qp_status;
}
)";

std::string double_text(bool mhe) {
  std::string t = R"(static int feedback(void *s, const double *y, const double *u_applied, double *out)
{
  RTI_FEEDBACK_CALL
}
static int set_reference(void *s, int stage, const double *yref)
{
  return rti_set_reference((rti_solver *)s, stage, yref);
}
static int set_params(void *s, int stage, const double *p)
{
  return rti_set_params((rti_solver *)s, stage, p);
}
static int set_state_guess(void *s, int stage, const double *x)
{
  return rti_set_state_guess((rti_solver *)s, stage, x);
}
static int set_constraint_bounds(void *s, int stage, const double *lo, const double *hi)
{
  return rti_set_constraint_bounds((rti_solver *)s, stage, lo, hi);
}
static const double *get_state(const void *s, int stage)
{
  return rti_get_state((const rti_solver *)s, stage);
}
)";
  replace(t, "RTI_FEEDBACK_CALL",
          mhe ? "return rti_feedback((rti_solver *)s, y, u_applied, out);"
              : "(void)u_applied;\n  return rti_feedback((rti_solver *)s, y, out);");
  return t;
}

std::string single_text(bool mhe, int nu_applied) {
  std::string t = R"(/* The solver computes in single precision, the descriptor in double: every array is
 * rounded to float on the way in and widened on the way out. */
typedef struct {
  rti_solver s; /* first: a pointer to the rti_host is one to the solver */
  double x[RTI_NX]; /* the stage get_state returned */
} rti_host;
static void to_real(rti_int n, const double *a, rti_real *b)
{
  rti_int i;
  for (i = 0; i < n; ++i) b[i] = (rti_real)a[i];
}
static void to_double(rti_int n, const rti_real *a, double *b)
{
  rti_int i;
  for (i = 0; i < n; ++i) b[i] = (double)a[i];
}
static int feedback(void *s, const double *y, const double *u_applied, double *out)
{
  RTI_FEEDBACK_CALL
}
static int set_reference(void *s, int stage, const double *yref)
{
  rti_real r[RTI_NY > RTI_NYN ? RTI_NY : (RTI_NYN > 0 ? RTI_NYN : 1)];
  r[0] = 0; /* the array has one entry for size 0: defined, not read */
  to_real(stage == RTI_N ? RTI_NYN : RTI_NY, yref, r);
  return rti_set_reference((rti_solver *)s, stage, r);
}
static int set_params(void *s, int stage, const double *p)
{
  rti_real q[RTI_NP > 0 ? RTI_NP : 1];
  q[0] = 0;
  to_real(RTI_NP, p, q);
  return rti_set_params((rti_solver *)s, stage, q);
}
static int set_state_guess(void *s, int stage, const double *x)
{
  rti_real g[RTI_NX];
  to_real(RTI_NX, x, g);
  return rti_set_state_guess((rti_solver *)s, stage, g);
}
static int set_constraint_bounds(void *s, int stage, const double *lo, const double *hi)
{
  rti_real l[RTI_NH + RTI_NHN + 1], h[RTI_NH + RTI_NHN + 1];
  rti_int n = stage == RTI_N ? RTI_NHN : RTI_NH;
  l[0] = h[0] = 0;
  to_real(n, lo, l);
  to_real(n, hi, h);
  return rti_set_constraint_bounds((rti_solver *)s, stage, l, h);
}
static const double *get_state(const void *s, int stage)
{
  rti_host *host = (rti_host *)s; /* the caller's buffer, not const memory */
  const rti_real *x = rti_get_state(&host->s, stage);
  if (x == 0) return 0;
  to_double(RTI_NX, x, host->x);
  return host->x;
}
)";
  const std::string nua = std::to_string(nu_applied > 0 ? nu_applied : 1);
  replace(t, "RTI_FEEDBACK_CALL",
          mhe ? "rti_real ys[RTI_NYN > 0 ? RTI_NYN : 1], ua[" + nua + "], xe[RTI_NX];\n"
                "  int st;\n"
                "  ys[0] = ua[0] = 0;\n"
                "  to_real(RTI_NYN, y, ys);\n"
                "  to_real(" + std::to_string(nu_applied) + ", u_applied, ua);\n"
                "  st = rti_feedback((rti_solver *)s, ys, ua, xe);\n"
                "  to_double(RTI_NX, xe, out);\n"
                "  return st;"
              : "rti_real x0[RTI_NX], u0[RTI_NU > 0 ? RTI_NU : 1];\n"
                "  int st;\n"
                "  (void)u_applied;\n"
                "  to_real(RTI_NX, y, x0);\n"
                "  st = rti_feedback((rti_solver *)s, x0, u0);\n"
                "  to_double(RTI_NU, u0, out);\n"
                "  return st;");
  return t;
}

}  // namespace

std::string interface_text(bool mhe, model::Precision precision, int nu_applied) {
  return (precision == model::Precision::Single ? single_text(mhe, nu_applied) : double_text(mhe)) +
         kCommon;
}

}  // namespace rtigen::emit
