// example_source: the closed-loop example of a solver (see kit_emitter.hpp).
#include <algorithm>
#include <sstream>

#include "emit/algebraic.hpp"
#include "emit/c_function.hpp"
#include "emit/c_number.hpp"
#include "emit/kit_emitter.hpp"

namespace rtigen::emit {

namespace {

std::string c_list(const std::vector<double>& v) {
  std::ostringstream s;
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << c_number(v[k]);
  if (v.empty()) s << "0";
  return s.str();
}

// The model's right-hand side (and for an MHE its measurement function) as static C.
std::string plant_functions(const SolverLayout& L) {
  const model::Model& m = *L.model;
  CFunction f;
  f.name = L.p + "_plant_f";
  f.comment = "the model's right-hand side (d x / d " +
              (m.independent ? m.independent->name : std::string("t")) + "), from the model file";
  f.is_static = true;
  f.inputs = {{"x", m.x_vars()}, {"u", m.u_vars()}, {"p", m.p_vars()}};
  f.outputs = {{"xdot", m.xdot, false}};
  // (a DAE's plant solves its algebraic states as the model functions do)
  std::string code = algebraic_solver(m, L.p) + emit_function_of_z(m, f, L.p + "_real").code;
  if (L.mhe) {
    CFunction h;
    h.name = L.p + "_measure";
    h.comment = "the state measurements h(x): the layout of y (see " + L.p + ".h)";
    h.is_static = true;
    h.inputs = {{"x", m.x_vars()}, {"p", m.p_vars()}};
    h.outputs = {{"y", L.problem->terminal->residual, false}};
    code += "\n" + emit_c_function(*m.graph, h, L.p + "_real").code;
  }
  return code;
}

// The initial state: the Riccati point or the arrival prior (else 0), moved by a small
// different amount per state so that the loop has something to correct.
std::vector<double> start_state(const SolverLayout& L, std::vector<double>& params) {
  const ocp::Problem& P = *L.problem;
  std::vector<double> x(L.nx, 0.0);
  params.assign(std::max(L.np, 1), 0.0);
  if (P.riccati_at) {
    for (int i = 0; i < L.nx && i < static_cast<int>(P.riccati_at->x.size()); ++i) x[i] = P.riccati_at->x[i];
    for (int i = 0; i < L.np && i < static_cast<int>(P.riccati_at->p.size()); ++i) params[i] = P.riccati_at->p[i];
  }
  if (P.arrival)
    for (int i = 0; i < L.nx; ++i) x[i] = P.arrival->x_prior[i] + 0.5 * P.arrival->sigma_prior[i] * (i + 1) / L.nx;
  else
    for (int i = 0; i < L.nx; ++i) x[i] += 0.1 * (i + 1) / L.nx;
  return x;
}

const char* const kRk4 = R"(/* One interval of the plant: RK4_STEPS classic Runge-Kutta steps. */
static void plant_interval(RTI_REAL *x, const RTI_REAL *u, const RTI_REAL *p)
{
  RTI_REAL k1[NX], k2[NX], k3[NX], k4[NX], xs[NX];
  const RTI_REAL h = (RTI_REAL)(INTERVAL / RK4_STEPS);
  int s, i;
  for (s = 0; s < RK4_STEPS; ++s) {
    PLANT_F(x, u, p, k1);
    for (i = 0; i < NX; ++i) xs[i] = x[i] + h / 2 * k1[i];
    PLANT_F(xs, u, p, k2);
    for (i = 0; i < NX; ++i) xs[i] = x[i] + h / 2 * k2[i];
    PLANT_F(xs, u, p, k3);
    for (i = 0; i < NX; ++i) xs[i] = x[i] + h * k3[i];
    PLANT_F(xs, u, p, k4);
    for (i = 0; i < NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}
)";

std::string nmpc_main(const SolverLayout& L) {
  const std::string& p = L.p;
  std::ostringstream s;
  s << "int main(void)\n{\n"
    << "  RTI_REAL x[NX] = {X0}, u[NU], p[NP > 0 ? NP : 1] = {P0};\n"
    << "  int k, i, solved = 0;\n"
    << "  " << p << "_init(&solver);\n"
    << "  if (NP > 0) " << p << "_set_params(&solver, -1, p);\n"
    << "  " << p << "_set_state_guess(&solver, -1, x); /* linearise first at the start */\n"
    << "  for (i = 0; i < NU; ++i) u[i] = " << p << "_get_control(&solver, 0)[i];\n"
    << "  for (k = 0; k < SAMPLES; ++k) {\n"
    << "    int status;\n"
    << "    " << p << "_prepare(&solver);               /* before the measurement */\n"
    << "    status = " << p << "_feedback(&solver, x, u); /* the state measured now */\n"
    << "    printf(\"sample %d u0\", k);\n"
    << "    for (i = 0; i < NU; ++i) printf(\" %.6g\", (double)u[i]);\n"
    << "    printf(\" status %s\\n\", " << p << "_status_string(status));\n"
    << "    if (status == " << L.PU << "_SOLVED) ++solved;\n"
    << "    plant_interval(x, u, p);                     /* u0 applied over one interval */\n"
    << "    " << p << "_shift(&solver);\n"
    << "  }\n"
    << "  printf(\"solved %d of %d samples\\n\", solved, SAMPLES);\n"
    << "  return 0;\n}\n";
  return s.str();
}

std::string mhe_main(const SolverLayout& L) {
  const std::string& p = L.p;
  std::ostringstream s;
  s << "int main(void)\n{\n"
    << "  RTI_REAL x[NX] = {X0}, xbar[NX] = {XBAR}, w[NU], y[NYN], xest[NX], p[NP > 0 ? NP : 1] = {P0};\n"
    << "  int k, i, solved = 0;\n"
    << "  " << p << "_init(&solver);\n"
    << "  if (NP > 0) " << p << "_set_params(&solver, -1, p);\n"
    << "  " << p << "_set_state_guess(&solver, -1, xbar); /* the window starts at the prior */\n"
    << "  for (i = 0; i < NU; ++i) w[i] = 0; /* the Huber split variables stay 0 in the plant */\n"
    << "  for (i = 0; i < NUP; ++i) w[i] = (RTI_REAL)(0.02 * sin((double)i));\n"
    << "  {\n"
    << "    /* the window's references before the first sample: the first measurement, the\n"
    << "       measured controls, 0 for the Huber residuals (else it fits zeros) */\n"
    << "    RTI_REAL r[" << L.PU << "_NY];\n"
    << "    for (i = 0; i < " << L.PU << "_NY; ++i) r[i] = 0;\n"
    << "    " << p << "_measure(x, p, r);\n"
    << "    for (i = 0; i < NMC; ++i) r[NYN + i] = w[meas_ctrl[i]];\n"
    << "    for (k = 0; k < " << L.PU << "_N; ++k) " << p << "_set_reference(&solver, k, r);\n"
    << "  }\n"
    << "  for (k = 0; k < SAMPLES; ++k) {\n"
    << "    int status;\n"
    << "    double err = 0;\n"
    << "    for (i = 0; i < NUP; ++i) w[i] = (RTI_REAL)(0.02 * sin(0.3 * k + i));\n"
    << "    plant_interval(x, w, p);                    /* the plant moves, then is measured */\n"
    << "    " << p << "_measure(x, p, y);\n"
    << "    " << p << "_prepare(&solver);\n"
    << "    status = " << p << "_feedback(&solver, y, w, xest);\n"
    << "    for (i = 0; i < NX; ++i)\n"
    << "      err = err > fabs((double)(xest[i] - x[i])) ? err : fabs((double)(xest[i] - x[i]));\n"
    << "    printf(\"sample %d x_est0 %.6g error %.3g status %s\\n\", k, (double)xest[0], err,\n"
    << "           " << p << "_status_string(status));\n"
    << "    if (status == " << L.PU << "_SOLVED) ++solved;\n"
    << "    " << p << "_shift(&solver);\n"
    << "  }\n"
    << "  printf(\"solved %d of %d samples\\n\", solved, SAMPLES);\n"
    << "  return 0;\n}\n";
  return s.str();
}

}  // namespace

std::string example_source(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const std::string& p = L.p;
  std::vector<double> params;
  const std::vector<double> x0 = start_state(L, params);
  std::ostringstream s;
  s << "/* example_" << p << ".c: the solver '" << p << "' in a closed loop on its own model,\n"
    << " * integrated with a plain RK4 (no noise, no model error). "
    << (L.mhe ? "The plant is driven by small\n * sinusoidal controls and measured exactly; each "
                "sample prints the estimate's first\n * state, its largest error and the status."
              : "It starts near the model's\n * linearisation point; each sample prints u0 and the "
                "status.")
    << " Generated by rtigen; a\n * starting point for your own loop. Build: see README.md. */\n"
    << "#include <math.h>\n#include <stdio.h>\n\n#include \"" << p << ".h\"\n\n"
    << "#define RTI_REAL " << p << "_real\n#define NX " << L.PU << "_NX\n#define NU " << L.PU
    << "_NU\n#define NP " << L.PU << "_NP\n"
    << (L.mhe ? "#define NYN " + L.PU + "_NYN\n#define NUP " + L.PU + "_NUP\n" : std::string())
    << "#define SAMPLES " << (L.mhe ? 30 : 40) << "\n#define RK4_STEPS 4\n#define INTERVAL "
    << c_number(P.horizon / P.N) << " /* one shooting interval */\n#define X0 " << c_list(x0)
    << "\n#define P0 " << c_list(params)
    << (L.mhe ? "\n#define XBAR " + c_list(P.arrival->x_prior) + "\n#define NMC " +
                    std::to_string(P.measured_controls.size()) : std::string()) << "\n#define PLANT_F " << p << "_plant_f\n\n"
    << "static " << p << "_solver solver; /* static: the struct may be large for a stack */\n";
  if (L.mhe) {
    s << "static const int meas_ctrl[" << std::max<size_t>(P.measured_controls.size(), 1)
      << "] = {"; /* the measured controls, in the stage residual's order */
    for (size_t i = 0; i < P.measured_controls.size(); ++i) s << (i ? ", " : "") << P.measured_controls[i];
    s << (P.measured_controls.empty() ? "0" : "") << "}; /* the controls measured, in r's order */\n";
  }
  s << "\n" << plant_functions(L) << "\n" << kRk4 << "\n";
  // the plant in the solver's precision (float literals and sinf, ... for single); main
  // prints in double, through explicit casts
  return c_dialect(s.str(), P.precision) + (L.mhe ? mhe_main(L) : nmpc_main(L));
}

}  // namespace rtigen::emit
