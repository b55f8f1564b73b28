/* Linearisation and condensing shared by the NMPC (ocp_rti.c) and MHE (mhe_rti.c)
 * templates: the stage Gauss-Newton blocks, the terminal cost, and the condensed
 * Hessian, gradient and constraint rows in the controls, with the parts that depend on
 * the initial state kept apart (G, P_0, AX0), so NMPC embeds x0 at feedback and MHE
 * keeps it as a variable. See ocp_rti.c for the recursions. Template: pasted after
 * rti_linalg.c and the products rti_mul_xux, _xxx, _uxx, _uux (emit/product_kernels.cpp:
 * register-tiled for this solver's NX and NU; "uxx" is NU x NX times NX x NX). */

/* Q = Jx' W Jx, S = Jx' W Ju, R = Ju' W Ju for a diagonal W, given WJx = W Jx and
 * WJu = W Ju: residual row by row, each adding the products of its nonzeros (an
 * output usually depends on a few states). Every entry sums its terms in increasing
 * row order, as the products Jx' (W Jx) etc. do, which only add zeros besides. */
static void rti_gauss_newton_by_rows(const rti_real *Jx, const rti_real *Ju, const rti_real *WJx,
                                     const rti_real *WJu, rti_real *Q, rti_real *S, rti_real *R)
{
  rti_int i, p, q, nx, nu, ix[RTI_NX], iu[RTI_NU];
  rti_zero(RTI_NX * RTI_NX, Q);
  rti_zero(RTI_NX * RTI_NU, S);
  rti_zero(RTI_NU * RTI_NU, R);
  for (i = 0; i < RTI_NY; ++i) {
    const rti_real *jx = Jx + i, *ju = Ju + i, *wjx = WJx + i, *wju = WJu + i; /* stride NY */
    nx = nu = 0;
    for (p = 0; p < RTI_NX; ++p)
      if (jx[RTI_NY * p] != 0) ix[nx++] = p;
    for (p = 0; p < RTI_NU; ++p)
      if (ju[RTI_NY * p] != 0) iu[nu++] = p;
    for (q = 0; q < nx; ++q)
      for (p = 0; p < nx; ++p) Q[ix[p] + RTI_NX * ix[q]] += jx[RTI_NY * ix[p]] * wjx[RTI_NY * ix[q]];
    for (q = 0; q < nu; ++q)
      for (p = 0; p < nx; ++p) S[ix[p] + RTI_NX * iu[q]] += wjx[RTI_NY * ix[p]] * ju[RTI_NY * iu[q]];
    for (q = 0; q < nu; ++q)
      for (p = 0; p < nu; ++p) R[iu[p] + RTI_NU * iu[q]] += ju[RTI_NY * iu[p]] * wju[RTI_NY * iu[q]];
  }
}

/* The Gauss-Newton blocks of stage k from the residual's Jacobians: WJx = W Jx, WJu =
 * W Ju, Q = Jx' W Jx, S = Jx' W Ju, R = Ju' W Ju, W stage k's weight. */
static void rti_gauss_newton_blocks(const rti_solver *s, rti_int k, const rti_real *Jx,
                                    const rti_real *Ju, rti_real *WJx, rti_real *WJu, rti_real *Q,
                                    rti_real *S, rti_real *R)
{
  rti_real JT[RTI_NY * (RTI_NX > RTI_NU ? RTI_NX : RTI_NU)];
  if (s->w_diag) { /* as an estimator's weights usually are: W scales the rows, and the
                      Jacobians' zeros are left out (the MHE's 24 x 16 and 24 x 9 have
                      51 and 11 nonzeros) */
    rti_scale_rows(RTI_NY, RTI_NX, RTI_STAGE_W(s, k), Jx, WJx);
    rti_scale_rows(RTI_NY, RTI_NU, RTI_STAGE_W(s, k), Ju, WJu);
    rti_gauss_newton_by_rows(Jx, Ju, WJx, WJu, Q, S, R);
    return;
  }
  rti_gemm_nn(RTI_NY, RTI_NX, RTI_NY, RTI_STAGE_W(s, k), Jx, 0, WJx);
  rti_gemm_nn(RTI_NY, RTI_NU, RTI_NY, RTI_STAGE_W(s, k), Ju, 0, WJu);
  /* the products with a transpose as rti_gemm_nn of the transposed factor, which skips
     the zeros of the other (Ju's) */
  rti_transpose(RTI_NY, RTI_NX, Jx, JT);
  rti_gemm_nn(RTI_NX, RTI_NX, RTI_NY, JT, WJx, 0, Q);
  rti_transpose(RTI_NY, RTI_NX, WJx, JT);
  rti_gemm_nn(RTI_NX, RTI_NU, RTI_NY, JT, Ju, 0, S);
  rti_transpose(RTI_NY, RTI_NU, Ju, JT);
  rti_gemm_nn(RTI_NU, RTI_NU, RTI_NY, JT, WJu, 0, R);
}

#if RTI_LS_CONST
/* An affine stage residual (RTI_LS_CONST): its Jacobians are the same at every point and
 * stage, so the blocks Q, S, R, the same for every stage (RTI_QK, RTI_SK, RTI_RK give
 * every stage the one), and W Jx, W Ju are computed once per weight (set_weight clears
 * ls_ready) instead of once per stage and sample. */
static void rti_prepare_linear_ls(rti_solver *s)
{
  rti_real res[RTI_NY];
  rti_stage_res(s->x, s->u, s->p, res, s->Jx, s->Ju);
  rti_gauss_newton_blocks(s, 0, s->Jx, s->Ju, s->WJx, s->WJu, s->Q, s->S, s->R);
  s->ls_ready = 1;
}
#endif

/* Everything of one stage that does not need the other stages, after the integration:
 * the Gauss-Newton blocks and the constraint linearisation. Stages run in parallel;
 * the residual's Jacobians of a stage k > 0 are used here only, in the calling
 * thread's pair of s->Jx, s->Ju (its slot). */
