/* Real-time iteration for a least-squares OCP: multiple shooting, Gauss-Newton, full
 * condensing in O(N^2), a dense warm-started QP. Template: the generated unit defines
 * the sizes and these functions before this text:
 *   rti_int rti_shoot_all(rti_solver *s)            all intervals: xend, A, B (0: ok)
 *   void rti_stage_res(x, u, p, r, drdx, drdu)       stage residual (NY) and Jacobians
 *   void rti_term_res(x, p, r, drdx)                 terminal residual (NYN)
 *   void rti_path(x, u, p, h, dhdx, dhdu)            path constraints (NH), if any
 *   void rti_term_path(x, p, h, dhdx)                terminal constraints (NHN), if any
 * and the constant tables rti_soft_slack[] (slack index of constraint i or -1),
 * rti_soft_l1[], rti_soft_l2[], rti_backoff[], rti_h_uses_u[] (size RTI_NHP),
 * rti_init_W[], rti_init_WN[], rti_init_lbu[], rti_init_ubu[], rti_init_lbh[],
 * rti_init_ubh[], rti_init_lbhN[], rti_init_ubhN[], rti_init_yref[], rti_init_yrefN[],
 * rti_lin_cost[] (NV, constant linear cost per stage).
 *
 * Condensing. With dx_k = M_k dx0 + sum_{j<k} Gam(k,j) du_j + d_k, the QP in
 * du = (du_0 .. du_{N-1}) has the Hessian built column block by column block with the
 * backward recursion  W = Q_N Gam(N,j);  H(k,j) = S_k' Gam(k,j) + B_k' W,
 * W = Q_k Gam(k,j) + A_k' W  (k = N-1 .. j+1);  H(j,j) = R_j + B_j' W, which costs
 * O(N^2 nx^2 nu). The gradient and the constraint rows are affine in dx0; their parts
 * that do not depend on dx0 and the matrices that multiply dx0 are all computed in the
 * preparation phase, so feedback is two matrix-vector products and the QP solve. */

#ifdef _OPENMP
#include <omp.h>
#endif

/* Index of block Gam(k, j), 0 <= j < k <= N. */
#define RTI_GAM(s, k, j) ((s)->Gam + ((k) * ((k) - 1) / 2 + (j)) * RTI_NX * RTI_NU)

const char *rti_status_string(rti_int status)
{
  switch (status) {
    case RTI_SOLVED: return "solved";
    case RTI_QP_ITERATION_LIMIT: return "qp_iteration_limit";
    case RTI_QP_FAILED: return "qp_failed_kept_previous_plan";
    case RTI_INTEGRATOR_FAILED: return "integrator_failed";
    case RTI_NAN_INPUT: return "nan_input";
    case RTI_BAD_ARGUMENT: return "bad_argument";
    case RTI_NOT_PREPARED: return "not_prepared";
    default: return "unknown";
  }
}

rti_int rti_init(rti_solver *s)
{
  rti_int k;
  unsigned char *bytes = (unsigned char *)s;
  unsigned long b;
  for (b = 0; b < (unsigned long)sizeof(rti_solver); ++b) bytes[b] = 0;
  for (k = 0; k < RTI_N; ++k) {
    rti_copy(RTI_NV, rti_init_lbu, s->lbu + k * RTI_NV);
    rti_copy(RTI_NV, rti_init_ubu, s->ubu + k * RTI_NV);
    rti_copy(RTI_NHP, rti_init_lbh, s->lbh + k * RTI_NHP);
    rti_copy(RTI_NHP, rti_init_ubh, s->ubh + k * RTI_NHP);
    rti_copy(RTI_NY, rti_init_yref, s->yref + k * RTI_NY);
  }
  rti_copy(RTI_NHNP, rti_init_lbhN, s->lbhN);
  rti_copy(RTI_NHNP, rti_init_ubhN, s->ubhN);
  rti_copy(RTI_NYN > 0 ? RTI_NYN : 1, rti_init_yrefN, s->yrefN);
  rti_copy(RTI_NY * RTI_NY, rti_init_W, s->W);
  rti_copy(RTI_NYN > 0 ? RTI_NYN * RTI_NYN : 1, rti_init_WN, s->WN);
  /* the initial guess for the controls: inside their bounds, as close to 0 as allowed */
  for (k = 0; k < RTI_N * RTI_NV; ++k)
    s->u[k] = rti_fmin(rti_fmax(0, s->lbu[k]), s->ubu[k]);
  s->levenberg = RTI_LEVENBERG;
  s->threads = 1;
  rti_qp_init(&s->qp, RTI_NZ, RTI_NC, s->qp_reals, s->qp_ints);
  RTI_INTEGRATOR_INIT
  return RTI_SOLVED;
}

