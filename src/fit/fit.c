/* fit.c — ds_fit_run: the averaged passage, stage (a)'s event estimate,
 * stage (b)'s model fit over the diameter and the bootstrap interval
 * (dentsim/fit.h). */
#include "fit/fit_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_rng.h>

#include "dentsim/defect.h"
#include "dentsim/params.h"
#include "dentsim/signal.h"

#define FIT_WIDE 32       /* log grid of stage (b) over the whole range */
#define FIT_SEEDED 12     /* and about stage (a)'s estimate */
#define FIT_STARTS 3      /* Brent runs from the grid's deepest local minima */
#define FIT_MAX_TRIALS 96 /* grid + Brent evaluations kept */
#define FIT_MIN_PASSAGES 8
#define FIT_COHERENT 1

/* The bands the fit is tried in, times f_s (dentsim/fit.h). */
static const double fit_bands[][2] = {{0.03125, 0.25}, {0.125, 0.375}, {0.25, 0.5}, {0.125, 0.5}};

/* The simulated trial diameters and their model passages. */
typedef struct trials {
    fit_model *fm;   /* borrowed */
    const double *a; /* the averaged passage, m samples; borrowed */
    size_t m;
    double D[FIT_MAX_TRIALS];     /* m */
    double S[FIT_MAX_TRIALS];     /* misfit, 1 */
    double shift[FIT_MAX_TRIALS]; /* samples */
    double *B[FIT_MAX_TRIALS];    /* owned */
    int n;
    int status;   /* first simulation failure other than an inadmissible D */
    ds_error err;
} trials;

void ds_fit_options_default(ds_fit_options *o)
{
    memset(o, 0, sizeof *o);
    o->race = DS_RACE_OUTER;
    o->shape = "dent";
    o->bootstrap = 200;
    o->seed = 1;
    o->estimate_depth = true;
}

void ds_fit_result_free(ds_fit_result *r)
{
    if (!r)
        return;
    free(r->averaged);
    free(r->model);
    memset(r, 0, sizeof *r);
}

/* S at D, simulated once (a repeated D is looked up). */
static double trial_misfit(trials *t, double D)
{
    for (int i = 0; i < t->n; i++)
        if (t->D[i] == D)
            return t->S[i];
    if (t->n >= FIT_MAX_TRIALS || t->status)
        return 2.0;
    double *b = malloc(t->m * sizeof *b);
    if (!b) {
        t->status = ds_error_set(&t->err, DS_ERR_NOMEM, "fit: out of memory");
        return 2.0;
    }
    ds_error e;
    int st = ds_fit_model_passage(t->fm, D, b, &e);
    if (st) {
        free(b);
        if (st != DS_ERR_INPUT) {
            t->status = st;
            t->err = e;
        }
        return 2.0; /* worse than any admissible fit (S <= 1) */
    }
    int i = t->n++;
    t->D[i] = D;
    t->B[i] = b;
    ds_fit_match fm = {0};
    t->S[i] = ds_fit_misfit(t->a, b, t->m, 0, (long)t->m, &fm);
    t->shift[i] = fm.shift;
    return t->S[i];
}

static double brent_fn(double u, void *ctx)
{
    return trial_misfit(ctx, exp(u));
}

/* Brent over ln D in the bracket (lo, mid, hi) of the grid. */
static double brent(trials *t, double lo, double mid, double hi)
{
    gsl_function F = {brent_fn, t};
    gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!s)
        return mid;
    double best = mid;
    if (gsl_min_fminimizer_set_with_values(s, &F, log(mid), trial_misfit(t, mid), log(lo),
                                           trial_misfit(t, lo), log(hi),
                                           trial_misfit(t, hi)) == GSL_SUCCESS) {
        for (int it = 0; it < 40; it++) {
            if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS)
                break;
            double a = gsl_min_fminimizer_x_lower(s), b = gsl_min_fminimizer_x_upper(s);
            if (gsl_min_test_interval(a, b, 1e-3, 0.0) == GSL_SUCCESS)
                break;
        }
        best = exp(gsl_min_fminimizer_x_minimum(s));
    }
    gsl_min_fminimizer_free(s);
    return best;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The grid then Brent: the diameter of least misfit.  The grid is FIT_WIDE
 * log-spaced diameters across [lo, hi] and FIT_SEEDED across
 * [seed/1.5, 1.5 seed] (inside [lo, hi]), in increasing order. */
