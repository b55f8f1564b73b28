#include "emit/memory_guard.hpp"

#include <cctype>
#include <cstdio>
#include <limits>

#include "diagnostics/error.hpp"
#include "emit/solver_emitter.hpp"

namespace rtigen::emit {

namespace {

long bytes_with(const ocp::Problem& P, int N, int steps) {
  ocp::Problem Q = P;
  Q.N = N;
  Q.integrator.steps = steps;
  return solver_bytes(Q);
}

// The largest value in [1, hi) for which fits(value) holds, fits monotone, fits(1)
// assumed; by bisection (each try lays the solver out once).
template <class Fits>
int largest_fitting(int hi, Fits fits) {
  int lo = 1;
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

std::string human_bytes(long bytes) {
  const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = static_cast<double>(bytes) / 1024;
  int u = 0;
  while (v >= 1024 && u < 3) {
    v /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, v == static_cast<long>(v) ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

bool parse_byte_count(const std::string& text, long& bytes) {
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return false;
  std::size_t k = 0;
  long v = 0;
  for (; k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); ++k) {
    if (v > (std::numeric_limits<long>::max() - 9) / 10) return false;
    v = 10 * v + (text[k] - '0');
  }
  int shift = 0;
  if (k + 1 == text.size()) {
    switch (text[k]) {
      case 'k': case 'K': shift = 10; break;
      case 'm': case 'M': shift = 20; break;
      case 'g': case 'G': shift = 30; break;
      default: return false;
    }
  } else if (k != text.size()) {
    return false;
  }
  if (v <= 0 || v > (std::numeric_limits<long>::max() >> shift)) return false;
  bytes = v << shift;
  return true;
}

void check_solver_memory(const ocp::Problem& P, long bytes, long limit) {
  if (bytes <= limit) return;
  const std::string head = "solver '" + P.name + "' takes " + human_bytes(bytes) + " of RAM (" +
                           std::to_string(bytes) + " bytes), over the limit of " +
                           human_bytes(limit) + " (rtigen --max-memory)";
  const int steps = P.integrator.steps;
  if (steps > 1 && bytes_with(P, P.N, 1) <= limit) {
    const int most = largest_fitting(steps, [&](int k) { return bytes_with(P, P.N, k) <= limit; });
    throw diag::Error(P.integrator.steps_loc.line > 0 ? P.integrator.steps_loc : P.integrator.loc,
                      head + ": the integrator's " + std::to_string(steps) +
                          " steps per interval drive it (each interval keeps every step's "
                          "stages); at most " + std::to_string(most) + " steps fit");
  }
  const diag::SourceLoc at = P.horizon_loc.line > 0 ? P.horizon_loc : P.loc;
  if (P.N > 1 && bytes_with(P, 1, steps) <= limit) {
    const int most = largest_fitting(P.N, [&](int n) { return bytes_with(P, n, steps) <= limit; });
    throw diag::Error(at, head + ": the horizon's " + std::to_string(P.N) +
                              " intervals drive it (the condensed QP grows with N^2); at most " +
                              std::to_string(most) + " intervals fit");
  }
  throw diag::Error(at, head + ": even one interval" + (steps > 1 ? " with one integrator step" : "") +
                            " takes " + human_bytes(bytes_with(P, 1, 1)) +
                            " (the model's size drives it)");
}

}  // namespace rtigen::emit
