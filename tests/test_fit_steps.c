/* test_fit_steps.c — the steps of dentsim fit against closed forms: the
 * band envelope of an amplitude-modulated tone is its modulation; a shifted,
 * scaled and lifted copy of a passage is matched with its shift, gain and
 * floor; two impulses are found at their separation; a pulse train's period
 * is found from a nominal 0.4 % off; a Gaussian smeared by a Gaussian kernel
 * is the Gaussian of the summed variances; passages at whole-sample lags
 * have the delta for their lag kernel; passages whose pulse the load zone
 * modulates are weighted, their weighted mean nearer the pulse than the
 * plain mean, and equal loads weighted uniformly. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "dentsim/signal.h"
#include "fit/fit_internal.h"

static void band_envelope_of_am_tone(void)
{
    size_t n = 8000;
    double fs = 8000.0, *x = malloc(n * sizeof *x), *env = malloc(n * sizeof *env);
    double *band = malloc(n * sizeof *band);
    for (size_t k = 0; k < n; k++) {
        double t = (double)k / fs;
        x[k] = (1.0 + 0.5 * cos(2 * M_PI * 10 * t)) * cos(2 * M_PI * 1000 * t) +
               0.7 * cos(2 * M_PI * 3000 * t); /* outside the band */
    }
    ds_error err;
    int st = ds_band_envelope(env, band, x, n, fs, 500.0, 1500.0, &err);
    double emax = 0.0, bmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        double t = (double)k / fs, m = 1.0 + 0.5 * cos(2 * M_PI * 10 * t);
        emax = fmax(emax, fabs(env[k] - m));
        bmax = fmax(bmax, fabs(band[k] - m * cos(2 * M_PI * 1000 * t)));
    }
    check_int("band envelope: status", st, DS_OK);
    check_abs("band envelope of (1 + 0.5 cos 10 Hz) cos 1 kHz is the modulation", emax, 0.0, 1e-9);
    check_abs("band-limited signal is the tone without the 3 kHz line", bmax, 0.0, 1e-9);
    free(x), free(env), free(band);
}

static double bump(double j, double c, double w) { return exp(-0.5 * (j - c) * (j - c) / (w * w)); }

static void misfit_recovers_shift_gain_floor(void)
{
    size_t m = 200;
    double a[200], b[200];
    for (size_t j = 0; j < m; j++) {
        b[j] = bump((double)j, 80, 4) + 0.6 * bump((double)j, 107, 3);
        a[j] = 2.0 * (bump((double)j, 83.3, 4) + 0.6 * bump((double)j, 110.3, 3)) + 0.5;
    }
    ds_fit_match fm = {0};
    double S = ds_fit_misfit(a, b, m, 0, (long)m, &fm);
    check_abs("misfit: shift 3.3 samples", fm.shift, 3.3, 0.051);
    check_rel("misfit: gain 2", fm.gain, 2.0, 0.01);
    check_abs("misfit: floor 0.5", fm.floor, 0.5, 0.01);
    check_abs("misfit of a shifted copy ~ 0", S, 0.0, 1e-3);
}

static void events_two_impulses(void)
{
    size_t m = 300, exit_index;
    double a[300];
    for (size_t j = 0; j < m; j++)
        a[j] = 0.1 + 1.0 * bump((double)j, 100, 1.5) + 1.4 * bump((double)j, 127, 1.5) +
               0.2 * bump((double)j, 160, 10); /* ringing below the 30 % line */
    double sep = ds_fit_event_separation(a, m, &exit_index);
    check_abs("entry to exit: 27 samples", sep, 27.0, 0.0);
    check_int("exit impulse at 127", (long)exit_index, 127);
}

