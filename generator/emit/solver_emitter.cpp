// solver_unit in named steps: lay out the problem (solver_layout.cpp), emit the
// integrator, the two headers (solver_header.cpp), the C file, the host-side
// descriptor, the example (kit_emitter.cpp) and the report.
#include "emit/solver_emitter.hpp"

#include <algorithm>
#include <sstream>

#include "emit/algebraic.hpp"
#include "emit/c_number.hpp"
#include "emit/host_adapters.hpp"
#include "emit/integrator_emitter.hpp"
#include "emit/kernel_text.hpp"
#include "emit/rounding_emitter.hpp"
#include "emit/kit_emitter.hpp"
#include "emit/memory_guard.hpp"
#include "emit/product_kernels.hpp"
#include "emit/solver_memory.hpp"
#include "emit/solver_perstage.hpp"
#include "emit/solver_ranges.hpp"
#include "emit/solver_costs.hpp"
#include "emit/solver_header.hpp"
#include "emit/solver_layout.hpp"
#include "kernels/kernel_registry.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

namespace {

using sym::Expr;

std::string real_array(const std::string& type, const std::string& name,
                       const std::vector<double>& v) {
  std::ostringstream s;
  s << "static const " << type << " " << name << "[" << std::max<size_t>(v.size(), 1) << "] = {";
  if (v.empty()) s << "0";
  for (size_t k = 0; k < v.size(); ++k) {
    double x = v[k];
    s << (k ? ", " : "") << (x >= 1e300 ? "RTI_INF" : x <= -1e300 ? "(-RTI_INF)" : c_number(x));
  }
  s << "};\n";
  return s.str();
}

std::string int_array(const std::string& type, const std::string& name, const std::vector<int>& v) {
  std::ostringstream s;
  s << "static const " << type << " " << name << "[" << std::max<size_t>(v.size(), 1) << "] = {";
  if (v.empty()) s << "0";
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << v[k];
  s << "};\n";
  return s.str();
}

void replace_all(std::string& s, const std::string& what, const std::string& by) {
  for (size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + by.size()))
    s.replace(k, what.size(), by);
}

// The MHE's constant tables (see mhe_phases.c); nothing for an NMPC.
std::string mhe_tables(const ocp::Problem& P) {
  if (P.kind != ocp::Kind::Mhe) return "";
  std::ostringstream s;
  const model::Model& m = *P.model;
  const int nup = m.nu() - 2 * static_cast<int>(P.hubers.size());
  s << "#define RTI_NMC " << P.measured_controls.size() << " /* applied controls measured */\n"
    << "#define RTI_NUP " << nup << " /* controls of the plant */\n";
  s << int_array("rti_int", "rti_meas_ctrl", P.measured_controls)
    << real_array("rti_real", "rti_init_xbar", P.arrival->x_prior)
    << real_array("rti_real", "rti_init_sigma_prior", P.arrival->sigma_prior)
    << real_array("rti_real", "rti_init_sigma_process", P.arrival->sigma_process);
  return s.str();
}

// The integrator of the solver's intervals: the block's method, no API of its own
// (the condensing's parallel region runs the intervals), a ring of memories.
IntegratorOptions integrator_options(const ocp::Problem& P) {
  IntegratorOptions io;
  switch (P.integrator.method) {
    case ocp::IntegratorMethod::GL1: io.method = IntegratorMethod::GaussLegendre1; break;
    case ocp::IntegratorMethod::GL2: io.method = IntegratorMethod::GaussLegendre2; break;
    case ocp::IntegratorMethod::Radau3: io.method = IntegratorMethod::RadauIIA3; break;
    case ocp::IntegratorMethod::RK4: io.method = IntegratorMethod::RK4; break;
  }
  io.steps = P.integrator.steps;
  io.newton = P.integrator.newton;
  io.interval_length = P.horizon / P.N;
  io.intervals = P.N;
  io.openmp = true;
  io.param_sens = false;  // the parameters are data of the OCP, not unknowns
  io.precision = P.precision;
  return io;
}

