#include "emit/solver_ranges.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "emit/c_number.hpp"

namespace rtigen::emit {

namespace {

// A value beyond this is no number a bound means (the DSL's inf is 1e300).
constexpr double kNoLimit = 1e299;

RangeTable declared(const std::vector<model::Symbol>& syms) {
  RangeTable t;
  for (const model::Symbol& s : syms) {
    t.lo.push_back(s.range ? std::optional<double>(s.range->lo) : std::nullopt);
    t.hi.push_back(s.range ? std::optional<double>(s.range->hi) : std::nullopt);
  }
  return t;
}

std::string table(const std::string& name, const std::vector<std::optional<double>>& v,
                  const std::string& fallback) {
  std::ostringstream s;
  s << "static const rti_real " << name << "[" << std::max<size_t>(v.size(), 1) << "] = {";
  if (v.empty()) s << "0";
  for (size_t k = 0; k < v.size(); ++k) s << (k ? ", " : "") << (v[k] ? c_number(*v[k]) : fallback);
  s << "};\n";
  return s.str();
}

}  // namespace

RangeTable param_ranges(const ocp::Problem& P) { return declared(P.model->params); }

RangeTable state_plausibility(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  RangeTable t = declared(m.states);
  std::vector<double> lo(m.nx(), -1e300), hi(m.nx(), 1e300);
  for (const ocp::Constraint& k : P.constraints) {
    if (k.soft) continue;
    for (int i = 0; i < m.nx(); ++i)
      if (k.expr == m.states[i].var) {
        lo[i] = std::max(lo[i], k.lo);
        hi[i] = std::min(hi[i], k.hi);
      }
  }
  for (int i = 0; i < m.nx(); ++i) {
    if (m.states[i].range) continue;
    const bool has_lo = lo[i] > -kNoLimit, has_hi = hi[i] < kNoLimit;
    if (!has_lo && !has_hi) continue;
    double scale = 1.0;
    if (has_lo) scale = std::max(scale, std::fabs(lo[i]));
    if (has_hi) scale = std::max(scale, std::fabs(hi[i]));
    if (has_lo && has_hi) scale = std::max(scale, hi[i] - lo[i]);
    if (has_lo) t.lo[i] = lo[i] - kBoundWidening * scale;
    if (has_hi) t.hi[i] = hi[i] + kBoundWidening * scale;
  }
  return t;
}

std::vector<int> measured_states(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  std::vector<int> out;
  if (!P.terminal) return out;
  for (sym::Expr e : P.terminal->residual) {
    int state = -1;
    for (int i = 0; i < m.nx(); ++i)
      if (e == m.states[i].var) state = i;
    out.push_back(state);
  }
  return out;
}

std::string range_tables(const ocp::Problem& P) {
  std::ostringstream s;
  const RangeTable pr = param_ranges(P);
  s << "/* The declared ranges of the parameters (set_params refuses a value outside), and\n"
       " * the plausibility ranges of the measured values (feedback refuses one outside:\n"
       " * RTI_IMPLAUSIBLE_INPUT): a state's declared range, else its hard bounds widened "
    << c_number(kBoundWidening) << "\n * times their scale, else RTI_PLAUSIBLE_MAX. */\n"
    << table("rti_p_lo", pr.lo, "(-RTI_INF)") << table("rti_p_hi", pr.hi, "RTI_INF");
  const RangeTable xr = state_plausibility(P);
  if (P.kind == ocp::Kind::Nmpc) {
    s << table("rti_x_lo", xr.lo, "(-RTI_PLAUSIBLE_MAX)")
      << table("rti_x_hi", xr.hi, "RTI_PLAUSIBLE_MAX");
  } else {
    RangeTable yr;
    for (int state : measured_states(P)) {
      yr.lo.push_back(state >= 0 ? xr.lo[state] : std::nullopt);
      yr.hi.push_back(state >= 0 ? xr.hi[state] : std::nullopt);
    }
    s << table("rti_y_lo", yr.lo, "(-RTI_PLAUSIBLE_MAX)")
      << table("rti_y_hi", yr.hi, "RTI_PLAUSIBLE_MAX");
  }
  return s.str();
}

}  // namespace rtigen::emit