static void period_of_pulse_train(void)
{
    size_t n = 50000;
    double P = 100.37, *e = calloc(n, sizeof *e);
    for (double t = 10.0; t < (double)n - 5; t += P)
        for (int k = -3; k <= 3; k++)
            e[(size_t)lround(t) + (size_t)(k + 3) - 3] += bump((double)k, 0.0, 1.0);
    double got = ds_fit_refine_period(e, n, 100.0);
    check_abs("period of a 100.37-sample pulse train from a nominal 100", got, P, 0.02);
    fit_passages fp;
    ds_error err;
    int st = ds_fit_passages_cut(&fp, e, NULL, n, got, 1.0, 0.0, 0.0, 8, &err);
    check_int("passages cut", st, DS_OK);
    double np = (double)fp.n_pass, want = (double)n / P;
    check_true("about n/P passages", np + 3.0 >= want && np < want);
    ds_fit_passages_free(&fp);
    st = ds_fit_passages_cut(&fp, e, NULL, 500, got, 1.0, 0.0, 0.0, 8, &err);
    check_int("5 periods: too few passages", st, DS_ERR_INPUT);
    check_contains("and says so", err.message, "at least 8");
    free(e);
}

/* Gaussian noise of unit variance (Box-Muller over a 64-bit LCG). */
static double gauss(unsigned long long *state)
{
    double u[2];
    for (int i = 0; i < 2; i++) {
        *state = *state * 6364136223846793005ull + 1442695040888963407ull;
        u[i] = ((double)(*state >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2.0 * log(u[0])) * cos(2 * M_PI * u[1]);
}

/* A squared envelope of n samples: a floor of 1 with Gaussian noise of sd
 * `noise` (seeded by `seed`), and in every `step`-th passage of period P a
 * pulse of sd `sd` samples at 50 + lag(k) (the noise is drawn first, then
 * the lags, from the same generator).  Caller frees. */
static double *pulse_train(size_t n, size_t P, double noise, unsigned long long seed, size_t step,
                           double sd, double (*lag)(size_t k, unsigned long long *rng))
{
    double *e = malloc(n * sizeof *e);
    unsigned long long rng = seed;
    for (size_t i = 0; i < n; i++)
        e[i] = 1.0 + noise * gauss(&rng);
    for (size_t k = 0; (k + 1) * P < n; k += step) {
        double c = lag(k, &rng);
        for (int j = -10; j <= 10; j++)
            e[k * P + 50 + (size_t)j] += bump((double)j, c, sd);
    }
    return e;
}

/* Passages of period 100 samples, each pulse displaced by a known lag of up
 * to 4 samples (slip), every other passage without a pulse (the inner race
 * out of the load zone), noise of 0.1 on a floor of 1: the passages with a
 * pulse line up (their mean is the pulse, to the noise), and those without
 * one are not aligned onto their own noise (no pulse-shaped bump: the
 * template bias a hard best-lag choice makes). */
static double slip_lag(size_t k, unsigned long long *rng)
{
    (void)k;
    return fmin(fmax(1.5 * gauss(rng), -4.0), 4.0);
}

static void alignment_of_jittered_passages(void)
{
    size_t n = 60000, P = 100;
    double *e = pulse_train(n, P, 0.1, 7, 2, 2.0, slip_lag);
    fit_passages fp;
    ds_error err;
    int st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, 0.0, 0.0, 8, &err);
    check_int("jittered passages cut", st, DS_OK);
    /* passage k of fp is record passage first + k; first = 1 (the lag
     * window must fit before it), so even record passages are odd rows */
    double *strong = calloc(P, sizeof *strong), *weak = calloc(P, sizeof *weak);
    size_t ns = 0, nw = 0;
    for (size_t k = 0; k < fp.n_pass; k++) {
        bool has = (k + 1) % 2 == 0;
        for (size_t j = 0; j < P; j++)
            (has ? strong : weak)[j] += fp.p[k * P + j];
        has ? ns++ : nw++;
    }
    size_t jp = 0;
    for (size_t j = 0; j < P; j++) {
        strong[j] /= (double)ns, weak[j] /= (double)nw;
        if (strong[j] > strong[jp])
            jp = j;
    }
    double err_shape = 0.0, wpeak = 0.0, wrest = 0.0;
    size_t nrest = 0;
    for (size_t j = 0; j < P; j++) {
        double d = (double)j - (double)jp;
        err_shape = fmax(err_shape, fabs(strong[j] - 1.0 - bump(d, 0.0, 2.0)));
        if (fabs(d) <= 2.0)
            wpeak += weak[j] / 5.0;
        else if (fabs(d) >= 20.0)
            wrest += weak[j], nrest++;
    }
    wrest /= (double)nrest;
    /* the noise of a mean over 300 passages is 0.1 / sqrt(300) = 0.006;
     * whole-sample lags register the pulses to within half a sample, which
     * against a bump of width 2 is up to 0.06 */
    check_abs("aligned passages with a pulse: their mean is the pulse", err_shape, 0.0, 0.06);
    check_abs("passages without one: no bump where the pulse is (3 noise sd)", wpeak - wrest, 0.0,
              0.018);
    ds_fit_passages_free(&fp);
    free(strong), free(weak), free(e);
}

/* A periodic Gaussian of sd 3 samples smeared by a sampled, normalised
 * Gaussian kernel of sd 2 is the Gaussian of sd sqrt(13), its peak scaled by
 * 3 / sqrt(13) (sums of sampled Gaussians of sd >= 2 are their integrals to
 * ~exp(-2 pi^2 sd^2)); the passage wraps around. */
static void smear_of_gaussian(void)
{
    size_t m = 64;
    long kw = 12;
    double x[64], want[64], scratch[64], K[25], z = 0.0;
    for (long d = -kw; d <= kw; d++)
        z += K[d + kw] = bump((double)d, 0.0, 2.0);
    for (long d = -kw; d <= kw; d++)
        K[d + kw] /= z;
    double s = sqrt(13.0), err = 0.0;
    for (size_t j = 0; j < m; j++) {
        /* centred at 2: the smear reaches across the wrap */
        x[j] = want[j] = 0.0;
        for (int w = -1; w <= 1; w++) {
            x[j] += bump((double)j + 64.0 * w, 2.0, 3.0);
            want[j] += 3.0 / s * bump((double)j + 64.0 * w, 2.0, s);
        }
    }
    ds_fit_smear(x, m, K, kw, scratch);
    for (size_t j = 0; j < m; j++)
        err = fmax(err, fabs(x[j] - want[j]));
    check_abs("Gaussian sd 3 smeared by Gaussian sd 2: the Gaussian sd sqrt 13", err, 0.0, 1e-9);
}

/* The lag kernel of passages of period 100 (a pulse of sd 1.5 samples on a
 * floor of 1, noise sd 0.05) at whole-sample lags -3..3: each is aligned
 * exactly, so K is the delta (and sums to 1). */
static double whole_lag(size_t k, unsigned long long *rng)
{
    (void)rng;
    return (double)((long)(k % 7) - 3);
}

static void lag_kernel_of_whole_lags(void)
{
    size_t n = 40000, P = 100;
    double *e = pulse_train(n, P, 0.05, 11, 1, 1.5, whole_lag);
    fit_passages fp;
    ds_error err;
    int st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, 0.0, 0.0, 8, &err);
    check_int("passages cut", st, DS_OK);
    double ksum = 0.0;
    for (long d = -fp.kw; d <= fp.kw; d++)
        ksum += fp.kernel[d + fp.kw];
    check_abs("lag kernel: sums to 1", ksum, 1.0, 1e-12);
    check_abs("whole-sample lags: the kernel is the delta", fp.kernel[fp.kw], 1.0, 1e-6);
    ds_fit_passages_free(&fp);
    free(e);
}

