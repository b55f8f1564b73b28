/* Fault recovery and the output contract of the RTI solvers. Template: pasted before
 * ocp_rti.c and the phases, which call it, after rti_linalg.c and the QP; the unit
 * defines rti_interval_memory().
 *
 * The last good plan. Every prepare that linearises and factors without a failure keeps
 * its plan (x, u; an MHE also its arrival cost) as the last good one, and the shift moves
 * it with the plan. A plan that a feedback step made unusable (non-finite, controls off
 * their bounds), or that a later prepare cannot integrate or factor, is replaced by it:
 * the failed prepare re-initialises the trajectory from the last good plan (shifted as
 * many samples as have passed), clears the warm starts that carried the blow-up (the
 * integrators' stages and Newton factorisations, the QP's active set) and tries once
 * more within the same call. A single absurd measurement therefore costs no more than
 * the samples it lasts.
 *
 * The output contract. Whatever feedback returns, the control it writes (an MHE: the
 * estimate) is finite and, for the NMPC, within the stage-0 control bounds; a status
 * that says usable (SOLVED, QP_ITERATION_LIMIT) comes with the step's control. Any other
 * status writes the fallback: the control given with rti_set_fallback_control if one is,
 * else the last good plan's first control, clamped to the bounds (an MHE: the last good
 * plan's newest node). */

/* Largest magnitude of a measurement or reference feedback and set_reference accept: a
 * finite value beyond it is a sensor or unit fault (RTI_IMPLAUSIBLE_INPUT). */
#ifndef RTI_PLAUSIBLE_MAX
#define RTI_PLAUSIBLE_MAX 1e8
#endif

/* An MHE refuses a measurement this many standard deviations from its prediction. */
#ifndef RTI_GATE_SIGMAS
#define RTI_GATE_SIGMAS 1e5
#endif

#if RTI_FREE_X0
/* Every entry finite and within RTI_PLAUSIBLE_MAX in magnitude (NaN fails both tests):
 * the MHE's applied controls (mhe_gate.c). */
static rti_int rti_all_plausible(rti_int n, const rti_real *v)
{
  rti_int i;
  for (i = 0; i < n; ++i)
    if (!(v[i] >= -RTI_PLAUSIBLE_MAX && v[i] <= RTI_PLAUSIBLE_MAX)) return 0;
  return 1;
}
#endif

/* The plan a successful prepare linearised at becomes the last good one. */
static void rti_keep_good_plan(rti_solver *s)
{
  rti_copy((RTI_N + 1) * RTI_NX, s->x, s->good_x);
  rti_copy(RTI_NZ, s->u, s->good_u);
#if RTI_FREE_X0
  rti_copy(RTI_NX * RTI_NX, s->Pa, s->good_Pa);
  rti_copy(RTI_NX, s->xbar, s->good_xbar);
#endif
  s->good_valid = 1;
}

/* The last good plan moves with the plan (rti_shift): node N and stage N-1 stay. */
static void rti_shift_good_plan(rti_solver *s)
{
  rti_int k;
  for (k = 0; k < RTI_N; ++k)
    rti_copy(RTI_NX, s->good_x + (k + 1) * RTI_NX, s->good_x + k * RTI_NX);
  for (k = 0; k + 1 < RTI_N; ++k)
    rti_copy(RTI_NV, s->good_u + (k + 1) * RTI_NV, s->good_u + k * RTI_NV);
}

/* The state the held guess starts from: the last accepted measurement (an MHE: its
 * last estimate), else the last good plan's first state, else 0. */
static void rti_held_state(const rti_solver *s, rti_real *x)
{
  rti_int i;
  const rti_real *v = s->have_meas ? s->x_meas : s->good_valid ? s->good_x : s->x;
  for (i = 0; i < RTI_NX; ++i) x[i] = v[i] - v[i] == 0 ? v[i] : 0;
}

/* The QP's step z (n entries) clamped to its bounds: the last iterate of a solve that
 * hit its iteration limit may leave them by the QP's tolerance or more, and the step
 * sets every stage's controls of the plan the solver reports. A NaN stays (the plan's
 * check refuses it). */
