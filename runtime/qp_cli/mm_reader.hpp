#pragma once
// Reader of the Maros-Meszaros text format of shared/data/maros_meszaros/README.md:
// `key value` lines (name, n, m, objective_constant, optimal_cost), then the dense blocks
// P (n rows), q, A (m rows), l, u, lb, ub, each introduced by its name on its own line.
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rtigen::qp {

struct MarosMeszarosProblem {
  std::string name;
  int n = 0, m = 0;
  double objective_constant = 0.0;
  double optimal_cost = std::numeric_limits<double>::quiet_NaN();  // NaN when absent
  std::vector<double> P, q, A, l, u, lb, ub;  // P n x n, A m x n, row-major
};

// A malformed file: what went wrong and on which line (1-based; 0 when not tied to one).
class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& file, int line, const std::string& what);
  int line() const { return line_; }

 private:
  int line_;
};

MarosMeszarosProblem read_maros_meszaros(const std::string& path);
MarosMeszarosProblem parse_maros_meszaros(const std::string& text,
                                          const std::string& file_name = "<text>");

}  // namespace rtigen::qp