static double fit_diameter(trials *t, double lo, double hi, double seed)
{
    double g[FIT_WIDE + FIT_SEEDED], S[FIT_WIDE + FIT_SEEDED];
    int n = 0;
    for (int i = 0; i < FIT_WIDE; i++)
        g[n++] = lo * pow(hi / lo, (double)i / (FIT_WIDE - 1));
    double a = fmax(seed / 1.5, lo), b = fmin(seed * 1.5, hi);
    for (int i = 0; a < b && i < FIT_SEEDED; i++)
        g[n++] = a * pow(b / a, (double)i / (FIT_SEEDED - 1));
    qsort(g, (size_t)n, sizeof *g, cmp_double);
    int ib = 0;
    for (int i = 0; i < n; i++) {
        S[i] = trial_misfit(t, g[i]);
        if (S[i] < S[ib])
            ib = i;
    }
    /* Brent from each of the FIT_STARTS deepest local minima of the grid:
     * the misfit has narrow basins (an event's timing within a sample), and
     * the best grid point need not lie in the deepest */
    double best = g[ib], sbest = S[ib];
    for (int k = 0; k < FIT_STARTS && !t->status; k++) {
        int im = -1;
        for (int i = 1; i < n - 1; i++)
            if (S[i] < S[i - 1] && S[i] <= S[i + 1] && (im < 0 || S[i] < S[im]))
                im = i;
        if (im < 0)
            break;
        double d = brent(t, g[im - 1], g[im], g[im + 1]);
        double sd = trial_misfit(t, d);
        if (sd < sbest)
            best = d, sbest = sd;
        S[im] = INFINITY; /* taken */
    }
    return best;
}

/* Order of the trials by diameter into idx. */
static void sort_trials(const trials *t, int *idx)
{
    for (int i = 0; i < t->n; i++)
        idx[i] = i;
    for (int i = 1; i < t->n; i++)
        for (int j = i; j > 0 && t->D[idx[j - 1]] > t->D[idx[j]]; j--) {
            int k = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = k;
        }
}

/* The vertex of the parabola through (x0, y0), (x1, y1), (x2, y2)
 * (x0 < x1 < x2, y1 the least), clipped to [x0, x2]. */
static double parabola_vertex(double x0, double x1, double x2, double y0, double y1, double y2)
{
    double num = (x1 - x0) * (x1 - x0) * (y1 - y2) - (x1 - x2) * (x1 - x2) * (y1 - y0);
    double den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
    double x = den != 0.0 ? x1 - 0.5 * num / den : x1;
    return fmin(fmax(x, x0), x2);
}

/* The vertex in ln v of the parabola through the least of y[] and its
 * neighbours, v[] increasing (n >= 1): exp of it, or the end point. */
static double log_vertex(const double *v, const double *y, int n)
{
    int k = 0;
    for (int i = 1; i < n; i++)
        if (y[i] < y[k])
            k = i;
    if (k == 0 || k == n - 1)
        return v[k];
    return exp(parabola_vertex(log(v[k - 1]), log(v[k]), log(v[k + 1]), y[k - 1], y[k],
                               y[k + 1]));
}

/* The vertex of the parabola in ln D through the best trial of S[] and its
 * neighbours in diameter order, clipped to them. */
static double vertex(const trials *t, const int *idx, const double *S)
{
    double D[FIT_MAX_TRIALS], y[FIT_MAX_TRIALS];
    for (int i = 0; i < t->n; i++) {
        D[i] = t->D[idx[i]];
        y[i] = S[idx[i]];
    }
    return log_vertex(D, y, t->n);
}

/* sum_j (a_j - A_j)^2 / sum_j (A_j - mean A)^2: a resample's average a[m]
 * against the full one A[m], in the units of the misfit S. */
static double resample_spread(const double *A, const double *a, size_t m)
{
    double mu = 0.0, num = 0.0, den = 0.0;
    for (size_t j = 0; j < m; j++)
        mu += A[j];
    mu /= (double)m;
    for (size_t j = 0; j < m; j++) {
        num += (a[j] - A[j]) * (a[j] - A[j]);
        den += (A[j] - mu) * (A[j] - mu);
    }
    return den > 0.0 ? num / den : 0.0;
}

/* A bootstrap over passages (dentsim/fit.h): resample b's diameter D[b]
 * (the vertex of its misfits over the trials) and least misfit S[b], in
 * the order of the draws, which depend only on the seed and the number of
 * passages (so two fits of the same passages at other depths draw the same
 * resamples); the mean spread of the resamples, and the trials' range. */
