/* fit.c — ds_fit_run: the averaged passage, stage (a)'s event estimate,
 * stage (b)'s model fit over the diameter and the bootstrap interval
 * (dentsim/fit.h). */
#include "fit/fit_internal.h"

#include <assert.h>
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
#define FIT_SLIP_MIN_SAMPLES 0.5 /* the slip stage where s P reaches it (dentsim/fit.h, Slip) */

/* The bands the fit is tried in, times f_s (dentsim/fit.h). */
static const double fit_band_fs[][2] = {{0.03125, 0.25}, {0.125, 0.375}, {0.25, 0.5}, {0.125, 0.5}};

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
    o->estimate_shoulder = true;
    o->slip = -1.0;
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

/* The coordinate u in which a fitted value v is interpolated and its
 * interval scaled: u = ln v (the diameter, the depth), else asinh(v / u0),
 * linear through 0 (the shoulder height, which may be 0). */
typedef struct fit_axis {
    bool log;
    double u0; /* m */
} fit_axis;

static const fit_axis log_axis = {.log = true};

static double axis_u(const fit_axis *a, double v) { return a->log ? log(v) : asinh(v / a->u0); }
static double axis_v(const fit_axis *a, double u) { return a->log ? exp(u) : a->u0 * sinh(u); }

/* The vertex in u of the parabola through the least of y[] and its
 * neighbours, v[] increasing (n >= 1), or the end point. */
static double axis_vertex(const fit_axis *a, const double *v, const double *y, int n)
{
    int k = 0;
    for (int i = 1; i < n; i++)
        if (y[i] < y[k])
            k = i;
    if (k == 0 || k == n - 1)
        return v[k];
    return axis_v(a, parabola_vertex(axis_u(a, v[k - 1]), axis_u(a, v[k]), axis_u(a, v[k + 1]),
                                     y[k - 1], y[k], y[k + 1]));
}

/* c's distance from x in u scaled by s. */
static double axis_scale(const fit_axis *a, double x, double c, double s)
{
    if (a->log)
        return x * pow(c / x, s);
    return axis_v(a, axis_u(a, x) + s * (axis_u(a, c) - axis_u(a, x)));
}

/* The 2.5 and 97.5 percentiles of v[B], their distances from x in a's u
 * scaled by s, clipped to [lo, hi], into out; 0 or DS_ERR_NOMEM. */
static int axis_percentiles(const fit_axis *a, const double *v, int B, double x, double s,
                            double lo, double hi, double out[2], ds_error *err)
{
    double *c = malloc((size_t)B * sizeof *c);
    if (!c)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory for the interval");
    memcpy(c, v, (size_t)B * sizeof *c);
    qsort(c, (size_t)B, sizeof *c, cmp_double);
    out[0] = fmax(axis_scale(a, x, c[(size_t)floor(0.025 * (B - 1))], s), lo);
    out[1] = fmin(axis_scale(a, x, c[(size_t)ceil(0.975 * (B - 1))], s), hi);
    free(c);
    return DS_OK;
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
    return axis_vertex(&log_axis, D, y, t->n);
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

/* The interval of D (dentsim/fit.h) from the draws D[B]: the residual
 * beyond what the passages' noise explains scales the percentiles' spread
 * in ln D by sqrt(S(D) / noise), and the timing resolution, half a sample
 * of travel (step/2), widens it. */
static int diameter_interval(const fit_draws *dr, const double *D_b, double D, double S_D,
                             double step, double out[2], ds_error *err)
{
    double s = sqrt(fmax(1.0, S_D / fmax(dr->noise, 1e-300)));
    int st = axis_percentiles(&log_axis, D_b, dr->B, D, s, dr->lo, dr->hi, out, err);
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
    if (opt->slip > DS_FIT_SLIP_MAX)
        return ds_error_set(err, DS_ERR_INPUT, "fit: slip %g; accepted: [0, %g] (or < 0: the "
                            "lags')", opt->slip, DS_FIT_SLIP_MAX);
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
    fm->weighted = fp->wt != NULL; /* averaged as the recording's (§14.1) */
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
                         double P, double shaft, ds_error *err)
{
    double fs = r->fs;
    double *env = malloc(2 * n * sizeof *env), *wave = env ? env + n : NULL;
    int st = env ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st)
        st = ds_band_envelope(env, wave, x, n, fs, r->band_hz[0], r->band_hz[1], err);
    *fp = (fit_passages){0};
    if (!st)
        st = ds_fit_passages_cut(fp, env, FIT_COHERENT ? wave : NULL, n, P,
                                 ds_fit_noise_kappa(fs, r->band_hz), shaft,
                                 FIT_LOAD_SIGNIFICANCE, FIT_MIN_PASSAGES, err);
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
    (void)cfg;
    r->depth = fm->depth;
    r->shoulder_height = strcmp(opt->shape, "dent") ? 0.0 : fm->shoulder;
    return model_stage(r, fp, fm, opt, dr, err);
}

