#pragma once
// Data tables as piecewise polynomials: the symbolic core's Table node evaluates one of
// these at its operand. A table's derivative is again a table (each segment's
// polynomial differentiated), so differentiation stays exact and symbolic: the Table
// node of a table differentiates to the Table node of its derivative table.
#include <string>
#include <vector>

namespace rtigen::sym {

// Outside the breakpoints [x.front(), x.back()]:
//   Clamp:       the argument is clamped (the value at the nearer end, slope 0);
//   Extrapolate: the first and last segments' polynomials continue;
//   Zero:        0 (the derivative of a clamped table).
enum class Outside { Clamp, Extrapolate, Zero };

struct PiecewisePoly {
  std::string name;           // a C identifier part: "kappa", "kappa_d1"
  std::vector<double> x;      // breakpoints, strictly increasing, size segments + 1
  int degree = 1;             // of every segment's polynomial (0 .. 3)
  // segment i's polynomial in d = arg - x[i]: sum_k c[i*(degree+1) + k] d^k
  std::vector<double> c;
  Outside outside = Outside::Clamp;

  int segments() const { return static_cast<int>(x.size()) - 1; }
  // The segment of `v`: i with x[i] <= v < x[i+1], the first/last one beyond the ends.
  int segment(double v) const;
  double eval(double v) const;
  // Every coefficient zero (the derivative of a degree-0 table).
  bool is_zero() const;
  // The derivative, named name + "_d" (the caller renames it if it likes).
  PiecewisePoly derivative() const;
};

// Linear interpolation through (x[i], y[i]).
PiecewisePoly linear_table(const std::string& name, const std::vector<double>& x,
                           const std::vector<double>& y, Outside outside);
// The natural cubic spline through (x[i], y[i]): C2, zero second derivative at both
// ends (x.size() >= 3; with 2 points it is the line).
PiecewisePoly cubic_table(const std::string& name, const std::vector<double>& x,
                          const std::vector<double>& y, Outside outside);

}  // namespace rtigen::sym
