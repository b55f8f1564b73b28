/* Real-time iteration for a least-squares OCP: multiple shooting, Gauss-Newton, full
 * condensing in O(N^2), a dense warm-started QP. Template: the generated unit defines
 * the sizes and these functions before this text:
 *   rti_int rti_shoot_interval(rti_solver *s, k)    interval k: xend, A, B (0: ok)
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
 * du = (du_0 .. du_{N-1}) has the Hessian blocks H(k,j) = E_k Gam(k,j) (k > j) and
 * H(j,j) = R_j + B_j' P_{j+1} B_j from the cost-to-go P_k = Q_k + A_k' P_{k+1} A_k and
 * E_k = S_k' + B_k' P_{k+1} A_k (ocp_condense.c): O(N nx^3) for the recursion and
 * O(N^2 nx nu (nx + nu)) for Gam and the blocks; the blocks of Gam and M are used as
 * they are made and not stored (a column task keeps one on its stack). The gradient and
 * the constraint rows are affine in dx0; their parts that do not depend on dx0 and the
 * matrices that multiply dx0 are all computed in the preparation phase, so feedback is
 * two matrix-vector products and the QP solve. */

#ifdef _OPENMP
#include <omp.h>
#endif

/* Relative tolerance of a weight's checks: the asymmetry |W_ij - W_ji| it accepts, and
 * the shift of the diagonal (times dim max|W_ij|) under which its Cholesky must succeed:
 * a semidefinite weight passes, rounding included; one with an eigenvalue below minus
 * that shift does not. */
#ifndef RTI_WEIGHT_TOL
#define RTI_WEIGHT_TOL (1000 * RTI_EPS)
#endif

/* Every entry of v within [lo_i, hi_i] (NaN fails): the declared ranges of the
 * parameters and the plausibility ranges of the measurements (the tables before this
 * text). */
static rti_int rti_in_ranges(rti_int n, const rti_real *v, const rti_real *lo,
                             const rti_real *hi)
{
  rti_int i;
  for (i = 0; i < n; ++i)
    if (!(v[i] >= lo[i] && v[i] <= hi[i])) return 0;
  return 1;
}

/* A full weight (dim x dim, column-major, finite, dim <= RTI_WMAX) symmetric within
 * RTI_WEIGHT_TOL and positive semidefinite: the Cholesky factorisation of W + shift I
 * succeeds, shift = dim RTI_WEIGHT_TOL max|W_ij|. 1 if so. */
#define RTI_WMAX (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN)
static rti_int rti_weight_psd(rti_int dim, const rti_real *W)
{
  rti_real L[RTI_WMAX > 0 ? RTI_WMAX * RTI_WMAX : 1], scale = 0, shift;
  rti_int i, j, k;
  for (i = 0; i < dim * dim; ++i) scale = rti_fmax(scale, rti_fabs(W[i]));
  if (scale == 0) return 1;
  for (j = 0; j < dim; ++j)
    for (i = 0; i < j; ++i) {
      rti_real d = W[i + dim * j] - W[j + dim * i];
      if (rti_fabs(d) > RTI_WEIGHT_TOL * scale) return 0;
    }
  shift = dim * RTI_WEIGHT_TOL * scale;
  for (j = 0; j < dim; ++j) { /* the lower triangle, column by column */
    rti_real djj = W[j + dim * j] + shift;
    for (k = 0; k < j; ++k) djj -= L[j + dim * k] * L[j + dim * k];
    if (!(djj > 0)) return 0;
    L[j + dim * j] = sqrt(djj);
    for (i = j + 1; i < dim; ++i) {
      rti_real a = W[i + dim * j];
      for (k = 0; k < j; ++k) a -= L[i + dim * k] * L[j + dim * k];
      L[i + dim * j] = a / L[j + dim * j];
    }
  }
  return 1;
}

/* The QP's layout: L in the Hessian's free half, and Q1 stored or not (the file's
   `qp basis`, RTI_QP_BASIS_STORED). */
#if RTI_QP_BASIS_STORED
#define RTI_QP_INIT rti_qp_init_in_h
#else
#define RTI_QP_INIT rti_qp_init_no_basis
#endif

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
    case RTI_IMPLAUSIBLE_INPUT: return "implausible_input";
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
  for (k = 0; k < (RTI_N + 1) * RTI_NP; ++k) /* 0, or the end of its declared range near it */
    s->p[k] = rti_fmin(rti_fmax(0, rti_p_lo[k % RTI_NPP]), rti_p_hi[k % RTI_NPP]);
  for (k = RTI_N * RTI_NV; k < RTI_NZ; ++k) { /* the terminal slacks */
    s->lbu[k] = 0;
    s->ubu[k] = RTI_INF;
  }
  rti_copy(RTI_NHNP, rti_init_lbhN, s->lbhN);
  rti_copy(RTI_NHNP, rti_init_ubhN, s->ubhN);
  rti_copy(RTI_NYN > 0 ? RTI_NYN : 1, rti_init_yrefN, s->yrefN);
  for (k = 0; k < RTI_NW; ++k) rti_copy(RTI_NY * RTI_NY, rti_init_W, s->W + k * RTI_NY * RTI_NY);
  s->w_diag = rti_is_diagonal(RTI_NY, s->W);
  rti_copy(RTI_NYN > 0 ? RTI_NYN * RTI_NYN : 1, rti_init_WN, s->WN);
  /* the initial guess for the controls: inside their bounds, as close to 0 as allowed */
  for (k = 0; k < RTI_NZ; ++k)
    s->u[k] = rti_fmin(rti_fmax(0, s->lbu[k]), s->ubu[k]);
  s->levenberg = RTI_LEVENBERG;
  s->ls_ready = 0;
  s->qp_factor_status = RTI_QP_NOT_FACTORED;
  s->qp_predict_status = RTI_QP_NOT_FACTORED;
  s->qp_predict_iterations = 0;
  s->threads = s->team = 1;
  /* the QP's Cholesky factor in its Hessian's other half (the condensing and the MHE's
     parts write the column-major upper triangle only, the half the QP reads); its R in
     PME (ocp_rti_struct.h); its basis Q1 in qp_reals, or none (`qp basis implicit`:
     RTI_QP_INIT) */