/* The whole fit in one band (r->band_hz), with the period P (samples) and
 * the common fields of r set: passages (into fp, owned by the caller
 * after success or failure), average, both stages. */
static int fit_in_band(ds_fit_result *r, fit_passages *fp, const double *x, size_t n, double P,
                       fit_model *fm, const ds_config *cfg, const ds_fit_options *opt,
                       fit_draws *dr, ds_error *err)
{
    int st = band_passages(r, fp, x, n, P, ds_fit_model_shaft(fm), err);
    if (!st)
        st = depth_model(r, fp, fm, cfg, opt, dr, err);
    return st;
}

/* The grid stages (dentsim/fit.h, Depth and Shoulder): a parameter of the
 * model (the depth H_d, the shoulder height H_s; depth_shoulder orders
 * them) fitted over a grid in the band kept, one code for both.  The fit of *r's
 * band is repeated at each value of the grid, at the vertex of the
 * misfit's parabola (in the grid's coordinate u) about the best and at
 * cfg's value when off the grid; the entry's value v_0 takes the fit given
 * on entry (not refitted); the intervals are the least misfit's, from the
 * bootstrap draws of all values (each resample takes the value where it
 * fits best: the same resamples at every value); the result is cfg's
 * value's fit where the interval holds it, else the least misfit's. */
#define FIT_GRID_MAX 8 /* grid values; and the vertex, v_0 and cfg's when off the grid */
#define FIT_DEPTHS 7
_Static_assert(FIT_DEPTHS <= FIT_GRID_MAX, "the depth grid fits fit_grid");
#define FIT_DEPTH_SAME 1e-3 /* values this close (relative) are one */
#define FIT_DEPTH_MIN_SAMPLES 4.0 /* samples the passage spans, at least */
#define FIT_SHOULDER_U0 0.125e-6 /* m: the shoulder's u = asinh(H / U0) */

/* A grid: its values and the coordinate u in which its vertex is taken and
 * its draws scaled: ln v (the depth's, v > 0), or asinh(v / u0) (the
 * shoulder's: linear through 0, logarithmic above u0). */
typedef struct fit_grid {
    int n;
    double v[FIT_GRID_MAX]; /* m, increasing */
    fit_axis axis;          /* the coordinate u of the values */
    double half;            /* half a grid step: a factor (log), else in u */
    double *slot;           /* fm's field the grid varies (fm->depth, fm->shoulder) */
    double prefer;          /* the value kept where the interval holds it: cfg's */
} fit_grid;

/* What a grid stage gives (ds_fit_result's depth_* or shoulder_*). */
typedef struct grid_estimate {
    ds_fit_source source;
    double interval[2]; /* m */
    double best;        /* least misfit's value, m */
    bool lower_bound;
} grid_estimate;


/* Whether a and b are one value of the grid (relative FIT_DEPTH_SAME;
 * 0 only itself). */
static bool grid_same(double a, double b)
{
    return b == 0.0 ? a == 0.0 : fabs(a / b - 1.0) < FIT_DEPTH_SAME;
}

/* x moved half a grid step down (dir -1) or up (+1). */
static double grid_widen(const fit_grid *g, double x, int dir)
{
    if (g->axis.log)
        return dir < 0 ? x / g->half : x * g->half;
    return axis_v(&g->axis, axis_u(&g->axis, x) + dir * g->half);
}

typedef struct grid_fits {
    int n;
    double H[FIT_GRID_MAX + 3];        /* m, increasing */
    ds_fit_result c[FIT_GRID_MAX + 3]; /* owned */
    fit_draws d[FIT_GRID_MAX + 3];     /* owned */
} grid_fits;

/* Put the fit c at value h, with its draws d, into df (kept in increasing
 * order); df takes c's arrays and d. */
static void grid_insert(grid_fits *df, double h, ds_fit_result c, fit_draws d)
{
    assert(df->n < FIT_GRID_MAX + 3); /* the grid, the vertex, the entry, cfg's */
    int k = df->n++;
    while (k > 0 && df->H[k - 1] > h) {
        df->H[k] = df->H[k - 1], df->c[k] = df->c[k - 1], df->d[k] = df->d[k - 1];
        k--;
    }
    df->H[k] = h, df->c[k] = c, df->d[k] = d;
}

