/* envelope.h — internal: the tabulated finite-ball envelope of a profile
 * (grid rule and error bound: dentsim/defect.h).
 *
 * Invariant: s[i] = (i - m) h for i = 0..n-1, n = 2m + 1, so s[0] = -zone,
 * s[n-1] = zone and s[m] = 0 exactly; e[0] = e[n-1] = 0 (flat race beyond
 * the zone).  Immutable after ds_envelope_tabulate: evaluation only reads. */
#ifndef DS_DEFECT_ENVELOPE_H
#define DS_DEFECT_ENVELOPE_H

#include <stddef.h>
#include <gsl/gsl_interp.h>

#include "dentsim/defect.h"

typedef struct ds_envelope {
    size_t n;          /* nodes, 2m + 1 */
    size_t m;          /* index of s = 0 */
    double h;          /* grid step, m */
    double inv_h;      /* 1/h, 1/m */
    double zone;       /* m h, half-width of the table, m */
    double error;      /* interpolation error bound, m */
    double *s;         /* nodes, m (owned) */
    double *e;         /* envelope at the nodes, m (owned) */
    gsl_interp *interp;/* linear interpolant over (s, e) (owned) */
} ds_envelope;

/* Half-width of the zone where the envelope of `type` with parameters p,
 * rolled by radius R (m), may differ from 0, before rounding to the grid;
 * also returns the grid step h0 the grid rule asks for. */
double ds_envelope_zone(const ds_defect_type *type, const ds_dent_params *p, double R, double *h0);

/* Tabulate the envelope into *t (all fields filled; free with
 * ds_envelope_free).  Returns DS_OK or DS_ERR_NOMEM / DS_ERR_NUMERIC. */
int ds_envelope_tabulate(ds_envelope *t, const ds_defect_type *type, const ds_dent_params *p,
                         double R, ds_error *err);

void ds_envelope_free(ds_envelope *t); /* releases the arrays; NULL-safe */

/* Envelope at s, |s| <= t->zone (the caller has checked). */
static inline double ds_envelope_eval(const ds_envelope *t, double s)
{
    /* The uniform grid gives the cell directly; a pre-seeded stack
     * accelerator makes gsl_interp_eval skip its binary search (an
     * off-by-one from rounding just falls back to it), and keeps the shared
     * interpolant untouched. */
    double x = (s + t->zone) * t->inv_h;
    size_t i = (size_t)x;
    if (i > t->n - 2)
        i = t->n - 2;
    gsl_interp_accel acc = {.cache = i, .miss_count = 0, .hit_count = 0};
    return gsl_interp_eval(t->interp, t->s, t->e, s, &acc);
}

#endif
