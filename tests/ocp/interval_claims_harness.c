/* The preparation's interval claims (generator/kernels/templates/interval_claims.c)
 * around a stand-in task that records who shot what: the template needs only these
 * sizes and the two members of the solver. */
#include <omp.h>
#include <time.h>

#include "interval_claims_harness.h"

typedef int rti_int;
#define RTI_N CLAIMS_N
#define RTI_CLAIM_STRIDE (64 / sizeof(rti_int))
typedef struct {
  rti_int claim_epoch;
  rti_int claim[(RTI_N + 2) * RTI_CLAIM_STRIDE];
} rti_solver;

#include "templates/interval_claims.c"

typedef struct {
  int shooter[CLAIMS_N], count[CLAIMS_N], slow_thread;
  long slow_ns;
} record;

static void pause_ns(long ns)
{
  struct timespec t;
  t.tv_sec = ns / 1000000000L;
  t.tv_nsec = ns % 1000000000L;
  nanosleep(&t, 0);
}

static void recording_task(rti_solver *s, rti_int t, void *ctx)
{
  record *r = (record *)ctx;
  const int me = omp_get_thread_num();
  (void)s;
  if (me == r->slow_thread) pause_ns(r->slow_ns);
#pragma omp atomic
  r->count[t] += 1;
  r->shooter[t] = me;
}

static rti_solver solver; /* zero, as rti_init leaves it */

int claims_round(int threads, int slow_thread, long slow_ns, int *shooter, int *count)
{
  record r;
  int t, team = 0;
  for (t = 0; t < CLAIMS_N; ++t) r.shooter[t] = -1, r.count[t] = 0;
  r.slow_thread = slow_thread;
  r.slow_ns = slow_ns;
  rti_claims_next_epoch(&solver);
#pragma omp parallel num_threads(threads)
  {
#pragma omp single nowait
    team = omp_get_num_threads();
    rti_claim_intervals(&solver, recording_task, &r);
  }
  for (t = 0; t < CLAIMS_N; ++t) shooter[t] = r.shooter[t], count[t] = r.count[t];
  return team;
}

void claims_set_epoch(int epoch) { solver.claim_epoch = epoch; }
int claims_epoch(void) { return solver.claim_epoch; }