typedef struct fit_draws {
    int B;
    double *D, *S;      /* B each, one block (D owns it) */
    double noise;       /* mean of the resamples' spread, units of S */
    double lo, hi;      /* least and largest trial diameter, m */
} fit_draws;

static void draws_free(fit_draws *d)
{
    free(d->D);
    memset(d, 0, sizeof *d);
}

static int bootstrap(const trials *t, const fit_passages *fp, const ds_fit_options *opt,
                     double r_fs, const double band[2], fit_draws *dr, ds_error *err)
{
    int B = opt->bootstrap > 0 ? opt->bootstrap : 200;
    size_t m = fp->m, np = fp->n_pass;
    memset(dr, 0, sizeof *dr);
    dr->D = malloc(2 * (size_t)B * sizeof *dr->D);
    double *a = malloc(2 * m * sizeof *a);
    double *scratch = a ? a + m : NULL;
    size_t *pick = malloc(np * sizeof *pick);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    int idx[FIT_MAX_TRIALS];
    double S[FIT_MAX_TRIALS];
    int st = DS_OK;
    if (!dr->D || !a || !pick || !rng)
        st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory for the bootstrap");
    if (!st) {
        dr->B = B;
        dr->S = dr->D + B;
        gsl_rng_set(rng, opt->seed);
        sort_trials(t, idx);
        dr->lo = t->D[idx[0]];
        dr->hi = t->D[idx[t->n - 1]];
        for (int b = 0; b < B; b++) {
            for (size_t i = 0; i < np; i++)
                pick[i] = (size_t)gsl_rng_uniform_int(rng, np);
            st = ds_fit_average(fp, pick, np, r_fs, band, NULL, 0, scratch, a, err);
            if (st)
                break;
            double least = INFINITY;
            for (int i = 0; i < t->n; i++) {
                ds_fit_match fm = {0};
                S[i] = ds_fit_misfit(a, t->B[i], m, lround(t->shift[i]), 3, &fm);
                least = fmin(least, S[i]);
            }
            dr->D[b] = vertex(t, idx, S);
            dr->S[b] = least;
            dr->noise += resample_spread(t->a, a, m) / B;
        }
    }
    gsl_rng_free(rng);
    free(pick);
    free(a);
    if (st)
        draws_free(dr);
    return st;
}

/* The 2.5 and 97.5 percentiles of v[B] > 0, their distances from x in
 * ln v scaled by s, clipped to [lo, hi], into out; 0 or DS_ERR_NOMEM. */
static int percentiles(const double *v, int B, double x, double s, double lo, double hi,
                       double out[2], ds_error *err)
{
    double *c = malloc((size_t)B * sizeof *c);
    if (!c)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory for the interval");
    memcpy(c, v, (size_t)B * sizeof *c);
    qsort(c, (size_t)B, sizeof *c, cmp_double);
    out[0] = fmax(x * pow(c[(size_t)floor(0.025 * (B - 1))] / x, s), lo);
    out[1] = fmin(x * pow(c[(size_t)ceil(0.975 * (B - 1))] / x, s), hi);
    free(c);
    return DS_OK;
}

/* The interval of D (dentsim/fit.h) from the draws D[B]: the residual
 * beyond what the passages' noise explains scales the percentiles' spread
 * in ln D by sqrt(S(D) / noise), and the timing resolution, half a sample
 * of travel (step/2), widens it. */
static int diameter_interval(const fit_draws *dr, const double *D_b, double D, double S_D,
                             double step, double out[2], ds_error *err)
{
    double s = sqrt(fmax(1.0, S_D / fmax(dr->noise, 1e-300)));
    int st = percentiles(D_b, dr->B, D, s, dr->lo, dr->hi, out, err);
    out[0] = fmin(out[0], D - 0.5 * step);
    out[1] = fmax(out[1], D + 0.5 * step);
    return st;
}

/* Contrast of the fold of env[n] at period P (samples): the standard
 * deviation of the bin means over their mean. */
static double fold_contrast(const double *env, size_t n, double P, double *sum, size_t *cnt,
                            size_t bins)
{
    ds_fit_fold(env, n, P, sum, cnt, bins);
    double mu = 0.0, sq = 0.0;
    size_t used = 0;
    for (size_t k = 0; k < bins; k++) {
        if (!cnt[k])
            continue;
        double v = sum[k] / (double)cnt[k];
        mu += v, sq += v * v, used++;
    }
    mu /= (double)used;
    double var = sq / (double)used - mu * mu;
    return mu > 0.0 && var > 0.0 ? sqrt(var) / mu : 0.0;
}