/* Noiseless records (what the model's own runs are) of 2 to 40 passages,
 * pulses at fractional lags in -4..4: the lag weights must stay finite
 * (a prior left one-hot by a noise variance near 0 once turned a passage
 * whose best lag it had left into 0/0). */
static void noiseless_fractional_lags(void)
{
    int bad = 0, tried = 0;
    for (size_t np = 2; np <= 40; np++)
        for (unsigned seed = 1; seed <= 30; seed++) {
            size_t P = 100, n = (np + 2) * P;
            double *e = calloc(n, sizeof *e);
            unsigned s = seed * 2654435761u + (unsigned)np;
            for (size_t k = 0; (k + 1) * P < n; k++) {
                s = s * 1103515245u + 12345u;
                double c = ((double)(s >> 8) / 16777216.0 - 0.5) * 8.0;
                for (int j = -10; j <= 10; j++)
                    e[k * P + 50 + (size_t)j] += bump((double)j, c, 2.0);
            }
            fit_passages fp;
            ds_error err;
            if (ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 4.0, 0.0, 0.0, 1, &err) == DS_OK) {
                tried++;
                bool finite = true;
                for (size_t i = 0; i < fp.n_pass * fp.m; i++)
                    finite = finite && isfinite(fp.p[i]);
                for (long d = 0; d <= 2 * fp.kw; d++)
                    finite = finite && isfinite(fp.kernel[d]);
                bad += !finite;
                ds_fit_passages_free(&fp);
            }
            free(e);
        }
    check_int("noiseless records cut", tried > 1000, 1);
    check_int("noiseless records with a non-finite passage or kernel", bad, 0);
}

