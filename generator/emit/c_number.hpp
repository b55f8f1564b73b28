#pragma once
// The C dialect of generated code, in one place (STYLE.md item 9): numbers, the real type,
// the <math.h> functions and the numerical constants for double or single precision.
//
// Emitters write C in the double dialect (double literals, sin/sqrt/fabs, ...) with the
// unit's real type; c_dialect turns a finished text into the dialect of its precision, and
// the three blocks below hold what differs beyond a literal's spelling.
#include <string>
#include <string_view>

#include "model/precision.hpp"

namespace rtigen::emit {

using model::Precision;

// A double as a C89 literal that reads back to the same bits, in its shortest form
// ("0.1", "2.0", "1e-05", "(-3.5)"); infinities as HUGE_VAL from <math.h>.
std::string c_number(double v);

// `text` (C in the double dialect) in the dialect of `p`; the identity for double. For
// single, outside comments and string literals: every floating constant becomes the
// nearest float with an f suffix (its shortest form), every call of a double <math.h>
// function its float variant (sinf, atan2f, sqrtf, fabsf, ...), HUGE_VAL a float. Throws
// std::invalid_argument for a constant outside float's range (or one that rounds to zero),
// a long double constant, or the keyword double: single-precision code has no double.
std::string c_dialect(std::string_view text, Precision p);

// "typedef double <prefix>_real;" or "typedef float <prefix>_real;", with a comment.
std::string c_real_typedef(const std::string& prefix, Precision p);

// The top of a generated .c file: #include <math.h> and, for single, the prototypes of
// the float functions (C99's, in every libm; C89's <math.h> declares none of them).
std::string c_math_include(Precision p);

// <P>_INF, <P>_EPS (the type's epsilon), <P>_LU_EPS and the QP kernels' tolerances and
// underflow guards (qp_common.h lists them), guarded by #ifndef <P>_INF so that units
// that share a prefix define them once. The double values are the kernels' own; the single
// ones keep the same fraction of the type's digits: tol_f = tol_d^(ln FLT_EPSILON / ln
// DBL_EPSILON) (1e-9 -> 1.0e-4), and the underflow guards the same fraction of the range;
// the proximal weight is the exception (c_number.cpp says why).
std::string c_numeric_constants(const std::string& prefix, Precision p);

}  // namespace rtigen::emit