/* The envelope band: the option's, else the candidate of FIT_BANDS (in
 * units of f_s) whose envelope folded at the nominal period P0 (samples)
 * has the largest contrast (dentsim/fit.h). */
static int fit_band(double band[2], const double *x, size_t n, double fs, double P0,
                    const ds_fit_options *opt, ds_error *err)
{
    if (opt->band_hi_hz > 0.0) {
        band[0] = opt->band_lo_hz;
        band[1] = opt->band_hi_hz;
        return DS_OK;
    }
    static const double cand[][2] = {{0.0, 0.5},    {0.0, 0.25},    {0.125, 0.375},
                                     {0.25, 0.5},   {0.0, 0.375},   {0.125, 0.5}};
    size_t bins = (size_t)ceil(P0) + 1;
    double *env = malloc(n * sizeof *env), *sum = malloc(bins * sizeof *sum);
    size_t *cnt = malloc(bins * sizeof *cnt);
    int st = env && sum && cnt ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    double best = -1.0;
    for (size_t c = 0; !st && c < sizeof cand / sizeof cand[0]; c++) {
        st = ds_band_envelope(env, NULL, x, n, fs, cand[c][0] * fs, cand[c][1] * fs, err);
        double k = st ? 0.0 : fold_contrast(env, n, P0, sum, cnt, bins);
        if (!st && k > best) {
            best = k;
            band[0] = cand[c][0] * fs;
            band[1] = cand[c][1] * fs;
        }
    }
    free(cnt);
    free(sum);
    free(env);
    return st;
}

/* The fitted model over the averaged passage, for the figure. */
static void fitted_curve(const trials *t, double D, double *out)
{
    int k = 0;
    for (int i = 1; i < t->n; i++)
        if (fabs(t->D[i] - D) < fabs(t->D[k] - D))
            k = i;
    ds_fit_match fm = {.curve = out};
    ds_fit_misfit(t->a, t->B[k], t->m, lround(t->shift[k]), 3, &fm);
}

static int check_options(const ds_fit_options *opt, ds_error *err)
{
    if (!opt->shape || (strcmp(opt->shape, "dent") && strcmp(opt->shape, "rectangular")))
        return ds_error_set(err, DS_ERR_INPUT, "fit: shape '%s'; accepted: dent, rectangular",
                            opt->shape ? opt->shape : "(none)");
    if (opt->race != DS_RACE_OUTER && opt->race != DS_RACE_INNER)
        return ds_error_set(err, DS_ERR_INPUT, "fit: race must be outer or inner");
    return DS_OK;
}

/* Stage (b) and the interval, once the averaged passage of band r->band_hz
 * is in r. */
static int model_stage(ds_fit_result *r, const fit_passages *fp, fit_model *fm,
                       const ds_fit_options *opt, fit_draws *dr, ds_error *err)
{
    trials *t = calloc(1, sizeof *t);
    if (!t)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    t->a = r->averaged;
    t->m = r->m;
    t->fm = fm;
    fm->band[0] = r->band_hz[0];
    fm->band[1] = r->band_hz[1];
    /* the model's passages smeared as the recording's are (§14.3) */
    fm->kernel = fp->kernel;
    fm->kw = fp->kw;
    int runs = fm->runs;
    double dmax = 0.98 * ds_fit_model_max_diameter(fm);
    /* from half a sample of travel (or 20 um) to half the ball spacing */
    double lo = fmax(0.5 * r->surface_speed / r->fs, 20e-6);
    r->diameter = fit_diameter(t, lo, dmax, r->signal_diameter);
    int st = t->status;
    if (st)
        *err = t->err;
    if (!st && t->n < 3)
        st = ds_error_set(err, DS_ERR_INPUT, "fit: the model admits no diameter in %g..%g m",
                          lo, dmax);
    if (!st) {
        r->misfit = trial_misfit(t, r->diameter); /* a trial's: fit_diameter returns one */
        st = bootstrap(t, fp, opt, r->fs, r->band_hz, dr, err);
    }
    if (!st)
        st = diameter_interval(dr, dr->D, r->diameter, r->misfit, r->surface_speed / r->fs,
                               r->diameter_interval, err);
    if (!st) {
        r->model = malloc(r->m * sizeof *r->model);
        if (!r->model)
            st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
        else
            fitted_curve(t, r->diameter, r->model);
    }
    r->simulations = fm->runs - runs;
    fm->kernel = NULL; /* borrowed from fp, which the caller frees */
    fm->kw = 0;
    for (int i = 0; i < t->n; i++)
        free(t->B[i]);
    free(t);
    return st;
}

