#include "emit/sensitivity_products.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace rtigen::emit {
namespace {

bool has(const sym::Sparsity& s, int r, int c) { return s.rows == 0 || s.has(r, c); }

std::string lit(int v) { return std::to_string(v); }

}  // namespace

std::string sensitivity_products(const std::string& p, const SensitivityLayout& l) {
  const int nd = static_cast<int>(l.dyn.size()), nq = static_cast<int>(l.quad.size());
  if (nd + nq != l.nx || nd < 1 || l.stages < 1 || l.nvr < nd + l.nu + (l.param_sens ? l.np : 0))
    throw std::invalid_argument("sensitivity_products: inconsistent sizes");
  auto check = [&](const sym::Sparsity& s, int cols) {
    if (s.rows != 0 && (s.rows != l.nx || s.cols != cols))
      throw std::invalid_argument("sensitivity_products: a pattern of the wrong size");
  };
  check(l.jx, l.nx);
  check(l.ju, l.nu);
  check(l.jp, l.np);
  const int nx = l.nx, nvr = l.nvr, nsd = l.stages * nd;
  const int nud = l.nu > 0 ? l.nu : 1, npd = l.np > 0 ? l.np : 1, nps = l.param_sens ? l.np : 0;
  const std::string real = p + "_real", in = p + "_int";
  // stage i's row rr (the Newton system's states, then the quadrature ones): its state
  // and its row of R (RTI_IRK_STATE_OF, RTI_IRK_ROW_OF)
  auto state_of = [&](int rr) { return rr < nd ? l.dyn[rr] : l.quad[rr - nd]; };
  auto row_of = [&](int i, int rr) { return rr < nd ? i * nd + rr : nsd + i * nq + (rr - nd); };
  std::ostringstream o;
  o << "/* ---- the sensitivity products for the model's Jacobian sparsity (rtigen\n"
       " * emit/sensitivity_products): ";
  if (l.jx.rows == 0)
    o << "no pattern given, df/dx taken as dense ---- */\n";
  else
    o << l.jx.nnz() << " of " << nx * nx << " entries of df/dx structurally nonzero ---- */\n";

  // R = J_i S + (0 | ju_i | jp_i), by rows
  o << "/* R = [J_i S + (0 | df_i/du | df_i/dp)]_i by rows (S = [I 0 0] on the first step:\n"
       " * then J_i S is J_i's columns of the Newton system's states) */\n"
    << "static void " << p << "_irk_sens_rhs(const " << real << " *jx, " << p
    << "_integrator_scratch *w, " << in << " first_step)\n{\n  " << in << " c;\n  const " << real
    << " *S = w->S, *J;\n  " << real << " *R = w->R;\n  if (first_step) {\n    for (c = 0; c < " << l.stages * nx * nvr
    << "; ++c)\n      R[c] = 0;\n";
  for (int i = 0; i < l.stages; ++i) {
    o << "    J = jx + " << i * nx * nx << ";\n";
    for (int rr = 0; rr < nx; ++rr) {
      const int r = state_of(rr), row = nvr * row_of(i, rr);
      std::string line;
      for (int c = 0; c < nd; ++c)
        if (has(l.jx, r, l.dyn[c])) line += " R[" + lit(row + c) + "] = J[" + lit(r + nx * l.dyn[c]) + "];";
      if (!line.empty()) o << "   " << line << "\n";
    }
  }
  // Later steps: R = J_i S one column of S at a time (the column's entries and J's
  // nonzeros in locals), so that the loop over the nvr columns is one straight-line
  // body the compiler vectorises over the columns; unrolled the other way, one pass
  // over the columns per group of products, the same arithmetic took 33 KB of code
  // for the vehicle. Each sum in increasing state index, as before.
  o << "  } else {\n";
  std::vector<bool> used(nx, false);  // S's rows some product reads
  for (int i = 0; i < l.stages; ++i)
    for (int rr = 0; rr < nx; ++rr)
      for (int k = 0; k < nx; ++k)
        if (has(l.jx, state_of(rr), k)) {
          if (!used[k]) o << "    const " << real << " *s" << k << " = S + " << nvr * k << ";\n";
          used[k] = true;
        }
  for (int i = 0; i < l.stages; ++i)
    for (int rr = 0; rr < nx; ++rr)
      for (int k = 0; k < nx; ++k) {
        const int r = state_of(rr);
        if (has(l.jx, r, k))
          o << "    const " << real << " j" << i << "_" << r + nx * k << " = jx["
            << i * nx * nx + r + nx * k << "];\n";
      }
  o << "    for (c = 0; c < " << nvr << "; ++c) {\n";
  bool any = false;
  for (int k = 0; k < nx; ++k)
    if (used[k]) {
      o << (any ? ", " : ("      const " + real + " ")) << "x" << k << " = s" << k << "[c]";
      any = true;
    }
  if (any) o << ";\n";
  for (int i = 0; i < l.stages; ++i)
    for (int rr = 0; rr < nx; ++rr) {
      const int r = state_of(rr), row = nvr * row_of(i, rr);
      std::string e;
      for (int k = 0; k < nx; ++k)
        if (has(l.jx, r, k))
          e += (e.empty() ? "" : " + ") + std::string("j") + lit(i) + "_" + lit(r + nx * k) + " * x" + lit(k);
      o << "      R[" << row << " + c] = " << (e.empty() ? "0" : e) << ";\n";
    }
  o << "    }\n";
  o << "  }\n";
  // the controls' and parameters' columns
  for (int i = 0; i < l.stages; ++i)
    for (int rr = 0; rr < nx; ++rr) {
      const int r = state_of(rr), row = nvr * row_of(i, rr);
      std::string line;
      for (int c = 0; c < l.nu; ++c)
        if (has(l.ju, r, c))
          line += " R[" + lit(row + nd + c) + "] += w->ju[" + lit(i * nx * nud + r + nx * c) + "];";
      for (int c = 0; c < nps; ++c)
        if (has(l.jp, r, c))
          line += " R[" + lit(row + nd + l.nu + c) + "] += w->jp[" + lit(i * nx * npd + r + nx * c) + "];";
      if (!line.empty()) o << " " << line << "\n";
    }
  o << "}\n\n";

  // S += sum_i hb_i dK_i
  o << "/* S += sum_i hb_i dK_i (dK in R, by rows) */\nstatic void " << p << "_irk_sens_accumulate("
    << p << "_integrator_scratch *w)\n{\n  " << in << " c;\n  " << real << " *S = w->S;\n  const " << real
    << " *R = w->R, *b = " << p << "_irk_hb;\n";
  for (int i = 0; i < l.stages; ++i)
    for (int rr = 0; rr < nx; ++rr)
      o << "  for (c = 0; c < " << nvr << "; ++c)\n    S[" << nvr * state_of(rr) << " + c] += b[" << i
        << "] * R[" << nvr * row_of(i, rr) << " + c];\n";
  o << "}\n\n";
  return o.str();
}

}  // namespace rtigen::emit