EmittedIntegrator solver_integrator(const SolverLayout& L, const IntegratorOptions& io) {
  IntegratorNaming naming;
  naming.prefix = naming.model_prefix = L.p;
  naming.static_linkage = true;
  naming.single_interval_api = false;
  naming.horizon_api = false;  // the condensing's parallel region runs the intervals
  naming.shift_api = false;    // the solver's memories are a ring (integ_first)
  naming.warm_copy = true;
  naming.shared_scratch = true;  // integ_scratch: one per thread, not per interval
  naming.numeric_constants = false;  // the solver's internal header has its own
  naming.status_string = false;
  return emit_integrator(integrator_dims(*L.model), io, naming);
}

// Residuals and constraints with their Jacobians (dense column-major, zeros skipped);
// their operation counts into `ops`.
std::string residual_functions(const SolverLayout& L, nlohmann::json& ops) {
  const model::Model& m = *L.model;
  sym::Graph& g = *m.graph;
  const auto x = m.x_vars(), u = m.u_vars(), pv = m.p_vars();
  const ocp::Problem& P = *L.problem;
  std::ostringstream c;
  auto emit_fn = [&](const std::string& name, const std::string& comment, bool with_u,
                     const std::vector<Expr>& values) {
    sym::SparseExprMatrix Jx = total_jacobian(m, values, x);
    CFunction f;
    f.name = L.p + "_" + name;
    f.comment = comment;
    f.is_static = true;
    f.inputs = {{"x", x}};
    if (with_u) f.inputs.push_back({"u", u});
    f.inputs.push_back({"p", pv});
    f.outputs = {{"r", values, false}, {"drdx", Jx.dense_column_major(g), true}};
    if (with_u) {
      sym::SparseExprMatrix Ju = total_jacobian(m, values, u);
      f.outputs.push_back({"drdu", Ju.dense_column_major(g), true});
    }
    EmittedFunction e = emit_function_of_z(m, f, L.p + "_real");
    c << e.code << "\n";
    ops[f.name] = e.ops.total();
  };
  emit_fn("stage_res", "stage residual and its Jacobians", true, P.stage.residual);
  if (L.nyn > 0) emit_fn("term_res", "terminal residual and its Jacobian", false, P.terminal->residual);
  std::vector<Expr> hx, hnx;
  for (const ocp::Constraint* k : L.path) hx.push_back(k->expr);
  for (const ocp::Constraint* k : L.terminal) hnx.push_back(k->expr);
  if (L.nh > 0) emit_fn("path", "path constraints and their Jacobians", true, hx);
  if (L.nhn > 0) emit_fn("term_path", "terminal constraints and their Jacobian", false, hnx);
  return c.str();
}

// The input rates' tables (ocp_rates.c), only with rates.
std::string rate_tables(const SolverLayout& L) {
  if (!L.rates) return "";
  return real_array("rti_real", "rti_rate_w", L.rate_w) + int_array("rti_int", "rti_rate_u", L.rate_u) +
         real_array("rti_real", "rti_rate_lo", L.rate_lo) + real_array("rti_real", "rti_rate_hi", L.rate_hi);
}

