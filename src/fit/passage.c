/* passage.c — the averaged passage: period re-estimation, cutting and
 * aligning the passages of an envelope record, their mean (dentsim/fit.h). */
#include "fit/fit_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "dentsim/signal.h"

void ds_fit_fold(const double *env, size_t n, double P, double *sum, size_t *cnt, size_t bins)
{
    memset(sum, 0, bins * sizeof *sum);
    memset(cnt, 0, bins * sizeof *cnt);
    double phase = 0.0;
    for (size_t i = 0; i < n; i++) {
        size_t b = (size_t)phase < bins ? (size_t)phase : bins - 1;
        sum[b] += env[i];
        cnt[b]++;
        phase += 1.0;
        if (phase >= P)
            phase -= P;
    }
}

/* Variance of the bin means of env folded at period P (samples), bins of one
 * sample, weighted by their counts. */
static double fold_variance(const double *env, size_t n, double P, double *sum, size_t *cnt,
                            size_t bins)
{
    ds_fit_fold(env, n, P, sum, cnt, bins);
    double total = 0.0, sq = 0.0;
    size_t nn = 0;
    for (size_t b = 0; b < bins; b++) {
        if (!cnt[b])
            continue;
        double mu = sum[b] / (double)cnt[b];
        total += sum[b];
        sq += mu * mu * (double)cnt[b];
        nn += cnt[b];
    }
    double mean = total / (double)nn;
    return sq / (double)nn - mean * mean;
}

double ds_fit_refine_period(const double *env, size_t n, double p0)
{
    size_t bins = (size_t)ceil(1.02 * p0) + 1;
    double *sum = malloc(bins * sizeof *sum);
    size_t *cnt = malloc(bins * sizeof *cnt);
    double best = p0;
    if (!sum || !cnt) {
        free(sum);
        free(cnt);
        return p0;
    }
    /* steps of 1e-4 p0 across +-2 %, then of 1e-6 p0 across the best +-1e-4:
     * a period off by 1e-6 drifts by 1e-3 of a period over 1000 passages,
     * well inside the alignment's lags */
    double vbest = -1.0, centre = p0;
    for (int level = 0; level < 2; level++) {
        double step = level ? 1e-6 * p0 : 1e-4 * p0, c = centre;
        for (int k = -200; k <= 200; k++) {
            if (level && abs(k) > 100)
                continue;
            double P = c + step * k;
            double v = fold_variance(env, n, P, sum, cnt, bins);
            if (v > vbest)
                vbest = v, best = P;
        }
        centre = best;
    }
    free(sum);
    free(cnt);
    return best;
}

/* The lags' posterior (dentsim/fit.h): passage k lies at lag l with weight
 * r_k(l) proportional to pi(l) exp(L_k(l) / (2 kappa sigma^2)),
 *     L_k(l) = max(0, <x_k(l), t_k>)^2 / <t_k, t_k>,
 * over the focus region R (a quarter period either side of the mean's
 * peak), x_k(l) the passage's envelope cut at start_k + l and t_k the mean
 * of the OTHER passages, both mean-free over R; L_k is the fraction of x's
 * energy its best positive multiple of t_k explains, so a passage weak in
 * the load zone is neither rejected nor trusted.  sigma^2 is the residual
 * variance per sample of the passages at their best lags, kappa the
 * samples per independent noise sample, pi(l) the lags' distribution shared
 * by all passages (what slip does, docs/model.md §8.3), re-estimated as the
 * mean of the r_k. */
typedef struct lag_em {
    size_t m, np, nl; /* samples a passage, passages, lags (2 w + 1) */
    long w;
    double kappa;
    double *pi;   /* nl */
    double *L;    /* np x nl, L_k(l); -inf where the cut leaves the record */
    double *r;    /* np x nl, weights */
    double *mean; /* m */
    double *t;    /* m, t_k over R, 0 elsewhere */
} lag_em;

static bool in_focus(size_t j, size_t jp, size_t m)
{
    size_t d = j > jp ? j - jp : jp - j;
    return 4 * d <= m;
}

/* t_k of passage row `own` (the leave-one-out mean, mean-free over R) into
 * e->t; returns <t_k, t_k> and the samples of R in *nr. */
