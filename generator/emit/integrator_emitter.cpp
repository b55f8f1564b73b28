#include "emit/integrator_emitter.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "emit/algebraic.hpp"
#include "emit/c_number.hpp"
#include "emit/kernel_text.hpp"
#include "emit/lu_fixed_size.hpp"
#include "emit/sensitivity_products.hpp"
#include "kernels/kernel_registry.hpp"
#include "model/model.hpp"
#include "symbolic/sparsity.hpp"

namespace rtigen::emit {
namespace {

// The shortest %.Ng form that reads back to the same double, always with a '.' or an
// exponent so it is a floating constant.
std::string real_literal(double v) {
  char buf[64];
  for (int prec = 15; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string array(const std::string& type, const std::string& name,
                  const std::vector<double>& v, double scale) {
  std::string s = "static const " + type + " " + name + "[" + std::to_string(v.size()) + "] = {";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + real_literal(v[i] * scale);
  return s + "};\n";
}

std::string int_table(const std::string& type, const std::string& name, const std::vector<int>& v) {
  std::string s = "static const " + type + " " + name + "[" + std::to_string(v.size()) + "] = {";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "};\n";
}

}  // namespace

IntegratorDims integrator_dims(const model::Model& m) {
  IntegratorDims d{m.name, m.nx(), m.nu(), m.np(), {}, {}, {}, {}};
  // (of a DAE: the total derivatives, through z)
  const bool dae = uses_algebraic(m, m.xdot);
  const sym::Sparsity J = dae ? total_jacobian(m, m.xdot, m.x_vars()).pattern
                              : sym::dependency_pattern(*m.graph, m.xdot, m.x_vars());
  d.jx = J;
  d.ju = dae ? total_jacobian(m, m.xdot, m.u_vars()).pattern
             : sym::dependency_pattern(*m.graph, m.xdot, m.u_vars());
  d.jp = dae ? total_jacobian(m, m.xdot, m.p_vars()).pattern
             : sym::dependency_pattern(*m.graph, m.xdot, m.p_vars());
  for (int c = 0; c < m.nx(); ++c)
    if (J.colptr[c] == J.colptr[c + 1]) d.quadrature.push_back(c);
  if (static_cast<int>(d.quadrature.size()) == m.nx()) d.quadrature.clear();  // nothing to solve for
  return d;
}

EmittedIntegrator emit_integrator(const IntegratorDims& d, const IntegratorOptions& o,
                                  const IntegratorNaming& nm) {
  validate(o);
  if (nm.prefix.empty() || nm.model_prefix.empty())
    throw std::invalid_argument("integrator: empty prefix");
  if (d.nx < 1) throw std::invalid_argument("integrator: the model has no states");
  const ButcherTableau t = butcher_tableau(o.method);
  const std::string p = nm.prefix, P = upper(p), mp = nm.model_prefix;
  const std::string real = p + "_real";
  const double hstep = o.interval_length / o.steps;

  EmittedIntegrator e;
  std::ostringstream ty;
  ty << "/* Integrator: " << integrator_method_name(o.method) << " (" << t.stages
     << " stage" << (t.stages > 1 ? "s" : "") << ", order " << t.order << "), " << o.steps
     << " step" << (o.steps > 1 ? "s" : "") << " per interval of length "
     << real_literal(o.interval_length);
  if (!t.is_explicit) ty << ", " << o.newton << " Newton iteration" << (o.newton > 1 ? "s" : "") << " per step";
  ty << "; " << o.intervals << " interval" << (o.intervals > 1 ? "s" : "")
     << " in the multiple-shooting call. */\n";
  auto def = [&](const std::string& n, const std::string& v) {
    ty << "#define " << P << "_IRK_" << n << " " << v << "\n";
  };
  for (size_t i = 0; i < d.quadrature.size(); ++i)
    if (d.quadrature[i] < 0 || d.quadrature[i] >= d.nx || (i > 0 && d.quadrature[i] <= d.quadrature[i - 1]))
      throw std::invalid_argument("integrator: quadrature states must be increasing state indices");
  if (static_cast<int>(d.quadrature.size()) >= d.nx)
    throw std::invalid_argument("integrator: every state would be a quadrature state");
  const int nq = t.is_explicit ? 0 : static_cast<int>(d.quadrature.size());
  // The matrix the Newton iterations factorise: the whole system, or for two stages
  // (block elimination, irk_implicit.c) one n x n block; straight-line code for its
  // size (emit/lu_fixed_size.hpp: the limits), the loops of linalg_lu.c above that
  // and for the two-stage methods' fallback to the whole system.
  const int nd = d.nx - nq, lu_n = t.stages == 2 ? nd : t.stages * nd;
  // the states of the Newton system, then the quadrature states (explicit)
  std::vector<int> dyn;
  for (int i = 0; i < d.nx; ++i)
    if (std::find(d.quadrature.begin(), d.quadrature.end(), i) == d.quadrature.end()) dyn.push_back(i);
  // the pattern of `blocks` x `blocks` blocks of I - (x) J over the Newton system's
  // states (hA dense), column-major; empty when J's pattern is unknown or the matrix is
  // above the straight-line sizes
  auto block_pattern = [&](int blocks) {
    const int m = blocks * nd;
    std::vector<bool> pat;
    if (t.is_explicit || d.jx.rows == 0 || m > kFixedLuMaxSize) return pat;
    pat.assign(static_cast<std::size_t>(m) * m, false);
    for (int i = 0; i < blocks; ++i)
      for (int j = 0; j < blocks; ++j)
        for (int c = 0; c < nd; ++c)
          for (int r = 0; r < nd; ++r)
            pat[(i * nd + r) + m * (j * nd + c)] = (i == j && r == c) || d.jx.has(dyn[r], dyn[c]);
    return pat;
  };
  // the Newton matrix's (a one- or three-stage method); the two-stage methods' Schur
  // complement holds E^-1 and is taken as dense, but their block E = a11 I - J1 has
  // J's pattern: its own straight-line LU (factorisation and the solve by rows that
  // gives E^-1) where the block LU is the loops'
  const std::vector<bool> newton_pattern = t.stages != 2 ? block_pattern(t.stages) : std::vector<bool>{};
  const std::vector<bool> e_pattern = t.stages == 2 ? block_pattern(1) : std::vector<bool>{};
  const bool lu_solve_fixed = !t.is_explicit && lu_n <= kFixedLuMaxSize;
  const bool lu_fixed = !t.is_explicit && (lu_n <= kFixedLuFactorMaxSize ||
                                           (!newton_pattern.empty() && lu_n <= kFixedLuMaxSize));
  const bool e_lu_fixed = !e_pattern.empty() && !lu_fixed;
  const int nvr = (nd + d.nu + (o.param_sens ? d.np : 0) + 3) / 4 * 4;  // RTI_IRK_NVR
  def("NX", std::to_string(d.nx));
  def("ND", std::to_string(nd) + " /* states in the Newton system */");
  def("NU", std::to_string(d.nu));
  def("NP", std::to_string(d.np));
  def("STAGES", std::to_string(t.stages));
  def("STEPS", std::to_string(o.steps));
  def("NEWTON", std::to_string(t.is_explicit ? 0 : o.newton));
  def("EXPLICIT", t.is_explicit ? "1" : "0");
  def("N", std::to_string(o.intervals));
  def("OPENMP", o.openmp ? "1" : "0");
  def("REUSE_LU", o.reuse_lu ? "1" : "0");
  def("LU_FIXED", lu_fixed ? "1" : "0");
  def("LU_SOLVE_FIXED", lu_solve_fixed ? "1" : "0");
  def("E_LU_FIXED", e_lu_fixed ? "1" : "0");
  def("SENS_P", o.param_sens ? "1" : "0");
  def("H", real_literal(o.interval_length) + " /* interval length */");
  def("SINGLE_API", nm.single_interval_api ? "1" : "0");
  def("STATUS_STRING", nm.status_string ? "1" : "0");
  def("SHIFT_API", nm.shift_api ? "1" : "0");
  def("WARM_COPY", nm.warm_copy ? "1" : "0");
  def("HORIZON_API", nm.horizon_api ? "1" : "0");
  def("SHARED_SCRATCH", nm.shared_scratch ? "1" : "0");
  if (nm.static_linkage) {
    ty << "#define " << P << "_IRK_STATIC\n#define " << P << "_IRK_API static\n";
  }
  if (p != mp) {
    ty << "typedef " << mp << "_real " << real << ";\ntypedef " << mp << "_int " << p
       << "_int;\n";
  }
  // C89 stand-ins the kernels use (rti_types.h), unless the unit's preamble has them.
  ty << c_math_include(o.precision) << "#ifndef " << p << "_fabs\n#define " << p << "_fabs(a) ((" << real << ")fabs(a))\n#endif\n"
     << "#ifndef " << p << "_fmax\n#define " << p << "_fmax(a, b) ((a) > (b) ? (a) : (b))\n#endif\n"
     << "#ifndef " << p << "_is_finite\n#define " << p << "_is_finite(x) (((x) - (x)) == 0)\n#endif\n"
     << (nm.numeric_constants ? c_numeric_constants(p, o.precision) : std::string());
  ty << kernel_text("irk_integrator.h", p);
  e.types = c_dialect(ty.str(), o.precision);

  std::ostringstream df;
  df << "#define " << P << "_IRK_F " << mp << "_f\n#define " << P << "_IRK_F_JAC " << mp
     << "_f_jac\n";
  df << "/* Butcher tableau times the step length " << real_literal(hstep) << " */\n";
  df << array(real, p + "_irk_hA", t.A, hstep) << array(real, p + "_irk_hb", t.b, hstep);
  if (!t.is_explicit && t.stages == 2) {
    // (hA)^-1 for the two-stage block elimination of the Newton system (irk_implicit.c)
    const double a = t.A[0] * hstep, b = t.A[1] * hstep, c = t.A[2] * hstep, d = t.A[3] * hstep;
    const double det = a * d - b * c;
    if (!(std::fabs(det) > 0)) throw std::invalid_argument("integrator: singular Butcher matrix");
    df << "/* its inverse */\n" << array(real, p + "_irk_hAi", {d / det, -b / det, -c / det, a / det}, 1.0);
  }
  if (!t.is_explicit) {
    df << int_table(p + "_int", p + "_irk_dyn", dyn);
    if (!d.quadrature.empty()) df << int_table(p + "_int", p + "_irk_quad", d.quadrature);
  }
  if (!t.is_explicit) {
    df << "#ifndef " << P << "_LINALG_API\n#define " << P << "_LINALG_API static\n#endif\n";
    if (!lu_fixed || t.stages == 2) {
      if (lu_solve_fixed && t.stages != 2) df << "#define " << P << "_LU_OMIT_SOLVE\n";
      df << kernel_text("linalg_lu.h", p) << kernel_text("linalg_lu.c", p);
    }
    if (lu_solve_fixed)
      df << fixed_size_lu(p, lu_n, nvr, lu_fixed ? LuParts::kAll : LuParts::kSolve, newton_pattern);
    if (e_lu_fixed) df << fixed_size_lu(p, nd, nd, LuParts::kFactorAndRows, e_pattern, "e");
    SensitivityLayout sl;
    sl.nx = d.nx;
    sl.nu = d.nu;
    sl.np = d.np;
    sl.stages = t.stages;
    sl.dyn = dyn;
    sl.quad = d.quadrature;
    sl.nvr = nvr;
    sl.param_sens = o.param_sens;
    sl.jx = d.jx;
    sl.ju = d.ju;
    sl.jp = d.jp;
    df << sensitivity_products(p, sl);
    df << kernel_text("irk_implicit.c", p);
  } else {
    df << kernel_text("irk_explicit.c", p);
  }
  df << kernel_text("irk_shooting.c", p);
  e.definitions = c_dialect(df.str(), o.precision);

  e.cost_sens = integrator_cost(o, d.nx, d.nu, d.np, true, 0, 0, nq);
  e.cost_plain = integrator_cost(o, d.nx, d.nu, d.np, false, 0, 0, nq);
  e.functions = {p + "_integrator_init", p + "_integrator_ms_init"};
  if (nm.horizon_api) {
    e.functions.push_back(p + "_integrator_ms_set_threads");
    e.functions.push_back(p + "_integrate_ms");
  }
  if (nm.shift_api) e.functions.push_back(p + "_integrator_ms_shift");
  if (nm.single_interval_api) {
    e.functions.push_back(p + "_integrate");
    e.functions.push_back(p + "_integrate_sens");
  }
  if (nm.status_string) e.functions.push_back(p + "_integrator_status_string");
  return e;
}

std::string integrator_c_text(const model::Model& m, const IntegratorOptions& o,
                              const std::string& prefix) {
  IntegratorNaming nm;
  nm.prefix = nm.model_prefix = prefix;
  nm.static_linkage = true;
  const EmittedIntegrator e = emit_integrator(integrator_dims(m), o, nm);
  return e.types + e.definitions;
}

std::string IntegratorUnitReport::json() const {
  auto cost = [](const IntegratorCost& c) {
    return nlohmann::ordered_json{{"f_calls", c.f_calls},
                                  {"f_jac_calls", c.f_jac_calls},
                                  {"lu_factorizations", c.lu_factorizations},
                                  {"linalg_flops", c.linalg_flops},
                                  {"model_ops", c.model_ops},
                                  {"total_ops", c.total_ops()}};
  };
  nlohmann::ordered_json j{
      {"files", files},
      {"method", integrator_method_name(options.method)},
      {"steps", options.steps},
      {"newton", options.newton},
      {"interval_length", options.interval_length},
      {"intervals", options.intervals},
      {"openmp", options.openmp},
      {"reuse_lu", options.reuse_lu},
      {"functions", functions},
      {"ops_per_interval_sens", cost(cost_sens)},
      {"ops_per_interval", cost(cost_plain)}};
  return j.dump(2);
}

IntegratorUnit emit_integrator_unit(const IntegratorDims& d, const IntegratorOptions& o,
                                    const std::string& prefix, long f_ops, long f_jac_ops) {
  IntegratorNaming nm;
  nm.prefix = prefix;
  nm.model_prefix = d.name;
  const EmittedIntegrator e = emit_integrator(d, o, nm);
  const std::string P = upper(prefix);
  IntegratorUnit u;
  std::ostringstream h, c;
  h << "/* " << prefix << "_integrator.h: shooting integrator of the model " << d.name
    << ", generated by rtigen. */\n#ifndef " << P << "_INTEGRATOR_H\n#define " << P
    << "_INTEGRATOR_H\n\n#include \"" << d.name
    << "_model.h\"\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n" << e.types
    << "\n#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  c << "/* " << prefix << "_integrator.c: generated by rtigen. */\n#include \"" << prefix
    << "_integrator.h\"\n\n" << e.definitions;
  u.files = {{prefix + "_integrator.h", h.str()}, {prefix + "_integrator.c", c.str()}};
  IntegratorUnitReport& r = u.report;
  r.files = {u.files[0].name, u.files[1].name};
  r.options = o;
  const int nq = static_cast<int>(d.quadrature.size());
  r.cost_sens = integrator_cost(o, d.nx, d.nu, d.np, true, f_ops, f_jac_ops, nq);
  r.cost_plain = integrator_cost(o, d.nx, d.nu, d.np, false, f_ops, f_jac_ops, nq);
  r.functions = e.functions;
  return u;
}

IntegratorUnit emit_integrator_unit(const model::Model& m, const IntegratorOptions& o,
                                    long f_ops, long f_jac_ops) {
  return emit_integrator_unit(integrator_dims(m), o, m.name, f_ops, f_jac_ops);
}

IntegratorUnitReport write_integrator_unit(const IntegratorDims& d, const IntegratorOptions& o,
                                           const std::string& dir, const std::string& prefix,
                                           long f_ops, long f_jac_ops) {
  IntegratorUnit u = emit_integrator_unit(d, o, prefix, f_ops, f_jac_ops);
  u.report.files.clear();
  for (const IntegratorUnit::File& f : u.files) {
    const std::string path = dir + "/" + f.name;
    std::ofstream out(path);
    out << f.text;
    if (!out) throw std::runtime_error("cannot write " + path);
    u.report.files.push_back(path);
  }
  return u.report;
}

IntegratorUnitReport write_integrator_unit(const model::Model& m, const IntegratorOptions& o,
                                           const std::string& dir, long f_ops, long f_jac_ops) {
  return write_integrator_unit(integrator_dims(m), o, dir, m.name, f_ops, f_jac_ops);
}

}  // namespace rtigen::emit
