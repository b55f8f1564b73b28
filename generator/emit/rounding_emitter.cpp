// Sum-up rounding of the relaxed plan's multipliers (kernel rti_rounding.c) behind a call
// that reads them from the solver, keeps the dwell's state in a caller-owned struct and
// fixes the plan's first interval to the rounded value.
#include "emit/rounding_emitter.hpp"

#include <sstream>

#include "emit/c_number.hpp"
#include "emit/kernel_text.hpp"

namespace rtigen::emit {

std::string rounding_header(const SolverLayout& L) {
  if (L.mhe || !L.model->integer_control) return "";
  const model::IntegerControl& ic = *L.model->integer_control;
  std::ostringstream h;
  h << "/* Integer control '" << ic.name << "' in {" << ic.lo << ".." << ic.hi
    << "} by outer convexification: its multipliers w_" << ic.name << "[0.." << ic.count() - 1
    << "] are controls " << ic.first << ".." << ic.first + ic.count() - 1
    << " (w_" << ic.name << "[k] for the value " << ic.lo << " + k), each in [0, 1], their sum 1 on every\n"
    << " * stage; the dynamics are their convex combination. Minimum dwell: " << ic.dwell
    << " intervals. */\n#define " << L.PU << "_INTEGER_FIRST " << ic.first << "\n#define " << L.PU
    << "_INTEGER_COUNT " << ic.count() << "\n#define " << L.PU << "_INTEGER_LO " << ic.lo << "\n#define "
    << L.PU << "_INTEGER_DWELL " << ic.dwell << "\n\n";
  h << with_prefix(R"(/* The rounding's state between samples: the value applied last (0-based index, -1:
 * none yet) and the intervals since it was shifted to. */
typedef struct {
  rti_int last;
  rti_int since;
} rti_rounding;

/* No value applied yet: the next rounding is free to pick any. */
void rti_rounding_init(rti_rounding *r);

/* After feedback: sum-up rounding (Sager) of the plan's relaxed multipliers over the
 * N intervals, with the minimum dwell (no shift within DWELL intervals of the last
 * shift, counted across calls through r). *value: the integer value to apply now
 * (INTEGER_LO + index); *gap: the integrality gap of the rounded horizon,
 * max_k max_i |sum_{j<=k} (w_ij - p_ij) dt| with dt = horizon / N (without dwell at most
 * (1/2 + ... + 1/COUNT) dt). The plan's first interval is then set to the rounded
 * value's unit vector, so the next prepare linearises at the applied value. Call once
 * per sample, after feedback and before shift. Returns SOLVED, or BAD_ARGUMENT (a NaN
 * multiplier; nothing changed). */
rti_int rti_round_integer(rti_solver *s, rti_rounding *r, rti_int *value, rti_real *gap);

)", L.p);
  h << kernel_text("rti_rounding.h", L.p);
  return h.str();
}

std::string rounding_source(const SolverLayout& L) {
  if (L.mhe || !L.model->integer_control) return "";
  const std::string dt = "(rti_real)" + c_number(L.problem->horizon / L.problem->N);
  std::string body = kernel_text("rti_rounding.c", L.p) + R"(
void rti_rounding_init(rti_rounding *r)
{
  r->last = -1;
  r->since = 0;
}

rti_int rti_round_integer(rti_solver *s, rti_rounding *r, rti_int *value, rti_real *gap)
{
  rti_real w[RTI_N * RTI_INTEGER_COUNT], dt[RTI_N];
  rti_int j, i, g;
  for (j = 0; j < RTI_N; ++j) {
    dt[j] = DT;
    for (i = 0; i < RTI_INTEGER_COUNT; ++i)
      w[j * RTI_INTEGER_COUNT + i] = s->u[j * RTI_NV + RTI_INTEGER_FIRST + i];
  }
  g = rti_sur_round(w, RTI_N, RTI_INTEGER_COUNT, dt, RTI_INTEGER_DWELL, r->last, r->since, 0, gap);
  if (g < 0) return RTI_BAD_ARGUMENT;
  if (g != r->last) r->since = 0;
  ++r->since;
  r->last = g;
  for (i = 0; i < RTI_INTEGER_COUNT; ++i) s->u[RTI_INTEGER_FIRST + i] = (rti_real)(i == g);
  *value = RTI_INTEGER_LO + g;
  return RTI_SOLVED;
}
)";
  for (size_t at; (at = body.find("= DT;")) != std::string::npos;) body.replace(at + 2, 2, dt);
  return with_prefix(body, L.p);
}

}  // namespace rtigen::emit