#if RTI_FREE_X0
  RTI_QP_INIT(&s->qp, RTI_NZQ, RTI_NC, s->qp_reals, s->qp_ints, s->Hm, s->PME);
#else
  RTI_QP_INIT(&s->qp, RTI_NZQ, RTI_NC, s->qp_reals, s->qp_ints, s->Hc, s->PME);
#endif
  s->qp.settings.max_iter = RTI_QP_MAX_ITERATIONS; /* the file's `qp max_iterations` */
  RTI_INTEGRATOR_INIT
  RTI_EXTRA_INIT
  return RTI_SOLVED;
}

rti_int rti_set_threads(rti_solver *s, rti_int threads)
{
  if (threads < 1) return RTI_BAD_ARGUMENT;
  s->threads = s->team = threads;
#ifdef _OPENMP
  s->team = rti_qp_team(threads); /* not on every prepare: omp_get_num_procs reads the
                                     affinity mask by a system call, 1 us here */
#endif
  s->qp.settings.threads = threads;
  return RTI_SOLVED;
}

/* The QP's cap on active-set changes per solve (feedback's, and prepare's with
 * warmstart predicted); what happens when it is hit: the solver header. */
rti_int rti_set_max_qp_iterations(rti_solver *s, rti_int n)
{
  if (n < 1) return RTI_BAD_ARGUMENT;
  s->qp.settings.max_iter = n;
  return RTI_SOLVED;
}

/* Stage k < N: NY values, or every stage's for k == -1; k == N: the terminal reference
 * (NYN values). An entry outside its plausibility (rti_yref_lo/hi, the tables before
 * this text) is refused before it reaches the plan: a step toward an absurd aim drives
 * every stage's controls to their bounds, and that plan is the next linearisation's. */
rti_int rti_set_reference(rti_solver *s, rti_int stage, const rti_real *yref)
{
  rti_int k;
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  if (stage == RTI_N) {
    if (!rti_all_finite(RTI_NYN, yref)) return RTI_NAN_INPUT;
    if (!rti_in_ranges(RTI_NYN, yref, rti_yrefN_lo, rti_yrefN_hi)) return RTI_IMPLAUSIBLE_INPUT;
    rti_copy(RTI_NYN, yref, s->yrefN);
    return RTI_SOLVED;
  }
  if (!rti_all_finite(RTI_NY, yref)) return RTI_NAN_INPUT;
  if (!rti_in_ranges(RTI_NY, yref, rti_yref_lo, rti_yref_hi)) return RTI_IMPLAUSIBLE_INPUT;
  for (k = 0; k < RTI_N; ++k)
    if (stage == -1 || stage == k) rti_copy(RTI_NY, yref, s->yref + k * RTI_NY);
  return RTI_SOLVED;
}

/* The plausibility set_reference checks: stage 0..N-1's (NY values; -1 too), stage N's
 * (NYN). */
rti_int rti_get_reference_range(rti_int stage, rti_real *lo, rti_real *hi)
{
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  rti_copy(stage == RTI_N ? RTI_NYN : RTI_NY, stage == RTI_N ? rti_yrefN_lo : rti_yref_lo, lo);
  rti_copy(stage == RTI_N ? RTI_NYN : RTI_NY, stage == RTI_N ? rti_yrefN_hi : rti_yref_hi, hi);
  return RTI_SOLVED;
}

/* Stage k's weight (NY x NY column-major; k = -1: every stage's), k == N: the terminal
 * weight (NYN x NYN). One stage alone only with a weight per stage (RTI_W_PER_STAGE),
 * else BAD_ARGUMENT. A negative diagonal entry, a full weight that is not symmetric
 * positive semidefinite (rti_weight_psd), or a stage weight without a positive diagonal
 * entry: BAD_ARGUMENT, nothing changed. The weight kept is (W + W')/2. */
