#include "emit/model_emitter.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "emit/algebraic.hpp"
#include "emit/c_number.hpp"
#include "emit/kernel_text.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

namespace {

std::vector<sym::Expr> concat(std::vector<sym::Expr> a, const std::vector<sym::Expr>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The block of columns [c0, c0 + n) of a Jacobian as a dense column-major vector.
std::vector<sym::Expr> columns(const std::vector<sym::Expr>& dense, int rows, int c0, int n) {
  return std::vector<sym::Expr>(dense.begin() + static_cast<long>(rows) * c0,
                                dense.begin() + static_cast<long>(rows) * (c0 + n));
}

std::string int_list(const std::vector<int>& v) {
  std::ostringstream s;
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << v[k];
  return s.str();
}

// Emits f (or an output) and its Jacobian function for one vector of expressions.
void emit_pair(const model::Model& m, const std::string& prefix, bool is_static,
               const std::string& base, const std::string& what,
               const std::vector<sym::Expr>& values, EmittedModelFunctions& out) {
  sym::Graph& g = *m.graph;
  const std::string real = prefix + "_real";
  const auto x = m.x_vars(), u = m.u_vars(), p = m.p_vars();
  std::vector<CArg> in = {{"x", x}, {"u", u}, {"p", p}};
  const std::string out_name = base == "f" ? "xdot" : "y";

  CFunction f;
  f.name = prefix + "_" + base;
  f.comment = what;
  f.is_static = is_static;
  f.inputs = in;
  f.outputs = {{out_name, values, false}};
  EmittedFunction ef = emit_function_of_z(m, f, real);

  const int rows = static_cast<int>(values.size());
  sym::SparseExprMatrix J = total_jacobian(m, values, concat(concat(x, u), p));
  std::vector<sym::Expr> dense = J.dense_column_major(g);
  const std::string d = base == "f" ? "dfd" : "dyd";
  CFunction fj;
  fj.name = prefix + "_" + base + "_jac";
  fj.comment = what + " and its Jacobians (dense column-major; structural zeros not written)";
  fj.is_static = is_static;
  fj.inputs = in;
  fj.outputs = {{out_name, values, false},
                {d + "x", columns(dense, rows, 0, m.nx()), true},
                {d + "u", columns(dense, rows, m.nx(), m.nu()), true},
                {d + "p", columns(dense, rows, m.nx() + m.nu(), m.np()), true}};
  EmittedFunction ej = emit_function_of_z(m, fj, real);

  // CCS patterns of the three blocks, so users and tests can see the structure.
  std::ostringstream tables;
  const char* blocks[3] = {"x", "u", "p"};
  const int offs[3] = {0, m.nx(), m.nx() + m.nu()};
  const int sizes[3] = {m.nx(), m.nu(), m.np()};
  for (int b = 0; b < 3 && !is_static; ++b) {  // embedded units have no use for them
    if (sizes[b] == 0 || rows == 0) continue;
    std::vector<int> colptr(1, 0), rowind;
    for (int j = offs[b]; j < offs[b] + sizes[b]; ++j) {
      for (int k = J.pattern.colptr[j]; k < J.pattern.colptr[j + 1]; ++k)
        rowind.push_back(J.pattern.rowind[k]);
      colptr.push_back(static_cast<int>(rowind.size()));
    }
    std::string tname = prefix + "_" + base + "_jac_" + blocks[b];
    std::string storage = is_static ? "static const " : "const ";
    tables << storage << prefix << "_int " << tname << "_colptr[" << colptr.size()
           << "] = {" << int_list(colptr) << "};\n";
    if (!rowind.empty())
      tables << storage << prefix << "_int " << tname << "_rowind[" << rowind.size()
             << "] = {" << int_list(rowind) << "};\n";
    if (!is_static) {
      out.declarations += "extern const " + prefix + "_int " + tname + "_colptr[" +
                          std::to_string(colptr.size()) + "];\n";
      if (!rowind.empty())
        out.declarations += "extern const " + prefix + "_int " + tname + "_rowind[" +
                            std::to_string(rowind.size()) + "];\n";
    }
  }

  if (!is_static) {
    out.declarations += "/* " + what + " */\n" + ef.prototype + ";\n";
    out.declarations += "/* " + what + " with Jacobians */\n" + ej.prototype + ";\n";
  }
  out.definitions += ef.code + "\n" + ej.code + "\n" + tables.str() + "\n";
  out.functions.push_back({f.name, ef.ops});
  out.functions.push_back({fj.name, ej.ops});
}

}  // namespace

EmittedModelFunctions emit_model_functions(const model::Model& m, const std::string& prefix,
                                           bool static_linkage, bool outputs) {
  EmittedModelFunctions out;
  out.definitions = algebraic_solver(m, prefix);
  const std::string der = m.independent ? "d/d" + m.independent->name : "d/dt";
  // the user's external functions: a file that includes this header has its
  // definitions checked against the types the generated code calls them with
  for (const model::Model::External& x : m.externals) {
    if (static_linkage) break;
    const sym::ExternalFn& fn = m.graph->external_data(x.index);
    const std::string real = prefix + "_real";
    out.declarations += "/* the user's external function " + x.name + ": in[" + std::to_string(fn.nargs) +
                        "] -> out[" + std::to_string(fn.nout) + "], and its Jacobian jac[" +
                        std::to_string(fn.nout * fn.nargs) + "] (column-major) */\nvoid " + fn.name +
                        "(const " + real + " *in, " + real + " *out);\nvoid " + fn.name + "_jac(const " +
                        real + " *in, " + real + " *jac);\n";
  }
  emit_pair(m, prefix, static_linkage, "f", "xdot = " + der + " x = f(x, u, p)", m.xdot, out);
  if (!outputs) return out;
  for (const model::Output& o : m.outputs)
    emit_pair(m, prefix, static_linkage, o.name, "output " + o.name, o.values, out);
  if (m.independent) {
    CFunction r;
    r.name = prefix + "_rate";
    r.comment = "rate = d" + m.independent->name + "/dt, to convert back to time";
    r.is_static = static_linkage;
    r.inputs = {{"x", m.x_vars()}, {"u", m.u_vars()}, {"p", m.p_vars()}};
    r.outputs = {{"rate", {m.independent->rate}, false}};
    EmittedFunction er = emit_function_of_z(m, r, prefix + "_real");
    if (!static_linkage) out.declarations += "/* " + r.comment + " */\n" + er.prototype + ";\n";
    out.definitions += er.code + "\n";
    out.functions.push_back({r.name, er.ops});
  }
  return out;
}

std::string unit_preamble(const model::Model& m, const std::string& prefix,
                          model::Precision precision) {
  const std::string P = upper(prefix);
  std::ostringstream s;
  s << "#ifndef " << P << "_TYPES_DEFINED\n"
    << "#define " << P << "_TYPES_DEFINED\n"
    << c_real_typedef(prefix, precision)
    << "typedef int " << prefix << "_int;\n"
    << "#endif\n\n";
  s << "#define " << P << "_NX " << m.nx() << " /* states */\n"
    << "#define " << P << "_NU " << m.nu() << " /* controls */\n"
    << "#define " << P << "_NP " << m.np() << " /* online parameters */\n";
  for (const model::Output& o : m.outputs)
    s << "#define " << P << "_NY_" << upper(o.name) << " " << o.values.size() << " /* output "
      << o.name << " */\n";
  return s.str();
}

namespace {

// Only the file name: output must not depend on where the checkout lives.
std::string base_name(const std::string& path) {
  size_t k = path.find_last_of('/');
  return k == std::string::npos ? path : path.substr(k + 1);
}

std::string symbol_table(const model::Model& m) {
  std::ostringstream s;
  auto list = [&s](const char* what, const std::vector<model::Symbol>& v) {
    s << " * " << what << ":";
    if (v.empty()) s << " none";
    for (size_t k = 0; k < v.size(); ++k) s << (k % 8 == 0 ? "\n *   " : " ") << k << ":" << v[k].name;
    s << "\n";
  };
  list("states x", m.states);
  list("controls u", m.controls);
  list("parameters p", m.params);
  if (m.independent)
    s << " * independent variable: " << m.independent->name
      << " (every derivative is taken with respect to it)\n";
  return s.str();
}

// A float model's f (and rate) behind the descriptor's double signature: the arguments
// rounded to float, the results widened back.
std::string double_adapters(const model::Model& m, const std::string& prefix) {
  const std::string real = prefix + "_real";
  const int nx = m.nx(), nu = m.nu(), np = m.np();
  auto loop = [](std::ostringstream& s, int n, const std::string& to, const std::string& from,
                 const std::string& cast) {
    if (n > 0) s << "  for (i = 0; i < " << n << "; ++i) " << to << "[i] = (" << cast << ")" << from << "[i];\n";
  };
  std::ostringstream s;
  auto fn = [&](const std::string& name, const std::string& callee, const std::string& out, int nout) {
    s << "static void " << name << "(const double *x, const double *u, const double *p, double *" << out
      << ")\n{\n  " << real << " xs[" << nx << "], us[" << std::max(nu, 1) << "], ps[" << std::max(np, 1)
      << "], os[" << nout << "];\n  int i;\n";
    if (nu == 0) s << "  (void)u;\n  us[0] = 0; /* not read */\n";
    if (np == 0) s << "  (void)p;\n  ps[0] = 0;\n";
    loop(s, nx, "xs", "x", real);
    loop(s, nu, "us", "u", real);
    loop(s, np, "ps", "p", real);
    s << "  " << callee << "(xs, us, ps, os);\n";
    loop(s, nout, out, "os", "double");
    s << "}\n";
  };
  s << "/* the model computes in single precision; the descriptor takes and gives doubles */\n";
  fn("f_double", prefix + "_f", "xdot", nx);
  if (m.independent) fn("rate_double", prefix + "_rate", "rate", 1);
  return s.str();
}

}  // namespace

UnitReport model_unit(const model::Model& m) {
  const std::string prefix = m.name;
  const std::string P = upper(prefix);
  EmittedModelFunctions fns = emit_model_functions(m, prefix, false);
  UnitReport r;
  r.functions = fns.functions;
  std::ostringstream h;
  h << "/* " << prefix << "_model.h: functions of the model '" << m.name
    << "', generated by rtigen from " << base_name(m.loc.file) << ".\n"
    << symbol_table(m) << " */\n"
    << "#ifndef " << P << "_MODEL_H\n#define " << P << "_MODEL_H\n\n"
    << unit_preamble(m, prefix, m.precision) << "\n"
    << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n"
    << fns.declarations << "\n"
    << "/* host-side descriptor for rtigen-sim (in " << prefix << "_model_interface.c) */\n"
    << "struct rtigen_model_interface;\n"
    << "const struct rtigen_model_interface *" << prefix << "_model_interface(void);\n\n"
    << "#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  std::ostringstream c;
  c << "/* " << prefix << "_model.c: generated by rtigen; do not edit. */\n"
    << c_math_include(m.precision) << "#include \"" << prefix << "_model.h\"\n\n"
    << fns.definitions;
  // The host-side descriptor (rtigen_interface.h), in its own file so embedded builds
  // that compile only <m>_model.c carry no name tables.
  std::ostringstream ic;
  auto names = [&](const char* what, const std::vector<model::Symbol>& v) {
    ic << "static const char *const " << what << "[" << std::max<size_t>(v.size(), 1) << "] = {";
    if (v.empty()) ic << "0";
    for (size_t k = 0; k < v.size(); ++k) ic << (k ? ", " : "") << "\"" << v[k].name << "\"";
    ic << "};\n";
  };
  ic << "/* " << prefix << "_model_interface.c: host-side descriptor of the model '" << m.name
     << "' (rtigen_interface.h); generated by rtigen. */\n"
     << "#include \"rtigen_interface.h\"\n#include \"" << prefix << "_model.h\"\n\n";
  names("state_names", m.states);
  names("control_names", m.controls);
  names("param_names", m.params);
  const bool single = m.precision == model::Precision::Single;
  if (single) ic << "\n" << double_adapters(m, prefix);
  ic << "\nstatic const rtigen_model_interface descriptor = {\n"
     << "  \"" << m.name << "\", " << m.nx() << ", " << m.nu() << ", " << m.np() << ",\n"
     << "  state_names, control_names, param_names, \""
     << (m.independent ? m.independent->name : std::string("t")) << "\",\n"
     << "  " << (single ? std::string("f_double") : prefix + "_f") << ", "
     << (m.independent ? (single ? std::string("rate_double") : prefix + "_rate") : std::string("0"))
     << "\n};\n\n"
     << "const rtigen_model_interface *" << prefix << "_model_interface(void)\n{\n"
     << "  return &descriptor;\n}\n";

  r.files.push_back({prefix + "_model.h", c_dialect(h.str(), m.precision)});
  r.files.push_back({prefix + "_model.c", c_dialect(c.str(), m.precision)});
  r.files.push_back({prefix + "_model_interface.c", ic.str()});
  return r;
}

}  // namespace rtigen::emit