/* Stage (b) at value h of g on the passages fp of base (the band's
 * averaged passage and stage (a)), into df.  A value the model cannot run
 * is left out; only running out of memory fails. */
static int grid_fit(grid_fits *df, const fit_grid *g, double h, const ds_fit_result *base,
                    const fit_passages *fp, fit_model *fm, const ds_config *cfg,
                    const ds_fit_options *opt, ds_error *err)
{
    ds_fit_result c = *base;
    c.model = NULL;
    c.averaged = malloc(2 * base->m * sizeof *c.averaged);
    if (!c.averaged)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    memcpy(c.averaged, base->averaged, 2 * base->m * sizeof *c.averaged);
    *g->slot = h;
    fit_draws d = {0};
    int st = depth_model(&c, fp, fm, cfg, opt, &d, err);
    if (st) {
        ds_fit_result_free(&c);
        draws_free(&d);
        return st == DS_ERR_NOMEM ? st : DS_OK;
    }
    grid_insert(df, h, c, d);
    return DS_OK;
}

/* The slot of value h, or -1. */
static int grid_index(const grid_fits *df, double h)
{
    for (int k = 0; k < df->n; k++)
        if (grid_same(df->H[k], h))
            return k;
    return -1;
}

static void grid_fits_free(grid_fits *df)
{
    for (int k = 0; k < df->n; k++) {
        ds_fit_result_free(&df->c[k]);
        draws_free(&df->d[k]);
    }
    free(df);
}

static int least_misfit(const grid_fits *df)
{
    int k = 0;
    for (int i = 1; i < df->n; i++)
        if (df->c[i].misfit < df->c[k].misfit)
            k = i;
    return k;
}

/* Resample b's value and diameter: the vertex in u of its least misfits
 * across the values, and the diameter at its best value. */
static void grid_draw(const fit_grid *g, const grid_fits *df, int b, double *H, double *D)
{
    double y[FIT_GRID_MAX + 3];
    int k = 0;
    for (int i = 0; i < df->n; i++) {
        y[i] = df->d[i].S[b];
        if (y[i] < y[k])
            k = i;
    }
    *H = axis_vertex(&g->axis, df->H, y, df->n);
    *D = df->d[k].D[b];
}

/* The value's interval beyond the bootstrap's (dentsim/fit.h, Depth): the
 * values whose misfit exceeds the least, S, by less than
 * max(FIT_DEPTH_FLAT S, N, S - N) are not told apart (below the ball's
 * reach a deeper dent looks the same; N, the passages' noise in the
 * averaged passage, and S - N, the residual beyond it, what the model
 * misses — slip for one — can favour a value as much; their diameters join
 * the diameter's interval), and the grid resolves u to half its step;
 * e->interval holds the percentiles on entry.  Where the indistinct values
 * reach the grid's top, larger values look alike: the interval's low end
 * is a lower bound. */
#define FIT_DEPTH_FLAT 0.1

static void grid_bounds(const fit_grid *g, const grid_fits *df, int kb, ds_fit_result *r,
                        grid_estimate *e)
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
    double vmin = g->v[0], vmax = g->v[g->n - 1];
    e->lower_bound = hi >= df->H[df->n - 1];
    e->interval[0] = fmax(fmin(e->interval[0], grid_widen(g, lo, -1)), vmin);
    e->interval[1] = fmin(fmax(e->interval[1], grid_widen(g, hi, 1)), vmax);
    /* the value fitted lies inside (an assumed value may be off the grid) */
    e->interval[0] = fmin(e->interval[0], df->H[kb]);
    e->interval[1] = fmax(e->interval[1], df->H[kb]);
    if (e->lower_bound)
        e->interval[1] = fmax(e->interval[1], vmax);
}

/* The stage over g: r is the fit at the value v_0 = *g->slot on the
 * passages fp, with its draws dr; it is v_0's entry (taken, not refitted:
 * the same passages, model runs and resamples would give it again) and fp
 * serves every other value.  On success r is the fit kept (g->prefer's
 * where the interval holds it, else the least misfit's), dr its draws,
 * *g->slot its value, and e says where it comes from. */
