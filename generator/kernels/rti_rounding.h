/* Sum-up rounding (SUR, Sager) of the relaxed multipliers of an integer control treated
 * by outer convexification (docs/dsl.md, "Integer controls by outer convexification").
 *
 * w is the relaxed plan, interval-major: w[j*ng + i] is the multiplier of the i-th value
 * on interval j (j = 0 .. nk-1, i = 0 .. ng-1, ng <= RTI_SUR_MAX_VALUES), dt[j] the
 * interval's length. On each interval the rounding picks the value with the largest
 * accumulated deficit  sum_{l<=j} w_il dt_l - sum_{l<j} p_il dt_l  (ties: the smaller
 * index), except that with dwell d > 0 it keeps the previous value while fewer than d
 * intervals have passed since the last shift. `last` is the value applied on the
 * interval before j = 0 (-1: none, the first interval is free and counts as a shift)
 * and `since` the intervals since that value was shifted to.
 *
 * Output: gear[j] (0-based value index; may be NULL) for j < nk, and *gap (may be NULL)
 * the integrality gap  max_k max_i | sum_{j<=k} (w_ij - p_ij) dt_j |. Without dwell SUR
 * keeps gap <= (1/2 + 1/3 + ... + 1/ng) max_j dt_j (Kirches, Lenders, Manns 2020).
 * Returns the value on interval 0, or -1 for bad input (sizes, a NaN in w or dt). */
#ifndef RTI_ROUNDING_H
#define RTI_ROUNDING_H

#include "rti_types.h"

#define RTI_SUR_MAX_VALUES 64

rti_int rti_sur_round(const rti_real* w, rti_int nk, rti_int ng, const rti_real* dt,
                      rti_int dwell, rti_int last, rti_int since, rti_int* gear,
                      rti_real* gap);

#endif
