#include "emit/lu_fixed_size.hpp"

#include <cctype>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rtigen::emit {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string idx(int i) { return std::to_string(i); }

// One pass over row `row` of b (by rows, r entries each): b_row = b_row - m_0 b_k0 - ...
// for the rows `from` (in that order, at most four: the multipliers stay in registers),
// then times the reciprocal of `scale` when given. The roundings of one update at a time.
void row_pass(std::ostringstream& o, int r, int row, const std::vector<int>& from,
              const std::vector<std::string>& mult, const std::string& scale) {
  o << "  {\n";
  for (std::size_t t = 0; t < from.size(); ++t)
    o << "    const REAL m" << t << " = " << mult[t] << ";\n";
  if (!scale.empty()) o << "    const REAL d = 1 / " << scale << ";\n";
  o << "    for (c = 0; c < " << r << "; ++c)\n      b[" << r * row << " + c] = ";
  std::string e = "b[" + idx(r * row) + " + c]";
  for (std::size_t t = 0; t < from.size(); ++t)
    e += " - m" + std::to_string(t) + " * b[" + idx(r * from[t]) + " + c]";
  if (!scale.empty()) e = (from.empty() ? e : "(" + e + ")") + " * d";
  o << e << ";\n  }\n";
}

}  // namespace

std::string fixed_size_lu(const std::string& p, int n, int r, bool solve_only) {
  if (n < 1 || n > kFixedLuMaxSize) throw std::invalid_argument("fixed_size_lu: size out of range");
  if (r < 1) throw std::invalid_argument("fixed_size_lu: no right-hand sides");
  const std::string P = upper(p), real = p + "_real", in = p + "_int";
  auto a = [n](int i, int j) { return idx(i + n * j); };  // column-major literal index
  std::ostringstream o;
  o << "/* ---- LU of the " << n << " x " << n
    << " Newton matrix, straight-line for that size (rtigen emit/lu_fixed_size):\n"
       " * the arithmetic, results and statuses of the loops in linalg_lu.c ---- */\n"
    << "#ifndef " << P << "_LU_EPS\n#ifdef " << P << "_SINGLE\n#define " << P
    << "_LU_EPS 1.1920929e-07f\n#else\n#define " << P << "_LU_EPS 2.220446049250313e-16\n#endif\n#endif\n\n";

  std::ostringstream f;
  // factorisation
  if (n > 1)
    f << "/* rows k and r of every column: the pivot's row swap */\n"
    << "static void " << p << "_lu_swap_rows_fixed(" << real << " *a, " << in << " k, " << in << " r)\n{\n"
    << "  " << in << " j;\n  " << real << " t;\n  for (j = 0; j < " << n << "; ++j) {\n"
    << "    t = a[k + " << n << " * j];\n    a[k + " << n << " * j] = a[r + " << n << " * j];\n"
    << "    a[r + " << n << " * j] = t;\n  }\n}\n\n";
  f << "/* P A = L U in place; 0, -1 (a NaN or Inf in A) or k + 1 (no usable pivot at step k) */\n"
    << "static " << in << " " << p << "_lu_factor_fixed(" << real << " *a, " << in << " *piv)\n{\n"
    << "  " << real << " sl[4] = {0, 0, 0, 0}, ml[4] = {0, 0, 0, 0}, t, pmax, tol"
    << (n > 1 ? ", s" : "") << ";\n  " << in << " i, " << (n * n >= 4 ? "j, " : "") << "q;\n";
  const int nn = n * n, rem = nn - 4 * (nn / 4);
  f << "  /* |a_ij|: the sum (finite?) and the largest, in four lanes as linalg_lu.c */\n";
  if (rem > 0)
    f << "  for (i = 0; i < " << rem << "; ++i) {\n    t = " << p << "_fabs(a[i]);\n"
      << "    sl[0] += t;\n    ml[0] = " << p << "_fmax(ml[0], t);\n  }\n";
  if (nn >= 4)
    f << "  for (i = " << rem << "; i < " << nn << "; i += 4)\n    for (j = 0; j < 4; ++j) {\n"
      << "      t = " << p << "_fabs(a[i + j]);\n      sl[j] += t;\n      ml[j] = " << p
      << "_fmax(ml[j], t);\n    }\n";
  f << "  if (!" << p << "_is_finite((sl[0] + sl[1]) + (sl[2] + sl[3])))\n    return -1;\n"
    << "  tol = (" << real << ")" << n << " * " << P << "_LU_EPS * " << p << "_fmax(" << p
    << "_fmax(ml[0], ml[1]), " << p << "_fmax(ml[2], ml[3]));\n";
  for (int k = 0; k < n; ++k) {
    f << "  /* column " << k << " */\n  pmax = " << p << "_fabs(a[" << a(k, k) << "]);\n  q = " << k << ";\n";
    if (k + 1 < n)
      f << "  for (i = " << k + 1 << "; i < " << n << "; ++i) {\n    t = " << p << "_fabs(a[i + "
        << n * k << "]);\n    if (t > pmax) {\n      pmax = t;\n      q = i;\n    }\n  }\n";
    f << "  piv[" << k << "] = q;\n  if (!(pmax > tol) || !" << p << "_is_finite(pmax))\n    return "
      << k + 1 << ";\n";
    if (k + 1 == n) break;
    f << "  if (q != " << k << ")\n    " << p << "_lu_swap_rows_fixed(a, " << k << ", q);\n";
    f << "  t = 1 / a[" << a(k, k) << "];\n ";
    for (int i = k + 1; i < n; ++i) f << " a[" << a(i, k) << "] *= t;";
    f << "\n";
    for (int j = k + 1; j < n; ++j) {
      f << "  s = a[" << a(k, j) << "];\n ";
      for (int i = k + 1; i < n; ++i) f << " a[" << a(i, j) << "] -= s * a[" << a(i, k) << "];";
      f << "\n";
    }
  }
  f << "  return 0;\n}\n\n";

  // one right-hand side, in registers
  o << "/* A x = b for one b, overwritten by x */\n"
    << "static void " << p << "_lu_solve_fixed(const " << real << " *lu, const " << in << " *piv, "
    << real << " *b)\n{\n  " << in << " k;\n  " << real << " t";
  for (int i = 0; i < n; ++i) o << ", x" << i;
  o << ";\n  for (k = 0; k < " << n << "; ++k) { /* the row swaps, in elimination order */\n"
    << "    t = b[piv[k]];\n    b[piv[k]] = b[k];\n    b[k] = t;\n  }\n ";
  for (int i = 0; i < n; ++i) o << " x" << i << " = b[" << i << "];";
  o << "\n  /* L (unit diagonal), by columns */\n";
  for (int k = 0; k + 1 < n; ++k) {
    o << " ";
    for (int i = k + 1; i < n; ++i) o << " x" << i << " -= x" << k << " * lu[" << a(i, k) << "];";
    o << "\n";
  }
  o << "  /* U, by columns from the last */\n";
  for (int k = n - 1; k >= 0; --k) {
    o << "  x" << k << " /= lu[" << a(k, k) << "];";
    for (int i = 0; i < k; ++i) o << " x" << i << " -= x" << k << " * lu[" << a(i, k) << "];";
    o << "\n";
  }
  o << " ";
  for (int i = 0; i < n; ++i) o << " b[" << i << "] = x" << i << ";";
  o << "\n}\n\n";

  // many right-hand sides, by rows
  std::ostringstream rows;
  rows << "/* A X = B for B by rows (" << r
       << " right-hand sides: row i at b + " << r << " * i), overwritten by X; each row\n"
          " * takes the rows before (L) or after it (U) four per pass */\n"
       << "static void " << p << "_lu_solve_rows_fixed(const " << real << " *lu, const " << in
       << " *piv, " << real << " *b)\n{\n  " << in << " k, c;\n"
       << "  for (k = 0; k < " << n << "; ++k) /* the row swaps, in elimination order */\n"
       << "    if (piv[k] != k) {\n      " << real << " *bk = b + " << r << " * k, *bp = b + " << r
       << " * piv[k];\n      for (c = 0; c < " << r << "; ++c) {\n        const " << real
       << " t = bk[c];\n        bk[c] = bp[c];\n        bp[c] = t;\n      }\n    }\n";
  rows << "  /* L (unit diagonal) */\n";
  for (int i = 1; i < n; ++i)
    for (int k0 = 0; k0 < i; k0 += 4) {
      std::vector<int> from;
      std::vector<std::string> mult;
      for (int k = k0; k < i && k < k0 + 4; ++k) {
        from.push_back(k);
        mult.push_back("lu[" + a(i, k) + "]");
      }
      row_pass(rows, r, i, from, mult, "");
    }
  rows << "  /* U, from the last row up, each row scaled by its pivot's reciprocal last */\n";
  for (int i = n - 1; i >= 0; --i) {
    const std::string d = "lu[" + a(i, i) + "]";
    if (i == n - 1) row_pass(rows, r, i, {}, {}, d);
    for (int l0 = n - 1; l0 > i; l0 -= 4) {
      std::vector<int> from;
      std::vector<std::string> mult;
      for (int l = l0; l > i && l > l0 - 4; --l) {
        from.push_back(l);
        mult.push_back("lu[" + a(i, l) + "]");
      }
      const bool last = from.back() == i + 1;
      row_pass(rows, r, i, from, mult, last ? d : "");
    }
  }
  rows << "}\n";
  std::string text = rows.str();
  for (std::size_t k = text.find("REAL"); k != std::string::npos; k = text.find("REAL", k))
    text.replace(k, 4, real);
  return solve_only ? o.str() : o.str() + f.str() + text;
}

}  // namespace rtigen::emit
