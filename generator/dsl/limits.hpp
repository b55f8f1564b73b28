#pragma once
// Limits that keep the front end safe on hostile input (docs/dsl.md, "Errors").
// Every one of them is reported as an ordinary located error, never a crash.
#include <cstddef>

namespace rtigen::dsl::limits {

constexpr std::size_t kMaxFileBytes = 1u << 20;      // 1 MiB per file
constexpr int kMaxLineChars = 10000;                 // code points per line
constexpr int kMaxNesting = 200;                     // parentheses, calls, loops, includes
constexpr int kMaxIncludeDepth = 64;                 // include levels
constexpr long kMaxLoopIterations = 1000000;         // summed over all loops of a file
constexpr long kMaxVectorSize = 1000000;             // elements of one vector
// Elaboration recursion: expressions are at most kMaxNesting deep, but user functions
// calling user functions multiply that; this bounds the C++ stack we use.
constexpr int kMaxExpansionDepth = 2000;
// Expression nodes built while elaborating (loops and function expansion can blow up
// exponentially: f1(x) = f0(x) + f0(x + 1), f2(x) = f1(x) + f1(x + 1), ...).
constexpr long kMaxElaborationSteps = 4000000;
constexpr long kMaxTablePoints = 100000;             // breakpoints of one table

// ocp and mhe blocks (docs/dsl.md, "Limits of a solver"): beyond these a solver is no
// real-time solver; below them its memory is checked against `rtigen --max-memory`.
constexpr int kMaxIntervals = 10000;        // `horizon N intervals`
constexpr int kMaxIntegratorSteps = 1000;   // `integrator ... steps K`
constexpr int kMaxNewtonIterations = 100;   // `integrator ... newton K`

}  // namespace rtigen::dsl::limits
