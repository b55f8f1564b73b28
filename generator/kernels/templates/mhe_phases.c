/* The MHE's real-time iteration. The window holds nodes 0..N; node N is the newest.
 * Stage k's residual is [h(x_k) - y_k; u_k - u_applied_k; Huber parts], the terminal
 * residual h(x_N) - y_N, and node 0 carries the arrival cost |Pa (x_0 - xbar)|^2.
 *
 * prepare (before the measurement): linearise and condense as the NMPC does; the QP
 * variables are (dx_0, du), its Hessian [[Lam_0 + Pa'Pa, G'], [G, Hc]]: the NMPC's
 * condensing already holds every block (G is d g / d dx_0, Lam_0 the x_0 block).
 * feedback(y, u_applied): the newest measurement enters the gradient linearly through
 * Gy = -(d dx_N / d z)' JxN' WN, the applied control through stage N-1's weight; solve,
 * step, return x_N. shift: the arrival cost is updated with node 0 (the QR update of
 * Kuehl et al. 2011, which keeps the weight bounded by the process noise), then the
 * window moves by one interval.
 *
 * Template: pasted after ocp_rti.c and ocp_condense.c; the unit defines RTI_NMC (input
 * measurements), rti_meas_ctrl[] (their controls), RTI_NUP (controls of the plant: the
 * model's before the Huber split), rti_init_xbar[], rti_init_sigma_prior[] and
 * rti_init_sigma_process[]. */

static void rti_mhe_init(rti_solver *s)
{
  rti_int i, k;
  for (i = 0; i < RTI_NX; ++i) {
    s->Pa[i + RTI_NX * i] = 1 / rti_init_sigma_prior[i];
    s->xbar[i] = rti_init_xbar[i];
    s->Wproc[i] = 1 / rti_init_sigma_process[i];
    s->xest[i] = rti_init_xbar[i];
  }
  for (k = 0; k <= RTI_N; ++k) rti_copy(RTI_NX, rti_init_xbar, s->x + k * RTI_NX);
  s->ncand = -1; /* no candidates yet: the first factorisation scans H */
  rti_gate_init(s);
}

/* The current arrival cost (square-root weight, column-major upper triangular; prior). */
const rti_real *rti_arrival_weight(const rti_solver *s) { return s->Pa; }
const rti_real *rti_arrival_prior(const rti_solver *s) { return s->xbar; }

/* The QP is scaled before it is factored: measurement weights span many decades (sigma
 * from 1e-3 to 5e2 in the vehicle), and an active-set method on the raw problem loses
 * its dependence tests. Variables get z = cs .* zs with cs = diag(H)^-1/2 (a unit
 * diagonal), rows are normalised to unit length. feedback scales g and unscales z.
 * The Hessian and the scales: rti_qp_hessian_part below; the rows: rti_qp_rows_task. */
static rti_real rti_mhe_scale_of(rti_real d) { return d > 0 ? 1 / sqrt(d) : 1; }

/* The newest measurement's gradient matrix Gy = -[M_N'; Gam(N, k)'] T with T = JxN' WN
 * (NX x NYN), block by block as products of the transposed sensitivities with -T: its
 * block of x_0 (j = -1, X = M_N, with the terminal slacks' zero rows) or of control j
 * (X = Gam(N, j), with its slacks' zero rows), written by the condensing's column tasks
 * as they make X (rti_condense_column, rti_condense_x0_column), after the terminal
 * cost. Each computes T, the same each time. */