/* The slip the lags show (docs/model.md §14.3): passages of period 200
 * samples, each pulse (sd 2 samples, noise 0.05 on a floor of 1) displaced
 * by a Gaussian lag of sd 2 samples (slip 1 %, clipped to the window's
 * +-12), give s = 0.01 to the spread of 200 draws (sd/sqrt(2 x 200), 5 %;
 * the rounding of the lags to whole samples taken out); pulses at one lag,
 * s = 0. */
static double one_percent_lag(size_t k, unsigned long long *rng)
{
    (void)k;
    return fmin(fmax(2.0 * gauss(rng), -11.0), 11.0);
}

static double zero_lag(size_t k, unsigned long long *rng)
{
    (void)k, (void)rng;
    return 0.0;
}

static void slip_of_gaussian_lags(void)
{
    size_t n = 40000, P = 200;
    double *e = pulse_train(n, P, 0.05, 3, 1, 2.0, one_percent_lag);
    fit_passages fp;
    ds_error err;
    int st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, 0.0, 0.0, 8, &err);
    check_int("slipping passages cut", st, DS_OK);
    check_abs("lags of sd 2 samples in 200: slip 1 %", st ? 0.0 : fp.slip, 0.01, 0.0015);
    if (!st)
        ds_fit_passages_free(&fp);
    free(e);
    e = pulse_train(n, P, 0.05, 3, 1, 2.0, zero_lag);
    st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, 0.0, 0.0, 8, &err);
    check_int("passages at one lag cut", st, DS_OK);
    check_abs("passages at one lag: no slip", st ? 1.0 : fp.slip, 0.0, 1e-12);
    if (!st)
        ds_fit_passages_free(&fp);
    free(e);
}


/* Load-zone weights (docs/model.md §14.1).  Passages of 100 samples, the
 * shaft turning once in 537 (5.37 passages: the inner race), the pulse's
 * amplitude a Gaussian of the shaft phase (the load zone, sd 0.5 rad) in
 * noise of 0.5 on a floor of 1: the passages are weighted (modulated), the
 * kernel stays a delta (a fold), and the weighted mean is nearer the pulse
 * than the plain mean (1 - r^2 against the clean pulse at least 2 times
 * less: measured 0.079 against 0.237).  Energies without a modulation
 * (equal loads, noise alone) give uniform weights, exactly. */
static double load_amplitude(double phi)
{
    double d = remainder(phi - M_PI, 2.0 * M_PI);
    return exp(-0.5 * d * d / (0.5 * 0.5));
}