/* The passages of band r->band_hz (fp) and r's fields they give: the
 * averaged passage and stage (a). */
static int band_passages(ds_fit_result *r, fit_passages *fp, const double *x, size_t n,
                         double P, ds_error *err)
{
    double fs = r->fs;
    double *env = malloc(2 * n * sizeof *env), *wave = env ? env + n : NULL;
    int st = env ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st)
        st = ds_band_envelope(env, wave, x, n, fs, r->band_hz[0], r->band_hz[1], err);
    *fp = (fit_passages){0};
    if (!st)
        st = ds_fit_passages_cut(fp, env, FIT_COHERENT ? wave : NULL, n, P,
                                 ds_fit_noise_kappa(fs, r->band_hz), FIT_MIN_PASSAGES, err);
    free(env);
    if (!st) {
        r->passages = fp->n_pass;
        r->m = fp->m;
        r->averaged = malloc(2 * fp->m * sizeof *r->averaged);
        if (!r->averaged)
            st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    }
    if (!st)
        st = ds_fit_average(fp, NULL, fp->n_pass, fs, r->band_hz, NULL, 0, r->averaged + fp->m,
                            r->averaged, err);
    if (!st) {
        size_t exit_index;
        double sep = ds_fit_event_separation(r->averaged, r->m, &exit_index);
        r->event_separation = sep / fs;
        r->signal_diameter = r->surface_speed * (sep > 0.0 ? sep : 1.0) / fs;
    }
    return st;
}

/* Stage (b) at fm's depth, on the passages fp of r's band. */
static int depth_model(ds_fit_result *r, const fit_passages *fp, fit_model *fm,
                       const ds_config *cfg, const ds_fit_options *opt, fit_draws *dr,
                       ds_error *err)
{
    r->depth = fm->depth;
    r->shoulder_height = strcmp(opt->shape, "dent") ? 0.0 : cfg->dents[0].shoulder_height;
    return model_stage(r, fp, fm, opt, dr, err);
}

/* The whole fit in one band (r->band_hz), with the period P (samples) and
 * the common fields of r set: passages (into fp, owned by the caller
 * after success or failure), average, both stages. */
static int fit_in_band(ds_fit_result *r, fit_passages *fp, const double *x, size_t n, double P,
                       fit_model *fm, const ds_config *cfg, const ds_fit_options *opt,
                       fit_draws *dr, ds_error *err)
{
    int st = band_passages(r, fp, x, n, P, err);
    if (!st)
        st = depth_model(r, fp, fm, cfg, opt, dr, err);
    return st;
}

/* The depth stage (dentsim/fit.h, Depth): the fit of *r's band repeated
 * at each depth of the grid, at the vertex of the misfit's parabola in ln H
 * about the best and at the assumed depth; the intervals are the least
 * misfit's, from the bootstrap draws of all depths (each resample takes
 * the depth where it fits best: the same resamples at every depth); the
 * result is the assumed depth's fit where the interval holds it, else the
 * least misfit's. */
#define FIT_DEPTHS 7 /* and the vertex, and the assumed depth when off the grid */
#define FIT_DEPTH_SAME 1e-3 /* depths this close (relative) are one */
#define FIT_DEPTH_MIN_SAMPLES 4.0 /* samples the passage spans, at least */

typedef struct depth_fits {
    int n;
    double H[FIT_DEPTHS + 2];           /* m, increasing */
    ds_fit_result c[FIT_DEPTHS + 2];    /* owned */
    fit_draws d[FIT_DEPTHS + 2];        /* owned */
} depth_fits;

/* Put the fit c at depth h, with its draws d, into df (kept in increasing
 * depth); df takes c's arrays and d. */
static void depth_insert(depth_fits *df, double h, ds_fit_result c, fit_draws d)
{
    int k = df->n++;
    while (k > 0 && df->H[k - 1] > h) {
        df->H[k] = df->H[k - 1], df->c[k] = df->c[k - 1], df->d[k] = df->d[k - 1];
        k--;
    }
    df->H[k] = h, df->c[k] = c, df->d[k] = d;
}

/* Stage (b) at depth h on the passages fp of base (the band's averaged
 * passage and stage (a)), into df (kept in increasing depth).  A depth
 * the model cannot run is left out; only running out of memory fails. */
