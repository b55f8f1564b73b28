/* The NMPC's real-time iteration: prepare (linearise, condense, factor) before the
 * state is measured, feedback (embed x0, solve, step), shift. Template: pasted after
 * ocp_rti.c and ocp_condense.c. */

/* Nothing to add: the feedback's matrices G and AX0 come from the condensing's own
 * tasks, and the QP Hessian is Hc. */
static void rti_phase_terminal_block(rti_solver *s, rti_int j, const rti_real *X)
{
  (void)s;
  (void)j;
  (void)X;
}

#if RTI_QP_SCALING
/* Single precision: the QP in the variables zs = z ./ qscale, qscale_i = 1 / sqrt(Hc_ii),
 * so that its Hessian has a unit diagonal. The Cholesky's pivot test is relative to the
 * largest diagonal entry, and the condensed Hessian's diagonal spans more decades than
 * float's digits (the first controls move the whole horizon, the last ones little):
 * unscaled, the factor finds H singular and the proximal fallback's weight distorts the
 * step. Hc, the rows (their columns) and the bounds are scaled in prepare, the gradient
 * in feedback, the solution back after the solve. */
static void rti_qp_scale_hessian(rti_solver *s)
{
  rti_int i, j;
  for (j = 0; j < RTI_NZ; ++j) {
    rti_real d = s->Hc[j + RTI_NZ * j];
    s->qscale[j] = d > 0 ? 1 / sqrt(d) : 1;
  }
  for (j = 0; j < RTI_NZ; ++j)
    for (i = 0; i <= j; ++i) s->Hc[i + RTI_NZ * j] *= s->qscale[i] * s->qscale[j];
}

static void rti_qp_scale_rows(rti_solver *s, rti_int r0, rti_int r1)
{
  rti_int r, j;
  for (r = r0; r < r1; ++r)
    for (j = 0; j < RTI_NZ; ++j) s->Ac[r * RTI_NZ + j] *= s->qscale[j];
}

static void rti_qp_scale_bounds(rti_solver *s)
{
  rti_int i;
  for (i = 0; i < RTI_NZ; ++i) {
    if (s->lbz[i] > -RTI_INF) s->lbz[i] /= s->qscale[i];
    if (s->ubz[i] < RTI_INF) s->ubz[i] /= s->qscale[i];
  }
}

/* v .* qscale in place: the gradient into the scaled variables, or the solution back */
static void rti_qp_scale_vector(const rti_solver *s, rti_real *v)
{
  rti_int i;
  for (i = 0; i < RTI_NZ; ++i) v[i] *= s->qscale[i];
}
#else
#define rti_qp_scale_hessian(s) ((void)0)
#define rti_qp_scale_rows(s, r0, r1) ((void)0)
#define rti_qp_scale_bounds(s) ((void)0)
#define rti_qp_scale_vector(s, v) ((void)0)
#endif

/* No parts (RTI_HESSIAN_PARTS is 0 with a fixed initial state): the QP Hessian is Hc. */
static void rti_qp_hessian_part(rti_solver *s, rti_int part)
{
  (void)s;
  (void)part;
}

/* The QP Hessian is Hc itself (round 2 of rti_linearise_and_condense), checked, its
 * factorisation begun. */
static const rti_real *rti_qp_hessian_task(rti_solver *s)
{
  rti_int k;
  for (k = 0; k < RTI_N; ++k) /* the rows' tasks checked them (rti_condense_hessian_row) */
    if (!s->hrow_finite[k]) {
      s->qp_hessian_status = RTI_QP_BAD_INPUT;
      return 0;
    }
  rti_qp_scale_hessian(s);
  rti_qp_factor_hessian_begin(&s->qp, s->Hc);
  return s->Hc;
}

/* Part `part` of RTI_ROW_TASKS of the rows' row-by-row factorisation (round 2, after
 * the Hessian task). */
static void rti_qp_rows_task(rti_solver *s, rti_int part)
{
  rti_qp_scale_rows(s, part * RTI_NC / RTI_ROW_TASKS, (part + 1) * RTI_NC / RTI_ROW_TASKS);
  s->qp_rows_status[part] =
      s->qp_hessian_status != RTI_QP_SOLVED
          ? s->qp_hessian_status
          : rti_qp_factor_rows_range(&s->qp, s->Ac, part * RTI_NC / RTI_ROW_TASKS,
                                     (part + 1) * RTI_NC / RTI_ROW_TASKS);
}

/* The last task of round 2, once the row tasks and the gradient are done: the QP's
 * bounds, the end of its factorisation (the kept active set rebuilt) and, with the OCP
 * statement `warmstart predicted`, the QP at the predicted state (see rti_prepare), on
 * the thread that gets it while the others compute the dx0 parts. */
