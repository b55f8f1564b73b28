#include "qp_driver.hpp"

#include <chrono>
#include <cmath>

extern "C" {
#include "qp_dense.h"
#include "qp_ipm.h"
}

namespace rtigen::qp {

const char* status_name(int s) {
  switch (s) {
    case RTI_QP_SOLVED: return "solved";
    case RTI_QP_MAX_ITER: return "max_iterations";
    case RTI_QP_PRIMAL_INFEASIBLE: return "infeasible";
    case RTI_QP_DUAL_INFEASIBLE: return "dual_infeasible";
    case RTI_QP_NOT_POSDEF: return "not_positive_definite";
    case RTI_QP_BAD_INPUT: return "bad_input";
    case RTI_QP_NOT_FACTORED: return "not_factored";
    case RTI_QP_NUMERICAL: return "numerical_error";
    default: return "unknown";
  }
}

const char* solver_name(int s) {
  switch (s) {
    case RTI_QP_SOLVER_ACTIVE_SET: return "active_set";
    case RTI_QP_SOLVER_PROXIMAL: return "proximal_active_set";
    case RTI_QP_SOLVER_IPM: return "ipm";
    default: return "none";
  }
}

DenseSolveResult solve_dense(const MarosMeszarosProblem& p, const DenseSolveOptions& o) {
  DenseSolveResult res;
  const int n = p.n, m = p.m;
  auto t0 = std::chrono::steady_clock::now();
  const double* A = m > 0 ? p.A.data() : nullptr;
  if (!o.force_ipm) {
    std::vector<rti_real> rbuf(RTI_QP_WORKSPACE_REALS(n, m));
    std::vector<rti_int> ibuf(RTI_QP_WORKSPACE_INTS(n, m));
    rti_qp_workspace w;
    res.status = rti_qp_init(&w, n, m, rbuf.data(), ibuf.data());
    if (o.max_iter > 0) w.settings.max_iter = o.max_iter;
    if (res.status == RTI_QP_SOLVED) res.status = rti_qp_factor(&w, p.P.data(), A);
    if (res.status == RTI_QP_SOLVED)
      res.status = rti_qp_solve(&w, p.q.data(), p.lb.data(), p.ub.data(), p.l.data(), p.u.data());
    res.active_set_status = res.status;
    res.solver = w.solver;
    res.iterations = w.iter;
    res.prox_iterations = w.prox_iter;
    res.x.assign(w.z, w.z + n);
    res.lam.assign(w.lam, w.lam + n + m);
  }
  bool retry = o.force_ipm || (o.allow_fallback && (res.status == RTI_QP_MAX_ITER ||
                                                     res.status == RTI_QP_NUMERICAL ||
                                                     res.status == RTI_QP_NOT_POSDEF));
  if (retry) {
    std::vector<rti_real> rbuf(RTI_QP_IPM_WORKSPACE_REALS(n, m));
    rti_qp_ipm_workspace w;
    int st = rti_qp_ipm_init(&w, n, m, rbuf.data());
    if (o.max_iter > 0) w.settings.max_iter = o.max_iter;
    if (st == RTI_QP_SOLVED)
      st = rti_qp_ipm_solve(&w, p.P.data(), p.q.data(), A, p.lb.data(), p.ub.data(),
                            p.l.data(), p.u.data());
    if (st == RTI_QP_SOLVED || o.force_ipm || res.status == RTI_QP_NOT_POSDEF) {
      res.status = st;
      res.solver = RTI_QP_SOLVER_IPM;
      res.iterations = w.iter;
      res.prox_iterations = 0;
      res.x.assign(w.z, w.z + n);
      res.lam.assign(w.lam, w.lam + n + m);
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.x.size() == static_cast<size_t>(n)) {
    std::vector<rti_real> work(n + m);
    rti_qp_kkt_residuals(n, m, p.P.data(), p.q.data(), A, p.lb.data(), p.ub.data(),
                         p.l.data(), p.u.data(), res.x.data(), res.lam.data(), work.data(),
                         &res.kkt);
    res.objective = res.kkt.objective + p.objective_constant;
  }
  return res;
}

}  // namespace rtigen::qp
