#include "emit/lu_fixed_size.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "emit/kernel_text.hpp"

namespace rtigen::emit {
namespace {

std::string idx(int i) { return std::to_string(i); }

// The solve by rows, one column of b at a time: the column's n entries are locals
// x0 .. x(n-1), the multipliers and the pivots' reciprocals constants set before the
// loop, so that the loop over the r columns is a single straight-line body the compiler
// vectorises over the columns. (Unrolled the other way, a pass over all r columns per
// row update, the same arithmetic took 100 KB of code for the vehicle's n = 14, r = 20,
// more than the L1 instruction cache, run once per step and interval.) Each entry's
// updates and roundings are those of linalg_lu.c: L by the earlier rows in increasing
// order, U by the later rows from the last, then times 1 / lu[i + n i].
void rows_by_columns(std::ostringstream& o, int n, int r, const std::vector<bool>& pat,
                     const std::string& ind) {
  auto lit = [n](int i, int j) { return std::to_string(i + n * j); };
  std::vector<std::vector<int>> lk(n), ul(n);  // L's rows k < i, U's columns l > i (descending)
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k)
      if (pat[i + n * k]) lk[i].push_back(k);
    for (int l = n - 1; l > i; --l)
      if (pat[i + n * l]) ul[i].push_back(l);
  }
  o << ind << "{\n";
  for (int i = 0; i < n; ++i) {
    for (int k : lk[i]) o << ind << "  const REAL m" << lit(i, k) << " = lu[" << lit(i, k) << "];\n";
    for (int l : ul[i]) o << ind << "  const REAL m" << lit(i, l) << " = lu[" << lit(i, l) << "];\n";
    o << ind << "  const REAL d" << i << " = 1 / lu[" << lit(i, i) << "];\n";
  }
  o << ind << "  for (c = 0; c < " << r << "; ++c) {\n" << ind << "    REAL";
  for (int i = 0; i < n; ++i) o << (i ? ", " : " ") << "x" << i;
  o << ";\n" << ind << "   ";
  for (int i = 0; i < n; ++i) o << " x" << i << " = b[" << r * i << " + c];";
  o << "\n" << ind << "    /* L (unit diagonal) */\n";
  for (int i = 1; i < n; ++i) {
    if (lk[i].empty()) continue;
    o << ind << "    x" << i << " = x" << i;
    for (int k : lk[i]) o << " - m" << lit(i, k) << " * x" << k;
    o << ";\n";
  }
  o << ind << "    /* U, from the last row up, each row times its pivot's reciprocal last */\n";
  for (int i = n - 1; i >= 0; --i) {
    o << ind << "    x" << i << " = ";
    if (ul[i].empty()) {
      o << "x" << i;
    } else {
      o << "(x" << i;
      for (int l : ul[i]) o << " - m" << lit(i, l) << " * x" << l;
      o << ")";
    }
    o << " * d" << i << ";\n";
  }
  o << ind << "   ";
  for (int i = 0; i < n; ++i) o << " b[" << r * i << " + c] = x" << i << ";";
  o << "\n" << ind << "  }\n" << ind << "}\n";
}

}  // namespace