static void load_zone_weights(void)
{
    size_t P = 100, n = 400 * P;
    double shaft = 537.0, *e = malloc(n * sizeof *e);
    unsigned long long rng = 11;
    for (size_t i = 0; i < n; i++)
        e[i] = 1.0 + 0.5 * gauss(&rng);
    for (size_t k = 0; (k + 1) * P < n; k++) {
        double a = load_amplitude(2.0 * M_PI * fmod((double)(k * P), shaft) / shaft);
        for (int j = -10; j <= 10; j++)
            e[k * P + 50 + (size_t)j] += a * bump((double)j, 0.0, 3.0);
    }
    fit_passages fp;
    ds_error err;
    int st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, shaft, FIT_LOAD_SIGNIFICANCE, 8,
                                 &err);
    check_int("load-zone passages cut", st, DS_OK);
    if (!st) {
        check_true("load-zone passages weighted", fp.wt != NULL);
        check_abs("and folded: the kernel a delta", fp.kernel[fp.kw], 1.0, 1e-12);
        double wmean[100], umean[100], r2[2];
        ds_fit_passages_mean(&fp, NULL, fp.n_pass, wmean);
        double *wt = fp.wt;
        fp.wt = NULL;
        ds_fit_passages_mean(&fp, NULL, fp.n_pass, umean);
        fp.wt = wt;
        for (int v = 0; v < 2; v++) {
            const double *x = v ? umean : wmean;
            double mx = 0.0, mb = 0.0, sxy = 0.0, sxx = 0.0, syy = 0.0;
            for (size_t j = 0; j < P; j++)
                mx += x[j] / (double)P, mb += bump((double)j, 50.0, 3.0) / (double)P;
            for (size_t j = 0; j < P; j++) {
                double dx = x[j] - mx, db = bump((double)j, 50.0, 3.0) - mb;
                sxy += dx * db, sxx += dx * dx, syy += db * db;
            }
            r2[v] = 1.0 - sxy * sxy / (sxx * syy);
        }
        printf("load-zone weights: 1 - r^2 weighted %.4f, uniform %.4f\n", r2[0], r2[1]);
        check_true("the weighted mean is 2 times nearer the pulse than the plain mean",
                   r2[0] * 2.0 < r2[1]);
        check_abs("the shaft's period searched from the exact one", fp.shaft, shaft, 0.5);
        ds_fit_passages_free(&fp);
    }
    /* the shaft's period given 2 % long (the passages' period measured,
     * the balls' slip taken for the shaft's): over the record's 74
     * revolutions the phases would drift 1.5 of them; the search finds it */
    for (int v = 0; v < 2; v++) {
        double given = shaft * (v ? 1.02 : 0.975);
        st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, given, FIT_LOAD_SIGNIFICANCE, 8,
                                 &err);
        check_true(v ? "shaft given 2 % long: weighted" : "shaft given 2.5 % short: weighted",
                   !st && fp.wt != NULL);
        check_abs("and the period found within 0.1 % of the shaft's", st ? 0.0 : fp.shaft, shaft,
                  1e-3 * shaft);
        if (!st)
            ds_fit_passages_free(&fp);
    }
    /* noise alone, cut with the search on: the F test's level divided by
     * the periods the search tells apart (13.3 here: 74 revolutions, the
     * third harmonic) keeps false weights rare: 0 of 40 records weighted;
     * without the division 11 of 40, divided by the first harmonic's 4.4
     * only 1 of 40 */
    int falses = 0;
    for (int r = 0; r < 40; r++) {
        for (size_t i = 0; i < n; i++)
            e[i] = 1.0 + 0.5 * gauss(&rng);
        st = ds_fit_passages_cut(&fp, e, NULL, n, (double)P, 1.0, shaft, FIT_LOAD_SIGNIFICANCE, 8,
                                 &err);
        falses += !st && fp.wt != NULL;
        if (!st)
            ds_fit_passages_free(&fp);
    }
    printf("noise alone with the shaft searched: %d of 40 weighted\n", falses);
    check_true("noise alone with the shaft searched: at most 3 of 40 weighted", falses <= 3);
    /* equal loads: energies 1 + noise at any phase */
    size_t np = 300;
    double E[300], phi[300], w[300], wmax = 0.0, wmin = 1.0;
    bool modulated = true;
    for (size_t k = 0; k < np; k++) {
        E[k] = 1.0 + 0.1 * gauss(&rng);
        phi[k] = 2.0 * M_PI * fmod((double)k * 100.0, shaft) / shaft;
    }
    st = ds_fit_load_weights(E, phi, np, FIT_LOAD_SIGNIFICANCE, w, &modulated);
    for (size_t k = 0; k < np; k++)
        wmax = fmax(wmax, w[k]), wmin = fmin(wmin, w[k]);
    check_int("equal loads: status", st, DS_OK);
    check_true("equal loads: not modulated", !modulated);
    check_abs("equal loads: weights uniform", wmax - wmin, 0.0, 0.0);
    check_abs("equal loads: weights 1/np", wmax, 1.0 / (double)np, 1e-15);
    /* equal noiseless energies, or a modulation of 1e-9 of them (below
     * rounding's reach for a scale-free weight): uniform at alpha 1 too,
     * whatever the constant (2.0 fits a flat series exactly; 0.7 leaves a
     * spread of 1e-16, which once put every weight on one passage) */
    const double level[] = {0.3, 0.7, 2.0, 3.0, 5.1, 1e-3};
    for (size_t c = 0; c < 2 * sizeof level / sizeof level[0]; c++) {
        double a = level[c / 2], dev = 0.0;
        for (size_t k = 0; k < np; k++)
            E[k] = a * (1.0 + (c % 2 ? 1e-9 * cos(phi[k]) : 0.0));
        st = ds_fit_load_weights(E, phi, np, 1.0, w, &modulated);
        for (size_t k = 0; k < np; k++)
            dev = fmax(dev, fabs(w[k] * (double)np - 1.0));
        char what[96];
        snprintf(what, sizeof what, "energies %g%s: uniform at alpha 1", a,
                 c % 2 ? " (1 + 1e-9 cos)" : "");
        check_true(what, !st && !modulated && dev == 0.0);
    }
    /* the weights themselves: E_k = 1 + 0.8 cos(phi_k - 2), which the
     * series holds exactly, so w_k = max(0, E_k - E_5) / sum, E_5 the 5th
     * percentile of the E_k (interpolated between order statistics, as
     * GSL's quantile), the largest at the phase nearest 2 rad */
    double sorted[300], ref[300], total = 0.0, dev = 0.0;
    size_t kmax = 0, kref = 0;
    for (size_t k = 0; k < np; k++)
        E[k] = sorted[k] = 1.0 + 0.8 * cos(phi[k] - 2.0);
    for (size_t i = 1; i < np; i++) /* insertion sort: the oracle owes nothing to GSL */
        for (size_t j = i; j > 0 && sorted[j - 1] > sorted[j]; j--) {
            double t = sorted[j];
            sorted[j] = sorted[j - 1], sorted[j - 1] = t;
        }
    double pos = 0.05 * (double)(np - 1), fr = pos - floor(pos);
    size_t lo = (size_t)floor(pos);
    double e5 = sorted[lo] + fr * (sorted[lo + 1] - sorted[lo]);
    for (size_t k = 0; k < np; k++)
        total += ref[k] = fmax(0.0, E[k] - e5);
    for (double alpha = FIT_LOAD_SIGNIFICANCE; alpha <= 1.0; alpha += 1.0 - FIT_LOAD_SIGNIFICANCE) {
        st = ds_fit_load_weights(E, phi, np, alpha, w, &modulated);
        for (size_t k = 0; k < np; k++) {
            dev = fmax(dev, fabs(w[k] - ref[k] / total) * (double)np);
            kmax = w[k] > w[kmax] ? k : kmax;
            kref = fabs(remainder(phi[k] - 2.0, 2.0 * M_PI)) <
                           fabs(remainder(phi[kref] - 2.0, 2.0 * M_PI))
                       ? k
                       : kref;
        }
        check_true("a pure modulation: modulated", !st && modulated);
        check_abs("its weights (F - F_5)^+ / sum, times np", dev, 0.0, 1e-12);
        check_true("its largest weight at the load's peak", kmax == kref);
    }
    free(e);
}

int main(void)
{
    band_envelope_of_am_tone();
    misfit_recovers_shift_gain_floor();
    events_two_impulses();
    period_of_pulse_train();
    alignment_of_jittered_passages();
    smear_of_gaussian();
    lag_kernel_of_whole_lags();
    noiseless_fractional_lags();
    slip_of_gaussian_lags();
    load_zone_weights();
    return check_summary();
}