static double loo_template(lag_em *e, const double *own, size_t jp, size_t *nr)
{
    size_t m = e->m;
    double others = e->np > 1 ? (double)(e->np - 1) : 1.0, mu = 0.0, tt = 0.0;
    *nr = 0;
    for (size_t j = 0; j < m; j++)
        if (in_focus(j, jp, m)) {
            e->t[j] = (e->mean[j] * (double)e->np - (e->np > 1 ? own[j] : 0.0)) / others;
            mu += e->t[j];
            ++*nr;
        }
    mu /= (double)*nr;
    for (size_t j = 0; j < m; j++) {
        e->t[j] = in_focus(j, jp, m) ? e->t[j] - mu : 0.0;
        tt += e->t[j] * e->t[j];
    }
    return tt;
}

/* L_k(l) of every passage into e->L; returns sigma^2. */
static double lag_scores(lag_em *e, const fit_passages *fp, const double *env, size_t n,
                         const long *start)
{
    size_t m = e->m, jp = 0;
    for (size_t j = 0; j < m; j++)
        if (e->mean[j] > e->mean[jp])
            jp = j;
    size_t j0 = jp > m / 4 ? jp - m / 4 : 0, j1 = jp + m / 4 < m ? jp + m / 4 : m - 1;
    double resid = 0.0;
    size_t count = 0;
    for (size_t k = 0; k < e->np; k++) {
        size_t nr;
        double tt = loo_template(e, fp->p + k * m, jp, &nr), best = -INFINITY, rb = 0.0;
        for (size_t li = 0; li < e->nl; li++) {
            long s = start[k] + (long)li - e->w;
            double *L = &e->L[k * e->nl + li];
            if (s < 0 || (size_t)s + m > n) {
                *L = -INFINITY;
                continue;
            }
            const double *x = env + s;
            double xm = 0.0, xx = 0.0, xt = 0.0;
            for (size_t j = j0; j <= j1; j++) /* R, in_focus's range */
                xm += x[j], xx += x[j] * x[j], xt += x[j] * e->t[j];
            xx -= xm * xm / (double)nr;
            *L = xt > 0.0 && tt > 0.0 ? xt * xt / tt : 0.0;
            if (*L > best)
                best = *L, rb = xx - *L;
        }
        resid += rb;
        count += nr;
    }
    return resid / (double)count;
}

/* The weights r from L, pi and sigma^2; pi re-estimated. */
static void lag_weights(lag_em *e, double sigma2)
{
    double scale = 1.0 / (2.0 * e->kappa * fmax(sigma2, 1e-300));
    double *pi_new = e->mean; /* free until the rows are re-cut */
    memset(pi_new, 0, e->nl * sizeof *pi_new);
    for (size_t k = 0; k < e->np; k++) {
        double *L = e->L + k * e->nl, *r = e->r + k * e->nl, top = -INFINITY, z = 0.0;
        /* the largest score where the prior is not 0: a top at a lag the
         * prior has left (noiseless records make pi one-hot) would underflow
         * every weight, 0/0 */
        for (size_t li = 0; li < e->nl; li++)
            if (e->pi[li] > 0.0)
                top = fmax(top, L[li]);
        for (size_t li = 0; li < e->nl; li++) {
            r[li] = isfinite(L[li]) && e->pi[li] > 0.0 ? e->pi[li] * exp(scale * (L[li] - top))
                                                       : 0.0;
            z += r[li];
        }
        for (size_t li = 0; li < e->nl; li++) {
            r[li] /= z;
            pi_new[li] += r[li] / (double)e->np;
        }
    }
    memcpy(e->pi, pi_new, e->nl * sizeof *pi_new);
}

/* Row k of rows[] = sum_l r_k(l) src[start_k + l ...] (weights below 1e-9
 * dropped: they change nothing a double holds). */
static void lag_rows(const lag_em *e, double *rows, const double *src, const long *start)
{
    size_t m = e->m;
    for (size_t k = 0; k < e->np; k++) {
        double *row = rows + k * m;
        memset(row, 0, m * sizeof *row);
        for (size_t li = 0; li < e->nl; li++) {
            double q = e->r[k * e->nl + li];
            if (q < 1e-9)
                continue;
            const double *x = src + (start[k] + (long)li - e->w);
            for (size_t j = 0; j < m; j++)
                row[j] += q * x[j];
        }
    }
}

/* Passage k's most likely lag (the mode of its posterior, index into the
 * lags) and its amplitude in the mean, g_k = sqrt(L_k(mode)) (0 without). */