static rti_int rti_prepare_stage(rti_solver *s, rti_int k, rti_int slot)
{
  rti_int i, j;
  const rti_real *x = s->x + k * RTI_NX, *u = s->u + k * RTI_NV, *p = s->p + k * RTI_NPP;
  const rti_int pair = k == 0 ? 0 : 1 + slot;
  rti_real *res = s->res + k * (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN);
  rti_real *Jx = s->Jx + pair * RTI_NY * RTI_NX, *Ju = s->Ju + pair * RTI_NY * RTI_NU;
  rti_real *q = s->q + k * RTI_NX, *r = s->r + k * RTI_NU;
#if RTI_LS_CONST
  const rti_real *WJx = s->WJx, *WJu = s->WJu;
#else
  rti_real WJx[RTI_NY * RTI_NX], WJu[RTI_NY * RTI_NU];
#endif

  rti_stage_res(x, u, p, res, Jx, Ju);
  for (i = 0; i < RTI_NY; ++i) res[i] -= s->yref[k * RTI_NY + i];
#if !RTI_LS_CONST
  rti_gauss_newton_blocks(s, k, Jx, Ju, WJx, WJu, RTI_QK(s, k), RTI_SK(s, k), RTI_RK(s, k));
#endif
  /* q = Jx' W res, r = Ju' W res */
  rti_zero(RTI_NX, q);
  rti_gemv_t(RTI_NY, RTI_NX, 1, WJx, res, q);
  rti_zero(RTI_NU, r);
  rti_gemv_t(RTI_NY, RTI_NU, 1, WJu, res, r);
  rti_add_stage_cost(x, u, p, q, r, RTI_QK(s, k), RTI_SK(s, k), RTI_RK(s, k)); /* ocp_costs.c;
                                       adds to the blocks only where RTI_LS_CONST is 0 */
#if RTI_NH > 0
  rti_path(x, u, p, s->h + k * RTI_NHP, s->Dx + k * RTI_NHP * RTI_NX,
           s->Du + k * RTI_NHP * RTI_NU);
#endif
  for (i = 0; i < RTI_NX; ++i)
    if (!rti_is_finite(s->xend[k * RTI_NX + i])) return RTI_INTEGRATOR_FAILED;
  for (j = 0; j < RTI_NX; ++j) /* a NaN residual or Jacobian shows in q or Q */
    if (!rti_is_finite(q[j])) return RTI_INTEGRATOR_FAILED;
#if !RTI_LS_CONST
  for (j = 0; j < RTI_NX * RTI_NX; ++j)
    if (!rti_is_finite(RTI_QK(s, k)[j])) return RTI_INTEGRATOR_FAILED;
#endif
  return 0;
}

static void rti_prepare_terminal(rti_solver *s)
{
  rti_int i;
  const rti_real *x = s->x + RTI_N * RTI_NX, *p = s->p + RTI_N * RTI_NPP;
  rti_real *Q = RTI_QK(s, RTI_N), *q = s->q + RTI_N * RTI_NX;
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
  rti_add_term_cost(x, p, q, Q); /* ocp_costs.c */
#if RTI_NHN > 0
  rti_term_path(x, p, s->hN, s->DxN);
#else
  (void)p;
#endif
}

/* The counters and flags the tasks of rti_linearise_and_condense wait on: an interval
 * failed; intervals shot and stage costs done (one per stage); stages of the cost-to-go
 * (N + 1 when done), the gap response d, the column tasks of Gam and the x0 column
 * task, the Hessian rows, the tasks before the Hessian task, the stage rows and the
 * Hessian task, the Hessian task's factor begun, the row tasks and the gradient; round
 * 2's next task.
 * Each group on cache lines of its own (the pads, RTI_CLAIM_STRIDE ints each, with
 * OpenMP only: the struct is on the stack): one thread spins on a counter while the
 * other counts another, takes its next task or reads `failed` before each task, and on
 * a shared line each of those accesses would first take the line back from the
 * spinner. */
#ifdef _OPENMP
#define RTI_LINE_PAD(name) rti_int name[RTI_CLAIM_STRIDE];
#else
#define RTI_LINE_PAD(name)
#endif
typedef struct {
  RTI_LINE_PAD(pad0)
  rti_int failed; /* read before every task, written only on a failure */
  RTI_LINE_PAD(pad1)
  rti_int next; /* round 2's next task to hand out */
  RTI_LINE_PAD(pad2)
  rti_int shot[RTI_N];
  RTI_LINE_PAD(pad3)
  rti_int progress;
  RTI_LINE_PAD(pad4)
  rti_int staged[RTI_N];
  RTI_LINE_PAD(pad5)
  rti_int response, columns, x0col;
  RTI_LINE_PAD(pad6)
  rti_int blocks;
  RTI_LINE_PAD(pad7)
  rti_int done;
  RTI_LINE_PAD(pad8)
  rti_int built, opened, ready;
  RTI_LINE_PAD(pad9)
} rti_rounds;

/* How they are counted and read: a task counts itself after its writes (seq_cst: a
 * flush, and an order tsan sees); a waiting task spins until the count reaches n;
 * rti_seen reads a flag another thread may set. */
static void rti_count_one(rti_int *count)
{
#ifdef _OPENMP
#pragma omp atomic seq_cst
#endif
  ++*count;
}

static rti_int rti_seen(rti_int *flag)
{
  rti_int seen;
#ifdef _OPENMP
#pragma omp atomic read seq_cst
#endif
  seen = *flag;
  return seen;
}

/* Round 2's next task: its index, counted on. */
static rti_int rti_take_next(rti_int *next)
{
  rti_int t;
#ifdef _OPENMP
#pragma omp atomic capture seq_cst
#endif
  t = (*next)++;
  return t;
}

static void rti_wait_for(rti_int *count, rti_int n)
{
  while (rti_seen(count) < n) {
    RTI_SPIN_PAUSE();
  }
}

/* The gap response: d_0 = 0, d_{k+1} = A_k d_k + (xend_k - x_{k+1}). */
static void rti_condense_free_response(rti_solver *s)
{
  rti_int k, i;
  rti_zero(RTI_NX, s->d);
  for (k = 0; k < RTI_N; ++k) {
    const rti_real *Ak = s->A + k * RTI_NX * RTI_NX;
    rti_real *dk1 = s->d + (k + 1) * RTI_NX;
    for (i = 0; i < RTI_NX; ++i)
      dk1[i] = s->xend[k * RTI_NX + i] - s->x[(k + 1) * RTI_NX + i];
    rti_gemv(RTI_NX, RTI_NX, 1, Ak, s->d + k * RTI_NX, dk1);
  }
}

/* The controls' part of the diagonal block k of Hc (NU x NU, symmetric). */
static void rti_put_diagonal_block(rti_solver *s, rti_int k, const rti_real *blk)
{
  rti_int i, j;
  for (j = 0; j < RTI_NU; ++j)
    for (i = 0; i < RTI_NU; ++i)
      RTI_HC(s)[k * RTI_NV + i + RTI_HC_LD * (k * RTI_NV + j)] = blk[i + RTI_NU * j];
}

