/* envelope.c — tabulation of the finite-ball envelope (MODEL.md §4; grid
 * rule and error bound in dentsim/defect.h).
 *
 *   e(s) = max_{|v-s|<R} [ z(v) - sag(v - s) ],  sag(u) = R - sqrt(R^2 - u^2)
 *
 * Per node s_i the maximum has three sources, all exact candidates (each is
 * a value of the maximised function, so the table never exceeds e):
 *   - the flat race |v| > extent: its best point is the nearest flat point,
 *     contributing -sag(extent - |s_i|) in closed form;
 *   - support nodes s_k: a scan limited to |s_k - s_i| < reach(zmax - best)
 *     (farther nodes cannot beat the current best since z <= zmax), which
 *     skips nodes with z_k <= best before taking a square root;
 *   - a Brent refinement (GSL) of the best node over its two neighbouring
 *     cells, with the profile evaluated directly, so crests and rims that
 *     fall between nodes are found.
 */
#include "envelope.h"

#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_machine.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdlib.h>

/* Drop of the ball surface at horizontal offset u, |u| <= R; stable for small u. */
static double sag(double R, double u)
{
    double u2 = u * u;
    return u2 / (R + sqrt(R * R - u2));
}

/* Offset at which the ball surface has dropped by d (inverse of sag), <= R. */
static double reach(double R, double d)
{
    return d >= R ? R : sqrt(d * (2.0 * R - d));
}

double ds_envelope_zone(const ds_defect_type *type, const ds_dent_params *p, double R, double *h0)
{
    double ext = type->extent(p);
    double step = type->narrowest(p) / DS_DEFECT_GRID_N;
    *h0 = step;
    /* Highest raised point, sampled 4x finer than the grid; the 1 % margin
     * covers the sampling error at a cusp crest (<= slope h0/8). */
    double zmax = 0.0, dv = 0.25 * step;
    long nv = (long)ceil(ext / dv);
    for (long k = -nv; k <= nv; k++) {
        double z = type->profile(p, (double)k * dv);
        if (z > zmax)
            zmax = z;
    }
    return ext + reach(R, 1.01 * zmax) + 4.0 * step;
}

/* Brent refinement: maximise z(v) - sag(v - s) over a bracket. */
typedef struct refine_ctx {
    const ds_defect_type *type;
    const ds_dent_params *p;
    double R, s, ext;
} refine_ctx;

static double neg_contact(double v, void *arg)
{
    const refine_ctx *c = arg;
    double u = v - c->s;
    if (fabs(u) >= c->R || fabs(v) > c->ext)
        return DBL_MAX;
    return -(c->type->profile(c->p, v) - sag(c->R, u));
}

static double refine(gsl_min_fminimizer *mz, refine_ctx *c, double lo, double mid, double hi,
                     double best)
{
    gsl_function f = {.function = neg_contact, .params = c};
    double flo = neg_contact(lo, c), fmid = neg_contact(mid, c), fhi = neg_contact(hi, c);
    if (!(fmid < flo && fmid < fhi))
        return best; /* maximum on the bracket's edge: the scan already has it */
    if (gsl_min_fminimizer_set_with_values(mz, &f, mid, fmid, lo, flo, hi, fhi) != GSL_SUCCESS)
        return best;
    /* Bracket tolerance in v: 1e-6 of the bracket, but no finer than Brent
     * can resolve near |v| (about sqrt(eps) |v|), else it runs to the
     * iteration limit; the e error left is slope x tol < 1e-13 m. */
    double tol = fmax(1e-6 * (hi - lo), 2.0 * GSL_SQRT_DBL_EPSILON * fabs(mid));
    for (int it = 0; it < 60; it++) {
        if (gsl_min_fminimizer_iterate(mz) != GSL_SUCCESS)
            break;
        if (gsl_min_fminimizer_x_upper(mz) - gsl_min_fminimizer_x_lower(mz) < tol)
            break;
    }
    double v = -gsl_min_fminimizer_f_minimum(mz);
    return v > best ? v : best;
}

/* Exact envelope at node i of the grid (z on the grid, support nodes
 * klo..khi); *arg receives the best support node (-1: the flat race). */
