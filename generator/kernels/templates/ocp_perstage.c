/* Per-stage data (docs/dsl.md, "Per-stage data"): the bound sides the model file gives
 * by expressions of the parameters (`bound u in [-umax, umax]`), evaluated from each
 * node's parameters, and the data rti_shift moves with the plan. Template: the
 * generated unit defines before this text RTI_NBP (the number of such sides), and for
 * RTI_NBP > 0 rti_param_bounds(p, v) (the NBP sides from one node's parameters),
 * rti_pb_target[] (the bound array of each side: 0 lbu, 1 ubu, 2 lbh, 3 ubh, 4 lbhN,
 * 5 ubhN) and rti_pb_index[] (its entry in a node's part of that array); and
 * RTI_SHIFT_YREF, RTI_SHIFT_P (`shift references`, `shift params`). */

#if RTI_NBP > 0
/* Entry i of bound array `target` of node k in the solver. */
static rti_real *rti_pb_slot(rti_solver *s, rti_int target, rti_int k, rti_int i)
{
  switch (target) {
    case 0: return s->lbu + k * RTI_NV + i;
    case 1: return s->ubu + k * RTI_NV + i;
    case 2: return s->lbh + k * RTI_NHP + i;
    case 3: return s->ubh + k * RTI_NHP + i;
    case 4: return s->lbhN + i;
    default: return s->ubhN + i;
  }
}

/* The file's constant bound of that entry (+-inf when it has none). */
static rti_real rti_pb_constant(rti_int target, rti_int i)
{
  switch (target) {
    case 0: return rti_init_lbu[i];
    case 1: return rti_init_ubu[i];
    case 2: return rti_init_lbh[i];
    case 3: return rti_init_ubh[i];
    case 4: return rti_init_lbhN[i];
    default: return rti_init_ubhN[i];
  }
}

/* Entry i of array `target` of node k as the sides v (from node k's parameters) make
 * it: the tightest of the file's constant bound and the sides on that entry; an entry
 * no side is on keeps the solver's value (set_control_bounds' or
 * set_constraint_bounds'). */
static rti_real rti_pb_value(rti_solver *s, rti_int target, rti_int k, rti_int i,
                             const rti_real *v)
{
  rti_int e, on = 0;
  rti_real b = rti_pb_constant(target, i);
  for (e = 0; e < RTI_NBP; ++e)
    if (rti_pb_target[e] == target && rti_pb_index[e] == i) {
      b = target % 2 == 0 ? rti_fmax(b, v[e]) : rti_fmin(b, v[e]);
      on = 1;
    }
  return on ? b : *rti_pb_slot(s, target, k, i);
}

/* Node k's bounds from its parameters (at prepare: the parameters may have changed or
 * shifted). Stages 0..N-1 take the stage arrays (0..3), node N the terminal ones. */
static void rti_apply_param_bounds(rti_solver *s)
{
  rti_real v[RTI_NBP], b[RTI_NBP];
  rti_int k, e;
  for (k = 0; k <= RTI_N; ++k) {
    rti_param_bounds(s->p + k * RTI_NPP, v);
    for (e = 0; e < RTI_NBP; ++e) /* all values first: an entry may have several sides */
      if ((rti_pb_target[e] >= 4) == (k == RTI_N))
        b[e] = rti_pb_value(s, rti_pb_target[e], k, rti_pb_index[e], v);
    for (e = 0; e < RTI_NBP; ++e)
      if ((rti_pb_target[e] >= 4) == (k == RTI_N))
        *rti_pb_slot(s, rti_pb_target[e], k, rti_pb_index[e]) = b[e];
  }
}
#endif

/* 1 if the parameters p, set on node `stage` (-1: every node), leave every bound they
 * give ordered (lower <= upper, no NaN) on the solver's current bounds. */
static rti_int rti_param_bounds_ok(rti_solver *s, rti_int stage, const rti_real *p)
{
#if RTI_NBP > 0
  rti_real v[RTI_NBP];
  rti_int k, e;
  rti_param_bounds(p, v);
  for (k = 0; k <= RTI_N; ++k)
    for (e = 0; e < RTI_NBP; ++e) {
      const rti_int lo = rti_pb_target[e] - rti_pb_target[e] % 2, i = rti_pb_index[e];
      if ((stage != -1 && stage != k) || (lo == 4) != (k == RTI_N)) continue;
      if (v[e] != v[e] || rti_pb_value(s, lo, k, i, v) > rti_pb_value(s, lo + 1, k, i, v))
        return 0;
    }
#endif
  (void)s;
  (void)stage;
  (void)p;
  return 1;
}

#if !RTI_FREE_X0
/* rti_shift's part for the data that moves with the plan: stage k gets stage k + 1's
 * reference (`shift references`) and node k node k + 1's parameters (`shift params`);
 * the last stage (node N) keeps its own until it is set again. */
static void rti_shift_data(rti_solver *s)
{
  rti_int k = 0;
#if RTI_SHIFT_YREF
  for (k = 0; k + 1 < RTI_N; ++k)
    rti_copy(RTI_NY, s->yref + (k + 1) * RTI_NY, s->yref + k * RTI_NY);
#endif
#if RTI_SHIFT_P
  for (k = 0; k < RTI_N; ++k) rti_copy(RTI_NP, s->p + (k + 1) * RTI_NPP, s->p + k * RTI_NPP);
#endif
  (void)s;
  (void)k;
}
#endif