static int grid_stage(ds_fit_result *r, const fit_passages *fp, fit_draws *dr, fit_model *fm,
                      const ds_config *cfg, const ds_fit_options *opt, const fit_grid *g,
                      grid_estimate *e, ds_error *err)
{
    grid_fits *df = calloc(1, sizeof *df);
    if (!df)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    double H0 = *g->slot;
    /* v_0's fit, inserted where the grid reaches it (or, off the grid,
     * after the vertex: the vertex is the grid's) */
    ds_fit_result prior = *r;
    fit_draws prior_d = *dr;
    bool placed = false;
    *dr = (fit_draws){0};
    r->averaged = r->model = NULL; /* prior owns them; r keeps its scalars */
    const ds_fit_result *base = &prior; /* the band's averaged passage and stage (a) */
    int st = DS_OK;
    for (int k = 0; k < g->n && !st; k++) {
        if (!placed && grid_same(g->v[k], H0)) {
            grid_insert(df, H0, prior, prior_d);
            placed = true;
        } else {
            st = grid_fit(df, g, g->v[k], base, fp, fm, cfg, opt, err);
        }
    }
    if (!st) {
        double y[FIT_GRID_MAX + 3] = {0};
        for (int k = 0; k < df->n; k++)
            y[k] = df->c[k].misfit;
        double h = axis_vertex(&g->axis, df->H, y, df->n);
        if (df->n && grid_index(df, h) < 0)
            st = grid_fit(df, g, h, base, fp, fm, cfg, opt, err);
    }
    if (!placed && st) {
        ds_fit_result_free(&prior);
        draws_free(&prior_d);
    } else if (!placed && grid_index(df, H0) < 0) {
        grid_insert(df, H0, prior, prior_d);
    } else if (!placed) { /* the vertex fell on v_0: prior's fit replaces its own */
        int k = grid_index(df, H0);
        ds_fit_result_free(&df->c[k]);
        draws_free(&df->d[k]);
        df->H[k] = H0, df->c[k] = prior, df->d[k] = prior_d;
    }
    /* the value kept where the data cannot rule it out: g->prefer (cfg's),
     * fitted too when neither on the grid nor the entry's */
    double Hp = g->prefer;
    if (!st && grid_index(df, Hp) < 0)
        st = grid_fit(df, g, Hp, base, fp, fm, cfg, opt, err);
    int k0 = grid_index(df, Hp);
    if (!st && k0 < 0) /* the model cannot run there: the entry's value stands in */
        k0 = grid_index(df, H0), Hp = H0;
    int kb = least_misfit(df);
    int B = df->n ? df->d[0].B : 0;
    double *Hb = st ? NULL : malloc(2 * (size_t)B * sizeof *Hb), *Db = Hb ? Hb + B : NULL;
    if (!st && !Hb)
        st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    grid_estimate least = {0};
    if (!st) {
        for (int b = 0; b < B; b++)
            grid_draw(g, df, b, &Hb[b], &Db[b]);
        ds_fit_result *c = &df->c[kb];
        const fit_draws *d = &df->d[kb];
        st = diameter_interval(d, Db, c->diameter, c->misfit, c->surface_speed / c->fs,
                               c->diameter_interval, err);
        double s = sqrt(fmax(1.0, c->misfit / fmax(d->noise, 1e-300)));
        if (!st)
            st = axis_percentiles(&g->axis, Hb, B, df->H[kb], s, g->v[0], g->v[g->n - 1],
                                  least.interval, err);
        grid_bounds(g, df, kb, c, &least);
        least.best = df->H[kb];
    }
    if (!st) {
        /* the assumed value unless the data rule it out: where they
         * cannot tell it from the best, its fit is the result; where every
         * value of the grid is alike, the value is not determined */
        const ds_fit_result lc = df->c[kb]; /* its scalars: its slot may move */
        bool inside = least.interval[0] <= Hp && Hp <= least.interval[1];
        bool all = least.interval[0] <= g->v[0] * (1.0 + FIT_DEPTH_SAME) &&
                   least.interval[1] >= g->v[g->n - 1] * (1.0 - FIT_DEPTH_SAME);
        int kp = inside ? k0 : kb;
        ds_fit_result out = df->c[kp];
        df->c[kp] = (ds_fit_result){0};
        *dr = df->d[kp];
        df->d[kp] = (fit_draws){0};
        *e = least;
        e->source = all      ? DS_FIT_SOURCE_UNDETERMINED
                    : inside ? (kp == kb ? DS_FIT_SOURCE_ESTIMATED : DS_FIT_SOURCE_PRIOR)
                             : DS_FIT_SOURCE_ESTIMATED;
        *g->slot = df->H[kp];
        /* the least misfit's interval (the value's uncertainty in it) and,
         * for the prior's fit, that fit's own bootstrap interval */
        out.diameter_interval[0] = fmin(lc.diameter_interval[0], out.diameter_interval[0]);
        out.diameter_interval[1] = fmax(lc.diameter_interval[1], out.diameter_interval[1]);
        ds_fit_result_free(r);
        *r = out;
    }
    grid_fits_free(df);
    free(Hb);
    return st;
}