/* The cost-to-go P_k = Q_k + A_k' P_{k+1} A_k (P_N = Q_N) turns the backward recursion
 * of the column blocks (W = Q_k Gam(k, j) + A_k' W) into W = P_k Gam(k, j), so with
 * E_k = S_k' + B_k' P_{k+1} A_k (NU x NX, kept for the gradient) the blocks are
 * H(k, j) = E_k Gam(k, j) for k > j and H(j, j) = R_j + B_j' P_{j+1} B_j: O(N nx^3) for
 * the P_k (this recursion, serial: only the P_k, into RTI_P) and O(N nx^2 nu) for E_k
 * and H(k, k) (rti_condense_stage_cost, a task per stage once P_{k+1} is there) and
 * O(N^2 nx nu^2) for the blocks (the column tasks, in parallel, each with Gam's
 * blocks as it makes them: rti_condense_column). Stage k once interval k is
 * shot (shot[k]), unless an interval failed; counts progress once for P_N and once per
 * P_k: N + 1 counts in all, P_0 = Lambda_0 (RTI_P) the last. */
static void rti_condense_cost_to_go(rti_solver *s, rti_rounds *r)
{
  rti_int k;
  rti_real PA[RTI_NX * RTI_NX], T[RTI_NX * RTI_NX];
  rti_copy(RTI_NX * RTI_NX, RTI_QK(s, RTI_N), RTI_P(s) + RTI_N * RTI_NX * RTI_NX);
  rti_count_one(&r->progress);
  for (k = RTI_N - 1; k >= 0; --k) {
    const rti_real *Ak = s->A + k * RTI_NX * RTI_NX, *P = RTI_P(s) + (k + 1) * RTI_NX * RTI_NX;
    rti_real *Pk = RTI_P(s) + k * RTI_NX * RTI_NX;
    rti_wait_for(r->shot + k, 1); /* interval k's blocks */
    if (rti_seen(&r->failed)) break;
    /* P_k = Q_k + A_k' (P_{k+1} A_k) */
    rti_mul_xxx(P, Ak, 0, PA);
    rti_copy(RTI_NX * RTI_NX, RTI_QK(s, k), Pk);
    rti_transpose(RTI_NX, RTI_NX, Ak, T);
    rti_mul_xxx(T, PA, 1, Pk);
    rti_count_one(&r->progress);
  }
  for (; k >= 0; --k) rti_count_one(&r->progress); /* the stages left after a failure */
}

/* E_k = S_k' + B_k' P_{k+1} A_k and the controls' part of H(k, k) = R_k + B_k' P_{k+1}
 * B_k (see rti_condense_cost_to_go), once P_{k+1} is there. Stages independent. */
static void rti_condense_stage_cost(rti_solver *s, rti_int k)
{
  rti_int i, j;
  rti_real blk[RTI_NU * RTI_NU], BP[RTI_NU * RTI_NX], T[RTI_NX * RTI_NU];
  const rti_real *Ak = s->A + k * RTI_NX * RTI_NX, *Bk = s->B + k * RTI_NX * RTI_NU;
  const rti_real *Sk = RTI_SK(s, k), *P = RTI_P(s) + (k + 1) * RTI_NX * RTI_NX;
  rti_real *Ek = RTI_E(s) + k * RTI_NU * RTI_NX;
  /* BP = B_k' P_{k+1}; E_k = S_k' + BP A_k; H(k, k) = R_k + BP B_k */
  rti_transpose(RTI_NX, RTI_NU, Bk, T);
  rti_mul_uxx(T, P, 0, BP);
  for (j = 0; j < RTI_NX; ++j)
    for (i = 0; i < RTI_NU; ++i) Ek[i + RTI_NU * j] = Sk[j + RTI_NX * i];
  rti_mul_uxx(BP, Ak, 1, Ek);
  rti_copy(RTI_NU * RTI_NU, RTI_RK(s, k), blk);
  rti_mul_uux(BP, Bk, 1, blk);
  rti_put_diagonal_block(s, k, blk);
}

/* The terminal slacks' columns of Hc (the last NSN): zero above the diagonal, which
 * holds their L2 weight and the Levenberg-Marquardt term. */
static void rti_condense_terminal_slack_columns(rti_solver *s)
{
  rti_int i, c;
  for (c = RTI_N * RTI_NV; c < RTI_NZ; ++c)
    for (i = 0; i <= c; ++i) RTI_HC(s)[i + RTI_HC_LD * c] = 0;
  for (i = 0; i < RTI_NHN; ++i)
    if (rti_soft_slackN[i] >= 0) {
      c = RTI_N * RTI_NV + rti_soft_slackN[i];
      RTI_HC(s)[c + RTI_HC_LD * c] = rti_soft_l2N[i] + s->levenberg;
    }
}

/* Block row k of the condensed Hessian but its blocks H(k, j), j < k, which the column
 * tasks write (rti_condense_column): the slacks' zeros and weights and the
 * Levenberg-Marquardt term of stage k, its rates' part, then the checks of the whole
 * block row (once every column task is done). Each task writes only the columns k*NV ..
 * (k+1)*NV - 1 of Hc, a contiguous region of memory. The blocks go above the diagonal
 * (column-major), the half the QP reads (it reads the row-major lower triangle, the
 * same entries); the other half of Hc is not written. The diagonal block's controls
 * come from the cost-to-go. */
static void rti_condense_hessian_row(rti_solver *s, rti_int k)
{
  rti_int a, b, i;
  rti_real *Hk = RTI_HC(s) + RTI_HC_LD * (k * RTI_NV); /* column k*NV of Hc */
  /* the slacks' part of the diagonal block and the slacks' columns above it */
  for (a = 0; a < RTI_NV; ++a)
    for (b = a < RTI_NU ? RTI_NU : 0; b < RTI_NV; ++b) Hk[RTI_HC_LD * a + k * RTI_NV + b] = 0;
  for (a = RTI_NU; a < RTI_NV; ++a)
    for (i = 0; i < k * RTI_NV; ++i) Hk[RTI_HC_LD * a + i] = 0;
  /* slacks: diagonal L2 weight */
  for (i = 0; i < RTI_NH; ++i)
    if (rti_soft_slack[i] >= 0) {
      rti_int c = k * RTI_NV + RTI_NU + rti_soft_slack[i];
      RTI_HC(s)[c + RTI_HC_LD * c] += rti_soft_l2[i];
    }
  for (i = k * RTI_NV; i < (k + 1) * RTI_NV; ++i) RTI_HC(s)[i + RTI_HC_LD * i] += s->levenberg;
  if (k == RTI_N - 1) rti_condense_terminal_slack_columns(s);
#ifdef RTI_RATES
  rti_rate_hessian_column(s, k); /* ocp_rates.c */
#endif
  /* the NMPC QP's input check of these rows of its lower triangle, here while they are
     in this thread's cache (the factorisation is then told H is checked; the MHE's QP
     checks its own Hessian, which holds Hc); the last stage's task checks the terminal
     slacks' rows too */
  s->hrow_finite[k] = 1;
  for (i = k * RTI_NV; !RTI_FREE_X0 && i < (k == RTI_N - 1 ? RTI_NZ : (k + 1) * RTI_NV); ++i)
    if (rti_qp_check_finite(i + 1, RTI_HC(s) + RTI_HC_LD * i) != RTI_QP_SOLVED) s->hrow_finite[k] = 0;
#if RTI_FREE_X0
  /* the MHE's QP Hessian's parts scale Hc in place (it is their block of Hm) and each
     needs the unscaled diagonal of the columns before its own: kept here */
  for (i = k * RTI_NV; i < (k == RTI_N - 1 ? RTI_NZ : (k + 1) * RTI_NV); ++i)
    s->hdiag[i] = RTI_HC(s)[i + RTI_HC_LD * i];
#endif
}

