/* figures.c — key figures of a defect's envelope (see ds_defect_figures).
 *
 * The envelope is sampled on the grid rule's nodes over the zone (the
 * table's own nodes when there is one), each extremum is refined by Brent's
 * method (GSL) over its two neighbouring cells, and the disturbed width is
 * the span between the outermost crossings of |e| = 1e-3 max|e|, located by
 * linear interpolation between samples. */
#include "dentsim/defect.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdlib.h>

#define DS_DISTURBED_FRACTION 1e-3

typedef struct probe {
    const ds_defect *d;
    double sign; /* +1: minimise e, -1: maximise e */
} probe;

static double probe_f(double s, void *arg)
{
    const probe *p = arg;
    return p->sign * ds_defect_eval(p->d, s);
}

/* Refine an extremum of sign*e found at sample s (neighbours s -+ h). */
static void refine(const ds_defect *d, double sign, double h, double *s, double *val)
{
    probe pr = {.d = d, .sign = sign};
    gsl_function f = {.function = probe_f, .params = &pr};
    double lo = *s - h, hi = *s + h;
    double flo = probe_f(lo, &pr), fm = probe_f(*s, &pr), fhi = probe_f(hi, &pr);
    if (!(fm < flo && fm < fhi))
        return; /* flat or at an edge: the sample is the answer */
    gsl_min_fminimizer *mz = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!mz)
        return;
    if (gsl_min_fminimizer_set_with_values(mz, &f, *s, fm, lo, flo, hi, fhi) == GSL_SUCCESS) {
        for (int it = 0; it < 60; it++) {
            if (gsl_min_fminimizer_iterate(mz) != GSL_SUCCESS)
                break;
            if (gsl_min_fminimizer_x_upper(mz) - gsl_min_fminimizer_x_lower(mz) < 1e-6 * h)
                break;
        }
        double fv = gsl_min_fminimizer_f_minimum(mz);
        if (fv < fm) {
            *s = gsl_min_fminimizer_x_minimum(mz);
            *val = sign * fv;
        }
    }
    gsl_min_fminimizer_free(mz);
}

/* s where |e| crosses thr between samples (a, ea) and (b, eb). */
static double crossing(double a, double ea, double b, double eb, double thr)
{
    double fa = fabs(ea), fb = fabs(eb);
    return fa == fb ? a : a + (b - a) * (thr - fa) / (fb - fa);
}

void ds_defect_figures_compute(const ds_defect *d, ds_defect_figures *f)
{
    *f = (ds_defect_figures){0};
    double L = ds_defect_zone(d);
    if (ds_defect_is_none(d) || !(L > 0.0))
        return;
    ds_gsl_quiet();
    double h = ds_defect_grid_step(d);
    if (!(h > 0.0))
        h = ds_defect_narrowest(d) / DS_DEFECT_GRID_N;
    long m = (long)ceil(L / h);
    if (2 * m + 1 > DS_DEFECT_GRID_MAX)
        m = (DS_DEFECT_GRID_MAX - 1) / 2;
    h = L / (double)m;
    double emax = 0.0;
    f->deepest = 0.0;
    f->crest_lead = f->crest_trail = -HUGE_VAL;
    /* Scan from the centre outwards so ties (flat race) go to the point
     * nearest the centre. */
    for (long k = 0; k <= m; k++) {
        for (int side = -1; side <= 1; side += 2) {
            if (k == 0 && side > 0)
                continue;
            double s = (double)(side * k) * h, e = ds_defect_eval(d, s);
            if (fabs(e) > emax)
                emax = fabs(e);
            if (e < f->deepest) {
                f->deepest = e;
                f->deepest_s = s;
            }
            if (side < 0 && k > 0 && e > f->crest_lead) {
                f->crest_lead = e;
                f->crest_lead_s = s;
            }
            if (side > 0 && e > f->crest_trail) {
                f->crest_trail = e;
                f->crest_trail_s = s;
            }
        }
    }
    if (f->deepest < 0.0)
        refine(d, 1.0, h, &f->deepest_s, &f->deepest);
    refine(d, -1.0, h, &f->crest_lead_s, &f->crest_lead);
    refine(d, -1.0, h, &f->crest_trail_s, &f->crest_trail);

    double thr = DS_DISTURBED_FRACTION * emax;
    double first = 0.0, last = 0.0;
    bool found = false;
    for (long k = -m; k < m && emax > 0.0; k++) {
        double a = (double)k * h, b = (double)(k + 1) * h;
        double ea = ds_defect_eval(d, a), eb = ds_defect_eval(d, b);
        bool ia = fabs(ea) > thr, ib = fabs(eb) > thr;
        if (!found && ib) {
            first = ia ? a : crossing(a, ea, b, eb, thr);
            found = true;
        }
        if (ia && !ib)
            last = crossing(a, ea, b, eb, thr);
        else if (ib)
            last = b;
    }
    f->disturbed_width = found ? last - first : 0.0;
    double v = ds_defect_crossing_speed(d);
    f->crossing_time = v > 0.0 ? f->disturbed_width / v : 0.0;
}
