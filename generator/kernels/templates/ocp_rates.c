/* Input rates of an NMPC (`rate u weight w`, `bound rate u in [lo, hi]`): the rate
 * r_k = u_k - u_{k-1} of stage k = 0..N-1, with u_{-1} = u_prev, the control applied at
 * the previous sample. In the condensed QP, whose variables are the steps du_k of the
 * controls, they need no extra state: the penalty sum_k 1/2 w (r_k + du_k - du_{k-1})^2
 * (du_{-1} = 0) adds w (2w on stages 0..N-2, whose control is in two rates) to the
 * diagonal of the controls' blocks H(k, k), -w to H(k-1, k), and w (r_k - r_{k+1}) to the
 * gradient (r_N = 0); a bound is a row lo - r_k <= du_k - du_{k-1} <= hi - r_k of stage
 * k, after its path rows, which does not depend on x0. u_prev: the plan's first control
 * at init; set_previous_control sets it; shift sets it to the control the last feedback
 * wrote (u_applied), so that after a shift u_{-1} is the control that was applied, and
 * prepare/feedback repeated without a shift keep it. Template: pasted after ocp_rti.c,
 * before ocp_condense.c (defined only with RTI_RATES). The tables rti_rate_w[NU],
 * rti_rate_u, rti_rate_lo, rti_rate_hi[NRATE] come from the generator. */

static void rti_rates_init(rti_solver *s)
{
  rti_copy(RTI_NU, s->u, s->u_prev);
  rti_copy(RTI_NU, s->u, s->u_applied);
}

rti_int rti_set_previous_control(rti_solver *s, const rti_real *u)
{
  if (!rti_all_finite(RTI_NU, u)) return RTI_NAN_INPUT;
  rti_copy(RTI_NU, u, s->u_prev);
  rti_copy(RTI_NU, u, s->u_applied); /* a shift before the next prepare keeps it */
  return RTI_SOLVED;
}

const rti_real *rti_get_previous_control(const rti_solver *s)
{
  return s->u_prev;
}

/* u_k - u_{k-1} of control i at the current plan. */
static rti_real rti_rate_now(const rti_solver *s, rti_int k, rti_int i)
{
  return s->u[k * RTI_NV + i] - (k == 0 ? s->u_prev[i] : s->u[(k - 1) * RTI_NV + i]);
}

/* The penalty's part of column k of Hc (the Hessian row task of stage k writes that
 * column: its diagonal block and the block above it, H(k-1, k)). */
static void rti_rate_hessian_column(rti_solver *s, rti_int k)
{
  rti_int i;
  for (i = 0; i < RTI_NU; ++i) {
    const rti_real w = rti_rate_w[i];
    const rti_int c = k * RTI_NV + i;
    if (w == 0) continue;
    RTI_HC(s)[c + RTI_HC_LD * c] += k < RTI_N - 1 ? 2 * w : w;
    if (k > 0) RTI_HC(s)[c - RTI_NV + RTI_HC_LD * c] -= w;
  }
}

/* The penalty's gradient, added to g0 (after rti_condense_gradient wrote it whole). */
static void rti_rate_gradient(rti_solver *s)
{
  rti_int k, i;
  for (k = 0; k < RTI_N; ++k)
    for (i = 0; i < RTI_NU; ++i)
      if (rti_rate_w[i] != 0)
        s->g0[k * RTI_NV + i] +=
            rti_rate_w[i] * (rti_rate_now(s, k, i) - (k + 1 < RTI_N ? rti_rate_now(s, k + 1, i) : 0));
}

/* The rate rows of stage k < N, from row `row` on (after its path rows). */
static void rti_rate_rows(rti_solver *s, rti_int k, rti_int row)
{
  rti_int j, c;
  for (j = 0; j < RTI_NRATE; ++j, ++row) {
    const rti_int i = rti_rate_u[j];
    const rti_real now = rti_rate_now(s, k, i);
    rti_real *a = RTI_AC_ROW(s, row);
    for (c = 0; c < RTI_NZ; ++c) a[c] = 0;
    a[k * RTI_NV + i] = 1;
    if (k > 0) a[(k - 1) * RTI_NV + i] = -1;
    for (c = 0; c < RTI_NX; ++c) RTI_AX0_ROW(s, row)[c] = 0;
    s->lbA0[row] = rti_rate_lo[j] <= -RTI_INF ? -RTI_INF : rti_rate_lo[j] - now;
    s->ubA0[row] = rti_rate_hi[j] >= RTI_INF ? RTI_INF : rti_rate_hi[j] - now;
  }
}
