/* shape_none.c — no defect: z = 0 everywhere, extent 0 (the healthy bearing). */
#include "dentsim/defect.h"

static double none_profile(const ds_dent_params *p, double s)
{
    (void)p;
    (void)s;
    return 0.0;
}

static double none_zero(const ds_dent_params *p)
{
    (void)p;
    return 0.0;
}

const ds_defect_type ds_shape_none = {
    .name = "none",
    .summary = "no defect (healthy bearing): z = 0",
    .profile = none_profile,
    .extent = none_zero,
    .narrowest = none_zero,
    .validate = NULL,
    .curvature = NULL,
};