static void rti_clamp_step(rti_int n, rti_real *z, const rti_real *lb, const rti_real *ub)
{
  rti_int i;
  for (i = 0; i < n; ++i) {
    if (z[i] < lb[i]) z[i] = lb[i];
    if (z[i] > ub[i]) z[i] = ub[i];
  }
}

/* The rows' tolerance of a capped QP's iterate, relative to the bound. */
#define RTI_ROW_TOL (1e-6 > 1000 * RTI_EPS ? 1e-6 : 1000 * RTI_EPS)

/* A QP status whose step feedback takes: SOLVED, or the iteration cap's last iterate if
 * it keeps the QP's rows (z, the QP's variables, against lbA/ubA, within RTI_ROW_TOL;
 * recomputed, as the clamp to the simple bounds has moved z): the dual active set's
 * iterates are primal feasible only at its end, and an iterate that leaves a hard row
 * (a state bound: the MHE's friction at 1e4 against [0.01, 10] after one change of
 * twenty) wrecks the plan the next samples start from. */
static rti_int rti_step_usable(const rti_qp_workspace *w, rti_int qs, const rti_real *z,
                               const rti_real *lbA, const rti_real *ubA)
{
  rti_int r, j;
  if (qs == RTI_QP_SOLVED) return 1;
  if (qs != RTI_QP_MAX_ITER) return 0;
  for (r = 0; r < w->m; ++r) {
    rti_real a = 0;
    for (j = 0; j < w->n; ++j) a += w->A[r * w->n + j] * z[j];
    if (lbA[r] > -RTI_INF && !(a >= lbA[r] - RTI_ROW_TOL * (1 + rti_fabs(lbA[r])))) return 0;
    if (ubA[r] < RTI_INF && !(a <= ubA[r] + RTI_ROW_TOL * (1 + rti_fabs(ubA[r])))) return 0;
  }
  return 1;
}

/* The plan re-initialised, the warm starts cleared; the user's data stay. From the last
 * good plan, or, with `held` (or before any good plan), the held state on every node and
 * init's controls: the guess a user would give after init. */
static void rti_recover_plan(rti_solver *s, rti_int held)
{
  rti_int k;
  if (s->good_valid && !held) {
    rti_copy((RTI_N + 1) * RTI_NX, s->good_x, s->x);
    rti_copy(RTI_NZ, s->good_u, s->u);
  } else {
    rti_held_state(s, s->x);
    for (k = 1; k <= RTI_N; ++k) rti_copy(RTI_NX, s->x, s->x + k * RTI_NX);
    for (k = 0; k < RTI_NZ; ++k) s->u[k] = rti_fmin(rti_fmax(0, s->lbu[k]), s->ubu[k]);
  }
#if RTI_FREE_X0
  if (s->good_valid) {
    rti_copy(RTI_NX * RTI_NX, s->good_Pa, s->Pa);
    rti_copy(RTI_NX, s->good_xbar, s->xbar);
  }
  if (held) rti_copy(RTI_NX, s->x, s->xbar);
#endif
  for (k = 0; k < RTI_N; ++k) {
    rti_integrator *m = rti_interval_memory(s, k);
    m->warm = 0;
    m->lu_valid = 0;
  }
  rti_qp_cold_start(&s->qp);
  s->recover = 0;
  s->prepared = 0;
  ++s->recoveries;
}

/* The user's reset: the plan back to the last good one, the warm starts cleared. */
rti_int rti_reset(rti_solver *s)
{
  rti_recover_plan(s, 0);
  return RTI_SOLVED;
}

/* The control feedback writes when no step is usable (u = 0 forgets a given one). */
rti_int rti_set_fallback_control(rti_solver *s, const rti_real *u)
{
  if (!u) {
    s->fallback_set = 0;
    return RTI_SOLVED;
  }
  if (!rti_all_finite(RTI_NU, u)) return RTI_NAN_INPUT;
  rti_copy(RTI_NU, u, s->fallback_u);
  s->fallback_set = 1;
  return RTI_SOLVED;
}

