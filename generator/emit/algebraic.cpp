// The algebraic states in the generated C (see algebraic.hpp).
#include "emit/algebraic.hpp"

#include <sstream>
#include <stdexcept>

#include "emit/kernel_text.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

using sym::Expr;

bool uses_algebraic(const model::Model& m, const std::vector<Expr>& values) {
  if (m.nz() == 0 || values.empty()) return false;
  return sym::dependency_pattern(*m.graph, values, m.z_vars()).nnz() > 0 ||
         sym::dependency_pattern(*m.graph, values, m.dz_vars).nnz() > 0;
}

bool depends_on_controls(const model::Model& m, const std::vector<Expr>& values) {
  const sym::Graph& g = *m.graph;
  if (m.nu() == 0 || values.empty()) return false;
  if (sym::dependency_pattern(g, values, m.u_vars()).nnz() > 0) return true;
  return uses_algebraic(m, values) && sym::dependency_pattern(g, m.alg, m.u_vars()).nnz() > 0;
}

namespace {

// The column of (x, u, p) variable v, or -1.
int xup_column(const model::Model& m, Expr v) {
  int c = 0;
  for (const auto* list : {&m.states, &m.controls, &m.params})
    for (const model::Symbol& s : *list) {
      if (s.var == v) return c;
      ++c;
    }
  return -1;
}

// The placeholder of dz_k/dw_c (c a column of (x, u, p)), or 0 when no equation
// depends on w_c.
Expr dz_entry(const model::Model& m, const sym::Sparsity& gdep, int k, int c) {
  if (gdep.colptr[c] == gdep.colptr[c + 1]) return m.graph->zero();
  return m.dz_vars[k + m.nz() * c];
}

}  // namespace

sym::SparseExprMatrix total_jacobian(const model::Model& m, const std::vector<Expr>& values,
                                     const std::vector<Expr>& wrt) {
  sym::Graph& g = *m.graph;
  if (!uses_algebraic(m, values)) return sym::jacobian(g, values, wrt);
  const int rows = static_cast<int>(values.size()), nz = m.nz(), nw = static_cast<int>(wrt.size());
  const std::vector<Expr> Jw = sym::jacobian(g, values, wrt).dense_column_major(g);
  const std::vector<Expr> Jz = sym::jacobian(g, values, m.z_vars()).dense_column_major(g);
  std::vector<Expr> all;
  for (const auto* list : {&m.states, &m.controls, &m.params})
    for (const model::Symbol& s : *list) all.push_back(s.var);
  const sym::Sparsity gdep = sym::dependency_pattern(g, m.alg, all);
  sym::SparseExprMatrix J;
  J.pattern.rows = rows;
  J.pattern.cols = nw;
  J.pattern.colptr.push_back(0);
  for (int c = 0; c < nw; ++c) {
    const int col = xup_column(m, wrt[c]);
    if (col < 0) throw std::invalid_argument("total_jacobian: not a state, control or parameter");
    for (int i = 0; i < rows; ++i) {
      Expr e = Jw[i + rows * c];
      for (int k = 0; k < nz; ++k) {
        const Expr d = dz_entry(m, gdep, k, col), a = Jz[i + rows * k];
        if (!g.is_zero(d) && !g.is_zero(a)) e = g.add(e, g.mul(a, d));
      }
      if (g.is_zero(e)) continue;
      J.pattern.rowind.push_back(i);
      J.nz.push_back(e);
    }
    J.pattern.colptr.push_back(static_cast<int>(J.nz.size()));
  }
  return J;
}

