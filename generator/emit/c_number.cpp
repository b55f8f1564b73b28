#include "emit/c_number.hpp"

#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

namespace rtigen::emit {

std::string c_number(double v) {
  if (std::isnan(v)) return "(HUGE_VAL - HUGE_VAL)";
  if (std::isinf(v)) return v > 0 ? "HUGE_VAL" : "(-HUGE_VAL)";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  if (s[0] == '-') s = "(" + s + ")";
  return s;
}

namespace {

// The shortest literal of a float, with an f suffix ("0.1f", "2.0f", "1e-05f").
std::string float_literal(float f) {
  char buf[64];
  for (int prec = 1; prec <= 9; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, static_cast<double>(f));
    if (std::strtof(buf, nullptr) == f) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s + "f";
}

// The double <math.h> functions generated code calls; each has a float variant name+"f".
const std::set<std::string>& math_functions() {
  static const std::set<std::string> f = {"sin",  "cos",  "tan",  "asin", "acos", "atan",
                                          "atan2", "exp", "log",  "sqrt", "tanh", "pow",
                                          "fabs", "sinh", "cosh", "floor", "ceil"};
  return f;
}

bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// A pp-number that is a double constant, as a float constant.
std::string to_float_constant(const std::string& tok) {
  const bool hex = tok.size() > 1 && tok[0] == '0' && (tok[1] == 'x' || tok[1] == 'X');
  if (hex || tok.find_first_of(".eE") == std::string::npos) return tok;  // an integer
  const char last = tok.back();
  if (last == 'f' || last == 'F') return tok;
  if (last == 'l' || last == 'L')
    throw std::invalid_argument("single precision: long double constant " + tok);
  const double v = std::strtod(tok.c_str(), nullptr);
  const float f = static_cast<float>(v);
  if (std::isinf(f) || (v != 0 && f == 0))
    throw std::invalid_argument("single precision: the constant " + tok +
                                " is outside the range of float");
  return float_literal(f);
}

}  // namespace

std::string c_dialect(std::string_view t, Precision p) {
  if (p == Precision::Double) return std::string(t);
  std::string out;
  out.reserve(t.size() + t.size() / 16);
  const size_t n = t.size();
  size_t i = 0;
  auto copy_until = [&](std::string_view end) {  // through the next `end`
    size_t e = t.find(end, i);
    e = e == std::string_view::npos ? n : e + end.size();
    out.append(t.substr(i, e - i));
    i = e;
  };
  while (i < n) {
    const char c = t[i];
    if (c == '/' && i + 1 < n && t[i + 1] == '*') {
      copy_until("*/");
    } else if (c == '/' && i + 1 < n && t[i + 1] == '/') {
      copy_until("\n");
    } else if (c == '"' || c == '\'') {
      size_t e = i + 1;
      while (e < n && t[e] != c) e += t[e] == '\\' ? 2 : 1;
      e = std::min(e + 1, n);
      out.append(t.substr(i, e - i));
      i = e;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               (c == '.' && i + 1 < n && std::isdigit(static_cast<unsigned char>(t[i + 1])))) {
      size_t e = i + 1;
      while (e < n && (ident_char(t[e]) || t[e] == '.' ||
                       ((t[e] == '+' || t[e] == '-') && (t[e - 1] == 'e' || t[e - 1] == 'E'))))
        ++e;
      out += to_float_constant(std::string(t.substr(i, e - i)));
      i = e;
    } else if (ident_char(c)) {
      size_t e = i + 1;
      while (e < n && ident_char(t[e])) ++e;
      const std::string id(t.substr(i, e - i));
      size_t k = e;
      while (k < n && (t[k] == ' ' || t[k] == '\t')) ++k;
      if (id == "double")
        throw std::invalid_argument("single precision: generated code uses the type double");
      if (id == "HUGE_VAL" && !(out.size() >= 7 && out.compare(out.size() - 7, 7, "(float)") == 0))
        out += "((float)HUGE_VAL)";
      else if (k < n && t[k] == '(' && math_functions().count(id))
        out += id + "f";
      else
        out += id;
      i = e;
    } else {
      out += c;
      ++i;
    }
  }
  return out;
}

std::string c_real_typedef(const std::string& prefix, Precision p) {
  if (p == Precision::Single)
    return "typedef float " + prefix + "_real; /* single precision: float arithmetic only */\n";
  return "typedef double " + prefix + "_real;\n";
}

std::string c_math_include(Precision p) {
  std::string s = "#include <math.h>\n";
  if (p == Precision::Double) return s;
  s += "#ifndef __cplusplus\n"
       "/* the float functions (C99, in every libm; C89's <math.h> declares none of them) */\n";
  for (const std::string& f : math_functions()) {
    const bool two = f == "atan2" || f == "pow";
    s += "#ifndef " + f + "f\nfloat " + f + "f(float" + (two ? ", float" : "") + ");\n#endif\n";
  }
  return s + "#endif\n";
}

namespace {

struct Constant {
  const char* name;
  double value;  // in double precision
  bool range;    // an underflow guard (scaled with the exponent range, not the digits)
  const char* what;
  double single = 0;  // in single precision when not the scaled double value (0: scaled)
};

// The kernels' tolerances (qp_common.h says where each is read).
const Constant kConstants[] = {
    // single: 100 FLT_EPSILON, the smallest shift whose factor the pivot test passes (a
    // few times QP_TOL_SINGULAR); the proximal rounds, iterative refinement of the shifted
    // solve, remove it. The double value's share of float's digits (2.2e-3) biased the
    // step in the directions of small curvature more than the rounds could correct before
    // their stop test (the pendulum's swing-up took seconds longer).
    {"QP_EPS_PROX", 1e-6, false, "proximal weight of the dual active set on a semidefinite H",
     100 * FLT_EPSILON},
    {"QP_TOL_PRIMAL", 1e-9, false, "QP: primal feasibility, relative to the bound"},
    {"QP_TOL_DUAL", 1e-10, false, "QP: dual feasibility of the proximal outer loop"},
    {"QP_TOL_DEP", 1e-11, false, "QP: a constraint linearly dependent on the active ones"},
    {"QP_TOL_SINGULAR", 1e-12, false, "QP: pivot of H's Cholesky factor, relative to max H"},
    {"QP_IPM_TOL", 1e-10, false, "interior point: KKT residual"},
    {"QP_IPM_REG", 1e-11, false, "interior point: primal regularisation"},
    {"QP_IPM_DELTA", 1e-12, false, "interior point: dual regularisation"},
    {"QR_TOL_DEP", 1e-13, false, "Householder QR: a column dependent on the earlier ones"},
    {"QP_HYPOT_SMALL", 1e-150, true, "hypot: below this a^2 + b^2 may underflow"},
    {"QP_TINY", 1e-300, true, "a positive lower bound of a scale"},
};

// The single-precision value of a double tolerance: the same fraction of float's digits
// (or of its exponent range) unless the table says otherwise, rounded to two digits.
float single_value(const Constant& c) {
  const double a = c.range ? std::log(FLT_MIN) / std::log(DBL_MIN)
                           : std::log(FLT_EPSILON) / std::log(DBL_EPSILON);
  const double v = c.single != 0 ? c.single : std::pow(c.value, a);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return std::strtof(buf, nullptr);
}

}  // namespace

std::string c_numeric_constants(const std::string& prefix, Precision p) {
  std::string P = prefix;
  for (char& ch : P) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const bool single = p == Precision::Single;
  std::ostringstream s;
  s << "#ifndef " << P << "_INF\n"
    << "/* numerical constants of " << (single ? "single" : "double") << " precision */\n";
  if (single)
    s << "#define " << P << "_INF 3.0e38f /* larger: no bound */\n"
      << "#define " << P << "_EPS " << float_literal(FLT_EPSILON) << " /* FLT_EPSILON */\n";
  else
    s << "#define " << P << "_INF 1.0e300 /* larger: no bound */\n"
      << "#define " << P << "_EPS 2.220446049250313e-16 /* DBL_EPSILON */\n";
  s << "#define " << P << "_LU_EPS " << P << "_EPS\n";
  for (const Constant& c : kConstants)
    s << "#define " << P << "_" << c.name << " "
      << (single ? float_literal(single_value(c)) : c_number(c.value)) << " /* " << c.what
      << " */\n";
  s << "#define " << P << "_QP_SCALING " << (single ? 1 : 0)
    << " /* 1: the NMPC's QP in unit-diagonal variables (nmpc_phases.c) */\n#endif\n";
  return s.str();
}

}  // namespace rtigen::emit