#if RTI_FREE_X0
/* Writes the fallback estimate (NX) into x_est and returns status: the last good plan's
 * newest node, else the last estimate, each entry finite (else 0). */
static rti_int rti_fallback_estimate(rti_solver *s, rti_real *x_est, rti_int status)
{
  const rti_real *v = s->good_valid ? s->good_x + RTI_N * RTI_NX : s->xest;
  rti_int i;
  for (i = 0; i < RTI_NX; ++i) x_est[i] = v[i] - v[i] == 0 ? v[i] : 0;
  ++s->fallbacks;
  return status;
}

#else
/* Entry i of v, finite (else 0) and clamped to stage 0's bounds of control i. */
static rti_real rti_safe_control(const rti_solver *s, const rti_real *v, rti_int i)
{
  rti_real a = v[i] - v[i] == 0 ? v[i] : 0;
  return rti_fmin(rti_fmax(a, s->lbu[i]), s->ubu[i]);
}

/* Writes the fallback control (NU) into u0 and returns status. */
static rti_int rti_fallback(rti_solver *s, rti_real *u0, rti_int status)
{
  const rti_real *v = s->fallback_set ? s->fallback_u : s->good_valid ? s->good_u : s->u;
  rti_int i;
  for (i = 0; i < RTI_NU; ++i) u0[i] = rti_safe_control(s, v, i);
  ++s->fallbacks;
  return status;
}

/* The step's plan is usable: every state and control finite, every stage's controls
 * (and slacks) within their bounds up to rounding (the output is clamped to them). */
static rti_int rti_plan_usable(const rti_solver *s)
{
  rti_int i;
  if (!rti_all_finite((RTI_N + 1) * RTI_NX, s->x) || !rti_all_finite(RTI_NZ, s->u)) return 0;
  for (i = 0; i < RTI_NZ; ++i) {
    rti_real tol = 1e-6 * (1 + fabs(s->u[i]));
    if (s->u[i] < s->lbu[i] - tol || s->u[i] > s->ubu[i] + tol) return 0;
  }
  return 1;
}

#endif

/* A step that left the plan unusable is undone: the plan goes back to the one this
 * sample's prepare linearised at (the last good one). */
static void rti_undo_step(rti_solver *s)
{
  rti_copy((RTI_N + 1) * RTI_NX, s->good_x, s->x);
  rti_copy(RTI_NZ, s->good_u, s->u);
}

/* After a feedback without a usable step: the plan it kept is this sample's prepared
 * one, which the QP could not use, so the next prepare starts from the held state. */
static void rti_feedback_failed(rti_solver *s) { s->recover = 2; }

/* prepare's one try (the phases' rti_prepare_once) and, after a failure, a second one
 * with cold warm starts: from the last good plan, or from the held state when the first
 * try already started from it (s->recover: 1 the last good plan, 2 the held state). A
 * plan that fails twice is left at the held guess, and the next prepare starts from it
 * cold. s->retried counts the prepares in a row whose first try failed. */
static rti_int rti_prepare_once(rti_solver *s);
rti_int rti_prepare(rti_solver *s)
{
  rti_int st, from = s->recover;
  if (from) rti_recover_plan(s, from == 2);
  st = rti_prepare_once(s);
  s->retried = st != RTI_SOLVED ? s->retried + 1 : 0;
  if (st != RTI_SOLVED) {
    /* the held state also when the sample before needed its second try: the last good
       plan it started from is what the failures come from (a plan a long absurd
       reference drove away, shifted sample after sample) */
    rti_recover_plan(s, from >= 1 || s->retried > 1);
    st = rti_prepare_once(s);
    if (st != RTI_SOLVED) {
      rti_recover_plan(s, 1);
      s->recover = 2;
    }
  }
  if (st == RTI_SOLVED) rti_keep_good_plan(s);
  return st;
}
