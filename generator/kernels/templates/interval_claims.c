/* Round 1 of the preparation (ocp_condense.c): which thread shoots which interval.
 * Template: needs rti_int, RTI_N, RTI_CLAIM_STRIDE and an rti_solver with the members
 * claim_epoch and claim[(RTI_N + 2) * RTI_CLAIM_STRIDE] (ocp_rti_struct.h).
 *
 * Each thread has the block of interval tasks a static schedule would give it, the same
 * each sample (their data stay in its cache), and shoots them in order; a thread done
 * with its own takes the other threads' from the end of their blocks (the intervals the
 * cost-to-go needs last) until it meets one its owner took. A virtual CPU of a shared
 * host can run at half the speed of the other for a while, and a static schedule then
 * waits for the slow one's last intervals. Each task is claimed once: the owner goes
 * forward, a thief backward, so each stops at the first task the other took, and every
 * task is shot by exactly one thread. */

/* A new epoch for this prepare's claims, before the parallel region: a flag holding it
 * is taken. At the wrap every flag is cleared, so no flag of an old epoch equals a new
 * one. */
static void rti_claims_next_epoch(rti_solver *s)
{
  rti_int t;
  if (s->claim_epoch >= 1000000000) {
    for (t = 0; t < (RTI_N + 2) * (rti_int)RTI_CLAIM_STRIDE; ++t) s->claim[t] = 0;
    s->claim_epoch = 0;
  }
  ++s->claim_epoch;
}

/* Takes interval task t for this thread: 1 if no other thread took it in this epoch
 * (the first to set its flag, a cache line of its own, to the epoch), 0 otherwise. */
static rti_int rti_claim_interval(rti_solver *s, rti_int t)
{
  rti_int *flag = s->claim + (t + 1) * RTI_CLAIM_STRIDE, old;
#ifdef _OPENMP
#pragma omp atomic capture seq_cst
#endif
  {
    old = *flag;
    *flag = s->claim_epoch;
  }
  return old != s->claim_epoch;
}

/* Called by every thread of the region: shoot(s, t, ctx) for each of the tasks
 * t = 0 .. RTI_N-1 this thread takes. */
static void rti_claim_intervals(rti_solver *s, void (*shoot)(rti_solver *, rti_int, void *),
                                void *ctx)
{
  rti_int me = 0, nth = 1, o, t;
#ifdef _OPENMP
  me = omp_get_thread_num();
  nth = omp_get_num_threads();
#endif
  for (o = 0; o < nth; ++o) {
    const rti_int owner = (me + o) % nth, lo = owner * RTI_N / nth,
                  hi = (owner + 1) * RTI_N / nth;
    if (o == 0) {
      for (t = lo; t < hi && rti_claim_interval(s, t); ++t) shoot(s, t, ctx);
    } else {
      for (t = hi - 1; t >= lo && rti_claim_interval(s, t); --t) shoot(s, t, ctx);
    }
  }
}
