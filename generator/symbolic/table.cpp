#include "symbolic/table.hpp"

#include <stdexcept>

namespace rtigen::sym {

int PiecewisePoly::segment(double v) const {
  // The same search as the generated C (emit/table_functions.cpp): x[lo] <= v < x[hi].
  int lo = 0, hi = segments();
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (v < x[mid]) hi = mid;
    else lo = mid;
  }
  return lo;
}

double PiecewisePoly::eval(double v) const {
  if (outside == Outside::Zero && (v < x.front() || v > x.back())) return 0.0;
  if (outside == Outside::Clamp) v = v < x.front() ? x.front() : v > x.back() ? x.back() : v;
  const int i = segment(v);
  const double d = v - x[i];
  double r = 0.0;
  for (int k = degree; k >= 0; --k) r = r * d + c[static_cast<size_t>(i) * (degree + 1) + k];
  return r;
}

bool PiecewisePoly::is_zero() const {
  for (double v : c)
    if (v != 0.0) return false;
  return true;
}

PiecewisePoly PiecewisePoly::derivative() const {
  PiecewisePoly d;
  d.name = name + "_d";
  d.x = x;
  d.outside = outside == Outside::Extrapolate ? Outside::Extrapolate : Outside::Zero;
  d.degree = degree > 0 ? degree - 1 : 0;
  const int n = segments();
  for (int i = 0; i < n; ++i) {
    if (degree == 0) {
      d.c.push_back(0.0);
      continue;
    }
    for (int k = 1; k <= degree; ++k) d.c.push_back(k * c[static_cast<size_t>(i) * (degree + 1) + k]);
  }
  return d;
}

namespace {

void check_points(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2 || x.size() != y.size()) throw std::invalid_argument("table: points");
  for (size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) throw std::invalid_argument("table: breakpoints not increasing");
}

}  // namespace

PiecewisePoly linear_table(const std::string& name, const std::vector<double>& x,
                           const std::vector<double>& y, Outside outside) {
  check_points(x, y);
  PiecewisePoly p;
  p.name = name;
  p.x = x;
  p.degree = 1;
  p.outside = outside;
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    p.c.push_back(y[i]);
    p.c.push_back((y[i + 1] - y[i]) / (x[i + 1] - x[i]));
  }
  return p;
}

PiecewisePoly cubic_table(const std::string& name, const std::vector<double>& x,
                          const std::vector<double>& y, Outside outside) {
  check_points(x, y);
  const size_t n = x.size();
  if (n == 2) {
    PiecewisePoly p = linear_table(name, x, y, outside);
    return p;
  }
  // Second derivatives M[i] of the natural spline: M[0] = M[n-1] = 0 and for the
  // inner points h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope
  // differences), a tridiagonal system solved by the Thomas algorithm (diagonally
  // dominant, so no pivoting).
  std::vector<double> h(n - 1), M(n, 0.0), diag(n, 0.0), rhs(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  for (size_t i = 1; i + 1 < n; ++i) {
    diag[i] = 2.0 * (h[i - 1] + h[i]);
    rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
  }
  for (size_t i = 2; i + 1 < n; ++i) {
    const double w = h[i - 1] / diag[i - 1];
    diag[i] -= w * h[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  for (size_t i = n - 2; i >= 1; --i) {
    M[i] = (rhs[i] - (i + 2 < n ? h[i] * M[i + 1] : 0.0)) / diag[i];
    if (i == 1) break;
  }
  PiecewisePoly p;
  p.name = name;
  p.x = x;
  p.degree = 3;
  p.outside = outside;
  for (size_t i = 0; i + 1 < n; ++i) {
    p.c.push_back(y[i]);
    p.c.push_back((y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0);
    p.c.push_back(M[i] / 2.0);
    p.c.push_back((M[i + 1] - M[i]) / (6.0 * h[i]));
  }
  return p;
}

}  // namespace rtigen::sym