// The constant tables the kernels read (ocp_rti.c's list).
std::string constant_tables(const SolverLayout& L) {
  return with_prefix(real_array("rti_real", "rti_init_W", L.W) + real_array("rti_real", "rti_init_WN", L.WN) +
                         real_array("rti_real", "rti_init_yref", L.yref) +
                         real_array("rti_real", "rti_init_yrefN", L.yrefN) +
                         real_array("rti_real", "rti_init_lbu", L.lbu) +
                         real_array("rti_real", "rti_init_ubu", L.ubu) +
                         real_array("rti_real", "rti_init_lbh", L.lbh) +
                         real_array("rti_real", "rti_init_ubh", L.ubh) +
                         real_array("rti_real", "rti_init_lbhN", L.lbhN) +
                         real_array("rti_real", "rti_init_ubhN", L.ubhN) +
                         real_array("rti_real", "rti_soft_l1", L.l1) +
                         real_array("rti_real", "rti_soft_l2", L.l2) +
                         real_array("rti_real", "rti_backoff", L.backoff) +
                         real_array("rti_real", "rti_soft_l1N", L.l1N) +
                         real_array("rti_real", "rti_soft_l2N", L.l2N) +
                         real_array("rti_real", "rti_backoffN", L.backoffN) +
                         int_array("rti_int", "rti_soft_slackN", L.slackN) +
                         real_array("rti_real", "rti_lin_cost", L.lin) + mhe_tables(*L.problem) +
                         int_array("rti_int", "rti_soft_slack", L.slack) +
                         int_array("rti_int", "rti_h_uses_u", L.uses_u) + rate_tables(L),
                     L.p) +
         "\n";
}

// The solver's glue around its integrator: the ring of memories and one interval's shot.
const char* const kIntervalGlue = R"(/* Interval k's integrator memory: the solver keeps them in a ring the shift turns. */
static rti_integrator *rti_interval_memory(rti_solver *s, rti_int k)
{
  return &s->integ.iv[(s->integ_first + k) % RTI_N];
}

/* Interval k: xend_k, A_k, B_k from x_k and the model's controls of u_k (a task
 * of the condensing's first round, which runs the intervals in parallel), in the
 * integrator scratch of the calling thread's slot (< RTI_THREADS_MAX). 0: ok. */
static rti_int rti_shoot_interval(rti_solver *s, rti_int k, rti_int slot)
{
  rti_int i;
  rti_real *um = s->umod + k * RTI_NU; /* one entry when NU = 0: not read then */
  for (i = 0; i < RTI_NU; ++i) um[i] = s->u[k * RTI_NV + i];
  /* no P: the integrator is generated without parameter sensitivities */
  s->integ.status[k] =
      rti_irk_interval(rti_interval_memory(s, k), s->integ_scratch + slot, s->x + k * RTI_NX, um,
                       s->p + k * RTI_NPP, s->xend + k * RTI_NX, s->A + k * RTI_NX * RTI_NX,
                       s->B + k * RTI_NX * RTI_NU, 0);
  return s->integ.status[k] != RTI_IRK_OK;
}

/* The warm starts shifted by one interval with the trajectory: interval k's memory is
 * interval k+1's, and the last interval's goes to the memory interval 0 leaves, which
 * becomes the last's (as rti_integrator_ms_shift, which copies N - 1 of them). Each
 * memory then stays with the thread that owns its interval's block but for one per
 * block boundary, instead of coming from the thread that ran the shift. */
static void rti_shift_integrators(rti_solver *s)
{
  rti_integrator_copy_warm(&s->integ.iv[s->integ_first],
                           &s->integ.iv[(s->integ_first + RTI_N - 1) % RTI_N]);
  s->integ_first = (s->integ_first + 1) % RTI_N;
}
)";