/* The dx0 part of the gradient of stage k: G_k = E_k M_k (NU x NX), in rows k*NV.. of G
 * (NZ x NX), given M_k (the x0 column task's, rti_condense_x0_column). */
static void rti_condense_gradient_x0(rti_solver *s, rti_int k, const rti_real *Mk)
{
  rti_int i, r2;
  rti_real Gk[RTI_NU * RTI_NX];
  rti_mul_uxx(RTI_E(s) + k * RTI_NU * RTI_NX, Mk, 0, Gk);
  for (i = 0; i < RTI_NX; ++i)
    for (r2 = 0; r2 < RTI_NV; ++r2)
      RTI_G_AT(s, k * RTI_NV + r2, i) = r2 < RTI_NU ? Gk[r2 + RTI_NU * i] : 0;
  for (i = 0; k == RTI_N - 1 && i < RTI_NX; ++i) /* the terminal slacks' rows: no dx0 */
    for (r2 = RTI_N * RTI_NV; r2 < RTI_NZ; ++r2) RTI_G_AT(s, r2, i) = 0;
}

/* g0: backward recursion on lam (the offset part). Leaves lam = lambda_0 and, from the
 * cost-to-go, P_0 = Lambda_0 in RTI_P (M_0 = I). */
static void rti_condense_gradient(rti_solver *s)
{
  rti_int k, i;
  const rti_real *QN = RTI_QK(s, RTI_N);
  /* lam = Q_N d_N + q_N */
  rti_copy(RTI_NX, s->q + RTI_N * RTI_NX, s->lam);
  rti_gemv(RTI_NX, RTI_NX, 1, QN, s->d + RTI_N * RTI_NX, s->lam);
  for (k = RTI_N - 1; k >= 0; --k) {
    const rti_real *Ak = s->A + k * RTI_NX * RTI_NX, *Bk = s->B + k * RTI_NX * RTI_NU;
    const rti_real *Sk = RTI_SK(s, k), *Qk = RTI_QK(s, k);
    const rti_real *dk = s->d + k * RTI_NX;
    rti_real *gk = s->g0 + k * RTI_NV;
    /* g_k = r_k + S_k' d_k + B_k' lam; the slacks' entries are written whole below
       (nothing of the previous sample's g0 may survive: they were once accumulated) */
    rti_copy(RTI_NU, s->r + k * RTI_NU, gk);
    for (i = RTI_NU; i < RTI_NV; ++i) gk[i] = 0;
    rti_gemv_t(RTI_NX, RTI_NU, 1, Sk, dk, gk);
    rti_gemv_t(RTI_NX, RTI_NU, 1, Bk, s->lam, gk);
    for (i = 0; i < RTI_NV; ++i) gk[i] += rti_lin_cost[i];
    for (i = 0; i < RTI_NH; ++i)
      if (rti_soft_slack[i] >= 0) {
        rti_int c = RTI_NU + rti_soft_slack[i];
        gk[c] += rti_soft_l2[i] * s->u[k * RTI_NV + c] + rti_soft_l1[i];
      }
    /* lam = Q_k d_k + q_k + A_k' lam */
    rti_copy(RTI_NX, s->q + k * RTI_NX, s->lam2);
    rti_gemv(RTI_NX, RTI_NX, 1, Qk, dk, s->lam2);
    rti_gemv_t(RTI_NX, RTI_NX, 1, Ak, s->lam, s->lam2);
    rti_copy(RTI_NX, s->lam2, s->lam);
  }
  /* the terminal slacks: l2 s + l1 at the current point, written whole */
  for (i = RTI_N * RTI_NV; i < RTI_NZ; ++i) s->g0[i] = 0;
  for (i = 0; i < RTI_NHN; ++i)
    if (rti_soft_slackN[i] >= 0) {
      rti_int c = RTI_N * RTI_NV + rti_soft_slackN[i];
      s->g0[c] = rti_soft_l2N[i] * s->u[c] + rti_soft_l1N[i];
    }
#ifdef RTI_RATES
  rti_rate_gradient(s);
#endif
}

/* The nonzeros of a constraint's Dx row (stride ld): their values and states. A path
 * constraint usually sees a few states (a bound on ey sees one), so the rows' products
 * run over these only: the same sums in the same order, without the zero terms
 * (vehicle NMPC: 168k of its 4.3M instructions per step before). */
static rti_int rti_dx_nonzeros(const rti_real *Dx, rti_int ld, rti_real *dx, rti_int *nzi)
{
  rti_int i, nnz = 0;
  for (i = 0; i < RTI_NX; ++i) {
    rti_real v = Dx[ld * i];
    if (v != 0) {
      dx[nnz] = v;
      nzi[nnz++] = i;
    }
  }
  return nnz;
}

/* One constraint row of stage k but its parts in the columns of the stages before
 * (Dx Gam(k, j), j < k) and in dx0 (Dx M_k), which the column tasks write
 * (rti_condense_column, rti_condense_x0_column): the stage's own Du and slack
 * (slack_col: its column of the QP, -1: hard), zeros in the later columns, the offset
 * Dx d_k + h and the bounds. A soft constraint's second row (twin >= 0: slack sign -1,
 * bounds -inf .. hi2) is the same with the slack negated. */