static void rti_phase_terminal_block(rti_solver *s, rti_int j, const rti_real *X)
{
  const rti_int n = RTI_NZQ;
  rti_int i, l;
  rti_real T[RTI_NX * RTI_NYN], XT[RTI_NX * (RTI_NX > RTI_NU ? RTI_NX : RTI_NU)];
  rti_real C[(RTI_NX > RTI_NU ? RTI_NX : RTI_NU) * RTI_NYN]; /* WN JxN first (NYN x NX) */
  rti_gemm_nn(RTI_NYN, RTI_NX, RTI_NYN, s->WN, s->JxN, 0, C);
  for (i = 0; i < RTI_NX; ++i)
    for (l = 0; l < RTI_NYN; ++l) T[i + RTI_NX * l] = -C[l + RTI_NYN * i];
  if (j < 0) {
    rti_transpose(RTI_NX, RTI_NX, X, XT);
    rti_mul_xyx(XT, T, 0, C);
    for (l = 0; l < RTI_NYN; ++l) {
      for (i = 0; i < RTI_NX; ++i) s->Gy[i + n * l] = C[i + RTI_NX * l];
      for (i = RTI_NX + RTI_N * RTI_NV; i < n; ++i) s->Gy[i + n * l] = 0;
    }
    return;
  }
  rti_transpose(RTI_NX, RTI_NU, X, XT);
  rti_mul_uyx(XT, T, 0, C);
  for (l = 0; l < RTI_NYN; ++l) {
    rti_real *gy = s->Gy + RTI_NX + j * RTI_NV + n * l;
    for (i = 0; i < RTI_NU; ++i) gy[i] = C[i + RTI_NU * l];
    for (i = RTI_NU; i < RTI_NV; ++i) gy[i] = 0;
  }
}

/* Entry (i, j), i <= j, of the QP Hessian's arrival block, unscaled:
 * Lambda_0 + Pa'Pa + lm (Lambda_0 = P_0, the cost-to-go's last). */
static rti_real rti_mhe_arrival_entry(const rti_solver *s, rti_int i, rti_int j)
{
  rti_real acc = RTI_P(s)[i + RTI_NX * j];
  rti_int l;
  for (l = 0; l < RTI_NX; ++l) acc += s->Pa[l + RTI_NX * i] * s->Pa[l + RTI_NX * j];
  return acc + (i == j ? s->levenberg : 0);
}

/* The work of column j of the QP Hessian's upper triangle: its j + 1 entries, an entry
 * of the arrival block (a dot product of length NX) counted as 1 + NX / 2 others. */
static rti_int rti_mhe_column_work(rti_int j) { return (j + 1) * (j < RTI_NX ? 1 + RTI_NX / 2 : 1); }

/* The first column of part `part` of the QP Hessian, whose parts are (nearly) equal
 * work: the first c with the columns before it at least part / PARTS of the whole. */
static rti_int rti_mhe_part_column(rti_int part)
{
  rti_int c, all = 0, before = 0;
  for (c = 0; c < RTI_NZQ; ++c) all += rti_mhe_column_work(c);
  for (c = 0; c < RTI_NZQ && before * RTI_HESSIAN_PARTS < part * all; ++c)
    before += rti_mhe_column_work(c);
  return c;
}

/* Part `part` of RTI_HESSIAN_PARTS of the QP Hessian [[Lam_0 + Pa'Pa + lm, G'], [G, Hc]]
 * (a task of round 2 of rti_linearise_and_condense, once Hc, G and P_0 are complete):
 * its columns c0..c1-1, upper triangle (column-major) only, the half the QP reads and
 * the half of Hc the condensing writes (Hc and G are already in place, RTI_HC and
 * RTI_G_AT: the arrival block is written here, the rest scaled in place), checked while
 * they are in this thread's cache, with what the QP's factorisation would scan H for
 * (see rti_qp_hessian_task): the columns' largest diagonal entry, whether each holds a
 * nonzero above the diagonal (its first nonzero ends the search: usually the first
 * entry), and in which candidates' entries (their columns of H's lower triangle, below
 * the diagonal). Each part computes the scales of the rows it needs (those of the
 * columns before c1), stores its own columns' in cs and scales their bounds. */