// <p>.c: model functions, residuals, tables, QP kernels, integrator, RTI kernels.
std::string solver_source(const SolverLayout& L, const EmittedIntegrator& integ, nlohmann::json& ops) {
  const std::string& p = L.p;
  std::ostringstream c;
  c << "/* " << p << ".c: generated by rtigen; do not edit. */\n"
    << c_math_include(L.problem->precision) << "#include \"" << p << ".h\"\n\n";
  c << emit_model_functions(*L.model, p, true, false).definitions;
  c << residual_functions(L, ops) << cost_functions(L, ops) << constant_tables(L)
    << param_bound_code(L, ops);
  c << kernel_text("qp_common.c", p) << kernel_text("qp_dense.c", p) << kernel_text("qp_ipm.c", p);
  c << integ.definitions << "\n" << with_prefix(kIntervalGlue, p);
  std::string kern = kernel_text("ocp_rti.c", p);
  replace_all(kern, L.PU + "_INTEGRATOR_INIT",
              p + "_integrator_ms_init(&s->integ);\n  s->integ_first = 0;\n  for (k = 0; k < " + L.PU +
                  "_THREADS_MAX; ++k) " + p + "_integrator_scratch_init(s->integ_scratch + k);");
  replace_all(kern, L.PU + "_EXTRA_INIT",
              L.mhe ? p + "_mhe_init(s);" : L.rates ? p + "_rates_init(s);" : std::string());
  std::string phases = kernel_text(L.mhe ? "mhe_phases.c" : "nmpc_phases.c", p);
  replace_all(phases, L.PU + "_INTEGRATOR_SHIFT", p + "_shift_integrators(s);");
  if (L.mhe) c << "static void " << p << "_mhe_init(" << p << "_solver *s);\n";
  if (L.rates) c << "static void " << p << "_rates_init(" << p << "_solver *s);\n";
  c << kernel_text("rti_linalg.c", p) << with_prefix(product_kernels(condensing_shapes(L.nx, L.nu, L.mhe, L.nyn)), p)
    << kernel_text("ocp_recovery.c", p)
    << with_prefix(range_tables(*L.problem), p) << "\n" << kernel_text("ocp_perstage.c", p) << kern
    << kernel_text("interval_claims.c", p) << (L.mhe ? kernel_text("mhe_gate.c", p) : std::string())
    << (L.rates ? kernel_text("ocp_rates.c", p) : std::string()) << kernel_text("ocp_costs.c", p)
    << kernel_text("ocp_condense.c", p) << phases
    << rounding_source(L);
  return c.str();
}

// <p>_interface.c: the host-side descriptor (rtigen_interface.h) for rtigen-sim.
std::string interface_source(const SolverLayout& L) {
  const ocp::Problem& P = *L.problem;
  const std::string& p = L.p;
  std::ostringstream ic;
  ic << "/* " << p << "_interface.c: host-side descriptor of the solver '" << p
     << "' (rtigen_interface.h); generated by rtigen. */\n"
     << "#include \"rtigen_interface.h\"\n#include \"" << p << ".h\"\n\n"
     << with_prefix(interface_text(L.mhe, P.precision,
                                   L.nu - 2 * static_cast<int>(P.hubers.size())), p)
     << "static const rtigen_solver_interface descriptor = {\n  \"" << p << "\", \"" << L.model->name
     << "\", " << (L.mhe ? "RTIGEN_KIND_MHE" : "RTIGEN_KIND_NMPC") << ",\n  " << L.nx << ", " << L.nu
     << ", " << L.np << ", " << P.N << ", " << L.ny << ", " << L.nyn << ", " << c_number(P.horizon)
     << ",\n  (unsigned long)sizeof(" << p
     << (P.precision == model::Precision::Single ? "_host" : "_solver") << "),\n  placement, init, prepare, feedback, shift, set_reference, set_params,\n  "
     << "set_threads, " << p << "_status_string, get_stats, set_state_guess,\n  " << L.nh << ", "
     << L.nhn << ", set_constraint_bounds, get_state\n};\n\n"
     << "const rtigen_solver_interface *" << p << "_interface(void)\n{\n  return &descriptor;\n}\n";
  return ic.str();
}