std::string fixed_size_lu(const std::string& p, int n, int r, LuParts parts,
                          const std::vector<bool>& pattern, const std::string& tag) {
  if (n < 1 || n > kFixedLuMaxSize) throw std::invalid_argument("fixed_size_lu: size out of range");
  if (r < 1) throw std::invalid_argument("fixed_size_lu: no right-hand sides");
  if (!pattern.empty() && pattern.size() != static_cast<std::size_t>(n) * n)
    throw std::invalid_argument("fixed_size_lu: a pattern of the wrong size");
  const std::string P = upper(p), real = p + "_real", in = p + "_int";
  auto a = [n](int i, int j) { return idx(i + n * j); };  // column-major literal index
  // The factors' pattern without row swaps: the matrix's (and the diagonal), filled in
  // by the elimination. Dense when no pattern is given.
  std::vector<bool> nz(static_cast<std::size_t>(n) * n, true);
  if (!pattern.empty()) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) nz[i + n * j] = i == j || pattern[i + n * j];
    for (int k = 0; k < n; ++k)
      for (int i = k + 1; i < n; ++i)
        if (nz[i + n * k])
          for (int j = k + 1; j < n; ++j)
            if (nz[k + n * j]) nz[i + n * j] = true;
  }
  std::vector<bool> full(nz.size(), true);
  // sparse code pays when the factors have structural zeros below the diagonal (a
  // swap is possible then; a triangular pattern needs none) or above it
  const bool sparse = nz != full;
  bool lower = false;  // below-diagonal nonzeros: a swap can happen
  for (int k = 0; k < n; ++k)
    for (int i = k + 1; i < n; ++i) lower = lower || nz[i + n * k];
  auto below = [&](const std::vector<bool>& s, int k) {  // rows i > k of column k in s
    std::vector<int> v;
    for (int i = k + 1; i < n; ++i)
      if (s[i + n * k]) v.push_back(i);
    return v;
  };
  auto right = [&](const std::vector<bool>& s, int k) {  // columns j > k of row k in s
    std::vector<int> v;
    for (int j = k + 1; j < n; ++j)
      if (s[k + n * j]) v.push_back(j);
    return v;
  };
  std::ostringstream o;
  o << "/* ---- LU of an " << n << " x " << n
    << " matrix (" << p << "_lu_*_" << tag << "), straight-line for that size (rtigen\n"
       " * emit/lu_fixed_size): the arithmetic, results and statuses of the loops in linalg_lu.c";
  if (sparse)
    o << ". While no row swap\n * is needed only the structural nonzeros of the factors are computed (the matrix's\n"
         " * sparsity, filled in by the elimination); after a swap the code for a dense\n"
         " * matrix takes over (the structural zeros are exact zeros there as well)";
  o << " ---- */\n\n";

  const bool vector_solve = parts != LuParts::kFactorAndRows;
  // one right-hand side, in registers
  auto solve_body = [&](std::ostream& s, const std::vector<bool>& pat, const std::string& ind) {
    s << ind << "/* L (unit diagonal), by columns */\n";
    for (int k = 0; k + 1 < n; ++k) {
      std::string line;
      for (int i : below(pat, k)) line += " x" + idx(i) + " -= x" + idx(k) + " * lu[" + a(i, k) + "];";
      if (!line.empty()) s << ind.substr(1) << line << "\n";
    }
    s << ind << "/* U, by columns from the last */\n";
    for (int k = n - 1; k >= 0; --k) {
      s << ind << "x" << k << " /= lu[" << a(k, k) << "];";
      for (int i = 0; i < k; ++i)
        if (pat[i + n * k]) s << " x" << i << " -= x" << k << " * lu[" << a(i, k) << "];";
      s << "\n";
    }
  };
  if (vector_solve) {
    o << "/* A x = b for one b, overwritten by x */\n"
      << "static void " << p << "_lu_solve_" << tag << "(const " << real << " *lu, const " << in << " *piv, "
      << real << " *b)\n{\n  " << in << " k" << (sparse ? ", swapped = 0" : "") << ";\n  " << real << " t";
    for (int i = 0; i < n; ++i) o << ", x" << i;
    o << ";\n  for (k = 0; k < " << n << "; ++k) { /* the row swaps, in elimination order */\n"
      << (sparse ? "    swapped |= piv[k] != k;\n" : "")
      << "    t = b[piv[k]];\n    b[piv[k]] = b[k];\n    b[k] = t;\n  }\n ";
    for (int i = 0; i < n; ++i) o << " x" << i << " = b[" << i << "];";
    o << "\n";
    if (sparse) {
      o << "  if (swapped) {\n";
      solve_body(o, full, "    ");
      o << "  } else { /* the factors' structural nonzeros only */\n";
      solve_body(o, nz, "    ");
      o << "  }\n";
    } else {
      solve_body(o, full, "  ");
    }
    o << " ";
    for (int i = 0; i < n; ++i) o << " b[" << i << "] = x" << i << ";";
    o << "\n}\n\n";
  }
  if (parts == LuParts::kSolve) return o.str();

  // factorisation: its body first, so that the declarations name only the locals it uses
  // (a sparse pattern may need no column update, and C89 with -Wall rejects an unused s)
  std::ostringstream head, f;
  if (n > 1 && (!sparse || lower))
    head << "/* rows k and r of every column: the pivot's row swap */\n"
      << "static void " << p << "_lu_swap_rows_" << tag << "(" << real << " *a, " << in << " k, " << in << " r)\n{\n"
      << "  " << in << " j;\n  " << real << " t;\n  for (j = 0; j < " << n << "; ++j) {\n"
      << "    t = a[k + " << n << " * j];\n    a[k + " << n << " * j] = a[r + " << n << " * j];\n"
      << "    a[r + " << n << " * j] = t;\n  }\n}\n\n";
  head << "/* P A = L U in place; 0, -1 (a NaN or Inf in A) or k + 1 (no usable pivot at step k) */\n"
       << "static " << in << " " << p << "_lu_factor_" << tag << "(" << real << " *a, " << in << " *piv)\n{\n";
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
  // column k of the elimination over the pattern pat; with swaps (dense) or, sparse,
  // leaving for the dense code at the first swap
  auto column = [&](const std::vector<bool>& pat, int k, bool swaps) {
    const std::vector<int> bl = below(pat, k);
    f << "  /* column " << k << " */\n  pmax = " << p << "_fabs(a[" << a(k, k) << "]);\n  q = " << k << ";\n";
    if (swaps && k + 1 < n)
      f << "  for (i = " << k + 1 << "; i < " << n << "; ++i) {\n    t = " << p << "_fabs(a[i + "
        << n * k << "]);\n    if (t > pmax) {\n      pmax = t;\n      q = i;\n    }\n  }\n";
    if (!swaps)
      for (int i : bl)
        f << "  t = " << p << "_fabs(a[" << a(i, k) << "]);\n  if (t > pmax) {\n    pmax = t;\n    q = "
          << i << ";\n  }\n";
    if (!swaps && !bl.empty())
      f << "  if (q != " << k << ") {\n    k = " << k << ";\n    goto swap;\n  }\n";
    f << "  piv[" << k << "] = q;\n  if (!(pmax > tol) || !" << p << "_is_finite(pmax))\n    return "
      << k + 1 << ";\n";
    if (k + 1 == n || bl.empty()) return;
    if (swaps) f << "  if (q != " << k << ")\n    " << p << "_lu_swap_rows_" << tag << "(a, " << k << ", q);\n";
    f << "  t = 1 / a[" << a(k, k) << "];\n ";
    for (int i : bl) f << " a[" << a(i, k) << "] *= t;";
    f << "\n";
    for (int j : right(pat, k)) {
      f << "  s = a[" << a(k, j) << "];\n ";
      for (int i : bl) f << " a[" << a(i, j) << "] -= s * a[" << a(i, k) << "];";
      f << "\n";
    }
  };
  if (sparse) {
    f << "  /* no row swap while each pivot is the largest of its column */\n";
    for (int k = 0; k < n; ++k) column(nz, k, false);
    if (lower) {
      f << "  return 0;\nswap: /* from column k on: the dense code */\n  switch (k) {\n";
      for (int k = 0; k < n; ++k) {
        if (k > 0) f << "    /* fall through */\n";
        f << "  case " << k << ":\n";
        column(full, k, true);
      }
      f << "  }\n";
    }
  } else {
    for (int k = 0; k < n; ++k) column(full, k, true);
  }
  f << "  return 0;\n}\n\n";
  const bool uses_s = f.str().find("  s = a[") != std::string::npos;
  head << "  " << real << " sl[4] = {0, 0, 0, 0}, ml[4] = {0, 0, 0, 0}, t, pmax, tol"
       << (uses_s ? ", s" : "") << ";\n  " << in << " i, " << (n * n >= 4 ? "j, " : "") << "q"
       << (sparse && lower ? ", k" : "") << ";\n";

  // many right-hand sides, by rows
  std::ostringstream rows;
  rows << "/* A X = B for B by rows (" << r
       << " right-hand sides: row i at b + " << r << " * i), overwritten by X, one column\n"
          " * at a time */\n"
       << "static void " << p << "_lu_solve_rows_" << tag << "(const " << real << " *lu, const " << in
       << " *piv, " << real << " *b)\n{\n  " << in << " k, c" << (sparse ? ", swapped = 0" : "") << ";\n"
       << "  for (k = 0; k < " << n << "; ++k) /* the row swaps, in elimination order */\n"
       << "    if (piv[k] != k) {\n      " << real << " *bk = b + " << r << " * k, *bp = b + " << r
       << " * piv[k];\n" << (sparse ? "      swapped = 1;\n" : "") << "      for (c = 0; c < " << r
       << "; ++c) {\n        const " << real
       << " t = bk[c];\n        bk[c] = bp[c];\n        bp[c] = t;\n      }\n    }\n";
  if (sparse) {
    rows << "  if (swapped)\n";
    rows_by_columns(rows, n, r, full, "  ");
    rows << "  else /* the factors' structural nonzeros only */\n";
    rows_by_columns(rows, n, r, nz, "  ");
  } else {
    rows_by_columns(rows, n, r, full, "  ");
  }
  rows << "}\n";
  std::string text = rows.str();
  for (std::size_t k = text.find("REAL"); k != std::string::npos; k = text.find("REAL", k))
    text.replace(k, 4, real);
  return o.str() + head.str() + f.str() + text;
}

}  // namespace rtigen::emit
