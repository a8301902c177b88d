/* checks.c — see checks.h. */
#include "checks.h"

#include <math.h>

int ds_defect_check_opening(const ds_dent_params *p, ds_error *err)
{
    if (!(p->diameter > 0.0) || !isfinite(p->diameter))
        return ds_error_set(err, DS_ERR_INPUT,
                            "dent.diameter = %g m must be a finite length > 0", p->diameter);
    if (!(p->depth > 0.0) || !isfinite(p->depth))
        return ds_error_set(err, DS_ERR_INPUT,
                            "dent.depth = %g m must be a finite length > 0", p->depth);
    return DS_OK;
}