/* A stage's estimate into the result's fields of its parameter. */
static void grid_report(const grid_estimate *e, ds_fit_source *source, double interval[2],
                        double *best, bool *lower_bound)
{
    *source = e->source;
    interval[0] = e->interval[0], interval[1] = e->interval[1];
    *best = e->best;
    *lower_bound = e->lower_bound;
}

/* The depth stage (dentsim/fit.h, Depth): 7 depths log-spaced over
 * [DS_FIT_DEPTH_MIN, DS_FIT_DEPTH_MAX] (the top exact). */
static int depth_stage(ds_fit_result *r, const fit_passages *fp, fit_draws *dr, fit_model *fm,
                       const ds_config *cfg, const ds_fit_options *opt, ds_error *err)
{
    fit_grid g = {.n = FIT_DEPTHS, .axis = log_axis, .slot = &fm->depth,
                  .prefer = cfg->dents[0].depth};
    for (int k = 0; k < FIT_DEPTHS; k++)
        g.v[k] = k == FIT_DEPTHS - 1
                     ? DS_FIT_DEPTH_MAX
                     : DS_FIT_DEPTH_MIN *
                           pow(DS_FIT_DEPTH_MAX / DS_FIT_DEPTH_MIN, (double)k / (FIT_DEPTHS - 1));
    g.half = pow(DS_FIT_DEPTH_MAX / DS_FIT_DEPTH_MIN, 0.5 / (FIT_DEPTHS - 1));
    grid_estimate e;
    int st = grid_stage(r, fp, dr, fm, cfg, opt, &g, &e, err);
    if (!st)
        grid_report(&e, &r->depth_source, r->depth_interval, &r->depth_best,
                    &r->depth_lower_bound);
    return st;
}

/* The shoulder stage (dentsim/fit.h, Shoulder): H_s over 0 and
 * DS_FIT_SHOULDER_MIN .. DS_FIT_SHOULDER_MAX doubling, at the depth kept. */
static int shoulder_stage(ds_fit_result *r, const fit_passages *fp, fit_draws *dr,
                          fit_model *fm, const ds_config *cfg, const ds_fit_options *opt,
                          ds_error *err)
{
    fit_grid g = {.axis = {.u0 = FIT_SHOULDER_U0}, .half = 0.5 * M_LN2,
                  .slot = &fm->shoulder, .prefer = cfg->dents[0].shoulder_height};
    g.v[g.n++] = 0.0;
    for (double h = DS_FIT_SHOULDER_MIN;
         h <= DS_FIT_SHOULDER_MAX * (1.0 + 1e-9) && g.n < FIT_GRID_MAX; h *= 2.0)
        g.v[g.n++] = h;
    grid_estimate e;
    int st = grid_stage(r, fp, dr, fm, cfg, opt, &g, &e, err);
    if (!st)
        grid_report(&e, &r->shoulder_source, r->shoulder_interval, &r->shoulder_best,
                    &r->shoulder_lower_bound);
    return st;
}

/* A deep copy of the fit c (its arrays) and its draws d into *c2, *d2. */
static int fit_copy(const ds_fit_result *c, const fit_draws *d, ds_fit_result *c2,
                    fit_draws *d2, ds_error *err)
{
    *c2 = *c;
    *d2 = *d;
    c2->averaged = malloc(2 * c->m * sizeof *c2->averaged);
    c2->model = malloc(c->m * sizeof *c2->model);
    d2->D = malloc(2 * (size_t)d->B * sizeof *d2->D);
    if (!c2->averaged || !c2->model || !d2->D) {
        free(c2->averaged), free(c2->model), free(d2->D);
        *c2 = (ds_fit_result){0}, *d2 = (fit_draws){0};
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    }
    memcpy(c2->averaged, c->averaged, 2 * c->m * sizeof *c2->averaged);
    memcpy(c2->model, c->model, c->m * sizeof *c2->model);
    memcpy(d2->D, d->D, 2 * (size_t)d->B * sizeof *d2->D);
    d2->S = d2->D + d->B;
    return DS_OK;
}