static void rti_qp_hessian_part(rti_solver *s, rti_int part)
{
  const rti_int n = RTI_NZQ, c0 = rti_mhe_part_column(part), c1 = rti_mhe_part_column(part + 1);
  rti_int i, j, a, finite = 1, *mark = s->hcmark + part * RTI_NZQ;
  rti_real cs[RTI_NZQ], hmax = 0;
  for (a = 0; a < s->ncand; ++a) mark[a] = 0;
  for (i = 0; i < c1; ++i)
    cs[i] = rti_mhe_scale_of(i < RTI_NX ? rti_mhe_arrival_entry(s, i, i)
                                        : s->hdiag[i - RTI_NX]);
  for (j = c0; j < c1; ++j) {
    rti_real *h = s->Hm + n * j;
    const rti_int c = j - RTI_NX; /* the control of column j */
    s->cs[j] = cs[j];
    if (j < RTI_NX) {
      for (i = 0; i <= j; ++i) h[i] = rti_mhe_arrival_entry(s, i, j) * (cs[i] * cs[j]);
      s->lbzm[j] = -RTI_INF;
      s->ubzm[j] = RTI_INF;
    } else {
      for (i = 0; i < RTI_NX; ++i) h[i] *= cs[i] * cs[j]; /* G's row c (RTI_G_AT) */
      for (i = 0; i <= c; ++i) h[RTI_NX + i] *= cs[RTI_NX + i] * cs[j]; /* Hc's column c */
      s->lbzm[j] = s->lbu[c] <= -RTI_INF ? -RTI_INF : (s->lbu[c] - s->u[c]) / cs[j];
      s->ubzm[j] = s->ubu[c] >= RTI_INF ? RTI_INF : (s->ubu[c] - s->u[c]) / cs[j];
    }
    if (rti_qp_check_finite(j + 1, h) != RTI_QP_SOLVED) finite = 0;
    hmax = rti_fmax(hmax, rti_fabs(h[j]));
    for (i = 0; i < j && h[i] == 0; ++i) {
    }
    s->habove[j] = i < j;
    for (a = 0; a < s->ncand && s->hcand[a] < j; ++a) mark[a] |= h[s->hcand[a]] != 0;
  }
  s->hpart_finite[part] = finite;
  s->hpart_hmax[part] = hmax;
}

/* The QP Hessian from its parts, its factorisation begun (the Hessian task of round 2
 * then factors it with the threads that reach it); 0 if a part is not finite.
 * The factorisation's first step finds the largest diagonal entry and which variables
 * are coupled (a row or column of H's lower triangle with a nonzero off the diagonal):
 * in H, by rows of the lower triangle, a cache line for each row's diagonal entry and
 * one for its first, which the parts wrote (on both threads): 1.6-3.6 us of the
 * preparation's serial path here. The parts found each row's nonzeros and, for the
 * variables whose rows had none in the sample before (the candidates: in the vehicle's
 * MHE only x_0's first state), their columns'. When a variable's row has none now and
 * it was not a candidate, its column is unknown, and the QP scans H as before (the
 * first sample); either way this sample's make the next candidates. */
static const rti_real *rti_qp_hessian_task(rti_solver *s)
{
  rti_int p, i, a, known, nn = 0, next[RTI_NZQ];
  rti_real hmax = 0;
  s->qp_hessian_status = RTI_QP_SOLVED;
  for (p = 0; p < RTI_HESSIAN_PARTS; ++p) {
    if (!s->hpart_finite[p]) s->qp_hessian_status = RTI_QP_BAD_INPUT;
    hmax = rti_fmax(hmax, s->hpart_hmax[p]);
  }
  if (s->qp_hessian_status != RTI_QP_SOLVED) return 0;
  known = s->ncand >= 0;
  for (i = 0; i < RTI_NZQ; ++i) s->hcoupled[i] = s->habove[i];
  for (a = 0, i = 0; i < RTI_NZQ; ++i) {
    while (a < s->ncand && s->hcand[a] < i) ++a;
    if (a < s->ncand && s->hcand[a] == i) /* a candidate: its row's marks */
      for (p = 0; p < RTI_HESSIAN_PARTS; ++p) s->hcoupled[i] |= s->hcmark[p * RTI_NZQ + a];
    else if (!s->habove[i])
      known = 0;
    if (!s->habove[i]) next[nn++] = i;
  }
  for (a = 0; a < nn; ++a) s->hcand[a] = next[a];
  s->ncand = nn;
  if (known)
    rti_qp_factor_hessian_begin_known(&s->qp, s->Hm, s->hcoupled, hmax);
  else
    rti_qp_factor_hessian_begin(&s->qp, s->Hm);
  return s->Hm;
}

/* Part `part` of RTI_ROW_TASKS of the QP rows [AX0, Ac] (x_0 is a variable, nothing to
 * embed), a task of round 2 once the stage rows and the Hessian task are done: scaled
 * with the variables' scales cs and normalised to unit length, then the QP's row-by-row
 * part of their factorisation. */