rti_int rti_set_threads(rti_solver *s, rti_int threads)
{
  if (threads < 1) return RTI_BAD_ARGUMENT;
  s->threads = threads;
  return RTI_SOLVED;
}

/* Stage k < N: NY values; k == N: the terminal reference (NYN values). */
rti_int rti_set_reference(rti_solver *s, rti_int stage, const rti_real *yref)
{
  if (stage < 0 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  if (stage == RTI_N) {
    if (!rti_all_finite(RTI_NYN, yref)) return RTI_NAN_INPUT;
    rti_copy(RTI_NYN, yref, s->yrefN);
    return RTI_SOLVED;
  }
  if (!rti_all_finite(RTI_NY, yref)) return RTI_NAN_INPUT;
  rti_copy(RTI_NY, yref, s->yref + stage * RTI_NY);
  return RTI_SOLVED;
}

/* Stage weight (NY x NY column-major) or, for terminal != 0, the terminal weight. */
rti_int rti_set_weight(rti_solver *s, rti_int terminal, const rti_real *W)
{
  rti_int n = terminal ? RTI_NYN * RTI_NYN : RTI_NY * RTI_NY;
  if (!rti_all_finite(n, W)) return RTI_NAN_INPUT;
  rti_copy(n, W, terminal ? s->WN : s->W);
  return RTI_SOLVED;
}

/* Parameters of stage 0..N, or of every stage for stage == -1. */
rti_int rti_set_params(rti_solver *s, rti_int stage, const rti_real *p)
{
  rti_int k;
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  if (RTI_NP == 0) return RTI_SOLVED;
  if (!rti_all_finite(RTI_NP, p)) return RTI_NAN_INPUT;
  for (k = 0; k <= RTI_N; ++k)
    if (stage == -1 || stage == k) rti_copy(RTI_NP, p, s->p + k * RTI_NPP);
  return RTI_SOLVED;
}

/* Bounds of the path constraints of stage 0..N-1 (N: terminal constraints), -1: all. */
rti_int rti_set_constraint_bounds(rti_solver *s, rti_int stage, const rti_real *lo,
                                  const rti_real *hi)
{
  rti_int k, i, n = stage == RTI_N ? RTI_NHN : RTI_NH;
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  for (i = 0; i < n; ++i) {
    if (lo[i] != lo[i] || hi[i] != hi[i]) return RTI_NAN_INPUT;
    if (lo[i] > hi[i]) return RTI_BAD_ARGUMENT;
  }
  if (stage == RTI_N) {
    rti_copy(RTI_NHN, lo, s->lbhN);
    rti_copy(RTI_NHN, hi, s->ubhN);
    return RTI_SOLVED;
  }
  for (k = 0; k < RTI_N; ++k)
    if (stage == -1 || stage == k) {
      rti_copy(RTI_NH, lo, s->lbh + k * RTI_NHP);
      rti_copy(RTI_NH, hi, s->ubh + k * RTI_NHP);
    }
  return RTI_SOLVED;
}

/* Bounds of the model's controls (NU values) on stage k, or every stage for -1. */
rti_int rti_set_control_bounds(rti_solver *s, rti_int stage, const rti_real *lo,
                               const rti_real *hi)
{
  rti_int k, i;
  if (stage < -1 || stage >= RTI_N) return RTI_BAD_ARGUMENT;
  for (i = 0; i < RTI_NU; ++i) {
    if (lo[i] != lo[i] || hi[i] != hi[i]) return RTI_NAN_INPUT;
    if (lo[i] > hi[i]) return RTI_BAD_ARGUMENT;
  }
  for (k = 0; k < RTI_N; ++k)
    if (stage == -1 || stage == k) {
      rti_copy(RTI_NU, lo, s->lbu + k * RTI_NV);
      rti_copy(RTI_NU, hi, s->ubu + k * RTI_NV);
    }
  return RTI_SOLVED;
}

/* Initial guess: state of stage k (0..N), or all stages for k == -1. */
rti_int rti_set_state_guess(rti_solver *s, rti_int stage, const rti_real *x)
{
  rti_int k;
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  if (!rti_all_finite(RTI_NX, x)) return RTI_NAN_INPUT;
  for (k = 0; k <= RTI_N; ++k)
    if (stage == -1 || stage == k) rti_copy(RTI_NX, x, s->x + k * RTI_NX);
  s->prepared = 0;
  return RTI_SOLVED;
}

/* Initial guess: model controls of stage k (0..N-1), or all stages for k == -1. */
rti_int rti_set_control_guess(rti_solver *s, rti_int stage, const rti_real *u)
{
  rti_int k;
  if (stage < -1 || stage >= RTI_N) return RTI_BAD_ARGUMENT;
  if (!rti_all_finite(RTI_NU, u)) return RTI_NAN_INPUT;
  for (k = 0; k < RTI_N; ++k)
    if (stage == -1 || stage == k) rti_copy(RTI_NU, u, s->u + k * RTI_NV);
  s->prepared = 0;
  return RTI_SOLVED;
}

const rti_real *rti_get_state(const rti_solver *s, rti_int stage)
{
  return s->x + (stage < 0 ? 0 : stage > RTI_N ? RTI_N : stage) * RTI_NX;
}

const rti_real *rti_get_control(const rti_solver *s, rti_int stage)
{
  return s->u + (stage < 0 ? 0 : stage >= RTI_N ? RTI_N - 1 : stage) * RTI_NV;
}

/* Everything of one stage that does not need the other stages, after the integration:
 * the Gauss-Newton blocks and the constraint linearisation. Stages run in parallel. */
static rti_int rti_prepare_stage(rti_solver *s, rti_int k)
{
  rti_int i, j;
  const rti_real *x = s->x + k * RTI_NX, *u = s->u + k * RTI_NV, *p = s->p + k * RTI_NPP;
  rti_real *res = s->res + k * (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN);
  rti_real *Jx = s->Jx + k * RTI_NY * RTI_NX, *Ju = s->Ju + k * RTI_NY * RTI_NU;
  rti_real *Q = s->Q + k * RTI_NX * RTI_NX, *S = s->S + k * RTI_NX * RTI_NU;
  rti_real *R = s->R + k * RTI_NU * RTI_NU, *q = s->q + k * RTI_NX, *r = s->r + k * RTI_NU;
  rti_real WJx[RTI_NY * RTI_NX], WJu[RTI_NY * RTI_NU];

  rti_stage_res(x, u, p, res, Jx, Ju);
  for (i = 0; i < RTI_NY; ++i) res[i] -= s->yref[k * RTI_NY + i];
  /* Q = Jx' W Jx, S = Jx' W Ju, R = Ju' W Ju, q = Jx' W res, r = Ju' W res */
  rti_zero(RTI_NY * RTI_NX, WJx);
  rti_gemm_nn(RTI_NY, RTI_NX, RTI_NY, s->W, Jx, 0, WJx);
  rti_zero(RTI_NY * RTI_NU, WJu);
  rti_gemm_nn(RTI_NY, RTI_NU, RTI_NY, s->W, Ju, 0, WJu);
  rti_gemm_tn(RTI_NX, RTI_NX, RTI_NY, Jx, WJx, 0, Q);
  rti_gemm_tn(RTI_NX, RTI_NU, RTI_NY, WJx, Ju, 0, S);
  rti_gemm_tn(RTI_NU, RTI_NU, RTI_NY, Ju, WJu, 0, R);
  rti_zero(RTI_NX, q);
  rti_gemv_t(RTI_NY, RTI_NX, 1, WJx, res, q);
  rti_zero(RTI_NU, r);
  rti_gemv_t(RTI_NY, RTI_NU, 1, WJu, res, r);
#if RTI_NH > 0
  rti_path(x, u, p, s->h + k * RTI_NHP, s->Dx + k * RTI_NHP * RTI_NX,
           s->Du + k * RTI_NHP * RTI_NU);
#endif
  for (i = 0; i < RTI_NX; ++i)
    if (!rti_is_finite(s->xend[k * RTI_NX + i])) return RTI_INTEGRATOR_FAILED;
  for (j = 0; j < RTI_NX * RTI_NX; ++j)
    if (!rti_is_finite(Q[j])) return RTI_INTEGRATOR_FAILED;
  return 0;
}

static void rti_prepare_terminal(rti_solver *s)
{
  rti_int i;
  const rti_real *x = s->x + RTI_N * RTI_NX, *p = s->p + RTI_N * RTI_NPP;
  rti_real *Q = s->Q + RTI_N * RTI_NX * RTI_NX, *q = s->q + RTI_N * RTI_NX;
#if RTI_NYN > 0
  rti_real *res = s->res + RTI_N * (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN);
  rti_real WJ[RTI_NYN * RTI_NX];
  rti_term_res(x, p, res, s->JxN);
  for (i = 0; i < RTI_NYN; ++i) res[i] -= s->yrefN[i];
  rti_zero(RTI_NYN * RTI_NX, WJ);
  rti_gemm_nn(RTI_NYN, RTI_NX, RTI_NYN, s->WN, s->JxN, 0, WJ);
  rti_gemm_tn(RTI_NX, RTI_NX, RTI_NYN, s->JxN, WJ, 0, Q);
  rti_zero(RTI_NX, q);
  rti_gemv_t(RTI_NYN, RTI_NX, 1, WJ, res, q);
#else
  rti_zero(RTI_NX * RTI_NX, Q);
  rti_zero(RTI_NX, q);
  (void)i;
  (void)x;
#endif
#if RTI_NHN > 0
  rti_term_path(x, p, s->hN, s->DxN);
#else
  (void)p;
#endif
}

/* Gam, M, d from the interval sensitivities. */
static void rti_condense_dynamics(rti_solver *s)
{
  rti_int k, j, i;
  rti_zero(RTI_NX * RTI_NX, s->M);
  for (i = 0; i < RTI_NX; ++i) s->M[i + RTI_NX * i] = 1;
  rti_zero(RTI_NX, s->d);
  for (k = 0; k < RTI_N; ++k) {
    const rti_real *Ak = s->A + k * RTI_NX * RTI_NX;
    rti_real *dk1 = s->d + (k + 1) * RTI_NX;
    for (j = 0; j < k; ++j) {
      rti_real *G1 = RTI_GAM(s, k + 1, j);
      rti_zero(RTI_NX * RTI_NU, G1);
      rti_gemm_nn(RTI_NX, RTI_NU, RTI_NX, Ak, RTI_GAM(s, k, j), 0, G1);
    }
    rti_copy(RTI_NX * RTI_NU, s->B + k * RTI_NX * RTI_NU, RTI_GAM(s, k + 1, k));
    rti_zero(RTI_NX * RTI_NX, s->M + (k + 1) * RTI_NX * RTI_NX);
    rti_gemm_nn(RTI_NX, RTI_NX, RTI_NX, Ak, s->M + k * RTI_NX * RTI_NX, 0,
                s->M + (k + 1) * RTI_NX * RTI_NX);
    /* d_{k+1} = A_k d_k + (xend_k - x_{k+1}) */
    for (i = 0; i < RTI_NX; ++i)
      dk1[i] = s->xend[k * RTI_NX + i] - s->x[(k + 1) * RTI_NX + i];
    rti_gemv(RTI_NX, RTI_NX, 1, Ak, s->d + k * RTI_NX, dk1);
  }
}

/* Hc(row block kr, column block kc) += blk (NU x NU), and its transpose. */
static void rti_put_block(rti_solver *s, rti_int kr, rti_int kc, const rti_real *blk)
{
  rti_int i, j;
  for (j = 0; j < RTI_NU; ++j)
    for (i = 0; i < RTI_NU; ++i) {
      rti_int row = kr * RTI_NV + i, col = kc * RTI_NV + j;
      s->Hc[row + RTI_NZ * col] = blk[i + RTI_NU * j];
      s->Hc[col + RTI_NZ * row] = blk[i + RTI_NU * j];
    }
}

static void rti_condense_hessian(rti_solver *s)
{
  rti_int j, k, i;
  rti_real blk[RTI_NU * RTI_NU];
  rti_zero(RTI_NZ * RTI_NZ, s->Hc);
  for (j = 0; j < RTI_N; ++j) {
    /* W = Q_N Gam(N, j) */
    rti_zero(RTI_NX * RTI_NU, s->Wk);
    rti_gemm_nn(RTI_NX, RTI_NU, RTI_NX, s->Q + RTI_N * RTI_NX * RTI_NX, RTI_GAM(s, RTI_N, j), 0,
                s->Wk);
    for (k = RTI_N - 1; k > j; --k) {
      const rti_real *Gkj = RTI_GAM(s, k, j);
      /* H(k, j) = S_k' Gam(k, j) + B_k' W */
      rti_gemm_tn(RTI_NU, RTI_NU, RTI_NX, s->S + k * RTI_NX * RTI_NU, Gkj, 0, blk);
      rti_gemm_tn(RTI_NU, RTI_NU, RTI_NX, s->B + k * RTI_NX * RTI_NU, s->Wk, 1, blk);
      rti_put_block(s, k, j, blk);
      /* W = Q_k Gam(k, j) + A_k' W */
      rti_gemm_tn(RTI_NX, RTI_NU, RTI_NX, s->A + k * RTI_NX * RTI_NX, s->Wk, 0, s->Wk2);
      rti_gemm_nn(RTI_NX, RTI_NU, RTI_NX, s->Q + k * RTI_NX * RTI_NX, Gkj, 1, s->Wk2);
      rti_copy(RTI_NX * RTI_NU, s->Wk2, s->Wk);
    }
    rti_copy(RTI_NU * RTI_NU, s->R + j * RTI_NU * RTI_NU, blk);
    rti_gemm_tn(RTI_NU, RTI_NU, RTI_NX, s->B + j * RTI_NX * RTI_NU, s->Wk, 1, blk);
    rti_put_block(s, j, j, blk);
    /* slacks: diagonal L2 weight */
    for (i = 0; i < RTI_NH; ++i)
      if (rti_soft_slack[i] >= 0) {
        rti_int c = j * RTI_NV + RTI_NU + rti_soft_slack[i];
        s->Hc[c + RTI_NZ * c] += rti_soft_l2[i];
      }
  }
  for (i = 0; i < RTI_NZ; ++i) s->Hc[i + RTI_NZ * i] += s->levenberg;
}

/* g0 and G: backward recursion on lam (offset part) and Lam (dx0 part). */
static void rti_condense_gradient(rti_solver *s)
{
  rti_int k, i;
  const rti_real *QN = s->Q + RTI_N * RTI_NX * RTI_NX;
  /* lam = Q_N d_N + q_N, Lam = Q_N M_N */
  rti_copy(RTI_NX, s->q + RTI_N * RTI_NX, s->lam);
  rti_gemv(RTI_NX, RTI_NX, 1, QN, s->d + RTI_N * RTI_NX, s->lam);
  rti_zero(RTI_NX * RTI_NX, s->Lam);
  rti_gemm_nn(RTI_NX, RTI_NX, RTI_NX, QN, s->M + RTI_N * RTI_NX * RTI_NX, 0, s->Lam);
  for (k = RTI_N - 1; k >= 0; --k) {
    const rti_real *Ak = s->A + k * RTI_NX * RTI_NX, *Bk = s->B + k * RTI_NX * RTI_NU;
    const rti_real *Sk = s->S + k * RTI_NX * RTI_NU, *Qk = s->Q + k * RTI_NX * RTI_NX;
    const rti_real *dk = s->d + k * RTI_NX, *Mk = s->M + k * RTI_NX * RTI_NX;
    rti_real *gk = s->g0 + k * RTI_NV;
    rti_real Gk[RTI_NU * RTI_NX];
    /* g_k = r_k + S_k' d_k + B_k' lam */
    rti_copy(RTI_NU, s->r + k * RTI_NU, gk);
    rti_gemv_t(RTI_NX, RTI_NU, 1, Sk, dk, gk);
    rti_gemv_t(RTI_NX, RTI_NU, 1, Bk, s->lam, gk);
    for (i = 0; i < RTI_NV; ++i) gk[i] += rti_lin_cost[i];
    for (i = 0; i < RTI_NH; ++i)
      if (rti_soft_slack[i] >= 0) {
        rti_int c = RTI_NU + rti_soft_slack[i];
        gk[c] += rti_soft_l2[i] * s->u[k * RTI_NV + c] + rti_soft_l1[i];
      }
    /* G_k = S_k' M_k + B_k' Lam (NU x NX), stored in rows k*NV.. of G (NZ x NX) */
    rti_gemm_tn(RTI_NU, RTI_NX, RTI_NX, Sk, Mk, 0, Gk);
    rti_gemm_tn(RTI_NU, RTI_NX, RTI_NX, Bk, s->Lam, 1, Gk);
    for (i = 0; i < RTI_NX; ++i) {
      rti_int r2;
      for (r2 = 0; r2 < RTI_NV; ++r2)
        s->G[k * RTI_NV + r2 + RTI_NZ * i] = r2 < RTI_NU ? Gk[r2 + RTI_NU * i] : 0;
    }
    /* lam = Q_k d_k + q_k + A_k' lam;  Lam = Q_k M_k + A_k' Lam */
    rti_copy(RTI_NX, s->q + k * RTI_NX, s->lam2);
    rti_gemv(RTI_NX, RTI_NX, 1, Qk, dk, s->lam2);
    rti_gemv_t(RTI_NX, RTI_NX, 1, Ak, s->lam, s->lam2);
    rti_copy(RTI_NX, s->lam2, s->lam);
    rti_gemm_tn(RTI_NX, RTI_NX, RTI_NX, Ak, s->Lam, 0, s->Lam2);
    rti_gemm_nn(RTI_NX, RTI_NX, RTI_NX, Qk, Mk, 1, s->Lam2);
    rti_copy(RTI_NX * RTI_NX, s->Lam2, s->Lam);
  }
}

/* One constraint row of stage k: coefficients Dx Gam(k, j) for j < k, the stage's own
 * Du and slack, offset Dx d_k + h, x0 part Dx M_k. */
static void rti_condense_row(rti_solver *s, rti_int row, rti_int k, const rti_real *Dx,
                             rti_int ldD, const rti_real *Du, rti_int slack_col,
                             rti_real slack_sign, rti_real h, rti_real lo, rti_real hi)
{
  rti_int j, c, i;
  rti_real *a = s->Ac + row * RTI_NZ, off = h;
  for (c = 0; c < RTI_NZ; ++c) a[c] = 0;
  for (j = 0; j < k; ++j) {
    const rti_real *G = RTI_GAM(s, k, j);
    for (c = 0; c < RTI_NU; ++c) {
      rti_real acc = 0;
      for (i = 0; i < RTI_NX; ++i) acc += Dx[ldD * i] * G[i + RTI_NX * c];
      a[j * RTI_NV + c] = acc;
    }
  }
  if (k < RTI_N) {
    if (Du)
      for (c = 0; c < RTI_NU; ++c) a[k * RTI_NV + c] = Du[ldD * c];
    if (slack_col >= 0) {
      a[k * RTI_NV + RTI_NU + slack_col] = slack_sign;
      off += slack_sign * s->u[k * RTI_NV + RTI_NU + slack_col];
    }
  }
  for (i = 0; i < RTI_NX; ++i) {
    rti_real acc = 0;
    rti_int l;
    off += Dx[ldD * i] * s->d[k * RTI_NX + i];
    for (l = 0; l < RTI_NX; ++l) acc += Dx[ldD * l] * s->M[k * RTI_NX * RTI_NX + l + RTI_NX * i];
    s->AX0[row * RTI_NX + i] = acc;
  }
  s->lbA0[row] = lo <= -RTI_INF ? -RTI_INF : lo - off;
  s->ubA0[row] = hi >= RTI_INF ? RTI_INF : hi - off;
}

static void rti_condense_constraints(rti_solver *s)
{
  rti_int k, i, row = 0;
  for (k = 0; k < RTI_N; ++k) {
    for (i = 0; i < RTI_NH; ++i) {
      const rti_real *Dx = s->Dx + k * RTI_NHP * RTI_NX + i;
      const rti_real *Du = s->Du + k * RTI_NHP * RTI_NU + i;
      rti_real h = s->h[k * RTI_NHP + i];
      rti_real lo = s->lbh[k * RTI_NHP + i], hi = s->ubh[k * RTI_NHP + i];
      if (rti_soft_slack[i] >= 0) {
        rti_real b = rti_backoff[i];
        rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, rti_soft_slack[i], 1, h,
                         lo <= -RTI_INF ? -RTI_INF : lo + b, RTI_INF);
        rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, rti_soft_slack[i], -1, h, -RTI_INF,
                         hi >= RTI_INF ? RTI_INF : hi - b);
      } else if (k == 0 && !rti_h_uses_u[i]) {
        /* a hard constraint on the fixed initial state: nothing to decide */
        rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, -1, 0, h, -RTI_INF, RTI_INF);
      } else {
        rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, -1, 0, h, lo, hi);
      }
    }
  }
  for (i = 0; i < RTI_NHN; ++i)
    rti_condense_row(s, row++, RTI_N, s->DxN + i, RTI_NHNP, 0, -1, 0, s->hN[i], s->lbhN[i],
                     s->ubhN[i]);
  (void)row;
}