static void rti_condense_row(rti_solver *s, rti_int row, rti_int k, const rti_real *Dx,
                             rti_int ldD, const rti_real *Du, rti_int slack_col, rti_int twin,
                             rti_real h, rti_real lo, rti_real hi, rti_real hi2)
{
  const rti_int c0 = (k < RTI_N ? k : RTI_N) * RTI_NV; /* the stage's first column */
  rti_int c, l, nnz, nzi[RTI_NX];
  rti_real *a = RTI_AC_ROW(s, row), off = h, dx[RTI_NX], sl = 0;
  nnz = rti_dx_nonzeros(Dx, ldD, dx, nzi);
  for (c = c0; c < RTI_NZ; ++c) a[c] = 0;
  if (k < RTI_N && Du)
    for (c = 0; c < RTI_NU; ++c) a[k * RTI_NV + c] = Du[ldD * c];
  if (slack_col >= 0) {
    a[slack_col] = 1;
    sl = s->u[slack_col];
  }
  for (l = 0; l < nnz; ++l) off += dx[l] * s->d[k * RTI_NX + nzi[l]];
  s->lbA0[row] = lo <= -RTI_INF ? -RTI_INF : lo - (off + sl);
  s->ubA0[row] = hi >= RTI_INF ? RTI_INF : hi - (off + sl);
  if (twin >= 0) {
    rti_copy(RTI_NZ - c0, a + c0, RTI_AC_ROW(s, twin) + c0);
    RTI_AC_ROW(s, twin)[slack_col] = -1;
    s->lbA0[twin] = -RTI_INF;
    s->ubA0[twin] = hi2 >= RTI_INF ? RTI_INF : hi2 - (off - sl);
  }
}

/* The constraint rows of stage k (k = N: the terminal constraints) but their parts in
 * the earlier stages' columns and in dx0 (the column tasks'). Stages independent: each
 * writes its own rows. */
static void rti_condense_stage_rows(rti_solver *s, rti_int k)
{
  rti_int i, row = k * RTI_NROW; /* NROW rows per stage: two for a soft constraint */
  if (k == RTI_N) { /* a soft one with its own slack, after the stages' (see RTI_NZ) */
    for (i = 0; i < RTI_NHN; ++i) {
      rti_real lo = s->lbhN[i], hi = s->ubhN[i], b = rti_backoffN[i];
      if (rti_soft_slackN[i] >= 0) {
        rti_condense_row(s, row, RTI_N, s->DxN + i, RTI_NHNP, 0,
                         RTI_N * RTI_NV + rti_soft_slackN[i], row + 1, s->hN[i],
                         lo <= -RTI_INF ? -RTI_INF : lo + b, RTI_INF,
                         hi >= RTI_INF ? RTI_INF : hi - b);
        row += 2;
      } else {
        rti_condense_row(s, row++, RTI_N, s->DxN + i, RTI_NHNP, 0, -1, -1, s->hN[i], lo, hi, 0);
      }
    }
    return;
  }
  for (i = 0; i < RTI_NH; ++i) {
    const rti_real *Dx = s->Dx + k * RTI_NHP * RTI_NX + i;
    const rti_real *Du = s->Du + k * RTI_NHP * RTI_NU + i;
    rti_real h = s->h[k * RTI_NHP + i];
    rti_real lo = s->lbh[k * RTI_NHP + i], hi = s->ubh[k * RTI_NHP + i];
    if (rti_soft_slack[i] >= 0) {
      rti_real b = rti_backoff[i];
      rti_condense_row(s, row, k, Dx, RTI_NHP, Du, k * RTI_NV + RTI_NU + rti_soft_slack[i],
                       row + 1, h,
                       lo <= -RTI_INF ? -RTI_INF : lo + b, RTI_INF,
                       hi >= RTI_INF ? RTI_INF : hi - b);
      row += 2;
    } else if (k == 0 && !rti_h_uses_u[i] && !RTI_FREE_X0) {
      /* a hard constraint on the fixed initial state (NMPC): nothing to decide */
      rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, -1, -1, h, -RTI_INF, RTI_INF, 0);
    } else {
      rti_condense_row(s, row++, k, Dx, RTI_NHP, Du, -1, -1, h, lo, hi, 0);
    }
  }
#ifdef RTI_RATES
  rti_rate_rows(s, k, row);
#endif
}

/* Defined by the phases template (nmpc_phases.c, mhe_phases.c): its own product of a
 * sensitivity of x_N as the column tasks make it (the MHE's feedback matrix Gy's block:
 * j >= 0, X = Gam(N, j), NX x NU, that of control j; j = -1, X = M_N, NX x NX, that of
 * x_0); tasks of round 2 below: part `part` of RTI_HESSIAN_PARTS of the QP Hessian (the
 * MHE's, built from Hc, G and P_0 and scaled, once they are complete); the QP Hessian,
 * checked, its factorisation begun, which the Hessian task then shares and ends (0 if
 * it is not to be factored: the status says why); part `part` of RTI_ROW_TASKS of the
 * QP rows' row-by-row factorisation; the final task (rti_phase_final_task: the end of
 * the factorisation). */
static void rti_phase_terminal_block(rti_solver *s, rti_int j, const rti_real *X);
static void rti_qp_hessian_part(rti_solver *s, rti_int part);
static const rti_real *rti_qp_hessian_task(rti_solver *s);
static void rti_qp_rows_task(rti_solver *s, rti_int part);
static void rti_phase_final_task(rti_solver *s);

/* The parts of the constraint rows of stage k (k = N: the terminal ones) in the columns
 * of a sensitivity X = d x_k / d v: Dx X, w columns. j >= 0: X = Gam(k, j) (w = NU), in
 * the columns j*NV.. of Ac (the slacks' zero); j = -1: X = M_k (w = NX), the rows' dx0
 * part AX0. A soft constraint's twin row (after it) gets the same entries (its slack's,
 * -1, is the stage rows' task's). Rate rows (after the path rows) have no such part. */
static void rti_condense_rows_part(rti_solver *s, rti_int k, rti_int j, const rti_real *X,
                                   rti_int w)
{
  rti_int i, c, l, nnz, row = k * RTI_NROW, nzi[RTI_NX];
  rti_real dx[RTI_NX];
  for (i = 0; i < (k < RTI_N ? RTI_NH : RTI_NHN); ++i) {
    const rti_int soft = (k < RTI_N ? rti_soft_slack[i] : rti_soft_slackN[i]) >= 0;
    rti_real *a = j >= 0 ? RTI_AC_ROW(s, row) + j * RTI_NV : RTI_AX0_ROW(s, row);
    nnz = k < RTI_N ? rti_dx_nonzeros(s->Dx + k * RTI_NHP * RTI_NX + i, RTI_NHP, dx, nzi)
                    : rti_dx_nonzeros(s->DxN + i, RTI_NHNP, dx, nzi);
    for (c = 0; c < w; ++c) {
      rti_real acc = 0;
      for (l = 0; l < nnz; ++l) acc += dx[l] * X[nzi[l] + RTI_NX * c];
      a[c] = acc;
    }
    for (c = w; j >= 0 && c < RTI_NV; ++c) a[c] = 0;
    if (soft)
      rti_copy(j >= 0 ? RTI_NV : RTI_NX, a,
               j >= 0 ? RTI_AC_ROW(s, row + 1) + j * RTI_NV : RTI_AX0_ROW(s, row + 1));
    row += soft ? 2 : 1;
  }
}