static size_t lag_mode(const lag_em *e, size_t k, double *g)
{
    const double *r = e->r + k * e->nl, *L = e->L + k * e->nl;
    size_t mode = 0;
    for (size_t li = 1; li < e->nl; li++)
        if (r[li] > r[mode])
            mode = li;
    *g = isfinite(L[mode]) && L[mode] > 0.0 ? sqrt(L[mode]) : 0.0;
    return mode;
}

/* The lag kernel K(d) = sum_k g_k r_k(mode_k + d) / sum_k g_k into
 * K[2 nl - 1]: how the weighting by the posteriors spreads a passage about
 * its most likely lag (a fractional lag split between two integer lags
 * included), each passage counted by its amplitude in the mean, g_k =
 * sqrt(L_k(mode_k)) (the norm of its best positive multiple of t_k: an
 * inner-race passage out of the load zone, spread wide, adds little to the
 * mean and so to its smear).  A delta when no passage has an amplitude. */
static void lag_kernel(const lag_em *e, double *K)
{
    size_t nk = 2 * e->nl - 1;
    double total = 0.0;
    memset(K, 0, nk * sizeof *K);
    for (size_t k = 0; k < e->np; k++) {
        const double *r = e->r + k * e->nl;
        double g;
        size_t mode = lag_mode(e, k, &g);
        total += g;
        for (size_t li = 0; li < e->nl; li++)
            K[li + e->nl - 1 - mode] += g * r[li];
    }
    for (size_t i = 0; i < nk; i++)
        K[i] = total > 0.0 ? K[i] / total : (i == e->nl - 1);
}

/* The slip the lags show (docs/model.md §14.3): s = sqrt(max(0, V - 1/12))
 * / P, V the variance of the passages' posterior modes weighted by g_k as
 * in lag_kernel (a passage's offset from k P is about s P samples for slip
 * s, §8.3: the ball's angular offset over the ball spacing), less the
 * variance 1/12 that rounding a continuous offset to whole lags adds.
 * Measured (1 mm, outer race, 2-DOF, 48 kHz, 2 s, true s = 1 %): 1.11 %
 * without noise, 1.12 % at 20 dB, 1.04 % at 0 dB (the EM prior keeps the
 * weak passages' modes from scattering); 0 without slip.  0 when no
 * passage has an amplitude. */
static double lag_slip(const lag_em *e, double P)
{
    double sw = 0.0, s1 = 0.0, s2 = 0.0;
    for (size_t k = 0; k < e->np; k++) {
        double g;
        double mode = (double)lag_mode(e, k, &g);
        sw += g, s1 += g * mode, s2 += g * mode * mode;
    }
    if (!(sw > 0.0))
        return 0.0;
    double var = s2 / sw - (s1 / sw) * (s1 / sw);
    return sqrt(fmax(0.0, var - 1.0 / 12.0)) / P;
}

#define FIT_EM_ROUNDS 8 /* EM rounds: pi and the weights settle in 3-5 */

static void mean_rows(const double *rows, size_t m, const double *wt, const size_t *pick,
                      size_t count, double *out);

/* Align fp's rows (cut at start[], lags within +-w) by FIT_EM_ROUNDS of EM;
 * the lag kernel and the slip (P the period, samples) from the posteriors.
 * fold: the slip from the posteriors, but the rows left as cut, at k P
 * (the posteriors replaced by lag 0: a plain fold, the kernel a delta). */
static int align(fit_passages *fp, const double *env, const double *wave, size_t n,
                 const long *start, long w, double kappa, double P, bool fold)
{
    lag_em e = {fp->m, fp->n_pass, (size_t)(2 * w + 1), w, kappa, NULL, NULL, NULL, NULL, NULL};
    e.pi = malloc(e.nl * sizeof *e.pi);
    e.L = malloc(e.np * e.nl * sizeof *e.L);
    e.r = malloc(e.np * e.nl * sizeof *e.r);
    e.mean = malloc((e.m > e.nl ? e.m : e.nl) * sizeof *e.mean);
    e.t = malloc(e.m * sizeof *e.t);
    int st = e.pi && e.L && e.r && e.mean && e.t ? DS_OK : DS_ERR_NOMEM;
    for (size_t l = 0; !st && l < e.nl; l++)
        e.pi[l] = 1.0 / (double)e.nl;
    for (int round = 0; !st && round < FIT_EM_ROUNDS; round++) {
        mean_rows(fp->p, e.m, NULL, NULL, e.np, e.mean);
        lag_weights(&e, lag_scores(&e, fp, env, n, start));
        lag_rows(&e, fp->p, env, start);
    }
    if (!st)
        fp->slip = lag_slip(&e, P);
    if (!st && fold) {
        for (size_t k = 0; k < e.np; k++)
            for (size_t l = 0; l < e.nl; l++)
                e.r[k * e.nl + l] = (long)l == w;
        lag_rows(&e, fp->p, env, start);
    }
    if (!st && wave)
        lag_rows(&e, fp->w, wave, start);
    if (!st)
        lag_kernel(&e, fp->kernel);
    free(e.pi), free(e.L), free(e.r), free(e.mean), free(e.t);
    return st;
}