rti_int rti_prepare(rti_solver *s)
{
  rti_int k, failed = 0, i;
  s->prepared = 0;
  if (rti_shoot_all(s) != 0) return s->status = RTI_INTEGRATOR_FAILED;
#ifdef _OPENMP
#pragma omp parallel for num_threads(s->threads) schedule(static) reduction(| : failed)
#endif
  for (k = 0; k < RTI_N; ++k)
    if (rti_prepare_stage(s, k) != 0) failed |= 1;
  if (failed) return s->status = RTI_INTEGRATOR_FAILED;
  rti_prepare_terminal(s);
  rti_condense_dynamics(s);
  rti_condense_hessian(s);
  rti_condense_gradient(s);
  rti_condense_constraints(s);
  for (k = 0; k < RTI_N; ++k)
    for (i = 0; i < RTI_NV; ++i) {
      rti_int c = k * RTI_NV + i;
      s->lbz[c] = s->lbu[c] <= -RTI_INF ? -RTI_INF : s->lbu[c] - s->u[c];
      s->ubz[c] = s->ubu[c] >= RTI_INF ? RTI_INF : s->ubu[c] - s->u[c];
    }
  k = rti_qp_factor(&s->qp, s->Hc, s->Ac);
  if (k != RTI_QP_SOLVED) {
    s->qp_status = k;
    return s->status = RTI_QP_FAILED;
  }
  s->prepared = 1;
  return s->status = RTI_SOLVED;
}