/* A grid stage after the first: its fit's diameter interval keeps the
 * uncertainty the earlier stages put in r's (the values they could not
 * tell apart, dentsim/fit.h), as the header says D's interval carries it. */
static int carry_stage(int (*stage)(ds_fit_result *, const fit_passages *, fit_draws *,
                                    fit_model *, const ds_config *, const ds_fit_options *,
                                    ds_error *),
                       ds_fit_result *r, const fit_passages *fp, fit_draws *dr, fit_model *fm,
                       const ds_config *cfg, const ds_fit_options *opt, ds_error *err)
{
    double lo = r->diameter_interval[0], hi = r->diameter_interval[1];
    int st = stage(r, fp, dr, fm, cfg, opt, err);
    if (!st) {
        r->diameter_interval[0] = fmin(r->diameter_interval[0], lo);
        r->diameter_interval[1] = fmax(r->diameter_interval[1], hi);
    }
    return st;
}

/* The depth and the shoulder height (dentsim/fit.h, Depth, Shoulder),
 * one at a time from the band's fit r (its passages fp, draws dr): the
 * depth at cfg's shoulder, then the shoulder at the depth kept.  Where the
 * depth moved from cfg's it may be making up for a wrong assumed shoulder
 * (a 4 um shoulder taken for a 10.8 um depth with the shoulder assumed at
 * 1 um: D 16 % long, and at that depth no other height fits better), so
 * the other order is tried too — the shoulder at cfg's depth, the depth at
 * the height kept, the shoulder again where the depth moved — and the
 * order of least misfit kept (where the depth stays, the other order's
 * first stage is the shoulder stage made, and the shoulder at cfg's depth
 * fitted nothing the depth could have made up for). */
static int depth_shoulder(ds_fit_result *r, const fit_passages *fp, fit_draws *dr,
                          fit_model *fm, const ds_config *cfg, const ds_fit_options *opt,
                          bool shoulder, ds_error *err)
{
    double h0 = fm->depth, s0 = fm->shoulder;
    ds_fit_result r2 = {0};
    fit_draws d2 = {0};
    int st = DS_OK;
    if (opt->estimate_depth && shoulder)
        st = fit_copy(r, dr, &r2, &d2, err);
    if (!st && opt->estimate_depth)
        st = depth_stage(r, fp, dr, fm, cfg, opt, err);
    double h1 = fm->depth;
    if (!st && shoulder)
        st = opt->estimate_depth ? carry_stage(shoulder_stage, r, fp, dr, fm, cfg, opt, err)
                                 : shoulder_stage(r, fp, dr, fm, cfg, opt, err);
    if (!st && opt->estimate_depth && shoulder && h1 != h0) {
        double h_a = fm->depth, s_a = fm->shoulder;
        fm->depth = h0, fm->shoulder = s0;
        st = shoulder_stage(&r2, fp, &d2, fm, cfg, opt, err);
        if (!st)
            st = carry_stage(depth_stage, &r2, fp, &d2, fm, cfg, opt, err);
        if (!st && fm->depth != h0)
            st = carry_stage(shoulder_stage, &r2, fp, &d2, fm, cfg, opt, err);
        if (!st && r2.misfit < r->misfit) {
            ds_fit_result_free(r);
            draws_free(dr);
            *r = r2, *dr = d2;
            r2 = (ds_fit_result){0}, d2 = (fit_draws){0};
        } else {
            fm->depth = h_a, fm->shoulder = s_a;
        }
    }
    ds_fit_result_free(&r2);
    draws_free(&d2);
    return st;
}

/* The slip stage (dentsim/fit.h, Slip): r's fit in its band, depth and
 * shoulder repeated with the model at slip s (fm->slip), kept where its
 * misfit is less than r's by more than the passages' noise N (its
 * resamples' spread: a smaller gain, within the noise, is no evidence
 * for the slip estimated, which noise inflates); the interval is the slip fit's, joined with r's
 * (the uncertainty of the depth and the shoulder stages) moved by the
 * ratio of the diameters. */