static int depth_fit(depth_fits *df, double h, const ds_fit_result *base,
                     const fit_passages *fp, fit_model *fm, const ds_config *cfg,
                     const ds_fit_options *opt, ds_error *err)
{
    ds_fit_result c = *base;
    c.model = NULL;
    c.averaged = malloc(2 * base->m * sizeof *c.averaged);
    if (!c.averaged)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    memcpy(c.averaged, base->averaged, 2 * base->m * sizeof *c.averaged);
    fm->depth = h;
    fit_draws d = {0};
    int st = depth_model(&c, fp, fm, cfg, opt, &d, err);
    if (st) {
        ds_fit_result_free(&c);
        draws_free(&d);
        return st == DS_ERR_NOMEM ? st : DS_OK;
    }
    depth_insert(df, h, c, d);
    return DS_OK;
}

/* The slot of depth h, or -1. */
static int depth_index(const depth_fits *df, double h)
{
    for (int k = 0; k < df->n; k++)
        if (fabs(df->H[k] / h - 1.0) < FIT_DEPTH_SAME)
            return k;
    return -1;
}

static void depth_fits_free(depth_fits *df)
{
    for (int k = 0; k < df->n; k++) {
        ds_fit_result_free(&df->c[k]);
        draws_free(&df->d[k]);
    }
    free(df);
}

static int least_misfit(const depth_fits *df)
{
    int k = 0;
    for (int i = 1; i < df->n; i++)
        if (df->c[i].misfit < df->c[k].misfit)
            k = i;
    return k;
}

/* Resample b's depth and diameter: the vertex in ln H of its least misfits
 * across the depths, and the diameter at its best depth. */
static void depth_draw(const depth_fits *df, int b, double *H, double *D)
{
    double y[FIT_DEPTHS + 2];
    int k = 0;
    for (int i = 0; i < df->n; i++) {
        y[i] = df->d[i].S[b];
        if (y[i] < y[k])
            k = i;
    }
    *H = log_vertex(df->H, y, df->n);
    *D = df->d[k].D[b];
}

/* The depth's interval beyond the bootstrap's (dentsim/fit.h, Depth): the
 * depths whose misfit exceeds the least, S, by less than
 * max(FIT_DEPTH_FLAT S, N, S - N) are not told apart (below the ball's
 * reach a deeper dent looks the same; N, the passages' noise in the
 * averaged passage, and S - N, the residual beyond it, what the model
 * misses — slip for one — can favour a depth as much; their diameters join
 * the diameter's interval), and the grid resolves ln H to half its step;
 * r->depth_interval holds the percentiles on entry.  Where the indistinct
 * depths reach the grid's top, deeper dents look alike: the interval's low
 * end is a lower bound. */
#define FIT_DEPTH_FLAT 0.1

static void depth_bounds(const depth_fits *df, int kb, ds_fit_result *r)
{
    double lo = df->H[kb], hi = df->H[kb], least = df->c[kb].misfit;
    double N = df->d[kb].noise;
    double tol = fmax(FIT_DEPTH_FLAT * least, fmax(N, least - N));
    for (int k = 0; k < df->n; k++)
        if (df->c[k].misfit <= least + tol) {
            lo = fmin(lo, df->H[k]);
            hi = fmax(hi, df->H[k]);
            /* and their diameters are as likely as the best's */
            r->diameter_interval[0] = fmin(r->diameter_interval[0], df->c[k].diameter);
            r->diameter_interval[1] = fmax(r->diameter_interval[1], df->c[k].diameter);
        }
    double half = pow(DS_FIT_DEPTH_MAX / DS_FIT_DEPTH_MIN, 0.5 / (FIT_DEPTHS - 1));
    r->depth_lower_bound = hi >= df->H[df->n - 1];
    r->depth_interval[0] = fmax(fmin(r->depth_interval[0], lo / half), DS_FIT_DEPTH_MIN);
    r->depth_interval[1] = fmin(fmax(r->depth_interval[1], hi * half), DS_FIT_DEPTH_MAX);
    /* the depth fitted lies inside (an assumed depth may be off the grid) */
    r->depth_interval[0] = fmin(r->depth_interval[0], r->depth);
    r->depth_interval[1] = fmax(r->depth_interval[1], r->depth);
    if (r->depth_lower_bound)
        r->depth_interval[1] = fmax(r->depth_interval[1], DS_FIT_DEPTH_MAX);
}

/* r is the band loop's fit at the assumed depth H0 = r->depth, on the
 * passages fp with the draws dr: it is H0's entry (taken, not refitted:
 * the same passages, model runs and resamples would give it again), fp
 * serves every other depth, and dr is taken (emptied). */