/* The load series' order for np passages: min(FIT_LOAD_ORDER, (np - 1) / 2). */
static size_t load_order(size_t np)
{
    size_t H = np >= 3 ? (np - 1) / 2 : 0;
    return H > FIT_LOAD_ORDER ? FIT_LOAD_ORDER : H;
}

/* Row k of the series' design: 1, cos h phi_k, sin h phi_k, h = 1..H. */
static void load_design(gsl_matrix *X, const double *phi, size_t np, size_t H)
{
    for (size_t k = 0; k < np; k++) {
        gsl_matrix_set(X, k, 0, 1.0);
        for (size_t h = 1; h <= H; h++) {
            gsl_matrix_set(X, k, 2 * h - 1, cos((double)h * phi[k]));
            gsl_matrix_set(X, k, 2 * h, sin((double)h * phi[k]));
        }
    }
}

/* phi[k] = 2 pi frac(start[k] / period). */
static void load_phases(double *phi, const long *start, size_t np, double period)
{
    for (size_t k = 0; k < np; k++)
        phi[k] = 2.0 * M_PI * fmod((double)start[k], period) / period;
}

int ds_fit_load_shaft(const double *E, const long *start, size_t np, double shaft, double *best,
                      double *looks)
{
    *best = shaft;
    *looks = 1.0;
    size_t H = load_order(np);
    if (H == 0 || shaft <= 0.0)
        return DS_OK;
    size_t nc = 2 * H + 1;
    if (np <= nc) /* every period fits exactly */
        return DS_OK;
    double revs = (double)(start[np - 1] - start[0]) / shaft;
    /* d from -range to +range, 0 among them */
    long half = revs > 0.0 ? (long)ceil(FIT_SHAFT_RANGE * revs / FIT_SHAFT_STEP) : 0;
    double step = half > 0 ? FIT_SHAFT_RANGE / (double)half : 0.0;
    ds_gsl_quiet();
    gsl_matrix *X = gsl_matrix_alloc(np, nc), *cov = gsl_matrix_alloc(nc, nc);
    gsl_vector_const_view y = gsl_vector_const_view_array(E, np);
    gsl_vector *c = gsl_vector_alloc(nc);
    gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(np, nc);
    double *phi = malloc(np * sizeof *phi), least = INFINITY;
    int st = X && cov && c && ws && phi ? DS_OK : DS_ERR_NOMEM;
    long at = 0;
    for (long j = 0; !st && j <= 2 * half; j++) { /* 0, -1, 1, -2, ...: ties keep the given */
        long i = j % 2 ? -(j + 1) / 2 : j / 2;
        double period = shaft * (1.0 + (double)i * step), chisq;
        load_phases(phi, start, np, period);
        load_design(X, phi, np, H);
        if (gsl_multifit_linear(X, &y.vector, c, cov, &chisq, ws) == GSL_SUCCESS &&
            chisq < least)
            least = chisq, *best = period, at = i;
    }
    if (!st)
        *looks = half > 0 && labs(at) == half ? INFINITY
                                              : fmax(1.0, 2.0 * FIT_SHAFT_RANGE * revs * (double)H);
    gsl_matrix_free(X), gsl_matrix_free(cov), gsl_vector_free(c);
    gsl_multifit_linear_free(ws);
    free(phi);
    return st;
}