static int slip_stage(ds_fit_result *r, const fit_passages *fp, fit_model *fm, double s,
                      const ds_fit_options *opt, ds_error *err)
{
    bool given = r->slip_source == DS_FIT_SLIP_GIVEN;
    ds_fit_result c = *r;
    c.model = NULL; /* c borrows r->averaged */
    fit_draws d = {0};
    fm->depth = r->depth; /* the model r was fitted with */
    if (!strcmp(opt->shape, "dent"))
        fm->shoulder = r->shoulder_height;
    fm->band[0] = r->band_hz[0]; /* the band kept: a given depth skips the stages that set it */
    fm->band[1] = r->band_hz[1];
    fm->slip = s;
    r->slip_target = s;
    /* the model's simulation.slip set so that its passages' lags show s
     * (given or the recording's lags'): its few draws' spread differs from
     * the parameter's (FIT_SLIP_PASSAGES: by about 1/sqrt(2 x 32), 12 %),
     * and the rule's own bias cancels against the recording's; the offsets
     * scale with the parameter at a fixed seed, so one run sets it (where
     * its lags show none, s stands) */
    double *b = malloc(r->m * sizeof *b);
    int st = b ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st)
        st = ds_fit_model_passage(fm, r->diameter, b, err);
    free(b);
    if (!st && fm->shown_slip > 0.0)
        fm->slip = fmin(s * s / fm->shown_slip, DS_FIT_SLIP_MAX);
    if (!st)
        st = model_stage(&c, fp, fm, opt, &d, err);
    double fm_slip = fm->slip;
    fm->slip = 0.0;
    if (st && !given)
        r->slip_source = DS_FIT_SLIP_FAILED;
    else if (!st && !given)
        r->slip_source = c.misfit < r->misfit - d.noise ? DS_FIT_SLIP_ESTIMATED
                                                        : DS_FIT_SLIP_NOT_KEPT;
    if (!st && (given || r->slip_source == DS_FIT_SLIP_ESTIMATED)) {
        double k = c.diameter / r->diameter;
        c.diameter_interval[0] = fmin(c.diameter_interval[0], k * r->diameter_interval[0]);
        c.diameter_interval[1] = fmax(c.diameter_interval[1], k * r->diameter_interval[1]);
        free(r->model);
        r->model = c.model;
        r->diameter = c.diameter;
        r->diameter_interval[0] = c.diameter_interval[0];
        r->diameter_interval[1] = c.diameter_interval[1];
        r->misfit = c.misfit;
        r->slip = fm_slip;
    } else {
        free(c.model);
    }
    draws_free(&d);
    /* a model that cannot run with slip leaves the fit without it (a
     * given slip fails the fit, as a given depth the model cannot run) */
    return st == DS_ERR_NOMEM || (st && given) ? st : DS_OK;
}

/* Samples r's diameter spans at the ball's surface speed (the gates of
 * the fold and of the depth, FIT_DEPTH_MIN_SAMPLES). */
static double span_samples(const ds_fit_result *r)
{
    return r->diameter * r->fs / r->surface_speed;
}

/* Relative width of r's interval, the choice among bands. */
static double rel_width(const ds_fit_result *r)
{
    return (r->diameter_interval[1] - r->diameter_interval[0]) / r->diameter;
}

/* Keeps in best (with its passages and draws) the fit c where take, else
 * best as it is; frees the other. */
static void fit_keep(bool take, ds_fit_result *best, fit_passages *best_fp, fit_draws *best_dr,
                     ds_fit_result *c, fit_passages *fp, fit_draws *dr)
{
    if (take) {
        ds_fit_result t = *best;
        fit_passages tp = *best_fp;
        fit_draws td = *best_dr;
        *best = *c, *best_fp = *fp, *best_dr = *dr;
        *c = t, *fp = tp, *dr = td;
    }
    ds_fit_result_free(c);
    ds_fit_passages_free(fp);
    draws_free(dr);
}

/* The fit in each candidate band fit_band_fs[] (or opt's given one, band),
 * with fm's fold: the one of the narrowest relative interval into best,
 * with its passages and draws; lag_slip the least slip any band's lags
 * show.  r holds the fields every band shares. */
