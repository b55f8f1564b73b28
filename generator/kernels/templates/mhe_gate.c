/* The MHE's measurement gate and the window's measurement weights.
 *
 * Weights: every stage of the window carries a 0/1 weight per row of its NYN state
 * measurements (s->wmask, NY per stage: the applied controls' and the Huber rows are
 * always 1). A refused entry of y enters the window with weight 0: it
 * neither pulls the estimate nor is repeated by the shift, and the arrival-cost update,
 * which reads node 0's linearised rows, finds a zero row in it, no information. The
 * condensing evaluates each stage's residual through rti_stage_res, redefined below
 * for this unit: a row of weight 0 gets residual 0 (r = its reference, which the
 * condensing subtracts) and zero Jacobians, exactly as if the row were not in the cost.
 *
 * Gate (feedback, per entry i of the newest measurement y): refused when outside its
 * plausibility range, or, while entry i's gate is armed, when
 *   |y_i - yhat_i| > RTI_PRED_GATE_SIGMAS sigma_i,
 * yhat = h(x_N) + JxN d_N the window's prediction of the newest measurement (the newest
 * node with the shooting gaps' free response, from prepare) and sigma_i = WN_ii^-1/2,
 * the measurement noise's standard deviation. A frame with more than half of its entries
 * refused is refused whole (a frame fault: its entries near their predictions are as
 * wrong as the others), and so is a frame of exact zeros with an entry refused (a
 * dropped frame read as zeros: noisy sensors do not all read 0.0 at once while the
 * prediction of one of them is far from it, and the entries whose true values happen to
 * be near 0 would pass their gates and pull the estimate). Entry i's gate is disarmed after
 * RTI_GATE_STREAK refusals in a row (a real jump of what it measures is then followed:
 * its next samples are held only to the loose gate of RTI_JUMP_GATE_SIGMAS, 1e4
 * standard deviations, beyond which no jump is physical: GPS 100 m, a wheel speed 10
 * rad/s in the vehicle) and armed again after N samples in a row inside the tight gate
 * (the window has caught up).
 * The applied controls keep the loose gate of RTI_GATE_SIGMAS (1e5) standard
 * deviations from the plan's control (that control is only the previous guess). A
 * refused applied control is replaced by the last accepted one (the row's value the
 * shift repeated), with its weight: a control row of weight 0 would leave that control
 * free, and a window of them without a prior (unobservable).
 *
 * Template: pasted after ocp_rti.c, before ocp_condense.c (whose rti_prepare_stage
 * calls rti_stage_res with s in scope and x = s->x + k NX); the unit defines RTI_NMC. */

/* The thresholds (RTI_PRED_GATE_SIGMAS, RTI_JUMP_GATE_SIGMAS, RTI_GATE_STREAK) and the verdicts
 * (RTI_REFUSED_*) are the generated header's. */

/* Stage k's residual (the model's) with the rows of weight 0 cleared. */
static void rti_masked_stage_res(const rti_solver *s, const rti_real *x, const rti_real *u,
                                 const rti_real *p, rti_real *r, rti_real *drdx, rti_real *drdu)
{
  const rti_int k = (rti_int)((x - s->x) / RTI_NX);
  const rti_int *w = s->wmask + k * RTI_NY;
  rti_int i, j;
  rti_stage_res(x, u, p, r, drdx, drdu);
  for (i = 0; i < RTI_NYN; ++i) {
    if (w[i]) continue;
    r[i] = s->yref[k * RTI_NY + i];
    for (j = 0; j < RTI_NX; ++j) drdx[i + RTI_NY * j] = 0;
    for (j = 0; j < RTI_NU; ++j) drdu[i + RTI_NY * j] = 0;
  }
}
#define rti_stage_res(x, u, p, r, drdx, drdu) rti_masked_stage_res(s, x, u, p, r, drdx, drdu)

/* Every measurement row of the window and of the newest frame weighted 1; no gate yet. */
static void rti_gate_init(rti_solver *s)
{
  rti_int i;
  for (i = 0; i < RTI_N * RTI_NY; ++i) s->wmask[i] = 1;
  for (i = 0; i < RTI_NY; ++i) {
    s->ymask[i] = 1;
    s->refused[i] = RTI_REFUSED_NONE;
    s->streak[i] = 0;
    s->rearm[i] = RTI_N; /* from init: no gate until a sample inside it (the window may */
    s->settled[i] = 0;   /* start far from the truth), the tight one after N in a row */
  }
}

/* yhat = h(x_N) + JxN d_N: the window's prediction of the newest measurement. */
static void rti_predicted_measurement(const rti_solver *s, rti_real *yhat)
{
  const rti_real *resN = s->res + RTI_N * (RTI_NY > RTI_NYN ? RTI_NY : RTI_NYN);
  rti_int i;
  for (i = 0; i < RTI_NYN; ++i) yhat[i] = s->yN_prep[i] + resN[i];
  rti_gemv(RTI_NYN, RTI_NX, 1, s->JxN, s->d + RTI_N * RTI_NX, yhat);
}

/* Entry i of y refused (RTI_REFUSED_*) or not; *within: its innovation inside the gate. */
static rti_int rti_gate_entry(const rti_solver *s, rti_int i, rti_real y, rti_real yhat,
                              rti_int *within)
{
  const rti_real e2 = (y - yhat) * (y - yhat) * s->WN[i + RTI_NYN * i];
  const rti_real lim = s->rearm[i] == 0 ? RTI_PRED_GATE_SIGMAS : RTI_JUMP_GATE_SIGMAS;
  *within = e2 <= RTI_PRED_GATE_SIGMAS * RTI_PRED_GATE_SIGMAS;
  if (!(y >= rti_y_lo[i] && y <= rti_y_hi[i])) return RTI_REFUSED_RANGE;
  return s->settled[i] && e2 > lim * lim ? RTI_REFUSED_GATE : RTI_REFUSED_NONE;
}