nlohmann::json solver_report(const SolverLayout& L, const IntegratorOptions& io,
                             const EmittedIntegrator& integ, const nlohmann::json& fn_ops) {
  const ocp::Problem& P = *L.problem;
  nlohmann::json r = {{"name", L.p},
                      {"model", L.model->name},
                      {"kind", L.mhe ? "mhe" : "nmpc"},
                      {"precision", model::precision_name(P.precision)},
                      {"N", P.N},
                      {"horizon", P.horizon},
                      {"nx", L.nx},
                      {"nu", L.nu},
                      {"np", L.np},
                      {"slacks", L.ns},
                      {"ny", L.ny},
                      {"nyN", L.nyn},
                      {"path_constraints", L.nh},
                      {"terminal_constraints", L.nhn},
                      {"terminal_slacks", L.nsn},
                      {"qp_variables", P.N * L.nv + L.nsn + (L.mhe ? L.nx : 0)},
                      {"qp_rows", P.N * L.nrow + L.nrown},
                      {"integrator", integrator_method_name(io.method)},
                      // the names count stages (acados's num_stages); ACADO's count the order
                      // (its INT_IRK_GL2 is gl1): both stated, so a report is unambiguous
                      {"integrator_stages", butcher_tableau(io.method).stages},
                      {"integrator_order", butcher_tableau(io.method).order},
                      {"integrator_steps", io.steps},
                      {"newton", io.newton},
                      {"function_ops", fn_ops},
                      {"integrator_ops_per_interval", integ.cost_sens.total_ops()}};
  if (!L.riccati.is_null()) r["riccati"] = L.riccati;
  return r;
}

}  // namespace

namespace {

// The two headers and the memory they lay out: all that is needed to know a solver's
// size, so that an oversized one is refused before its C is emitted.
struct Headers {
  std::string pub, internal;
  SolverMemory memory;
};

Headers solver_headers(const SolverLayout& L, const EmittedIntegrator& integ) {
  Headers h;
  h.pub = public_header(L);
  h.internal = internal_header(L, integ.types);
  // <P>_MEMORY_BYTES: the struct as laid out from both headers (its typedef, which the
  // public header declares before the struct's tag is defined, moved after it), in the
  // public one
  const std::string td = "typedef struct " + L.p + "_solver " + L.p + "_solver;";
  std::string both = h.pub + h.internal;
  const size_t at = both.find(td);
  if (at != std::string::npos) both.erase(at, td.size());
  h.memory = solver_memory(both + "\n" + td + "\n", L.p,
                           model::precision_name(L.problem->precision));
  h.pub.insert(h.pub.rfind("#endif"), h.memory.define + "\n");
  return h;
}

// sizeof the solver struct on a 64-bit host (in the problem's precision, which the
// headers fix).
long host_bytes(const SolverMemory& m) { return m.bytes_lp64; }

}  // namespace

long solver_bytes(const ocp::Problem& P) {
  SolverLayout L = lay_out_solver(P);
  const EmittedIntegrator integ = solver_integrator(L, integrator_options(P));
  return host_bytes(solver_headers(L, integ).memory);
}

SolverUnit solver_unit(const ocp::Problem& P, const std::string& source_dir, long max_memory) {
  SolverLayout L = lay_out_solver(P);
  L.source_dir = source_dir;
  const IntegratorOptions io = integrator_options(P);
  const EmittedIntegrator integ = solver_integrator(L, io);
  nlohmann::json fn_ops = nlohmann::json::object();
  const model::Precision prec = P.precision;
  Headers h = solver_headers(L, integ);
  const long bytes = host_bytes(h.memory);
  if (max_memory > 0) check_solver_memory(P, bytes, max_memory);
  SolverUnit out;
  out.files.push_back({L.p + ".h", c_dialect(h.pub, prec)});
  out.files.push_back({L.p + "_internal.h", c_dialect(h.internal, prec)});
  out.files.push_back({L.p + ".c", c_dialect(solver_source(L, integ, fn_ops), prec)});
  out.files.push_back({L.p + "_interface.c", interface_source(L)});
  out.files.push_back({"example_" + L.p + ".c", example_source(L)});
  out.report = solver_report(L, io, integ, fn_ops);
  out.report["memory"] = h.memory.report;
  out.report["memory"]["threads_max"] = P.threads_max;  // integrator scratches in the struct
  out.report["memory_bytes"] = bytes;
  return out;
}

}  // namespace rtigen::emit