static void rti_qp_rows_task(rti_solver *s, rti_int part)
{
  const rti_int n = RTI_NZQ, r0 = part * RTI_NC / RTI_ROW_TASKS,
                r1 = (part + 1) * RTI_NC / RTI_ROW_TASKS;
  rti_int i, j;
  if (s->qp_hessian_status != RTI_QP_SOLVED) {
    s->qp_rows_status[part] = s->qp_hessian_status;
    return;
  }
  for (i = r0; i < r1; ++i) {
    rti_real *a = s->Am + i * n, norm = 0; /* [AX0, Ac] as the condensing wrote it */
    for (j = 0; j < n; ++j) {
      a[j] *= s->cs[j];
      norm += a[j] * a[j];
    }
    s->rs[i] = norm > 0 ? 1 / sqrt(norm) : 1;
    for (j = 0; j < n; ++j) a[j] *= s->rs[i];
    s->lbAm[i] = s->lbA0[i] <= -RTI_INF ? -RTI_INF : s->lbA0[i] * s->rs[i];
    s->ubAm[i] = s->ubA0[i] >= RTI_INF ? RTI_INF : s->ubA0[i] * s->rs[i];
  }
  s->qp_rows_status[part] = rti_qp_factor_rows_range(&s->qp, s->Am, r0, r1);
}

/* The last task of round 2, once the row tasks and the gradient are done: the QP's
 * gradient [lambda_0 + Pa'Pa (x_0 - xbar); g0] and the end of its factorisation (the
 * kept active set rebuilt). */
static void rti_phase_final_task(rti_solver *s)
{
  rti_int k, i;
  rti_real e[RTI_NX], pe[RTI_NX];
  for (i = 0; i < RTI_NX; ++i) e[i] = s->x[i] - s->xbar[i];
  rti_zero(RTI_NX, pe);
  rti_gemv(RTI_NX, RTI_NX, 1, s->Pa, e, pe);
  rti_copy(RTI_NX, s->lam, s->gbase);
  rti_gemv_t(RTI_NX, RTI_NX, 1, s->Pa, pe, s->gbase);
  rti_copy(RTI_NZ, s->g0, s->gbase + RTI_NX);
  k = s->qp_hessian_status;
  for (i = 0; i < RTI_ROW_TASKS && k == RTI_QP_SOLVED; ++i) k = s->qp_rows_status[i];
  if (k == RTI_QP_SOLVED) k = rti_qp_factor_rows_finish(&s->qp, s->Am);
  s->qp_factor_status = k;
}

/* One try of the preparation (rti_prepare, ocp_recovery.c, retries it). */
static rti_int rti_prepare_once(rti_solver *s)
{
  s->prepared = 0;
  rti_copy(RTI_NX, s->x, s->x0_lin);
  rti_copy(RTI_NV, s->u, s->u0_lin);
  rti_copy(RTI_NYN, s->yrefN, s->yN_prep);
  /* leaves lam = lambda_0, P_0 = Lambda_0, G = d g / d dx_0, the QP's gradient, bounds
     and rows, and the QP factored */
  if (rti_linearise_and_condense(s) != 0) return s->status = RTI_INTEGRATOR_FAILED;
  if (s->qp_factor_status != RTI_QP_SOLVED) {
    s->qp_status = s->qp_factor_status;
    return s->status = RTI_QP_FAILED;
  }
  s->prepared = 1;
  return s->status = RTI_SOLVED;
}

/* The feedback phase: embed the newest measurement y (NYN) and the control applied over
 * the last interval (RTI_NUP), solve, step; x_est = the estimate of the newest state.
 * The gate (mhe_gate.c) decides first which entries are used: a refused one is replaced
 * here by its prediction and enters the window with weight 0. */