namespace {

// The Newton iteration for z, the LU of dg/dz and the solve, in rti_ names (renamed to
// the unit's prefix): RTI_ALG_NZ algebraic states, RTI_ALG_NW = nx + nu + np columns.
const char* const kSolver = R"(#include <float.h>
#define RTI_ALG_ABS(a) ((a) < 0 ? -(a) : (a))
/* the real type's machine epsilon (both operands of the type: no promotion) */
#define RTI_ALG_EPS \
  (sizeof(rti_real) == sizeof(float) ? (rti_real)FLT_EPSILON : (rti_real)DBL_EPSILON)

/* LU with partial pivoting of dg/dz (column-major); 1: a pivot is below 64 machine
   epsilons of the largest entry, or not finite: singular. */
static rti_int rti_alg_lu(rti_real *a, rti_int *piv)
{
  const rti_real eps = 64 * RTI_ALG_EPS;
  rti_real amax = 0;
  rti_int i, j, k;
  for (i = 0; i < RTI_ALG_NZ * RTI_ALG_NZ; ++i)
    if (!(RTI_ALG_ABS(a[i]) <= amax)) amax = RTI_ALG_ABS(a[i]);
  for (k = 0; k < RTI_ALG_NZ; ++k) {
    rti_int pk = k;
    rti_real best = RTI_ALG_ABS(a[k + RTI_ALG_NZ * k]);
    for (i = k + 1; i < RTI_ALG_NZ; ++i)
      if (RTI_ALG_ABS(a[i + RTI_ALG_NZ * k]) > best) {
        best = RTI_ALG_ABS(a[i + RTI_ALG_NZ * k]);
        pk = i;
      }
    if (!(best > eps * amax)) return 1;
    piv[k] = pk;
    if (pk != k)
      for (j = 0; j < RTI_ALG_NZ; ++j) {
        const rti_real t = a[k + RTI_ALG_NZ * j];
        a[k + RTI_ALG_NZ * j] = a[pk + RTI_ALG_NZ * j];
        a[pk + RTI_ALG_NZ * j] = t;
      }
    for (i = k + 1; i < RTI_ALG_NZ; ++i) a[i + RTI_ALG_NZ * k] /= a[k + RTI_ALG_NZ * k];
    for (j = k + 1; j < RTI_ALG_NZ; ++j)
      for (i = k + 1; i < RTI_ALG_NZ; ++i)
        a[i + RTI_ALG_NZ * j] -= a[i + RTI_ALG_NZ * k] * a[k + RTI_ALG_NZ * j];
  }
  return 0;
}

/* b = a^-1 b with a's LU */
static void rti_alg_lu_solve(const rti_real *a, const rti_int *piv, rti_real *b)
{
  rti_int i, k;
  for (k = 0; k < RTI_ALG_NZ; ++k)
    for (i = k + 1; i < RTI_ALG_NZ; ++i) /* (i, not piv[k], indexes b: in bounds) */
      if (piv[k] == i) {
        const rti_real t = b[k];
        b[k] = b[i];
        b[i] = t;
      }
  for (k = 0; k < RTI_ALG_NZ; ++k)
    for (i = k + 1; i < RTI_ALG_NZ; ++i) b[i] -= a[i + RTI_ALG_NZ * k] * b[k];
  for (k = RTI_ALG_NZ - 1; k >= 0; --k) {
    b[k] /= a[k + RTI_ALG_NZ * k];
    for (i = 0; i < k; ++i) b[i] -= a[i + RTI_ALG_NZ * k] * b[k];
  }
}

/* z with g(x, z, u, p) = 0 by Newton's method from z = 0, stopped after a step below
   4096 machine epsilons relative to 1 + |z| (about 1e-12 in double, 5e-4 in single
   precision: quadratic convergence leaves an error of about its square), and with dz not NULL
   dz/d(x, u, p) = -(dg/dz)^-1 dg/d(x, u, p) at the solution (column-major, nz rows,
   nx + nu + np columns). 0: solved; 1: dg/dz singular or not finite; 2: no
   convergence in 30 iterations. */
static rti_int rti_alg_solve(const rti_real *x, const rti_real *u, const rti_real *p, rti_real *z,
                             rti_real *dz)
{
  const rti_real tol = 4096 * RTI_ALG_EPS;
  rti_real g[RTI_ALG_NZ], M[RTI_ALG_NZ * RTI_ALG_NZ];
  rti_int piv[RTI_ALG_NZ], it, i, done = 0;
  for (i = 0; i < RTI_ALG_NZ; ++i) z[i] = 0;
  if (dz) /* (written on every path: no caller reads it uninitialised) */
    for (i = 0; i < RTI_ALG_NZ * RTI_ALG_NW; ++i) dz[i] = 0;
  for (it = 0;; ++it) {
    rti_real step = 0, size = 0;
    rti_alg_g_dgdz(x, z, u, p, g, M); /* at the final z too: dz's factorisation */
    if (rti_alg_lu(M, piv) != 0) return 1;
    if (done) break;
    if (it == 30) return 2;
    rti_alg_lu_solve(M, piv, g);
    for (i = 0; i < RTI_ALG_NZ; ++i) {
      z[i] -= g[i];
      if (!(RTI_ALG_ABS(g[i]) <= step)) step = RTI_ALG_ABS(g[i]);
      if (RTI_ALG_ABS(z[i]) > size) size = RTI_ALG_ABS(z[i]);
    }
    if (step != step) return 1;
    done = step <= tol * (1 + size);
  }
  if (dz) {
    rti_real gw[RTI_ALG_NZ * RTI_ALG_NW];
    rti_alg_dgdw(x, z, u, p, gw);
    for (i = 0; i < RTI_ALG_NZ * RTI_ALG_NW; ++i) dz[i] = -gw[i];
    for (i = 0; i < RTI_ALG_NW; ++i) rti_alg_lu_solve(M, piv, dz + RTI_ALG_NZ * i);
  }
  return 0;
}

)";