static int fit_bands(ds_fit_result *best, fit_passages *best_fp, fit_draws *best_dr,
                     double *lag_slip, const ds_fit_result *r, const double *x, size_t n,
                     double P, const double band[2], fit_model *fm, const ds_config *cfg,
                     const ds_fit_options *opt, ds_error *err)
{
    double fs = r->fs;
    size_t nb = opt->band_hi_hz > 0.0 ? 1 : sizeof fit_band_fs / sizeof fit_band_fs[0];
    int st = DS_OK;
    for (size_t b = 0; !st && b < nb; b++) {
        ds_fit_result c = *r;
        c.band_hz[0] = nb == 1 ? band[0] : fit_band_fs[b][0] * fs;
        c.band_hz[1] = nb == 1 ? band[1] : fit_band_fs[b][1] * fs;
        fit_draws dr = {0};
        fit_passages fp = {0};
        st = fit_in_band(&c, &fp, x, n, P, fm, cfg, opt, &dr, err);
        if (!st)
            *lag_slip = fmin(*lag_slip, fp.slip);
        fit_keep(!st && (!best->averaged || rel_width(&c) < rel_width(best)), best, best_fp,
                 best_dr, &c, &fp, &dr);
    }
    return st;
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
    /* the fit in each candidate band, aligned; on the inner race at a rate
     * where slip moves a passage by under a sample, where the aligned fit
     * resolves the passage, again folded and load-weighted, that pass kept
     * where its misfit is the lower (§14.1): below 4 samples the weighted
     * fold follows too few passages' noise (a 0.2 mm dent at 12 kHz sized 4
     * times long), and where the noise is weak the fold's slip smear, which
     * the model lacks, makes it fit worse and long (0.7 mm, 20 dB, 10 s:
     * S 0.0037 against 0.0016, 0.910 mm against 0.714) */
    ds_fit_result best = {0};
    fit_passages best_fp = {0}; /* the kept band's passages and draws, for the depth */
    fit_draws best_dr = {0};
    double lag_slip = INFINITY; /* the least any band's lags show (dentsim/fit.h, Slip) */
    st = fit_bands(&best, &best_fp, &best_dr, &lag_slip, r, x, n, P, band, &fm, cfg, opt, err);
    fm.fold = true;
    if (!st && ds_fit_model_shaft(&fm) > 0.0 &&
        span_samples(&best) >= FIT_DEPTH_MIN_SAMPLES) {
        ds_fit_result fb = {0};
        fit_passages fb_fp = {0};
        fit_draws fb_dr = {0};
        double fb_slip = INFINITY;
        st = fit_bands(&fb, &fb_fp, &fb_dr, &fb_slip, r, x, n, P, band, &fm, cfg, opt, err);
        bool folded = !st && fb.misfit < best.misfit;
        fit_keep(folded, &best, &best_fp, &best_dr, &fb, &fb_fp, &fb_dr);
        if (folded)
            lag_slip = fb_slip;
        /* a pass made only to be compared does not fail a fit made: its
         * other failures leave the aligned one */
        if (st && st != DS_ERR_NOMEM && st != DS_ERR_INTERRUPTED) {
            st = DS_OK;
            ds_error_clear(err);
        }
        fm.fold = folded;
    } else {
        fm.fold = false;
    }
    fm.weighted = best_fp.wt != NULL; /* the later stages' model averaged as the kept band's */
    best.averaging = !fm.fold     ? DS_FIT_ALIGNED
                     : fm.weighted ? DS_FIT_FOLDED_WEIGHTED
                                   : DS_FIT_FOLDED;
    /* the depth, then the shoulder at the depth kept, only where the
     * passage is resolved: over fewer samples a wider, shallower dent and a
     * narrower, deeper one look alike, and the rim's events merge */
    bool dent = !strcmp(opt->shape, "dent");
    bool shoulder = opt->estimate_shoulder && dent;
    best.depth_source = DS_FIT_SOURCE_GIVEN;
    best.shoulder_source = dent ? DS_FIT_SOURCE_GIVEN : DS_FIT_SOURCE_NO_SHOULDER;
    if (!st && (opt->estimate_depth || shoulder)) {
        best.depth_samples = span_samples(&best);
        bool resolved = best.depth_samples >= FIT_DEPTH_MIN_SAMPLES;
        if (opt->estimate_depth)
            best.depth_source = DS_FIT_SOURCE_FEW_SAMPLES;
        if (shoulder)
            best.shoulder_source = DS_FIT_SOURCE_FEW_SAMPLES;
        if (resolved)
            st = depth_shoulder(&best, &best_fp, &best_dr, &fm, cfg, opt, shoulder, err);
    }
    /* slip: opt's where given (>= 0), else the lags' (dentsim/fit.h, Slip) */
    bool given = opt->slip >= 0.0;
    best.slip_source = given ? DS_FIT_SLIP_GIVEN : DS_FIT_SLIP_NONE;
    double slip = given ? opt->slip : lag_slip;
    best.slip_measured = lag_slip;
    if (!st && (given ? slip > 0.0 : slip * P >= FIT_SLIP_MIN_SAMPLES))
        st = slip_stage(&best, &best_fp, &fm, slip, opt, err);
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
