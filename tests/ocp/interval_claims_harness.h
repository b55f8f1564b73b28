/* A C harness around the preparation's interval claims (interval_claims_harness.c). */
#ifndef INTERVAL_CLAIMS_HARNESS_H
#define INTERVAL_CLAIMS_HARNESS_H
#ifdef __cplusplus
extern "C" {
#endif

#define CLAIMS_N 10

/* One prepare's round 1 on `threads` threads: the thread slow_thread (-1: none) sleeps
 * slow_ns before each of its tasks. shooter[t]: the thread that shot task t (-1: none),
 * count[t]: how many times it was shot. Returns the team's size. */
int claims_round(int threads, int slow_thread, long slow_ns, int *shooter, int *count);
void claims_set_epoch(int epoch);
int claims_epoch(void);

#ifdef __cplusplus
}
#endif
#endif