int ds_fit_load_weights(const double *E, const double *phi, size_t np, double alpha, double *w,
                        bool *modulated)
{
    size_t H = load_order(np);
    size_t nc = 2 * H + 1;
    double total = 0.0;
    *modulated = false;
    ds_gsl_quiet();
    if (H > 0) {
        gsl_matrix *X = gsl_matrix_alloc(np, nc), *cov = gsl_matrix_alloc(nc, nc);
        gsl_vector_const_view y = gsl_vector_const_view_array(E, np);
        gsl_vector *c = gsl_vector_alloc(nc);
        gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(np, nc);
        double *F = malloc(2 * np * sizeof *F), *sorted = F ? F + np : NULL, chisq;
        int st = X && cov && c && ws && F ? DS_OK : DS_ERR_NOMEM;
        if (!st)
            load_design(X, phi, np, H);
        /* the modulation against none: F = ((RSS_0 - RSS) / 2H) / (RSS / (np - 2H - 1)) */
        double mean = 0.0, rss0 = 0.0;
        for (size_t k = 0; !st && k < np; k++)
            mean += E[k] / (double)np;
        for (size_t k = 0; !st && k < np; k++)
            rss0 += (E[k] - mean) * (E[k] - mean);
        bool fitted = alpha > 0.0 && !st && rss0 > 0.0 &&
                      gsl_multifit_linear(X, &y.vector, c, cov, &chisq, ws) == GSL_SUCCESS;
        for (size_t k = 0; fitted && k < np; k++) {
            gsl_vector_const_view row = gsl_matrix_const_row(X, k);
            gsl_blas_ddot(&row.vector, c, &F[k]);
            sorted[k] = F[k];
        }
        if (fitted)
            gsl_sort(sorted, 1, np);
        /* a modulation the rounding of equal energies could make is none:
         * the weights are scale-free, so F's spread must be a real part of
         * its mean (300 energies of 0.7 fit a series whose spread is 1e-16
         * of it, which would put every weight on one passage) */
        bool real = fitted && sorted[np - 1] - sorted[0] > FIT_LOAD_SPREAD_MIN * fabs(mean);
        *modulated = real && (alpha >= 1.0 ||
                              (np > nc && (chisq <= 0.0 ||
                                           gsl_cdf_fdist_Q((rss0 - chisq) / (double)(nc - 1) /
                                                               (chisq / (double)(np - nc)),
                                                           (double)(nc - 1),
                                                           (double)(np - nc)) < alpha)));
        if (*modulated) {
            double floor5 = gsl_stats_quantile_from_sorted_data(sorted, 1, np, 0.05);
            for (size_t k = 0; k < np; k++) {
                w[k] = fmax(0.0, F[k] - floor5);
                total += w[k];
            }
        }
        gsl_matrix_free(X), gsl_matrix_free(cov), gsl_vector_free(c);
        gsl_multifit_linear_free(ws);
        free(F);
        if (st)
            return st;
    }
    *modulated = *modulated && total > 0.0;
    for (size_t k = 0; k < np; k++)
        w[k] = *modulated ? w[k] / total : 1.0 / (double)np;
    return DS_OK;
}