/* The streak rule of entry i after this sample's verdict (refused) and innovation
 * (within: inside the gate, armed or not): RTI_GATE_STREAK refusals in a row disarm
 * its gate, N samples in a row within it arm it again. */
static void rti_gate_count(rti_solver *s, rti_int i, rti_int refused, rti_int within)
{
  if (refused) {
    if (++s->streak[i] >= RTI_GATE_STREAK) s->rearm[i] = RTI_N;
  } else {
    s->streak[i] = 0;
  }
  if (s->rearm[i] > 0 && !refused) s->rearm[i] = within ? s->rearm[i] - 1 : RTI_N;
  if (!refused && within) s->settled[i] = 1;
}

/* feedback's gate: refused[] for y (NYN) and the measured controls (NMC) of u_applied,
 * the newest frame's weights ymask, and y's refused entries replaced in yw by their
 * prediction (the prepared QP still holds their
 * curvature: a measurement equal to the prediction moves nothing). The number of
 * refused entries. */
static rti_int rti_gate(rti_solver *s, const rti_real *y, const rti_real *u_applied, rti_real *yw)
{
  rti_real yhat[RTI_NYN > 0 ? RTI_NYN : 1];
  rti_int i, n = 0, zeros = 0, within[RTI_NYN > 0 ? RTI_NYN : 1];
  rti_predicted_measurement(s, yhat);
  for (i = 0; i < RTI_NYN; ++i) {
    n += (s->refused[i] = rti_gate_entry(s, i, y[i], yhat[i], within + i)) != RTI_REFUSED_NONE;
    zeros += y[i] == 0;
  }
  if (2 * n > RTI_NYN || (n > 0 && zeros == RTI_NYN))
    for (i = 0; i < RTI_NYN; ++i) s->refused[i] = RTI_REFUSED_FRAME;
  for (i = 0, n = 0; i < RTI_NYN; ++i) {
    const rti_int refused = s->refused[i] != RTI_REFUSED_NONE;
    rti_gate_count(s, i, refused, within[i]);
    s->ymask[i] = !refused;
    yw[i] = refused ? yhat[i] : y[i];
    n += refused;
  }
  for (i = 0; i < RTI_NMC; ++i) { /* the applied controls against the plan's */
    const rti_int r = RTI_NYN + i, c = rti_meas_ctrl[i];
    const rti_real d = u_applied[c] - s->u[(RTI_N - 1) * RTI_NV + c];
    s->refused[r] = !rti_all_plausible(1, u_applied + c)
                        ? RTI_REFUSED_RANGE
                        : d * d * s->W[r + RTI_NY * r] > RTI_GATE_SIGMAS * RTI_GATE_SIGMAS
                              ? RTI_REFUSED_GATE
                              : RTI_REFUSED_NONE;
    n += s->refused[r] != RTI_REFUSED_NONE;
  }
  /* a control that is not measured is not used: beyond PLAUSIBLE_MAX it only shows */
  n += !rti_all_plausible(RTI_NUP, u_applied);
  if (n > 0) ++s->refused_samples;
  return n;
}

/* A feedback that solves nothing (a NaN input, not prepared): the whole frame enters
 * the window with weight 0; an applied control that is finite and plausible is still
 * stage N-1's, another is replaced by the last accepted one. */
static void rti_refuse_frame(rti_solver *s, const rti_real *u_applied)
{
  rti_int i;
  for (i = 0; i < RTI_NYN; ++i) {
    s->refused[i] = RTI_REFUSED_FRAME;
    s->ymask[i] = 0;
    rti_gate_count(s, i, 1, 0);
  }
  for (i = 0; i < RTI_NMC; ++i) {
    const rti_int r = RTI_NYN + i, c = rti_meas_ctrl[i], ok = rti_all_plausible(1, u_applied + c);
    s->refused[r] = ok ? RTI_REFUSED_NONE : RTI_REFUSED_FRAME;
    if (ok) s->yref[(RTI_N - 1) * RTI_NY + r] = u_applied[c];
  }
  ++s->refused_samples;
}

/* The weights move with the window (rti_shift): stage N-1's measurements are the newest
 * frame's, its controls (the next applied ones) weighted 1, the next frame 1. */
static void rti_shift_weights(rti_solver *s)
{
  rti_int k, i;
  for (k = 0; k + 1 < RTI_N; ++k)
    for (i = 0; i < RTI_NY; ++i) s->wmask[k * RTI_NY + i] = s->wmask[(k + 1) * RTI_NY + i];
  for (i = 0; i < RTI_NY; ++i)
    s->wmask[(RTI_N - 1) * RTI_NY + i] = i < RTI_NYN ? s->ymask[i] : 1;
  for (i = 0; i < RTI_NYN; ++i) s->ymask[i] = 1;
}

/* The last feedback's verdict per entry of y, then per measured control (RTI_REFUSED_*). */
const rti_int *rti_get_refused(const rti_solver *s) { return s->refused; }

/* Feedbacks that refused an entry since init. */
long rti_refused_samples(const rti_solver *s) { return s->refused_samples; }

/* Stage k's (0..N-1, clamped) measurement weights: 1 used, 0 refused (NY entries: the
 * state measurements, then the measured controls' and the Huber rows, always 1). */
const rti_int *rti_get_measurement_weights(const rti_solver *s, rti_int stage)
{
  const rti_int k = stage < 0 ? 0 : stage >= RTI_N ? RTI_N - 1 : stage;
  return s->wmask + k * RTI_NY;
}
