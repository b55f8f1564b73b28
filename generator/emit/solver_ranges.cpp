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

// The bounds of the problem on variable v (their constant sides; soft ones too with
// `soft`) widened by kBoundWidening times their scale into t's entry i; nothing without
// a bound.
void widened_bounds(const ocp::Problem& P, sym::Expr v, bool soft, RangeTable& t, std::size_t i) {
  double lo = -1e300, hi = 1e300;
  for (const ocp::Constraint& k : P.constraints) {
    if ((k.soft && !soft) || !(k.expr == v)) continue;
    if (!k.lo_param) lo = std::max(lo, k.lo);
    if (!k.hi_param) hi = std::min(hi, k.hi);
  }
  const bool has_lo = lo > -kNoLimit, has_hi = hi < kNoLimit;
  if (!has_lo && !has_hi) return;
  double scale = 1.0;
  if (has_lo) scale = std::max(scale, std::fabs(lo));
  if (has_hi) scale = std::max(scale, std::fabs(hi));
  if (has_lo && has_hi) scale = std::max(scale, hi - lo);
  if (has_lo) t.lo[i] = lo - kBoundWidening * scale;
  if (has_hi) t.hi[i] = hi + kBoundWidening * scale;
}

}  // namespace

RangeTable param_ranges(const ocp::Problem& P) { return declared(P.model->params); }

RangeTable state_plausibility(const ocp::Problem& P) {
  const model::Model& m = *P.model;
  RangeTable t = declared(m.states);
  for (int i = 0; i < m.nx(); ++i)
    if (!m.states[i].range) widened_bounds(P, m.states[i].var, false, t, i);
  return t;
}

RangeTable reference_plausibility(const ocp::Problem& P, const std::vector<sym::Expr>& residual) {
  const model::Model& m = *P.model;
  const RangeTable xr = state_plausibility(P);
  RangeTable t;
  t.lo.assign(residual.size(), std::nullopt);
  t.hi = t.lo;
  if (P.kind != ocp::Kind::Nmpc) return t;
  for (std::size_t r = 0; r < residual.size(); ++r) {
    for (int i = 0; i < m.nx(); ++i)
      if (residual[r] == m.states[i].var) {
        if (xr.lo[i] || xr.hi[i]) {
          t.lo[r] = xr.lo[i];
          t.hi[r] = xr.hi[i];
        } else {
          widened_bounds(P, m.states[i].var, true, t, r);
        }
      }
    for (int j = 0; j < m.nu(); ++j)
      if (residual[r] == m.controls[j].var) widened_bounds(P, m.controls[j].var, true, t, r);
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
  const RangeTable rs = reference_plausibility(P, P.stage.residual);
  const RangeTable rn =
      reference_plausibility(P, P.terminal ? P.terminal->residual : std::vector<sym::Expr>{});
  s << "/* The plausibility of the references (set_reference refuses one outside:\n"
       " * RTI_IMPLAUSIBLE_INPUT): an NMPC's entry that is a state takes its range above, else\n"
       " * its bounds, soft ones too, widened as above; one that is a control its bounds\n"
       " * widened; any other entry RTI_PLAUSIBLE_MAX. */\n"
    << table("rti_yref_lo", rs.lo, "(-RTI_PLAUSIBLE_MAX)")
    << table("rti_yref_hi", rs.hi, "RTI_PLAUSIBLE_MAX")
    << table("rti_yrefN_lo", rn.lo, "(-RTI_PLAUSIBLE_MAX)")
    << table("rti_yrefN_hi", rn.hi, "RTI_PLAUSIBLE_MAX");
  return s.str();
}

}  // namespace rtigen::emit