int ds_fit_passages_cut(fit_passages *fp, const double *env, const double *wave, size_t n,
                        double P, double kappa, double shaft, double alpha, size_t min_pass,
                        ds_error *err)
{
    memset(fp, 0, sizeof *fp);
    size_t m = (size_t)lround(P);
    long w = (long)ceil(0.06 * P);
    /* passages whose whole lag window lies inside the record */
    size_t first = 1, last = 0;
    while ((double)first * P < (double)w)
        first++;
    for (size_t k = first; (size_t)floor((double)k * P) + (size_t)w + m <= n; k++)
        last = k;
    size_t count = last >= first ? last - first + 1 : 0;
    if (count < min_pass || m < 4)
        return ds_error_set(err, DS_ERR_INPUT,
                            "fit: the record holds %zu whole fault periods of %.1f samples; "
                            "at least %zu are needed", count, P, min_pass);
    long *start = malloc(count * sizeof *start);
    fp->p = malloc(count * m * sizeof *fp->p);
    fp->w = wave ? malloc(count * m * sizeof *fp->w) : NULL;
    fp->kw = 2 * w;
    fp->kernel = malloc((size_t)(2 * fp->kw + 1) * sizeof *fp->kernel);
    if (!start || !fp->p || (wave && !fp->w) || !fp->kernel) {
        free(start), free(fp->p), free(fp->w), free(fp->kernel);
        fp->p = fp->w = fp->kernel = NULL;
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory for %zu passages", count);
    }
    fp->n_pass = count;
    fp->m = m;
    for (size_t k = 0; k < count; k++) {
        start[k] = (long)floor((double)(first + k) * P);
        memcpy(fp->p + k * m, env + start[k], m * sizeof *env);
    }
    int st = DS_OK;
    if (shaft > 0.0) {
        /* the load-zone weights from the passages as cut, at the shaft
         * phase of their start */
        double *E = malloc(2 * count * sizeof *E), *phi = E ? E + count : NULL;
        fp->wt = malloc(count * sizeof *fp->wt);
        st = E && fp->wt ? DS_OK : DS_ERR_NOMEM;
        for (size_t k = 0; !st && k < count; k++) {
            const double *row = fp->p + k * m;
            double e = 0.0;
            for (size_t j = 0; j < m; j++)
                e += row[j] * row[j];
            E[k] = e / (double)m;
        }
        /* a recording's shaft period searched, its F test's level divided
         * by the periods tried; a model's (alpha >= 1) is exact */
        double period = shaft, looks = 1.0;
        if (!st && alpha > 0.0 && alpha < 1.0)
            st = ds_fit_load_shaft(E, start, count, shaft, &period, &looks);
        if (!st)
            load_phases(phi, start, count, period);
        bool modulated = false;
        if (!st)
            st = ds_fit_load_weights(E, phi, count, alpha < 1.0 ? alpha / looks : alpha, fp->wt,
                                     &modulated);
        free(E);
        if (!modulated) { /* uniform */
            free(fp->wt);
            fp->wt = NULL;
        } else {
            fp->shaft = period;
        }
    }
    if (!st)
        st = align(fp, env, wave, n, start, w, kappa, P, shaft > 0.0);
    free(start);
    if (st) {
        ds_fit_passages_free(fp);
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory for %zu passages", count);
    }
    return DS_OK;
}

/* out[m] = the mean of rows pick[] of rows[], weighted by wt (NULL, or
 * picked weights summing to 0: uniform). */
static void mean_rows(const double *rows, size_t m, const double *wt, const size_t *pick,
                      size_t count, double *out)
{
    double total = 0.0;
    for (size_t i = 0; wt && i < count; i++)
        total += wt[pick ? pick[i] : i];
    if (!(total > 0.0))
        wt = NULL, total = (double)count;
    memset(out, 0, m * sizeof *out);
    for (size_t i = 0; i < count; i++) {
        size_t k = pick ? pick[i] : i;
        const double *row = rows + k * m;
        double q = wt ? wt[k] : 1.0;
        for (size_t j = 0; j < m; j++)
            out[j] += q * row[j];
    }
    for (size_t j = 0; j < m; j++)
        out[j] /= total;
}

void ds_fit_passages_free(fit_passages *fp)
{
    if (!fp)
        return;
    free(fp->p);
    free(fp->w);
    free(fp->wt);
    free(fp->kernel);
    memset(fp, 0, sizeof *fp);
}

void ds_fit_passages_mean(const fit_passages *fp, const size_t *pick, size_t count, double *out)
{
    mean_rows(fp->p, fp->m, fp->wt, pick, count, out);
}

void ds_fit_smear(double *x, size_t m, const double *K, long kw, double *scratch)
{
    memset(scratch, 0, m * sizeof *scratch);
    for (long d = -kw; d <= kw; d++) {
        double q = K[d + kw];
        if (q == 0.0)
            continue;
        /* (j + d) mod m, d possibly beyond m for very short passages */
        size_t off = (size_t)(((d % (long)m) + (long)m) % (long)m);
        for (size_t j = 0; j < m; j++) {
            size_t i = j + off;
            scratch[j] += q * x[i < m ? i : i - m];
        }
    }
    memcpy(x, scratch, m * sizeof *x);
}

int ds_fit_average(const fit_passages *fp, const size_t *pick, size_t count, double fs,
                   const double band[2], const double *kernel, long kw, double *scratch,
                   double *out, ds_error *err)
{
    if (!fp->w) {
        mean_rows(fp->p, fp->m, fp->wt, pick, count, out);
        if (kernel)
            ds_fit_smear(out, fp->m, kernel, kw, scratch);
        return DS_OK;
    }
    mean_rows(fp->w, fp->m, fp->wt, pick, count, scratch);
    if (kernel)
        ds_fit_smear(scratch, fp->m, kernel, kw, scratch + fp->m);
    return ds_band_envelope(out, NULL, scratch, fp->m, fs, band[0], band[1], err);
}