static void rti_phase_final_task(rti_solver *s)
{
  rti_int k, i;
  for (i = 0; i < RTI_NZ; ++i) { /* every stage's controls and slacks, the terminal slacks */
    s->lbz[i] = s->lbu[i] <= -RTI_INF ? -RTI_INF : s->lbu[i] - s->u[i];
    s->ubz[i] = s->ubu[i] >= RTI_INF ? RTI_INF : s->ubu[i] - s->u[i];
  }
  rti_qp_scale_bounds(s);
  k = s->qp_hessian_status;
  for (i = 0; i < RTI_ROW_TASKS && k == RTI_QP_SOLVED; ++i) k = s->qp_rows_status[i];
  if (k == RTI_QP_SOLVED) k = rti_qp_factor_rows_finish(&s->qp, s->Ac);
  s->qp_factor_status = k;
  /* The active set for the predicted state: the QP at dx0 = 0 (x0 = the shifted plan's
   * first state, what the previous sample predicted). The measured x0 is close to it,
   * so feedback starts from this active set and its solve needs few changes even when
   * many constraints switch at once (an obstacle entering the horizon); the iterations
   * move from the measurement-to-control delay into the preparation. Its result is
   * only a warm start. By default (no `warmstart predicted`) feedback starts from the
   * previous sample's active set, shifted. */
#if RTI_QP_PREDICT
  if (k == RTI_QP_SOLVED) {
#if RTI_QP_SCALING
    rti_copy(RTI_NZ, s->g0, s->g); /* feedback overwrites g */
    rti_qp_scale_vector(s, s->g);
    s->qp_predict_status = rti_qp_solve(&s->qp, s->g, s->lbz, s->ubz, s->lbA0, s->ubA0);
#else
    s->qp_predict_status = rti_qp_solve(&s->qp, s->g0, s->lbz, s->ubz, s->lbA0, s->ubA0);
#endif
    s->qp_predict_iterations = s->qp.iter;
  }
#endif
}

/* One try of the preparation (rti_prepare, ocp_recovery.c, retries it). */
static rti_int rti_prepare_once(rti_solver *s)
{
  rti_int k;
  s->prepared = 0;
#if RTI_NBP > 0
  rti_apply_param_bounds(s); /* the bounds given by parameters, from each node's */
#endif
  if (rti_linearise_and_condense(s) != 0) return s->status = RTI_INTEGRATOR_FAILED;
  k = s->qp_factor_status;
#if RTI_QP_PREDICT
  if (k == RTI_QP_SOLVED && s->qp_predict_status != RTI_QP_SOLVED &&
      s->qp_predict_status != RTI_QP_MAX_ITER) {
    /* the predicted QP failed: the factorisation rebuilt from scratch (stopped at the
       cap, its active set is a warm start with the changes made so far) */
    rti_qp_cold_start(&s->qp);
    k = rti_qp_factor(&s->qp, s->Hc, s->Ac);
  }
#endif
  if (k != RTI_QP_SOLVED) {
    s->qp_status = k;
    return s->status = RTI_QP_FAILED;
  }
  s->prepared = 1;
  return s->status = RTI_SOLVED;
}

/* The feedback phase: embed x0, solve the QP, take the step, return u0 (the fallback
 * when there is no usable step, ocp_recovery.c). */
static rti_int rti_feedback_step(rti_solver *s, const rti_real *x0, rti_real *u0)
{
  rti_int i, k, qs, usable;
  if (!rti_all_finite(RTI_NX, x0)) return rti_fallback(s, u0, RTI_NAN_INPUT);
  if (!rti_in_ranges(RTI_NX, x0, rti_x_lo, rti_x_hi))
    return rti_fallback(s, u0, RTI_IMPLAUSIBLE_INPUT);
  rti_copy(RTI_NX, x0, s->x_meas);
  s->have_meas = 1;
  if (!s->prepared) return rti_fallback(s, u0, RTI_NOT_PREPARED);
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
  rti_qp_scale_vector(s, s->g);
  qs = rti_qp_solve(&s->qp, s->g, s->lbz, s->ubz, s->lbA, s->ubA);
  rti_clamp_step(RTI_NZ, s->qp.z, s->lbz, s->ubz);
  usable = rti_step_usable(&s->qp, qs, s->qp.z, s->lbA, s->ubA);
  rti_qp_scale_vector(s, s->qp.z);
  s->qp_status = qs;
  s->qp_iterations = s->qp.iter;
  s->prepared = 0;
  if (!usable) {
    /* keep the plan (this prepare's, the last good one); the next prepare starts over,
       but not after a solve the cap stopped: its plan is good and its active set, the
       next solve's warm start, has the changes made so far */
    if (qs != RTI_QP_MAX_ITER) rti_feedback_failed(s);
    return s->status = rti_fallback(s, u0, RTI_QP_FAILED);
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
  if (!rti_plan_usable(s)) { /* a garbage step (absurd references): undone */
    rti_undo_step(s);
    rti_feedback_failed(s);
    return s->status = rti_fallback(s, u0, RTI_QP_FAILED);
  }
  for (i = 0; i < RTI_NU; ++i) u0[i] = rti_safe_control(s, s->u, i);
  return s->status = qs == RTI_QP_SOLVED ? RTI_SOLVED : RTI_QP_ITERATION_LIMIT;
}

rti_int rti_feedback(rti_solver *s, const rti_real *x0, rti_real *u0)
{
  const rti_int status = rti_feedback_step(s, x0, u0);
#ifdef RTI_RATES
  rti_copy(RTI_NU, u0, s->u_applied); /* whatever the status: the control written */
#endif
  return status;
}

/* Moves the plan one interval ahead: the warm start for the next sample. */
rti_int rti_shift(rti_solver *s)
{
  rti_int k;
#ifdef RTI_RATES
  rti_copy(RTI_NU, s->u_applied, s->u_prev); /* u_{-1}: the control that was applied */
#endif
  rti_shift_active_set(s);
  rti_shift_good_plan(s);
  rti_shift_data(s);
  for (k = 0; k < RTI_N; ++k) rti_copy(RTI_NX, s->x + (k + 1) * RTI_NX, s->x + k * RTI_NX);
  for (k = 0; k + 1 < RTI_N; ++k) rti_copy(RTI_NV, s->u + (k + 1) * RTI_NV, s->u + k * RTI_NV);
  RTI_INTEGRATOR_SHIFT
  return RTI_SOLVED;
}