rti_int rti_feedback(rti_solver *s, const rti_real *y, const rti_real *u_applied,
                     rti_real *x_est)
{
  rti_int i, k, qs, refused, usable;
  rti_real dy[RTI_NYN > 0 ? RTI_NYN : 1], yw[RTI_NYN > 0 ? RTI_NYN : 1];
  const rti_int n = RTI_NZQ;
  if (!rti_all_finite(RTI_NYN, y) || !rti_all_finite(RTI_NUP, u_applied)) {
    rti_refuse_frame(s, u_applied);
    return rti_fallback_estimate(s, x_est, RTI_NAN_INPUT);
  }
  if (!s->prepared) {
    rti_refuse_frame(s, u_applied);
    return rti_fallback_estimate(s, x_est, RTI_NOT_PREPARED);
  }
  refused = rti_gate(s, y, u_applied, yw);
  for (i = 0; i < RTI_NYN; ++i) dy[i] = yw[i] - s->yN_prep[i];
  rti_copy(n, s->gbase, s->gm);
  rti_gemv(n, RTI_NYN, 1, s->Gy, dy, s->gm);
  for (i = 0; i < RTI_NMC; ++i) {
    rti_int r = RTI_NYN + i, c = rti_meas_ctrl[i];
    rti_real *ref = s->yref + (RTI_N - 1) * RTI_NY + r;
    if (s->refused[r] == RTI_REFUSED_NONE)
      s->gm[RTI_NX + (RTI_N - 1) * RTI_NV + c] -= s->W[r + RTI_NY * r] * (u_applied[c] - *ref);
  }
  for (i = 0; i < n; ++i) s->gm[i] *= s->cs[i];
  qs = rti_qp_solve(&s->qp, s->gm, s->lbzm, s->ubzm, s->lbAm, s->ubAm);
  rti_clamp_step(n, s->qp.z, s->lbzm, s->ubzm);
  usable = rti_step_usable(&s->qp, qs, s->qp.z, s->lbAm, s->ubAm);
  for (i = 0; i < n; ++i) s->qp.z[i] *= s->cs[i];
  s->qp_status = qs;
  s->qp_iterations = s->qp.iter;
  s->prepared = 0;
  /* the measurement and the control belong to the window whatever the QP did (a
     refused entry with weight 0, its prediction or the plan's control as its value) */
  rti_copy(RTI_NYN, yw, s->yrefN);
  for (i = 0; i < RTI_NMC; ++i)
    if (s->refused[RTI_NYN + i] == RTI_REFUSED_NONE)
      s->yref[(RTI_N - 1) * RTI_NY + RTI_NYN + i] = u_applied[rti_meas_ctrl[i]];
  if (!usable) { /* a capped solve: the window and the active set kept (nmpc_phases.c) */
    if (qs != RTI_QP_MAX_ITER) rti_feedback_failed(s);
    return s->status = rti_fallback_estimate(s, x_est, RTI_QP_FAILED);
  }
  {
    rti_real dx[RTI_NX], dxn[RTI_NX];
    const rti_real *z = s->qp.z;
    rti_copy(RTI_NX, z, dx);
    for (i = 0; i < RTI_NX; ++i) s->x[i] += dx[i];
    for (i = 0; i < RTI_NZ; ++i) s->u[i] += z[RTI_NX + i];
    for (k = 0; k < RTI_N; ++k) {
      for (i = 0; i < RTI_NX; ++i)
        dxn[i] = s->xend[k * RTI_NX + i] - s->x[(k + 1) * RTI_NX + i];
      rti_gemv(RTI_NX, RTI_NX, 1, s->A + k * RTI_NX * RTI_NX, dx, dxn);
      rti_gemv(RTI_NX, RTI_NU, 1, s->B + k * RTI_NX * RTI_NU, z + RTI_NX + k * RTI_NV, dxn);
      for (i = 0; i < RTI_NX; ++i) s->x[(k + 1) * RTI_NX + i] += dxn[i];
      rti_copy(RTI_NX, dxn, dx);
    }
  }
  if (!rti_all_finite((RTI_N + 1) * RTI_NX, s->x) || !rti_all_finite(RTI_NZ, s->u)) {
    rti_undo_step(s);
    rti_feedback_failed(s);
    return s->status = rti_fallback_estimate(s, x_est, RTI_QP_FAILED);
  }
  rti_copy(RTI_NX, s->x + RTI_N * RTI_NX, s->xest);
  rti_copy(RTI_NX, s->xest, x_est);
  rti_copy(RTI_NX, s->xest, s->x_meas);
  s->have_meas = 1;
  if (refused) return s->status = RTI_IMPLAUSIBLE_INPUT; /* the step's estimate, written */
  return s->status = qs == RTI_QP_SOLVED ? RTI_SOLVED : RTI_QP_ITERATION_LIMIT;
}

/* dot[c + t] = v'X_{c+t} for t < w (w <= 8, a constant at each call), v = X's column j
 * from row r: each sum in the order of one column at a time, but w independent sums in
 * flight (one dot after another was a chain of dependent additions, most of the QR's
 * time). */
