#include "ocp/riccati.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "diagnostics/error.hpp"
#include "symbolic/derivative.hpp"
#include "symbolic/interpreter.hpp"

namespace rtigen::ocp {

namespace {

using Mat = Eigen::MatrixXd;

std::vector<double> values(const model::Model& m, const std::vector<double>& x,
                           const std::vector<double>& u, const std::vector<double>& p) {
  std::vector<double> v(m.graph->num_variables(), 0.0);
  for (int i = 0; i < m.nx(); ++i) v[m.graph->node(m.states[i].var).ivalue] = x.at(i);
  for (int i = 0; i < m.nu(); ++i) v[m.graph->node(m.controls[i].var).ivalue] = u.at(i);
  for (int i = 0; i < m.np(); ++i) v[m.graph->node(m.params[i].var).ivalue] = p.at(i);
  return v;
}

Mat to_mat(const std::vector<double>& v, int rows, int cols) {
  return Eigen::Map<const Mat>(v.data(), rows, cols);
}

std::vector<double> to_vec(const Mat& m) { return std::vector<double>(m.data(), m.data() + m.size()); }

}  // namespace

void discretise(const model::Model& m, const std::vector<double>& x0, const std::vector<double>& u,
                const std::vector<double>& p, double h, int substeps, std::vector<double>& x_next,
                std::vector<double>& A, std::vector<double>& B) {
  const int nx = m.nx(), nu = m.nu();
  std::vector<sym::Expr> xu = m.x_vars();
  for (sym::Expr e : m.u_vars()) xu.push_back(e);
  sym::SparseExprMatrix J = sym::jacobian(*m.graph, m.xdot, xu);
  std::vector<sym::Expr> outs = m.xdot;
  std::vector<sym::Expr> dense = J.dense_column_major(*m.graph);
  outs.insert(outs.end(), dense.begin(), dense.end());
  // z = [x, Phi (nx x nx), Gam (nx x nu)],  z' = [f, fx Phi, fx Gam + fu]
  auto rhs = [&](const Eigen::VectorXd& z) {
    std::vector<double> xs(z.data(), z.data() + nx);
    std::vector<double> ev = sym::evaluate<double>(*m.graph, outs, values(m, xs, u, p));
    Eigen::VectorXd dz(z.size());
    Mat fx = Eigen::Map<const Mat>(ev.data() + nx, nx, nx);
    Mat fu = Eigen::Map<const Mat>(ev.data() + nx + nx * nx, nx, nu);
    Mat Phi = Eigen::Map<const Mat>(z.data() + nx, nx, nx);
    Mat Gam = Eigen::Map<const Mat>(z.data() + nx + nx * nx, nx, nu);
    for (int i = 0; i < nx; ++i) dz[i] = ev[i];
    Mat dPhi = fx * Phi, dGam = fx * Gam + fu;
    dz.segment(nx, nx * nx) = Eigen::Map<Eigen::VectorXd>(dPhi.data(), nx * nx);
    dz.segment(nx + nx * nx, nx * nu) = Eigen::Map<Eigen::VectorXd>(dGam.data(), nx * nu);
    return dz;
  };
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nx + nx * nx + nx * nu);
  for (int i = 0; i < nx; ++i) {
    z[i] = x0.at(i);
    z[nx + i + nx * i] = 1.0;
  }
  const double dt = h / substeps;
  for (int s = 0; s < substeps; ++s) {
    Eigen::VectorXd k1 = rhs(z), k2 = rhs(z + 0.5 * dt * k1), k3 = rhs(z + 0.5 * dt * k2),
                    k4 = rhs(z + dt * k3);
    z += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  x_next.assign(z.data(), z.data() + nx);
  A.assign(z.data() + nx, z.data() + nx + nx * nx);
  B.assign(z.data() + nx + nx * nx, z.data() + z.size());
}

RiccatiResult terminal_weight_from_riccati(const Problem& P) {
  const model::Model& m = *P.model;
  const int nx = m.nx(), nu = m.nu();
  const diag::SourceLoc loc = P.terminal ? P.terminal->loc : P.loc;
  std::vector<double> xs(nx, 0.0), us(nu, 0.0), ps(m.np(), 0.0);
  if (P.riccati_at) {
    xs = P.riccati_at->x;
    us = P.riccati_at->u;
    if (!P.riccati_at->p.empty()) ps = P.riccati_at->p;
  }
  if (static_cast<int>(xs.size()) != nx || static_cast<int>(us.size()) != nu ||
      static_cast<int>(ps.size()) != m.np())
    throw diag::Error(P.riccati_at ? P.riccati_at->loc : loc,
                     "the Riccati linearisation point needs " + std::to_string(nx) + " states, " +
                         std::to_string(nu) + " controls and " + std::to_string(m.np()) +
                         " parameters");
  RiccatiResult r;
  std::vector<double> xn;
  discretise(m, xs, us, ps, P.horizon / P.N, 200, xn, r.A, r.B);
  Mat A = to_mat(r.A, nx, nx), B = to_mat(r.B, nx, nu);

  // Stage cost at the point: residual Jacobians through the weight.
  std::vector<sym::Expr> xu = m.x_vars();
  for (sym::Expr e : m.u_vars()) xu.push_back(e);
  const int ny = static_cast<int>(P.stage.residual.size());
  sym::SparseExprMatrix J = sym::jacobian(*m.graph, P.stage.residual, xu);
  std::vector<double> jv = sym::evaluate<double>(*m.graph, J.dense_column_major(*m.graph), values(m, xs, us, ps));
  Mat Jxu = to_mat(jv, ny, nx + nu);
  Mat W(ny, ny);
  W.setZero();
  if (P.stage.kind == WeightKind::Diagonal)
    for (int i = 0; i < ny; ++i) W(i, i) = P.stage.weight.at(i);
  else
    W = to_mat(P.stage.weight, ny, ny);
  Mat H = Jxu.transpose() * W * Jxu;
  Mat Q = H.topLeftCorner(nx, nx), S = H.topRightCorner(nx, nu), R = H.bottomRightCorner(nu, nu);

  Mat Pm = Q;
  double change = 0;
  const int kMaxIter = 200000;
  int it = 0;
  for (; it < kMaxIter; ++it) {
    Mat BtP = B.transpose() * Pm;
    Mat K = (R + BtP * B).ldlt().solve(BtP * A + S.transpose());
    Mat Pn = Q + A.transpose() * Pm * A - (A.transpose() * Pm * B + S) * K;
    Pn = 0.5 * (Pn + Pn.transpose());
    change = (Pn - Pm).cwiseAbs().maxCoeff();
    Pm = Pn;
    if (!std::isfinite(change)) break;
    if (change <= 1e-11 * (1.0 + Pm.cwiseAbs().maxCoeff())) break;
  }
  if (!std::isfinite(change) || it == kMaxIter)
    throw diag::Error(loc, "the discrete algebraic Riccati equation did not converge at the stated "
                          "point (is the linearisation stabilisable and its unstable modes weighted?)");
  r.iterations = it + 1;
  r.P = to_vec(Pm);

  // Map P to the terminal residual's space.
  const int nyn = static_cast<int>(P.terminal->residual.size());
  sym::SparseExprMatrix C = sym::jacobian(*m.graph, P.terminal->residual, m.x_vars());
  std::vector<double> cv = sym::evaluate<double>(*m.graph, C.dense_column_major(*m.graph), values(m, xs, us, ps));
  Mat Cm = to_mat(cv, nyn, nx);
  Mat Cp = Cm.completeOrthogonalDecomposition().pseudoInverse();  // nx x nyn
  Mat WN = Cp.transpose() * Pm * Cp;
  WN = 0.5 * (WN + WN.transpose());
  r.residual = (Cm.transpose() * WN * Cm - Pm).cwiseAbs().maxCoeff();
  r.WN = to_vec(WN);
  return r;
}

}  // namespace rtigen::ocp