/* The feedback phase: embed x0, solve the QP, take the step, return u0. */
rti_int rti_feedback(rti_solver *s, const rti_real *x0, rti_real *u0)
{
  rti_int i, k, qs;
  if (!rti_all_finite(RTI_NX, x0)) return RTI_NAN_INPUT;
  if (!s->prepared) return RTI_NOT_PREPARED;
  for (i = 0; i < RTI_NX; ++i) s->dx0[i] = x0[i] - s->x[i];
  rti_copy(RTI_NZ, s->g0, s->g);
  rti_gemv(RTI_NZ, RTI_NX, 1, s->G, s->dx0, s->g);
  for (i = 0; i < RTI_NC; ++i) {
    rti_real acc = 0;
    rti_int l;
    for (l = 0; l < RTI_NX; ++l) acc += s->AX0[i * RTI_NX + l] * s->dx0[l];
    s->lbA[i] = s->lbA0[i] <= -RTI_INF ? -RTI_INF : s->lbA0[i] - acc;
    s->ubA[i] = s->ubA0[i] >= RTI_INF ? RTI_INF : s->ubA0[i] - acc;
  }
  qs = rti_qp_solve(&s->qp, s->g, s->lbz, s->ubz, s->lbA, s->ubA);
  s->qp_status = qs;
  s->qp_iterations = s->qp.iter;
  s->prepared = 0;
  if (qs != RTI_QP_SOLVED && qs != RTI_QP_MAX_ITER) {
    /* keep the plan: u0 is the current linearisation point (the shifted previous
       solution); the solver state stays consistent for the next prepare */
    rti_copy(RTI_NU, s->u, u0);
    return s->status = RTI_QP_FAILED;
  }
  /* full step: controls, then states by the linearised dynamics */
  for (i = 0; i < RTI_NZ; ++i) s->u[i] += s->qp.z[i];
  {
    rti_real dx[RTI_NX], dxn[RTI_NX];
    rti_copy(RTI_NX, s->dx0, dx);
    rti_copy(RTI_NX, x0, s->x);
    for (k = 0; k < RTI_N; ++k) {
      for (i = 0; i < RTI_NX; ++i)
        dxn[i] = s->xend[k * RTI_NX + i] - s->x[(k + 1) * RTI_NX + i];
      rti_gemv(RTI_NX, RTI_NX, 1, s->A + k * RTI_NX * RTI_NX, dx, dxn);
      rti_gemv(RTI_NX, RTI_NU, 1, s->B + k * RTI_NX * RTI_NU, s->qp.z + k * RTI_NV, dxn);
      for (i = 0; i < RTI_NX; ++i) s->x[(k + 1) * RTI_NX + i] += dxn[i];
      rti_copy(RTI_NX, dxn, dx);
    }
  }
  rti_copy(RTI_NU, s->u, u0);
  return s->status = qs == RTI_QP_SOLVED ? RTI_SOLVED : RTI_QP_ITERATION_LIMIT;
}

/* Moves the plan one interval ahead: the warm start for the next sample. */
rti_int rti_shift(rti_solver *s)
{
  rti_int k;
  for (k = 0; k < RTI_N; ++k) rti_copy(RTI_NX, s->x + (k + 1) * RTI_NX, s->x + k * RTI_NX);
  for (k = 0; k + 1 < RTI_N; ++k) rti_copy(RTI_NV, s->u + (k + 1) * RTI_NV, s->u + k * RTI_NV);
  RTI_INTEGRATOR_SHIFT
  return RTI_SOLVED;
}