typedef struct grid {
    const double *s, *z;
    long klo, khi;
    double h, R, ext, zmax;
    const double *bmax; /* max z over each block of GRID_BLOCK support nodes */
} grid;

/* Support nodes are scanned in blocks: a block whose highest z, lowered by
 * the ball's sag at the block's nearest point, cannot beat the best so far
 * is skipped whole.  Only nodes that cannot win are skipped, so the table
 * is the same as with the plain scan; the scan near the dent centre drops
 * from ~1000 nodes a node to a few blocks. */
enum { GRID_BLOCK = 32 };

static double node_envelope(const grid *g, long i, long prev, long *arg)
{
    double si = g->s[i], R = g->R;
    double best = g->z[i];
    long a = (i >= g->klo && i <= g->khi) ? i : -1;
    double dflat = g->ext - fabs(si);
    double fp = dflat <= 0.0 ? 0.0 : (dflat < R ? -sag(R, dflat) : -HUGE_VAL);
    if (fp > best) {
        best = fp;
        a = -1;
    }
    if (prev >= 0 && fabs(g->s[prev] - si) < R) { /* warm start: last node's contact */
        double c = g->z[prev] - sag(R, g->s[prev] - si);
        if (c > best) {
            best = c;
            a = prev;
        }
    }
    if (g->zmax > best) {
        long K = (long)(reach(R, g->zmax - best) / g->h) + 1;
        long lo = i - K > g->klo ? i - K : g->klo;
        long hi = i + K < g->khi ? i + K : g->khi;
        for (long k = lo; k <= hi;) {
            long bi = (k - g->klo) / GRID_BLOCK;
            long bend = g->klo + (bi + 1) * GRID_BLOCK - 1;
            if (bend > hi)
                bend = hi;
            double u0 = g->s[k] - si, u1 = g->s[bend] - si;
            double umin = (u0 <= 0.0 && u1 >= 0.0) ? 0.0 : fmin(fabs(u0), fabs(u1));
            if (g->bmax[bi] <= best || (umin < R && g->bmax[bi] - sag(R, umin) <= best)) {
                k = bend + 1;
                continue;
            }
            for (; k <= bend; k++) {
                if (g->z[k] <= best)
                    continue; /* sag >= 0: cannot win */
                double u = g->s[k] - si;
                if (fabs(u) >= R)
                    continue;
                double c = g->z[k] - sag(R, u);
                if (c > best) {
                    best = c;
                    a = k;
                }
            }
        }
    }
    *arg = a;
    return best;
}

/* A-posteriori error of linear interpolation per cell [i, i+1] from the
 * second differences D_i = |e_{i+1} - 2 e_i + e_{i-1}|: a kink of slope
 * jump J at fraction t of the cell gives D_i = h J (1-t), D_{i+1} = h J t
 * and an error h J t (1-t) = D_i D_{i+1} / (D_i + D_{i+1}) (0 when the kink
 * sits on a node, as the symmetric bridging kink at s = 0 does); the
 * curvature beside the kink adds up to min(D_i, D_{i+1}) / 8.  On a smooth
 * stretch the sum is 5 h^2 e''/8, 5x the true h^2 e''/8. */
static double kink_estimate(const double *e, size_t n)
{
    double worst = 0.0, prev = 0.0;
    for (size_t i = 1; i + 1 < n; i++) {
        double d2 = fabs(e[i + 1] - 2.0 * e[i] + e[i - 1]);
        if (prev + d2 > 0.0) {
            double c = prev * d2 / (prev + d2) + 0.125 * fmin(prev, d2);
            if (c > worst)
                worst = c;
        }
        prev = d2;
    }
    return worst;
}