/* Column task j of the condensing: the sensitivities Gam(k, j) = d x_k / d u_j,
 * Gam(j+1, j) = B_j, Gam(k+1, j) = A_k Gam(k, j), one at a time (two blocks on the
 * stack), each used at once: for H(k, j) = E_k Gam(k, j) (k < N; see
 * rti_condense_cost_to_go), in column block k of Hc with the zeros of stage j's slacks'
 * rows, the constraint rows of stage k (rti_condense_rows_part) and the phases' block
 * at k = N. Nothing stores Gam. The columns are independent of each other; two of them
 * write neighbouring rows of the same columns of Hc and of the same rows of Ac
 * (distinct entries: with two threads, some false sharing of those cache lines). */
static void rti_condense_column(rti_solver *s, rti_int j)
{
  rti_int k, a, b;
  rti_real X[2][RTI_NX * RTI_NU], blk[RTI_NU * RTI_NU], *x = X[0], *next = X[1], *t;
  rti_copy(RTI_NX * RTI_NU, s->B + j * RTI_NX * RTI_NU, x);
  for (k = j + 1; k < RTI_N; ++k) {
    rti_mul_uux(RTI_E(s) + k * RTI_NU * RTI_NX, x, 0, blk);
    for (a = 0; a < RTI_NU; ++a) {
      rti_real *col = RTI_HC(s) + RTI_HC_LD * (k * RTI_NV + a) + j * RTI_NV;
      for (b = 0; b < RTI_NU; ++b) col[b] = blk[a + RTI_NU * b];
      for (b = RTI_NU; b < RTI_NV; ++b) col[b] = 0;
    }
    rti_condense_rows_part(s, k, j, x, RTI_NU);
    rti_mul_xux(s->A + k * RTI_NX * RTI_NX, x, 0, next);
    t = x;
    x = next;
    next = t;
  }
  rti_condense_rows_part(s, RTI_N, j, x, RTI_NU);
  rti_phase_terminal_block(s, j, x);
}

/* The x0 column task: the free response M_k = d x_k / d x_0, M_0 = I, M_{k+1} = A_k M_k,
 * one at a time as Gam's columns are (rti_condense_column), each used at once for the
 * gradient's dx0 part G_k = E_k M_k (k < N), the rows' dx0 part Dx M_k and the phases'
 * block of x_0 at k = N. */
static void rti_condense_x0_column(rti_solver *s)
{
  rti_int k, i;
  rti_real M[2][RTI_NX * RTI_NX], *m = M[0], *next = M[1], *t;
  rti_zero(RTI_NX * RTI_NX, m);
  for (i = 0; i < RTI_NX; ++i) m[i + RTI_NX * i] = 1;
  for (k = 0; k < RTI_N; ++k) {
    rti_condense_gradient_x0(s, k, m);
    rti_condense_rows_part(s, k, -1, m, RTI_NX);
    rti_mul_xxx(s->A + k * RTI_NX * RTI_NX, m, 0, next);
    t = m;
    m = next;
    next = t;
  }
  rti_condense_rows_part(s, RTI_N, -1, m, RTI_NX);
  rti_phase_terminal_block(s, -1, m);
}

/* The part of the preparation phase both the NMPC and the MHE run, in one parallel
 * region (at one thread without one, rti_condense_rounds): two rounds of tasks, the
 * second needing the first:
 *   1. every interval's integration with sensitivities followed by its stage blocks
 *      (Gauss-Newton, constraint linearisation: the Jacobians are still in the
 *      thread's cache), N equal tasks, each thread's own block of them the same each
 *      sample, and a thread done with its block takes the others' last ones
 *      (rti_claim_intervals, interval_claims.c);
 *   2. the terminal cost and the cost-to-go recursion (P_k only: the one long serial
 *      task, first in the list so that it starts at once), the gap response d, then
 *      per stage k = N-1 down to 0 the column task of control k (rti_condense_column:
 *      Gam's column k made and used block by block, for the Hessian's blocks below the
 *      diagonal and the rows' parts, which need the E_l of the later stages) and E_k
 *      and H(k, k) once P_{k+1} is there (rti_condense_stage_cost): in the order the
 *      recursion makes them, so the columns follow it while it runs; then the tasks
 *      that need those: the x0 column task (rti_condense_x0_column: M_k made and used
 *      the same way, for G and the rows' dx0 part; it needs every E_k); the rest of the
 *      block rows of the condensed Hessian (rti_condense_hessian_row: the slacks, the
 *      Levenberg-Marquardt term, the rates, the checks, the longest first), once every
 *      column task is done; the gradient's offset part (a recursion over the stages);
 *      for the MHE, the parts of its QP Hessian (rti_qp_hessian_part), once the rows,
 *      the x0 column and P_0 are there; the Hessian task, which factors the QP Hessian
 *      (rti_qp_factor_hessian_begin .. _end), after the rows (NMPC) or after the parts
 *      (MHE); the rest of the constraint rows of every stage (offsets, bounds, the
 *      stage's own columns); helpers that share the Hessian task's Cholesky blocks;
 *      the QP's row-by-row part of its factorisation (rti_qp_factor_rows_range) in two
 *      tasks, which wait until the rows, the columns and the Hessian task are done (for
 *      the NMPC, the x0 column, for the feedback only, before them), and the final task
 *      (the end of the factorisation; the NMPC's predicted solve).
 * Round 1 ends without a barrier: each interval counts itself (shot), and round 2's
 * tasks wait for the intervals they need, so a thread done with its intervals starts
 * the recursion (interval N-1's stage first) and follows the other's intervals as they
 * come (each thread shoots its intervals last first).
 * A task that needs others waits for them on a counter (rti_wait_for): they were all
 * handed out before it, so they are running or done, and at most the other threads'
 * current tasks are left; the other threads go on to the tasks after it. The Hessian
 * task needs the Hessian rows and, with a free initial state (MHE), its parts, which
 * need the x0 column too (G is a block of that Hessian); the threads that reach a
 * helper take part in its Cholesky. Most of the factorisation is off the serial path.
 * Every entry is written by one task, which does its arithmetic in a fixed order, so
 * the result is bitwise the same at any thread count and schedule. Nonzero when an
 * interval failed. */
