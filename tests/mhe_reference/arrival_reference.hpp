#pragma once
#include <Eigen/Dense>
#include <cmath>

// The arrival-cost update of one shift, computed independently: stack the prior, node 0's
// weighted residual and the process-noise rows at the preparation point (VEHICLE.md
// "MHE"), eliminate x_0, u_0 by least squares (pseudo-inverse: rank deficiency allowed),
// leaving |Q (M3 x_1 + c)|^2 = information M3' Q M3 and prior xbar+.
namespace mheref {
// held: the controls from this index on (the Huber split variables) are held at their
// preparation values instead of being eliminated.
template <int NX, int NY, int NV, class Sol>
void arrival_ref(const Sol& s, Eigen::MatrixXd& info, Eigen::VectorXd& xb, int held = NV) {
  const int m = 2 * NX + NY, n = 2 * NX + NV;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(m);
  Eigen::Map<const Eigen::MatrixXd> Pa(s.Pa, NX, NX), Jx(s.Jx, NY, NX), Ju(s.Ju, NY, NV), A(s.A, NX, NX), B(s.B, NX, NV);
  Eigen::Map<const Eigen::VectorXd> xl(s.x0_lin, NX), ul(s.u0_lin, NV), xbar(s.xbar, NX), xend(s.xend, NX);
  Eigen::VectorXd res(NY), yref(NY);
  for (int i = 0; i < NY; ++i) { res[i] = s.res[i]; yref[i] = s.yref[i]; }
  // residual r(x,u) - yref ~ res + Jx (x - xl) + Ju (u - ul)
  M.block(0, 0, NX, NX) = Pa; c.head(NX) = -Pa * xbar;
  for (int i = 0; i < NY; ++i) {
    double v = std::sqrt(s.W[i + NY * i]);
    M.block(NX + i, 0, 1, NX) = v * Jx.row(i);
    M.block(NX + i, NX, 1, held) = v * Ju.row(i).head(held);
    c[NX + i] = v * (res[i] - Jx.row(i).dot(xl) - Ju.row(i).head(held).dot(ul.head(held)));
  }
  for (int i = 0; i < NX; ++i) {
    double w = s.Wproc[i];
    M.block(NX + NY + i, 0, 1, NX) = -w * A.row(i);
    M.block(NX + NY + i, NX, 1, NV) = -w * B.row(i);
    M(NX + NY + i, NX + NV + i) = w;
    c[NX + NY + i] = -w * (xend[i] - A.row(i).dot(xl) - B.row(i).dot(ul));
  }
  Eigen::MatrixXd M12 = M.leftCols(NX + NV), M3 = M.rightCols(NX);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(M12);
  Eigen::MatrixXd P = M12 * cod.pseudoInverse();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(m, m) - P;
  info = M3.transpose() * Q * M3;
  // marginal: |Q (M3 x1 + c)|^2 -> x1 = -(M3'QM3)^-1 M3'Q c
  xb = -info.ldlt().solve(M3.transpose() * Q * c);
}
}  // namespace mheref