std::vector<Expr> concat(std::vector<Expr> a, const std::vector<Expr>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

std::string algebraic_solver(const model::Model& m, const std::string& prefix) {
  if (m.nz() == 0) return "";
  sym::Graph& g = *m.graph;
  const std::string real = prefix + "_real";
  const auto x = m.x_vars(), u = m.u_vars(), p = m.p_vars(), z = m.z_vars();
  const int nw = m.nx() + m.nu() + m.np();
  CFunction gz;
  gz.name = prefix + "_alg_g_dgdz";
  gz.comment = "the algebraic equations g(x, z, u, p) and dg/dz (dense column-major)";
  gz.is_static = true;
  gz.inputs = {{"x", x}, {"z", z}, {"u", u}, {"p", p}};
  gz.outputs = {{"g", m.alg, false},
                {"dgdz", sym::jacobian(g, m.alg, z).dense_column_major(g), false}};
  CFunction gw = gz;
  gw.name = prefix + "_alg_dgdw";
  gw.comment = "dg/d(x, u, p) (dense column-major)";
  gw.outputs = {{"dgdw", sym::jacobian(g, m.alg, concat(concat(x, u), p)).dense_column_major(g), false}};
  std::string solver = kSolver;
  std::ostringstream s;
  s << "#define " << upper(prefix) << "_ALG_NZ " << m.nz() << " /* algebraic states */\n"
    << "#define " << upper(prefix) << "_ALG_NW " << nw << " /* nx + nu + np */\n"
    << emit_c_function(g, gz, real).code << "\n" << emit_c_function(g, gw, real).code << "\n"
    << with_prefix(solver, prefix);
  return s.str();
}

EmittedFunction emit_function_of_z(const model::Model& m, const CFunction& f, const std::string& real) {
  std::vector<Expr> all;
  for (const COut& o : f.outputs) all.insert(all.end(), o.values.begin(), o.values.end());
  if (!uses_algebraic(m, all)) return emit_c_function(*m.graph, f, real);
  bool with_u = false;
  for (const CArg& a : f.inputs) with_u = with_u || a.name == "u";
  if (!with_u && m.nu() > 0 && sym::dependency_pattern(*m.graph, m.alg, m.u_vars()).nnz() > 0)
    throw std::invalid_argument(f.name + ": a function of the state alone (a terminal term) uses "
                                "algebraic states whose equations depend on the controls");
  const bool with_dz = sym::dependency_pattern(*m.graph, all, m.dz_vars).nnz() > 0;
  const std::string prefix = real.substr(0, real.size() - 5);  // "<p>_real"
  CFunction inner = f;
  inner.name = f.name + "_z";
  inner.is_static = true;
  inner.inputs = {{"x", m.x_vars()}, {"u", m.u_vars()}, {"p", m.p_vars()}, {"z", m.z_vars()}};
  if (with_dz) inner.inputs.push_back({"dz", m.dz_vars});
  EmittedFunction e = emit_c_function(*m.graph, inner, real);
  CFunction outer = f;  // its prototype only
  for (COut& o : outer.outputs) o.values.clear();
  EmittedFunction proto = emit_c_function(*m.graph, outer, real);
  const int nz = m.nz(), ndz = nz * (m.nx() + m.nu() + m.np());
  std::ostringstream c;
  c << e.code << "\n";
  if (!f.comment.empty()) c << "/* " << f.comment << " (z from g = 0 at (x, u, p)) */\n";
  c << (f.is_static ? "static " : "") << proto.prototype << "\n{\n  " << real << " z[" << nz << "]";
  if (with_dz) c << ", dz[" << ndz << "]";
  if (!with_u) c << ", u[" << (m.nu() > 0 ? m.nu() : 1) << "]";
  c << ";\n  " << prefix << "_int i;\n";
  if (!with_u) c << "  for (i = 0; i < " << (m.nu() > 0 ? m.nu() : 1) << "; ++i) u[i] = 0;\n";
  c << "  if (" << prefix << "_alg_solve(x, u, p, z, " << (with_dz ? "dz" : "0")
    << ") != 0) { /* g = 0 not solved here: NaN out, which the caller reports */\n"
    << "    " << real << " zero = 0;\n"
    << "    for (i = 0; i < " << nz << "; ++i) z[i] = zero / zero;\n";
  if (with_dz) c << "    for (i = 0; i < " << ndz << "; ++i) dz[i] = zero / zero;\n";
  c << "  }\n  " << inner.name << "(x, u, p, z" << (with_dz ? ", dz" : "");
  for (const COut& o : f.outputs) c << ", " << o.name;
  c << ");\n}\n";
  e.prototype = proto.prototype;
  e.code = c.str();
  return e;
}

}  // namespace rtigen::emit