/* The kinds of round 2's tasks after the cost-to-go, the gap response, the column tasks
 * and the stage costs. */
enum {
  RTI_TASK_GRADIENT, RTI_TASK_X0_COLUMN, RTI_TASK_HESSIAN_ROW, RTI_TASK_HESSIAN_PART,
  RTI_TASK_STAGE_ROWS, RTI_TASK_SHARE, RTI_TASK_ROWS, RTI_TASK_FINAL
};
#define RTI_SHARE_TASKS 3                       /* helpers: up to 4 threads factor H */
#define RTI_ROW_TASKS 2                         /* the QP rows' parts */
#define RTI_HESSIAN_PARTS (RTI_FREE_X0 ? 4 : 0) /* the MHE's QP Hessian's parts */
/* The solver's arrays of the parts' statuses (ocp_rti_struct.h) hold every part: a
 * compile error (an array of size -1) otherwise. */
typedef char rti_part_statuses_fit
    [2 * (RTI_ROW_TASKS * sizeof(rti_int) <= sizeof(((rti_solver *)0)->qp_rows_status) &&
          RTI_HESSIAN_PARTS * sizeof(rti_int) <= sizeof(((rti_solver *)0)->hpart_finite)) -
     1];
/* The order they are handed out in, kind and count: the NMPC, whose Hessian task is
 * long (it factors H), starts with the Hessian rows so that it starts soonest, then
 * hands out what the final task needs (the x0 column too: it reads E, whose storage
 * the QP's R shares, which the final task writes) and the final task. The MHE's
 * Hessian task needs the x0 column and its Hessian's parts, which come first (the x0
 * column, the longest, first of all); the stage rows and the gradient, which nothing
 * before the final task needs, follow it: the other threads' work while the Hessian
 * task factors alone, before they join it (helpers). Handed out before the parts, they
 * delayed the factorisation's start by each thread's share of their time and shortened
 * nothing after it. */
#if RTI_FREE_X0
#define RTI_LATER_KINDS 8
static const rti_int rti_later_kind[RTI_LATER_KINDS] = {
    RTI_TASK_X0_COLUMN, RTI_TASK_HESSIAN_ROW, RTI_TASK_HESSIAN_PART, RTI_TASK_STAGE_ROWS,
    RTI_TASK_GRADIENT, RTI_TASK_SHARE, RTI_TASK_ROWS, RTI_TASK_FINAL};
static const rti_int rti_later_count[RTI_LATER_KINDS] = {
    1, RTI_N, RTI_HESSIAN_PARTS, RTI_N + 1, 1, RTI_SHARE_TASKS, RTI_ROW_TASKS, 1};
#define RTI_HESSIAN_TASK (RTI_N + 1 + RTI_HESSIAN_PARTS) /* its place among them */
#else
#define RTI_LATER_KINDS 7
static const rti_int rti_later_kind[RTI_LATER_KINDS] = {
    RTI_TASK_HESSIAN_ROW, RTI_TASK_GRADIENT, RTI_TASK_STAGE_ROWS, RTI_TASK_SHARE,
    RTI_TASK_X0_COLUMN, RTI_TASK_ROWS, RTI_TASK_FINAL};
static const rti_int rti_later_count[RTI_LATER_KINDS] = {
    RTI_N, 1, RTI_N + 1, RTI_SHARE_TASKS, 1, RTI_ROW_TASKS, 1};
#define RTI_HESSIAN_TASK RTI_N
#endif
#define RTI_LATER_TASKS \
  (2 * RTI_N + 5 + RTI_SHARE_TASKS + RTI_ROW_TASKS + RTI_HESSIAN_PARTS)
#define RTI_EARLY_TASKS (2 * RTI_N + 2) /* cost-to-go, gap response, columns, stage costs */

/* The kind of the later task at place p (the Hessian task's place left out), and its
 * index among those of its kind. */
static rti_int rti_later_task(rti_int p, rti_int *index)
{
  rti_int i;
  for (i = 0; p >= rti_later_count[i]; ++i) p -= rti_later_count[i];
  *index = p;
  return rti_later_kind[i];
}

/* What a thread's interval tasks need: the rounds' counters, and the thread's slot of
 * the integrator scratch (its number in the region: two threads never share one, and
 * an interval's result does not depend on the scratch it ran in). */
typedef struct {
  rti_rounds *r;
  rti_int slot;
} rti_shooter;

/* Interval task t (rti_claim_intervals): the integration of interval N-1-t and its
 * stage blocks, then counted (shot), a failure flagged before. */
static void rti_shoot_task(rti_solver *s, rti_int t, void *shooter)
{
  rti_rounds *r = ((rti_shooter *)shooter)->r;
  const rti_int k = RTI_N - 1 - t;
  const rti_int slot = ((rti_shooter *)shooter)->slot;
  if (rti_shoot_interval(s, k, slot) != 0 || rti_prepare_stage(s, k, slot) != 0) {
#ifdef _OPENMP
#pragma omp atomic write seq_cst
#endif
    r->failed = 1; /* before shot[k]: whoever waits for it sees the failure */
  }
  rti_count_one(r->shot + k);
}

/* Both rounds of rti_linearise_and_condense, by every thread of its parallel region
 * (or by the one thread, without a region): thread `slot` of the region (0 without). */
