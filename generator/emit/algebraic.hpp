#pragma once
// The algebraic states of an index-1 DAE (`algebraic z`, `0 = g(x, z, u, p)`) in the
// generated C. Wherever a function of (x, u, p) (the model's f, an output, a residual
// or constraint of the OCP) uses z, z is the solution of g(x, z, u, p) = 0 at that
// point, found by Newton's method from z = 0 (<p>_alg_solve: at most 30 iterations,
// stopped when the step is below 4096 machine epsilons relative to 1 + |z|, 9e-13 in
// double and 5e-4 in single precision, whose square the quadratic convergence leaves as
// the error; dg/dz is factorised with partial pivoting). The function's Jacobians are the total
// ones, through the implicit function theorem: dE/dw = E_w + E_z dz/dw with
// dz/dw = -(dg/dz)^-1 dg/dw for w = x, u, p, exact at the solution. An implicit
// integrator's stage equations K_i = f(X_i, z(X_i)) are then the collocation
// equations of the DAE with the algebraic ones 0 = g(X_i, Z_i) eliminated (the
// state-space form: the same stages, the same x_{k+1} and the same sensitivities as
// solving (K, Z) together), and a node's z is consistent with its x_k, u_k to the
// Newton tolerance. When g = 0 cannot be solved at a point (dg/dz singular, NaN, no
// convergence) the function returns NaN: the integrator reports it as not finite and
// the solver as an integrator failure.
#include <string>
#include <vector>

#include "emit/c_function.hpp"
#include "model/model.hpp"
#include "symbolic/derivative.hpp"

namespace rtigen::emit {

// Whether some of `values` depends on the model's algebraic states.
bool uses_algebraic(const model::Model& m, const std::vector<sym::Expr>& values);

// Whether `values` depend on the controls, directly or through z (whose equations may).
bool depends_on_controls(const model::Model& m, const std::vector<sym::Expr>& values);

// The total Jacobian of `values` with respect to `wrt` (the model's x, u or p, or the
// three one after the other: the block of columns is found from the first variable),
// through z, with dz/dw written as the model's placeholders m.dz_vars. Without
// algebraic states in `values` this is sym::jacobian.
sym::SparseExprMatrix total_jacobian(const model::Model& m, const std::vector<sym::Expr>& values,
                                     const std::vector<sym::Expr>& wrt);

// <p>_alg_solve and its helpers (static functions), for a unit that emits functions
// of z with emit_function_of_z; "" for a model without algebraic states.
std::string algebraic_solver(const model::Model& m, const std::string& prefix);

// f as emit_c_function would emit it for inputs (x, u, p) or (x, p); when f's outputs
// use z or the placeholders: a static <name>_z of (x, u, p, z[, dz]) and <name> itself,
// which solves z (and dz) first and calls it. Throws std::invalid_argument for a
// function without controls whose z depends on them.
EmittedFunction emit_function_of_z(const model::Model& m, const CFunction& f, const std::string& real);

}  // namespace rtigen::emit