rti_int rti_set_weight(rti_solver *s, rti_int stage, const rti_real *W)
{
  const rti_int terminal = stage == RTI_N;
  rti_int n = terminal ? RTI_NYN * RTI_NYN : RTI_NY * RTI_NY, dim = terminal ? RTI_NYN : RTI_NY;
  rti_int diag, i, j, k, positive = 0;
  if (stage < -1 || stage > RTI_N || (!RTI_W_PER_STAGE && stage >= 0 && !terminal))
    return RTI_BAD_ARGUMENT;
  if (!rti_all_finite(n, W)) return RTI_NAN_INPUT;
  /* a weight is positive semidefinite, so no diagonal entry is negative; a stage weight
     of zeros leaves the stage cost nothing to minimise */
  for (i = 0; i < dim; ++i) {
    if (W[i + dim * i] < 0) return RTI_BAD_ARGUMENT;
    positive += W[i + dim * i] > 0;
  }
  if (!terminal && positive == 0) return RTI_BAD_ARGUMENT;
  diag = rti_is_diagonal(dim, W);
  if (!diag && !rti_weight_psd(dim, W)) return RTI_BAD_ARGUMENT;
  /* the MHE's arrival update weighs node 0's residual by the square roots of W's
     diagonal (mhe_phases.c), so its stage weight must be diagonal */
  if (RTI_FREE_X0 && !terminal && !diag) return RTI_BAD_ARGUMENT;
  for (k = terminal ? 0 : RTI_NW - 1; k >= 0; --k) {
    rti_real *dst = terminal ? s->WN : s->W + k * RTI_NY * RTI_NY;
    if (!terminal && stage >= 0 && k != stage) continue;
    for (j = 0; j < dim; ++j)
      for (i = 0; i < dim; ++i) dst[i + dim * j] = (W[i + dim * j] + W[j + dim * i]) / 2;
  }
  if (!terminal) {
    s->ls_ready = 0;
    s->w_diag = 1;
    for (k = 0; k < RTI_NW; ++k)
      s->w_diag = s->w_diag && rti_is_diagonal(RTI_NY, s->W + k * RTI_NY * RTI_NY);
  }
  return RTI_SOLVED;
}

/* Parameters of stage 0..N, or of every stage for stage == -1. A value outside its
 * declared range (rti_p_lo, rti_p_hi), or one that orders a bound given by parameters
 * lower > upper (ocp_perstage.c): BAD_ARGUMENT, nothing changed. */
rti_int rti_set_params(rti_solver *s, rti_int stage, const rti_real *p)
{
  rti_int k;
  if (stage < -1 || stage > RTI_N) return RTI_BAD_ARGUMENT;
  if (RTI_NP == 0) return RTI_SOLVED;
  if (!rti_all_finite(RTI_NP, p)) return RTI_NAN_INPUT;
  if (!rti_in_ranges(RTI_NP, p, rti_p_lo, rti_p_hi)) return RTI_BAD_ARGUMENT;
  if (!rti_param_bounds_ok(s, stage, p)) return RTI_BAD_ARGUMENT;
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

/* The QP's active set moves with the plan (NMPC) or the window (MHE): a bound or row of
 * stage k + 1 becomes the same of stage k, stage 0's leave, and the last stage keeps its
 * own (as it keeps its controls); terminal rows and the MHE's x0 variables (first in its
 * QP, never bounded) stay. Without this the warm start of every constraint that is
 * active along the horizon (an obstacle passing through it) is one stage off. prepare's
 * factorisation rebuilds the factors for this list. */
static void rti_shift_active_set(rti_solver *s)
{
  rti_qp_workspace *w = &s->qp;
  rti_int i, q = 0, nold = w->nact, *act = w->iscr, *side = w->iscr + RTI_NZQ;
  for (i = 0; i < nold; ++i) {
    act[i] = w->act[i];
    side[i] = w->side[i];
  }
  for (i = 0; i < RTI_NZQ + RTI_NC; ++i) w->cstate[i] = 0;
  for (i = 0; i < nold; ++i) {
    rti_int c = act[i], k, t, cand[2];
    if (c < RTI_NZQ - RTI_NZ) { /* MHE: x0 */
      k = -1;
      cand[0] = c;
    } else if (c >= RTI_NZQ - RTI_NSN && c < RTI_NZQ) { /* a terminal slack's bound */
      k = RTI_N;
      cand[0] = c;
    } else if (c < RTI_NZQ) {
      k = (c - (RTI_NZQ - RTI_NZ)) / RTI_NV;
      cand[0] = k > 0 ? c - RTI_NV : -1;
    } else {
      k = RTI_NROW > 0 ? (c - RTI_NZQ) / (RTI_NROW > 0 ? RTI_NROW : 1) : RTI_N;
      cand[0] = k >= RTI_N ? c : k > 0 ? c - RTI_NROW : -1;
    }
    cand[1] = k == RTI_N - 1 ? c : -1;
    for (t = 0; t < 2; ++t)
      if (cand[t] >= 0 && w->cstate[cand[t]] == 0 && q < RTI_NZQ) {
        w->act[q] = cand[t];
        w->side[q] = side[i];
        w->cstate[cand[t]] = 1;
        ++q;
      }
  }
  w->nact = q;
  w->have_z = 0;
}