static void rti_condense_rounds(rti_solver *s, rti_rounds *r, rti_int slot)
{
  rti_int t;
  rti_shooter me;
  me.r = r;
  me.slot = slot;
  /* no barrier after the intervals: a thread done with its own goes on to the next
     round's tasks, which wait for the intervals they need (shot). Last interval
     first: each thread's intervals are shot in the order the cost-to-go needs them
     (N-1 down to 0), so the recursion, started by the first thread done, follows
     them as they come instead of waiting for the other thread's last. */
  rti_claim_intervals(s, rti_shoot_task, &me);
  /* From here every task waits for what it needs, then does its work unless an
     interval failed, then counts itself, so that no task waits for ever. Each thread
     takes the next task from a counter (what a dynamic schedule does, without the
     runtime's calls per task), and no barrier after the loop: the region's end is one
     (each barrier costs its last thread a futex system call, about 1 us here, on the
     preparation's serial path). */
  for (t = rti_take_next(&r->next); t < RTI_EARLY_TASKS + RTI_LATER_TASKS;
       t = rti_take_next(&r->next)) {
    rti_int p = t - RTI_EARLY_TASKS, k = 0, kind, l;
    if (t == 0) {
      rti_prepare_terminal(s); /* P_N = Q_N, at the plan's x_N: needs no interval */
      rti_condense_cost_to_go(s, r);
      continue;
    }
    if (t == 1) { /* the gap response */
      for (k = 0; k < RTI_N; ++k) rti_wait_for(r->shot + k, 1);
      if (!rti_seen(&r->failed)) rti_condense_free_response(s);
      rti_count_one(&r->response);
      continue;
    }
    if (p < 0 && (t - 2) % 2 == 0) { /* the column of control k = N-1 first: its intervals,
                                        the later stages' E and the terminal rows */
      k = RTI_N - 1 - (t - 2) / 2;
      for (l = k; l < RTI_N; ++l) rti_wait_for(r->shot + l, 1);
      for (l = k + 1; l < RTI_N; ++l) rti_wait_for(r->staged + l, 1);
      rti_wait_for(&r->progress, 1);
      if (!rti_seen(&r->failed)) rti_condense_column(s, k);
      rti_count_one(&r->columns);
      continue;
    }
    if (p < 0) { /* the stage cost of k = N-1 first, after the column of k */
      k = RTI_N - 1 - (t - 2) / 2;
      rti_wait_for(r->shot + k, 1);
      rti_wait_for(&r->progress, RTI_N - k); /* P_{k+1} */
      if (!rti_seen(&r->failed)) rti_condense_stage_cost(s, k);
      rti_count_one(r->staged + k);
      continue;
    }
    if (p == RTI_HESSIAN_TASK) {
      const rti_real *H = 0;
      rti_wait_for(&r->done, RTI_HESSIAN_TASK);
      if (!rti_seen(&r->failed)) H = rti_qp_hessian_task(s); /* its factor begun */
      s->qp_sharing = H != 0;
      rti_count_one(&r->opened);
      if (H) s->qp_hessian_status = rti_qp_factor_hessian_end(&s->qp); /* shares too */
      rti_count_one(&r->built);
      continue;
    }
    kind = rti_later_task(p < RTI_HESSIAN_TASK ? p : p - 1, &k);
    switch (kind) { /* the waits */
    case RTI_TASK_GRADIENT:   /* d and the terminal cost (counted with P_N) */
    case RTI_TASK_STAGE_ROWS: /* d and the terminal constraints */
      rti_wait_for(&r->response, 1);
      rti_wait_for(&r->progress, 1);
      break;
    case RTI_TASK_X0_COLUMN: /* every interval and E_k, the terminal rows */
      for (k = 0; k < RTI_N; ++k) rti_wait_for(r->staged + k, 1);
      rti_wait_for(&r->progress, 1);
      break;
    case RTI_TASK_HESSIAN_PART: /* Hc, G and P_0 */
      rti_wait_for(&r->blocks, RTI_N);
      rti_wait_for(&r->x0col, 1);
      rti_wait_for(&r->progress, RTI_N + 1);
      break;
    case RTI_TASK_HESSIAN_ROW: /* the longest first: k = N-1; its diagonal block (the
                                  stage cost's) and the column tasks' H(k, j), j < k */
      k = RTI_N - 1 - k;
      rti_wait_for(r->staged + k, 1);
      rti_wait_for(&r->columns, RTI_N);
      break;
    case RTI_TASK_SHARE: /* the Hessian task's Cholesky, once it began */
      rti_wait_for(&r->opened, 1);
      break;
    case RTI_TASK_ROWS: /* every row: the stage rows, the columns' parts (the MHE's dx0
                           parts too: its rows hold them) and the Hessian task */
      rti_wait_for(&r->built, RTI_N + 2);
      rti_wait_for(&r->columns, RTI_N);
      if (RTI_FREE_X0) rti_wait_for(&r->x0col, 1);
      break;
    default: /* RTI_TASK_FINAL: the rows' parts, g0 and the x0 column (with the column
                tasks, which the rows' parts waited for, the last readers of E, whose
                storage the QP's R shares: RTI_PME_REALS) */
      rti_wait_for(&r->ready, RTI_ROW_TASKS + 1);
      rti_wait_for(&r->x0col, 1);
      break;
    }
    if (!rti_seen(&r->failed)) switch (kind) { /* the work */
      case RTI_TASK_GRADIENT: rti_condense_gradient(s); break;
      case RTI_TASK_X0_COLUMN: rti_condense_x0_column(s); break;
      case RTI_TASK_STAGE_ROWS: rti_condense_stage_rows(s, k); break;
      case RTI_TASK_HESSIAN_ROW: rti_condense_hessian_row(s, k); break;
      case RTI_TASK_HESSIAN_PART: rti_qp_hessian_part(s, k); break;
      case RTI_TASK_SHARE:
        if (s->qp_sharing) rti_qp_factor_hessian_share(&s->qp);
        break;
      case RTI_TASK_ROWS: rti_qp_rows_task(s, k); break;
      default: rti_phase_final_task(s); break;
      }
    if (kind == RTI_TASK_HESSIAN_ROW) rti_count_one(&r->blocks);
    if (kind == RTI_TASK_X0_COLUMN) rti_count_one(&r->x0col);
    if (kind == RTI_TASK_GRADIENT || kind == RTI_TASK_ROWS) rti_count_one(&r->ready);
    if (kind == RTI_TASK_STAGE_ROWS) rti_count_one(&r->built);
    if (p < RTI_HESSIAN_TASK) rti_count_one(&r->done);
  }
}

static rti_int rti_linearise_and_condense(rti_solver *s)
{
  rti_int t;
  rti_rounds r;
#if RTI_LS_CONST
  if (!s->ls_ready) rti_prepare_linear_ls(s);
#endif
  r.failed = r.progress = r.response = r.columns = r.x0col = r.blocks = r.done = r.built = r.opened =
      r.ready = r.next = 0;
  for (t = 0; t < RTI_N; ++t) r.shot[t] = r.staged[t] = 0;
  rti_claims_next_epoch(s);
#ifdef _OPENMP
  if (s->team > 1) { /* one thread without a region: with one, the runtime allocates a
                        team each time (about 1 us here); at most RTI_THREADS_MAX, the
                        integrator scratches the struct has */
#pragma omp parallel num_threads(s->team < RTI_THREADS_MAX ? s->team : RTI_THREADS_MAX)
    rti_condense_rounds(s, &r, omp_get_thread_num());
    return r.failed ? 1 : 0;
  }
#endif
  rti_condense_rounds(s, &r, 0);
  return r.failed ? 1 : 0;
}
