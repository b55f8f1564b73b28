/* Sum-up rounding with a minimum dwell: see rti_rounding.h. */
#include "rti_rounding.h"

rti_int rti_sur_round(const rti_real* w, rti_int nk, rti_int ng, const rti_real* dt,
                      rti_int dwell, rti_int last, rti_int since, rti_int* gear,
                      rti_real* gap) {
    rti_real deficit[RTI_SUR_MAX_VALUES]; /* sum w dt - sum p dt, per value */
    rti_real worst = 0;
    rti_int j, i, first = -1;
    if (nk < 1 || ng < 1 || ng > RTI_SUR_MAX_VALUES || last >= ng || dwell < 0) return -1;
    for (i = 0; i < ng; ++i) deficit[i] = 0;
    for (j = 0; j < nk; ++j) {
        rti_int pick = 0;
        if (!(dt[j] >= 0)) return -1; /* (also NaN) */
        for (i = 0; i < ng; ++i) {
            if (w[j * ng + i] != w[j * ng + i]) return -1;
            deficit[i] += w[j * ng + i] * dt[j];
            if (deficit[i] > deficit[pick]) pick = i;
        }
        if (last >= 0 && pick != last && since < dwell) pick = last; /* dwell: no shift yet */
        if (pick != last) since = 0;
        ++since;
        last = pick;
        deficit[pick] -= dt[j];
        for (i = 0; i < ng; ++i)
            if (rti_fabs(deficit[i]) > worst) worst = rti_fabs(deficit[i]);
        if (gear) gear[j] = pick;
        if (j == 0) first = pick;
    }
    if (gap) *gap = worst;
    return first;
}
