/* stats.c — statistics of a whole record (dentsim/signal.h), through the
 * streaming moments of dentsim/moments.h so that there is one set of
 * formulas in the program. */
#include "dentsim/signal.h"

#include <math.h>
#include <string.h>

int ds_stats_compute(ds_stats *s, const double *x, size_t n, ds_error *err)
{
    memset(s, 0, sizeof *s);
    if (n < 2)
        return ds_error_set(err, DS_ERR_INPUT, "statistics: %zu samples; need at least 2", n);
    ds_moments m;
    ds_moments_init(&m);
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(x[k]))
            return ds_error_set(err, DS_ERR_INPUT, "statistics: sample %zu is not finite", k);
        ds_moments_add(&m, x[k]);
    }
    ds_moments_stats(&m, s);
    return DS_OK;
}