static int fill(ds_envelope *t, const ds_defect_type *type, const ds_dent_params *p, double R,
                double *z, ds_error *err)
{
    double ext = type->extent(p);
    grid g = {.s = t->s, .z = z, .klo = -1, .khi = -2, .h = t->h, .R = R, .ext = ext, .zmax = 0.0};
    for (size_t i = 0; i < t->n; i++) {
        t->s[i] = ((double)i - (double)t->m) * t->h;
        z[i] = fabs(t->s[i]) <= ext ? type->profile(p, t->s[i]) : 0.0;
        if (fabs(t->s[i]) <= ext) {
            if (g.klo < 0)
                g.klo = (long)i;
            g.khi = (long)i;
            if (z[i] > g.zmax)
                g.zmax = z[i];
        }
    }
    long nblk = g.khi >= g.klo ? (g.khi - g.klo) / GRID_BLOCK + 1 : 0;
    double *bmax = malloc(sizeof(double) * (size_t)(nblk > 0 ? nblk : 1));
    gsl_min_fminimizer *mz = bmax ? gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent) : NULL;
    if (!mz) {
        free(bmax);
        return ds_error_set(err, DS_ERR_NOMEM, "defect envelope: out of memory");
    }
    for (long b = 0; b < nblk; b++) {
        bmax[b] = -HUGE_VAL;
        for (long k = g.klo + b * GRID_BLOCK; k <= g.khi && k < g.klo + (b + 1) * GRID_BLOCK; k++)
            bmax[b] = fmax(bmax[b], z[k]);
    }
    g.bmax = bmax;
    refine_ctx c = {.type = type, .p = p, .R = R, .s = 0.0, .ext = ext};
    long prev = -1;
    for (size_t i = 0; i < t->n; i++) {
        long a;
        double best = node_envelope(&g, (long)i, prev, &a);
        if (a >= 0) {
            c.s = t->s[i];
            double va = t->s[a];
            best = refine(mz, &c, va - t->h, va, va + t->h, best);
        }
        t->e[i] = best;
        prev = a;
    }
    gsl_min_fminimizer_free(mz);
    free(bmax);
    if (t->e[0] != 0.0 || t->e[t->n - 1] != 0.0)
        return ds_error_set(err, DS_ERR_NUMERIC,
                            "defect envelope: e = %g m at the zone edge %g m is not 0 (the zone "
                            "rule failed for shape '%s')",
                            fmax(fabs(t->e[0]), fabs(t->e[t->n - 1])), t->zone, type->name);
    return DS_OK;
}

int ds_envelope_tabulate(ds_envelope *t, const ds_defect_type *type, const ds_dent_params *p,
                         double R, ds_error *err)
{
    *t = (ds_envelope){0};
    double h0;
    double L = ds_envelope_zone(type, p, R, &h0);
    if (!(h0 > 0.0) || !isfinite(L))
        return ds_error_set(err, DS_ERR_INPUT,
                            "defect envelope: shape '%s' has no positive feature width",
                            type->name);
    double mm = ceil(L / h0);
    if (2.0 * mm + 1.0 > (double)DS_DEFECT_GRID_MAX)
        mm = (double)((DS_DEFECT_GRID_MAX - 1) / 2); /* cap: h grows */
    t->m = (size_t)mm;
    t->n = 2 * t->m + 1;
    t->h = L / mm;
    t->inv_h = 1.0 / t->h;
    t->zone = mm * t->h; /* == s[n-1] bit for bit */
    t->s = malloc(t->n * sizeof *t->s);
    t->e = malloc(t->n * sizeof *t->e);
    double *z = malloc(t->n * sizeof *z);
    int st = DS_OK;
    if (!t->s || !t->e || !z) {
        st = ds_error_set(err, DS_ERR_NOMEM, "defect envelope: out of memory for %zu nodes", t->n);
        goto done;
    }
    ds_gsl_quiet();
    st = fill(t, type, p, R, z, err);
    if (st)
        goto done;
    t->interp = gsl_interp_alloc(gsl_interp_linear, t->n);
    if (!t->interp || gsl_interp_init(t->interp, t->s, t->e, t->n) != GSL_SUCCESS) {
        st = ds_error_set(err, DS_ERR_NOMEM, "defect envelope: cannot build the interpolant");
        goto done;
    }
    double kappa = type->curvature ? type->curvature(p) : 0.0;
    if (1.0 / R > kappa)
        kappa = 1.0 / R;
    t->error = fmax(t->h * t->h * kappa / 8.0, kink_estimate(t->e, t->n));
done:
    free(z);
    if (st)
        ds_envelope_free(t);
    return st;
}

void ds_envelope_free(ds_envelope *t)
{
    if (!t)
        return;
    if (t->interp)
        gsl_interp_free(t->interp);
    free(t->s);
    free(t->e);
    *t = (ds_envelope){0};
}