static int depth_stage(ds_fit_result *r, const fit_passages *fp, fit_draws *dr, fit_model *fm,
                       const ds_config *cfg, const ds_fit_options *opt, ds_error *err)
{
    depth_fits *df = calloc(1, sizeof *df);
    if (!df)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    double H0 = r->depth; /* the assumed depth: the configuration's */
    /* H0's fit, inserted where the grid reaches it (or, off the grid,
     * after the vertex: the vertex is the grid's) */
    ds_fit_result prior = *r;
    fit_draws prior_d = *dr;
    bool placed = false;
    *dr = (fit_draws){0};
    r->averaged = r->model = NULL; /* prior owns them; r keeps its scalars */
    const ds_fit_result *base = &prior; /* the band's averaged passage and stage (a) */
    int st = DS_OK;
    for (int k = 0; k < FIT_DEPTHS && !st; k++) {
        double h = k == FIT_DEPTHS - 1
                       ? DS_FIT_DEPTH_MAX
                       : DS_FIT_DEPTH_MIN *
                             pow(DS_FIT_DEPTH_MAX / DS_FIT_DEPTH_MIN, (double)k / (FIT_DEPTHS - 1));
        if (!placed && fabs(h / H0 - 1.0) < FIT_DEPTH_SAME) {
            depth_insert(df, H0, prior, prior_d);
            placed = true;
        } else {
            st = depth_fit(df, h, base, fp, fm, cfg, opt, err);
        }
    }
    if (!st) {
        double y[FIT_DEPTHS + 2] = {0};
        for (int k = 0; k < df->n; k++)
            y[k] = df->c[k].misfit;
        double h = log_vertex(df->H, y, df->n);
        if (df->n && depth_index(df, h) < 0)
            st = depth_fit(df, h, base, fp, fm, cfg, opt, err);
    }
    if (!placed && st) {
        ds_fit_result_free(&prior);
        draws_free(&prior_d);
    } else if (!placed && depth_index(df, H0) < 0) {
        depth_insert(df, H0, prior, prior_d);
    } else if (!placed) { /* the vertex fell on H0: prior's fit replaces its own */
        int k = depth_index(df, H0);
        ds_fit_result_free(&df->c[k]);
        draws_free(&df->d[k]);
        df->H[k] = H0, df->c[k] = prior, df->d[k] = prior_d;
    }
    int k0 = depth_index(df, H0);
    int kb = least_misfit(df);
    int B = df->n ? df->d[0].B : 0;
    double *Hb = st ? NULL : malloc(2 * (size_t)B * sizeof *Hb), *Db = Hb ? Hb + B : NULL;
    if (!st && !Hb)
        st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st) {
        for (int b = 0; b < B; b++)
            depth_draw(df, b, &Hb[b], &Db[b]);
        ds_fit_result *c = &df->c[kb];
        const fit_draws *d = &df->d[kb];
        c->depth = df->H[kb];
        st = diameter_interval(d, Db, c->diameter, c->misfit, c->surface_speed / c->fs,
                               c->diameter_interval, err);
        double s = sqrt(fmax(1.0, c->misfit / fmax(d->noise, 1e-300)));
        if (!st)
            st = percentiles(Hb, B, df->H[kb], s, DS_FIT_DEPTH_MIN, DS_FIT_DEPTH_MAX,
                             c->depth_interval, err);
        depth_bounds(df, kb, c);
    }
    if (!st) {
        /* the assumed depth unless the data rule it out: where they
         * cannot tell it from the best, its fit is the result; where every
         * depth of the grid is alike, the depth is not determined */
        const ds_fit_result least = df->c[kb]; /* its scalars: its slot may move */
        const ds_fit_result *c = &least;
        bool inside = c->depth_interval[0] <= H0 && H0 <= c->depth_interval[1];
        bool all = c->depth_interval[0] <= DS_FIT_DEPTH_MIN * (1.0 + FIT_DEPTH_SAME) &&
                   c->depth_interval[1] >= DS_FIT_DEPTH_MAX * (1.0 - FIT_DEPTH_SAME);
        int kp = inside ? k0 : kb;
        ds_fit_result out = df->c[kp];
        df->c[kp] = (ds_fit_result){0};
        out.depth_best = c->depth;
        out.depth_samples = r->depth_samples;
        out.depth_source = all      ? DS_FIT_DEPTH_UNDETERMINED
                           : inside ? (kp == kb ? DS_FIT_DEPTH_ESTIMATED : DS_FIT_DEPTH_PRIOR)
                                    : DS_FIT_DEPTH_ESTIMATED;
        out.depth = df->H[kp];
        out.depth_interval[0] = c->depth_interval[0];
        out.depth_interval[1] = c->depth_interval[1];
        out.depth_lower_bound = c->depth_lower_bound;
        /* the least misfit's interval (the depth's uncertainty in it) and,
         * for the prior's fit, that fit's own bootstrap interval */
        out.diameter_interval[0] = fmin(c->diameter_interval[0], out.diameter_interval[0]);
        out.diameter_interval[1] = fmax(c->diameter_interval[1], out.diameter_interval[1]);
        ds_fit_result_free(r);
        *r = out;
    }
    depth_fits_free(df);
    free(Hb);
    return st;
}