static void rti_qr_dots(rti_int m, const rti_real *X, rti_int r, rti_int j, rti_int c, rti_int w,
                        rti_real *dot)
{
  const rti_real *v = X + m * j, *xc = X + m * c;
  rti_real d[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  rti_int i, t;
  for (i = r; i < m; ++i)
    for (t = 0; t < w; ++t) d[t] += v[i] * xc[i + m * t];
  for (t = 0; t < w; ++t) dot[c + t] = d[t];
}

/* Householder QR of the m x (n + 1) column-major matrix X in row-echelon form: column
 * j gets the next free pivot row unless it has (numerically) nothing left below the
 * rows already used, then piv[j] = -1. The last column (the right-hand side) is only
 * transformed. Works for m < n and for zero columns (held or unused variables): no
 * row's information is dropped by a skipped column. dot: n + 1 entries of scratch. */
static void rti_qr_echelon(rti_int m, rti_int n, rti_real *X, rti_int *piv, rti_real *dot)
{
  rti_int j, i, c, r = 0;
  for (j = 0; j < n; ++j) {
    rti_real norm = 0, big = 0, alpha, vnorm2 = 0;
    piv[j] = -1;
    if (r >= m) continue;
    for (i = 0; i < m; ++i) big = rti_fmax(big, rti_fabs(X[i + m * j]));
    for (i = r; i < m; ++i) norm += X[i + m * j] * X[i + m * j];
    norm = sqrt(norm);
    if (norm <= RTI_QR_TOL_DEP * big || norm == 0) continue;
    alpha = X[r + m * j] > 0 ? -norm : norm;
    X[r + m * j] -= alpha; /* v = x - alpha e_r, kept in place during the update */
    for (i = r; i < m; ++i) vnorm2 += X[i + m * j] * X[i + m * j];
    /* v'X_c eight later columns at a time, then four, then one (rti_qr_dots) */
    for (c = j + 1; c + 7 <= n; c += 8) rti_qr_dots(m, X, r, j, c, 8, dot);
    for (; c + 3 <= n; c += 4) rti_qr_dots(m, X, r, j, c, 4, dot);
    for (; c <= n; ++c) rti_qr_dots(m, X, r, j, c, 1, dot);
    for (c = j + 1; c <= n; ++c) {
      const rti_real f = 2 * dot[c] / vnorm2;
      for (i = r; i < m; ++i) X[i + m * c] -= f * X[i + m * j];
    }
    X[r + m * j] = alpha;
    for (i = r + 1; i < m; ++i) X[i + m * j] = 0;
    piv[j] = r++;
  }
}

/* Arrival cost update with node 0 at the preparation point:
 *   min over x0, u0 of |Pa (x0 - xbar)|^2 + |V (yref_0 - Hx x0 - Hu u0 - ht)|^2
 *                      + |Wp (x1 - Xx x0 - Xu u0 - xt)|^2 = |Pa+ (x1 - xbar+)|^2 + const. */
static void rti_arrival_update(rti_solver *s)
{
  enum { m = 2 * RTI_NX + RTI_NY, n = 2 * RTI_NX + RTI_NV };
  rti_real *X = RTI_QR_IN_PME ? s->PME : s->qr;
  rti_real ht[RTI_NY], xt[RTI_NX], dot[n + 1];
  rti_int i, j;
  const rti_real *Jx = s->Jx, *Ju = s->Ju, *A0 = s->A, *B0 = s->B;
  rti_zero(m * (n + 1), X);
  /* linearisation offsets: r(x, u) ~ Jx x + Ju u + ht, x1 ~ A0 x + B0 u + xt */
  for (i = 0; i < RTI_NY; ++i) ht[i] = s->res[i] + s->yref[i];
  rti_gemv(RTI_NY, RTI_NX, -1, Jx, s->x0_lin, ht);
  rti_gemv(RTI_NY, RTI_NU, -1, Ju, s->u0_lin, ht);
  rti_copy(RTI_NX, s->xend, xt);
  rti_gemv(RTI_NX, RTI_NX, -1, A0, s->x0_lin, xt);
  rti_gemv(RTI_NX, RTI_NU, -1, B0, s->u0_lin, xt);
  /* rows of the prior */
  for (j = 0; j < RTI_NX; ++j)
    for (i = 0; i < RTI_NX; ++i) X[i + m * j] = s->Pa[i + RTI_NX * j];
  for (i = 0; i < RTI_NX; ++i) {
    rti_real acc = 0;
    for (j = 0; j < RTI_NX; ++j) acc += s->Pa[i + RTI_NX * j] * s->xbar[j];
    X[i + m * n] = -acc;
  }
  /* rows of node 0's residual, weighted by V = sqrt(diag W) */
  for (i = 0; i < RTI_NY; ++i) {
    rti_real v = sqrt(s->W[i + RTI_NY * i]);
    rti_int r = RTI_NX + i;
    for (j = 0; j < RTI_NX; ++j) X[r + m * j] = -v * Jx[i + RTI_NY * j];
    /* the Huber split variables (controls RTI_NUP..) are held at their values: free,
       they would absorb their row and drop the penalised control's information */
    for (j = 0; j < RTI_NUP; ++j) X[r + m * (RTI_NX + j)] = -v * Ju[i + RTI_NY * j];
    X[r + m * n] = v * (s->yref[i] - ht[i]);
    for (j = RTI_NUP; j < RTI_NU; ++j) X[r + m * n] += v * Ju[i + RTI_NY * j] * s->u0_lin[j];
  }
  /* rows of the dynamics with the process noise weight */
  for (i = 0; i < RTI_NX; ++i) {
    rti_real w = s->Wproc[i];
    rti_int r = RTI_NX + RTI_NY + i;
    for (j = 0; j < RTI_NX; ++j) X[r + m * j] = -w * A0[i + RTI_NX * j];
    for (j = 0; j < RTI_NU; ++j) X[r + m * (RTI_NX + j)] = -w * B0[i + RTI_NX * j];
    X[r + m * (RTI_NX + RTI_NV + i)] = w;
    X[r + m * n] = -w * xt[i];
  }
  rti_qr_echelon(m, n, X, s->qrpiv, dot);
  /* The rows below the pivots of (x0, u0) carry everything known about x1: they are the
   * new square-root weight (row-echelon, not necessarily triangular), and the prior
   * solves Pa xbar = -rho there; a direction no row sees keeps the current estimate. */
  {
    const rti_int o = RTI_NX + RTI_NV;
    rti_int r0 = 0, t, c;
    rti_real rho3[RTI_NX];
    for (j = 0; j < o; ++j) r0 += s->qrpiv[j] >= 0;
    for (t = 0; t < RTI_NX; ++t) {
      rti_int row = r0 + t;
      for (c = 0; c < RTI_NX; ++c) s->Pa[t + RTI_NX * c] = row < m ? X[row + m * (o + c)] : 0;
      rho3[t] = row < m ? X[row + m * n] : 0;
    }
    for (c = RTI_NX - 1; c >= 0; --c) {
      rti_int prow = s->qrpiv[o + c];
      if (prow < 0) {
        s->xbar[c] = s->x[RTI_NX + c];
        continue;
      }
      t = prow - r0;
      {
        rti_real acc = -rho3[t];
        for (j = c + 1; j < RTI_NX; ++j) acc -= s->Pa[t + RTI_NX * j] * s->xbar[j];
        s->xbar[c] = acc / s->Pa[t + RTI_NX * c];
      }
    }
  }
}

/* Moves the window one interval: arrival cost from node 0, then everything shifts; the
 * newest node is predicted as the last one until the next measurement. */
rti_int rti_shift(rti_solver *s)
{
  rti_int k, i;
  rti_arrival_update(s);
  rti_shift_weights(s);
  rti_shift_active_set(s);
  rti_shift_good_plan(s);
  for (k = 0; k < RTI_N; ++k) rti_copy(RTI_NX, s->x + (k + 1) * RTI_NX, s->x + k * RTI_NX);
  for (k = 0; k + 1 < RTI_N; ++k) {
    rti_copy(RTI_NV, s->u + (k + 1) * RTI_NV, s->u + k * RTI_NV);
    rti_copy(RTI_NY, s->yref + (k + 1) * RTI_NY, s->yref + k * RTI_NY);
  }
  /* stage N-1 now ends at the newest node: its state measurement is the last terminal one */
  for (i = 0; i < RTI_NYN; ++i) s->yref[(RTI_N - 1) * RTI_NY + i] = s->yrefN[i];
  RTI_INTEGRATOR_SHIFT
  return RTI_SOLVED;
}
