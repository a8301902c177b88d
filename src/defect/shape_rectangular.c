/* shape_rectangular.c — a rectangular spall: z = -H_d for |s| <= a (a = D_d/2).
 *
 * The common flat-bottomed spall of the literature.  Its edges are
 * discontinuous (z jumps from 0 to -H_d at |s| = a): with the envelope on the
 * ball rolls over the edge corners, so e stays continuous; with the envelope
 * off the displacement steps, which an adaptive integrator only resolves
 * because the step is capped inside the zone.  The shoulder keys are ignored.
 * Narrowest feature: D_d.  extent: a.
 */
#include <math.h>

#include "checks.h"
#include "dentsim/defect.h"

static double rect_profile(const ds_dent_params *p, double s)
{
    return fabs(s) <= 0.5 * p->diameter ? -p->depth : 0.0;
}

static double rect_extent(const ds_dent_params *p) { return 0.5 * p->diameter; }

/* Kinks: the two edges +-a, where z steps between -H_d and 0. */
static size_t rect_kinks(const ds_dent_params *p, double *v, size_t cap)
{
    double a = 0.5 * p->diameter;
    if (cap > 0)
        v[0] = -a;
    if (cap > 1)
        v[1] = a;
    return 2;
}

static double rect_narrowest(const ds_dent_params *p) { return p->diameter; }

static int rect_validate(const ds_dent_params *p, double race_radius, ds_error *err)
{
    (void)race_radius;
    return ds_defect_check_opening(p, err);
}

const ds_defect_type ds_shape_rectangular = {
    .name = "rectangular",
    .summary = "rectangular spall: z = -H_d over the width D_d (discontinuous edges)",
    .profile = rect_profile,
    .extent = rect_extent,
    .narrowest = rect_narrowest,
    .validate = rect_validate,
    .curvature = NULL, /* z'' = 0 where smooth; the edges are covered by the kink estimate */
    .kinks = rect_kinks,
};