/* Relative width of r's interval, the choice among bands. */
static double rel_width(const ds_fit_result *r)
{
    return (r->diameter_interval[1] - r->diameter_interval[0]) / r->diameter;
}

int ds_fit_run(ds_fit_result *r, const double *x, size_t n, double fs, const ds_config *cfg,
               const ds_fit_options *opt, ds_error *err)
{
    memset(r, 0, sizeof *r);
    int st = check_options(opt, err);
    if (st)
        return st;
    ds_geometry g;
    ds_config_geometry(cfg, &g);
    ds_frequencies f;
    ds_frequencies_compute(&f, &g);
    bool outer = opt->race == DS_RACE_OUTER;
    r->race = opt->race;
    r->fs = fs;
    r->nominal_period = 1.0 / (outer ? f.bpfo_hz : f.bpfi_hz);
    /* the period, from the envelope of the band of largest contrast (or
     * the given band) */
    double band[2];
    st = fit_band(band, x, n, fs, r->nominal_period * fs, opt, err);
    double *env = st ? NULL : malloc(n * sizeof *env);
    if (!st && !env)
        st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st)
        st = ds_band_envelope(env, NULL, x, n, fs, band[0], band[1], err);
    double P = st ? 0.0 : ds_fit_refine_period(env, n, r->nominal_period * fs);
    free(env);
    if (st)
        return st;
    r->period = P / fs;
    /* the surface speed at the measured period (docs/model.md §5.7) */
    double v = outer ? g.outer_radius * g.cage_speed : g.inner_radius * (g.shaft_speed - g.cage_speed);
    r->surface_speed = v * r->nominal_period / r->period;
    fit_model fm;
    st = ds_fit_model_init(&fm, cfg, opt, fs, P, r->nominal_period * fs, band, (size_t)lround(P),
                           err);
    if (st)
        return st;
    fm.coherent = FIT_COHERENT;
    /* the fit in each candidate band (or the given one); the one of the
     * narrowest relative interval is kept */
    size_t nb = opt->band_hi_hz > 0.0 ? 1 : sizeof fit_bands / sizeof fit_bands[0];
    ds_fit_result best = {0};
    fit_passages best_fp = {0}; /* the kept band's passages and draws, for the depth */
    fit_draws best_dr = {0};
    for (size_t b = 0; !st && b < nb; b++) {
        ds_fit_result c = *r;
        c.band_hz[0] = nb == 1 ? band[0] : fit_bands[b][0] * fs;
        c.band_hz[1] = nb == 1 ? band[1] : fit_bands[b][1] * fs;
        fit_draws dr = {0};
        fit_passages fp = {0};
        st = fit_in_band(&c, &fp, x, n, P, &fm, cfg, opt, &dr, err);
        if (!st && (!best.averaged || rel_width(&c) < rel_width(&best))) {
            ds_fit_result_free(&best);
            ds_fit_passages_free(&best_fp);
            draws_free(&best_dr);
            best = c, best_fp = fp, best_dr = dr;
        } else {
            ds_fit_result_free(&c);
            ds_fit_passages_free(&fp);
            draws_free(&dr);
        }
    }
    /* the depth only where the passage is resolved: over fewer samples a
     * wider, shallower dent and a narrower, deeper one look alike */
    if (!st && opt->estimate_depth) {
        best.depth_samples = best.diameter * fs / best.surface_speed;
        best.depth_source = DS_FIT_DEPTH_FEW_SAMPLES;
        if (best.depth_samples >= FIT_DEPTH_MIN_SAMPLES)
            st = depth_stage(&best, &best_fp, &best_dr, &fm, cfg, opt, err);
    }
    ds_fit_passages_free(&best_fp);
    draws_free(&best_dr);
    int runs = fm.runs;
    ds_fit_model_free(&fm);
    if (st) {
        ds_fit_result_free(&best);
        ds_fit_result_free(r);
        return st;
    }
    *r = best;
    r->simulations = runs;
    return DS_OK;
}
