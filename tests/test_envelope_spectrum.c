/* test_envelope_spectrum.c — squared-envelope spectrum, fast kurtogram and
 * fault lines against signals with known envelopes:
 *  - an amplitude-modulated carrier, whose squared envelope
 *    (1 + m cos w t)^2 - mean = 2m cos w t + (m^2/2) cos 2w t is exact;
 *  - a train of decaying 3 kHz resonance bursts (5 % damping) repeating at
 *    107 Hz in Gaussian noise, fs 12 kHz: its envelope lines are 107 Hz and
 *    harmonics, and its impulsive band holds 3 kHz; the fault-line search
 *    finds them with the speed 1.5 % off, and flags a line another
 *    family's harmonic shares;
 *  - the same bursts under a tone 30 times their peak: the kurtogram finds
 *    them (a band without the tone, holding less than the bursts' own share
 *    of the power, 6e-5, and the share GSL's FFT gives), unless candidates
 *    must hold 1 % of the power (DS_BAND_MIN_POWER_SHARE);
 *  - a record of three kurtogram pieces (DS_KURTOGRAM_PIECE): the band
 *    kurtosis, the kurtogram's best band and its power share against the
 *    estimator over pieces that signal.h states, computed here with GSL's
 *    radix-2 FFT (bins taken to index 0, a power-of-two envelope length of
 *    its own). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_fft_complex.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "dentsim/constants.h"
#include "check.h"
#include "dentsim/signal.h"

static const double PI = DS_PI;

#define FS 12000.0
#define DUR 4.0 /* s: 0.25 Hz bins */
#define RATE 107.0
#define F_RES 3000.0
#define ZETA 0.05

static double amp_at(const ds_spectrum *s, double f)
{
    return s->amplitude[(size_t)lround(f / s->df)];
}

static void test_am(void)
{
    enum { N = 48000 };
    const double fc = 2000.0, fm = 50.0, m = 0.4;
    double *x = malloc(N * sizeof *x);
    for (int k = 0; k < N; k++) {
        double t = k / FS;
        x[k] = (1.0 + m * cos(2 * PI * fm * t)) * cos(2 * PI * fc * t);
    }
    ds_spectrum s;
    ds_error err;
    check_int("envelope of an AM carrier succeeds",
              ds_envelope_spectrum(&s, x, N, FS, 1800.0, 2200.0, &err), DS_OK);
    check_rel("AM: the modulation line has amplitude 2m", amp_at(&s, fm), 2 * m, 0.005);
    check_rel("AM: its second harmonic has amplitude m^2/2", amp_at(&s, 2 * fm), m * m / 2,
              0.005);
    check_true("AM: the mean is removed (DC < 1e-9)", fabs(s.amplitude[0]) < 1e-9);
    check_true("AM: nothing at 3 fm (< 1e-6)", amp_at(&s, 3 * fm) < 1e-6);
    ds_spectrum_free(&s);
    check_int("a band above fs/2 is refused",
              ds_envelope_spectrum(&s, x, N, FS, 1000.0, 7000.0, &err), DS_ERR_INPUT);
    check_contains("the refusal gives the accepted range", err.message, "fs/2 = 6000 Hz");
    free(x);
}

/* Bursts x(t) = sum_k e^{-zeta w (t - t_k)} sin(w_d (t - t_k)), t_k = k/RATE,
 * plus noise of standard deviation `noise` and a steady tone (e.g. 2.0 at
 * 500 Hz, twice the bursts' peak), so that the whole band is not impulsive and the kurtogram has to
 * find the resonance. */
static double *bursts(size_t n, double noise, double tone, unsigned long seed)
{
    double *x = malloc(n * sizeof *x);
    const double w = 2 * PI * F_RES, wd = w * sqrt(1 - ZETA * ZETA), sig = ZETA * w;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed);
    for (size_t k = 0; k < n; k++) {
        double t = (double)k / FS, tk = floor(t * RATE) / RATE, v = 0.0;
        for (int back = 0; back < 3; back++, tk -= 1.0 / RATE) /* tails of earlier bursts */
            if (tk >= 0)
                v += exp(-sig * (t - tk)) * sin(wd * (t - tk));
        x[k] = v + gsl_ran_gaussian(r, noise) + tone * sin(2 * PI * 500.0 * t);
    }
    gsl_rng_free(r);
    return x;
}

/* True if bin of f (+-1) is a local maximum standing 10x above the median
 * within +-10 % of f. */
static bool is_line(const ds_spectrum *s, double f, double *hz)
{
    size_t j = ds_spectrum_peak(s, f - s->df, f + s->df);
    *hz = (double)j * s->df;
    size_t lo = (size_t)(0.9 * f / s->df), hi = (size_t)(1.1 * f / s->df), below = 0;
    for (size_t i = lo; i <= hi; i++)
        if (s->amplitude[i] * 10.0 < s->amplitude[j])
            below++;
    return 2 * below > hi - lo + 1; /* the median of the neighbourhood is 10x below */
}

static void test_bursts(void)
{
    size_t n = (size_t)(FS * DUR);
    double *x = bursts(n, 0.2, 2.0, 7);
    ds_error err;
    ds_kurtogram kg;
    check_int("kurtogram of the burst train succeeds",
              ds_kurtogram_compute(&kg, x, n, FS, NULL, &err), DS_OK);
    printf("      kurtogram: level %g band %g-%g Hz, K = %g\n", kg.best_level, kg.best_lo_hz,
           kg.best_hi_hz, kg.best_kurtosis);
    check_true("the kurtogram's band holds the 3 kHz resonance",
               kg.best_lo_hz <= F_RES && F_RES <= kg.best_hi_hz);
    check_true("the chosen band is impulsive (spectral kurtosis > 1)", kg.best_kurtosis > 1.0);
    check_true("the band is narrower than the whole spectrum (level >= 1)", kg.best_level >= 1.0);
    check_int("six levels by default: 12 rows (1/3-binary)", kg.rows, 12);
    ds_kurtogram_free(&kg);

    /* Without noise or tone |c|^2 = e^{-2 sigma t} repeated every T = 1/RATE:
     * <|c|^2> = (1 - e^{-2sT})/(2sT), <|c|^4> = (1 - e^{-4sT})/(4sT), so
     * K = sT (1 - e^{-4sT}) / (1 - e^{-2sT})^2 - 2 (sT = 8.81: K = 6.81). */
    double *clean = bursts(n, 0.0, 0.0, 1);
    double sT = ZETA * 2 * PI * F_RES / RATE, K0, q = 1 - exp(-2 * sT);
    double want = sT * (1 - exp(-4 * sT)) / (q * q) - 2.0;
    check_int("band kurtosis of clean bursts succeeds",
              ds_band_kurtosis(clean, n, FS, 100.0, 5900.0, &K0, &err), DS_OK);
    check_rel("clean bursts have the spectral kurtosis of a decaying exponential", K0, want, 0.1);
    free(clean);

    ds_kurtogram_options wide = {6, 400.0, 0.0};
    check_int("kurtogram with bands at least 400 Hz wide succeeds",
              ds_kurtogram_compute(&kg, x, n, FS, &wide, &err), DS_OK);
    check_true("the wide band holds 3 kHz", kg.best_lo_hz <= F_RES && F_RES <= kg.best_hi_hz);
    check_true("the wide band is at least 400 Hz", kg.best_hi_hz - kg.best_lo_hz >= 400.0);

    ds_spectrum s;
    check_int("envelope spectrum over the band succeeds",
              ds_envelope_spectrum(&s, x, n, FS, kg.best_lo_hz, kg.best_hi_hz, &err), DS_OK);
    size_t j = ds_spectrum_peak(&s, 5.0, FS / 2);
    check_abs("the strongest envelope line is the repetition rate (one bin)", (double)j * s.df,
              RATE, s.df);
    double hz;
    check_true("2x the rate is an envelope line", is_line(&s, 2 * RATE, &hz));
    check_abs("  at 214 Hz (one bin)", hz, 2 * RATE, s.df);
    check_true("3x the rate is an envelope line", is_line(&s, 3 * RATE, &hz));
    check_abs("  at 321 Hz (one bin)", hz, 3 * RATE, s.df);

    /* As an outer-race fault: BPFO = 107 Hz, the other families elsewhere. */
    ds_frequencies f = {107.0 / 3.5848, 107.0 / 9.0, 107.0, 107.0 * 5.4152 / 3.5848,
                        107.0 * 2.357 / 3.5848};
    ds_fault_report rep;
    check_int("fault lines are found", ds_fault_lines_find(&rep, &s, &f, NULL, &err), DS_OK);
    check_int("the verdict is the outer race (BPFO)", rep.verdict, DS_FAULT_BPFO);
    check_int("the strongest fundamental is BPFO", rep.strongest, DS_FAULT_BPFO);
    check_abs("the BPFO line is at 107 Hz (one bin)", rep.family[DS_FAULT_BPFO].harmonic[0].hz,
              107.0, s.df);
    check_true("BPFI does not stand out", !rep.family[DS_FAULT_BPFI].stands_out);

    /* The nominal speed 1.5 % low (the bearing turns faster than recorded):
     * the search within +-2 % finds the whole series at factor 1.015 (the
     * oracle is the bursts' known rate), without it the 1 % window misses. */
    ds_frequencies slow = f;
    slow.shaft_hz /= 1.015, slow.ftf_hz /= 1.015, slow.bpfo_hz /= 1.015;
    slow.bpfi_hz /= 1.015, slow.bsf_hz /= 1.015;
    check_int("fault lines at a speed 1.5 % low are found",
              ds_fault_lines_find(&rep, &s, &slow, NULL, &err), DS_OK);
    check_int("  the verdict is still BPFO", rep.verdict, DS_FAULT_BPFO);
    check_abs("  its speed factor is 1.015 (half a bin at 3 BPFO, plus a search step)",
              rep.family[DS_FAULT_BPFO].speed_factor, 1.015, 0.75 * s.df / 321.0);
    check_abs("  its line is at 107 Hz (one bin)", rep.family[DS_FAULT_BPFO].harmonic[0].hz, 107.0,
              s.df);
    check_true("  the line lies in its window",
               rep.family[DS_FAULT_BPFO].harmonic[0].hz >= rep.family[DS_FAULT_BPFO].harmonic[0].window_lo_hz &&
               rep.family[DS_FAULT_BPFO].harmonic[0].hz <= rep.family[DS_FAULT_BPFO].harmonic[0].window_hi_hz);
    ds_fault_options fixed = {0};
    fixed.slip = -1.0;
    check_int("fault lines at the nominal speed only are found",
              ds_fault_lines_find(&rep, &s, &slow, &fixed, &err), DS_OK);
    check_true("  without the search BPFO does not stand out (107 Hz is outside 105.4 +- 1 %)",
               !rep.family[DS_FAULT_BPFO].stands_out && rep.family[DS_FAULT_BPFO].speed_factor == 1.0);

    /* Another component's harmonic in a window: BSF placed so that 3 BSF
     * lies 0.5 % above 2 BPFO (and BPFI moved to 1.3 BPFO, so that 2 BPFI,
     * 0.7 % from 3 BPFO with the 6205's orders, leaves 3 BPFO alone).  The
     * shared line is ambiguous for both families and counts for neither;
     * BPFO still stands out on its third harmonic. */
    ds_frequencies near = f;
    near.bsf_hz = 2.0 * 107.0 * 1.005 / 3.0;
    near.bpfi_hz = 1.3 * 107.0;
    check_int("fault lines with 3 BSF beside 2 BPFO are found",
              ds_fault_lines_find(&rep, &s, &near, NULL, &err), DS_OK);
    const ds_fault_line *b2 = &rep.family[DS_FAULT_BPFO].harmonic[1];
    const ds_fault_line *s3 = &rep.family[DS_FAULT_BSF].harmonic[2];
    check_true("  2 BPFO is ambiguous, shared with 3 BSF",
               b2->ambiguous && b2->shared_family == DS_FAULT_BSF && b2->shared_order == 3);
    check_true("  3 BSF is ambiguous, shared with 2 BPFO",
               s3->ambiguous && s3->shared_family == DS_FAULT_BPFO && s3->shared_order == 2);
    check_true("  BSF does not stand out on the borrowed line", !rep.family[DS_FAULT_BSF].stands_out);
    check_int("  the verdict is BPFO (supported by 3 BPFO)", rep.verdict, DS_FAULT_BPFO);
    check_true("  its support is 3 BPFO's ratio, not 2 BPFO's",
               rep.family[DS_FAULT_BPFO].support == rep.family[DS_FAULT_BPFO].harmonic[2].ratio);
    ds_spectrum_free(&s);
    ds_kurtogram_free(&kg);
    free(x);

    /* Noise alone: nothing stands out. */
    double *w = malloc(n * sizeof *w);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 99);
    for (size_t k = 0; k < n; k++)
        w[k] = gsl_ran_gaussian(r, 1.0);
    gsl_rng_free(r);
    double K;
    check_int("band kurtosis of noise succeeds", ds_band_kurtosis(w, n, FS, 2000, 4000, &K, &err),
              DS_OK);
    /* The complex envelope of Gaussian noise is circular Gaussian: K = 0,
     * with sampling error ~ sqrt(4 / samples) for ~4000 samples. */
    check_abs("Gaussian noise has spectral kurtosis 0", K, 0.0, 0.15);
    check_int("envelope of noise succeeds", ds_envelope_spectrum(&s, w, n, FS, 2000, 4000, &err),
              DS_OK);
    check_int("fault lines of noise are found", ds_fault_lines_find(&rep, &s, &f, NULL, &err),
              DS_OK);
    check_int("noise gives the verdict none", rep.verdict, -1);
    ds_spectrum_free(&s);
    free(w);
}

static double mean_square(const double *x, size_t n)
{
    double m = 0.0, s = 0.0;
    for (size_t k = 0; k < n; k++)
        m += x[k];
    m /= (double)n;
    for (size_t k = 0; k < n; k++)
        s += (x[k] - m) * (x[k] - m);
    return s / (double)n;
}

/* Share of x's power (bin 0 left out) in the bins of [lo, hi) Hz and the
 * Nyquist bin when hi = fs/2, by GSL's mixed-radix real FFT: an oracle
 * independent of FFTW and of the kurtogram's band buffers. */
static double band_share(const double *x, size_t n, double lo, double hi)
{
    double *y = malloc(n * sizeof *y);
    for (size_t k = 0; k < n; k++)
        y[k] = x[k];
    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc(n);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc(n);
    gsl_fft_real_transform(y, 1, n, wt, ws);
    double in = 0.0, all = 0.0, df = FS / (double)n;
    for (size_t j = 1; j <= n / 2; j++) {
        double re = y[2 * j - 1], im = 2 * j < n ? y[2 * j] : 0.0, p = re * re + im * im;
        all += p;
        if ((double)j * df >= lo - 1e-9 && ((double)j * df < hi - 1e-9 || j == n / 2))
            in += p;
    }
    gsl_fft_real_wavetable_free(wt);
    gsl_fft_real_workspace_free(ws);
    free(y);
    return in / all;
}

static void test_power_floor(void)
{
    size_t n = (size_t)(FS * DUR);
    double *b = bursts(n, 0.0, 0.0, 7), *x = bursts(n, 0.02, 30.0, 7);
    double share = mean_square(b, n) / mean_square(x, n);
    printf("      bursts' share of the power: %.3g\n", share);
    ds_error err;
    ds_kurtogram kg;
    ds_kurtogram_options all = {6, 0.0, 0.0}, floor = {6, 0.0, DS_BAND_MIN_POWER_SHARE};
    check_int("kurtogram without a power floor succeeds",
              ds_kurtogram_compute(&kg, x, n, FS, &all, &err), DS_OK);
    printf("      no floor: level %g band %g-%g Hz, K = %g\n", kg.best_level, kg.best_lo_hz,
           kg.best_hi_hz, kg.best_kurtosis);
    check_true("  its band leaves out the 500 Hz tone", kg.best_lo_hz > 500.0 || kg.best_hi_hz < 500.0);
    check_true("  it holds less power than the bursts have (time domain)", kg.best_power_share < share);
    check_rel("  its power share is the one GSL's FFT gives", kg.best_power_share,
              band_share(x, n, kg.best_lo_hz, kg.best_hi_hz), 1e-6);
    check_true("  below the floor", kg.best_power_share < DS_BAND_MIN_POWER_SHARE);
    ds_kurtogram_free(&kg);
    check_int("kurtogram with the floor succeeds",
              ds_kurtogram_compute(&kg, x, n, FS, &floor, &err), DS_OK);
    check_true("  its band holds at least 1 % of the power",
               kg.best_power_share >= DS_BAND_MIN_POWER_SHARE);
    check_true("  and not the bursts' band alone: it holds the 500 Hz tone",
               kg.best_lo_hz <= 500.0 && 500.0 <= kg.best_hi_hz);
    ds_kurtogram_free(&kg);
    free(b);
    free(x);
}

/* The pieced estimator of dentsim/signal.h over bins [a, b) (a >= 1) of
 * each piece, by GSL: *sk = P sum e4 / (sum e2)^2 - 2 with e2, e4 a piece's
 * mean |c|^2, |c|^4; *share = sum of the band's |X|^2 over the pieces
 * against that of bins 1 .. L/2. */
static void pieced_oracle(const double *x, size_t n, size_t a, size_t b, double *sk,
                          double *share)
{
    const size_t L = DS_KURTOGRAM_PIECE, P = (n + L - 1) / L;
    size_t m = 1;
    while (m < 2 * (b - a))
        m *= 2;
    double *X = malloc(2 * L * sizeof *X), *c = malloc(2 * m * sizeof *c);
    double e2 = 0.0, e4 = 0.0, band = 0.0, all = 0.0;
    for (size_t p = 0; p < P; p++) {
        size_t start = p * (n - L) / (P - 1);
        for (size_t k = 0; k < L; k++) {
            X[2 * k] = x[start + k];
            X[2 * k + 1] = 0.0;
        }
        gsl_fft_complex_radix2_forward(X, 1, L);
        for (size_t j = 1; j <= L / 2; j++)
            all += X[2 * j] * X[2 * j] + X[2 * j + 1] * X[2 * j + 1];
        for (size_t k = 0; k < 2 * m; k++)
            c[k] = 0.0;
        for (size_t j = a; j < b; j++) {
            c[2 * (j - a)] = X[2 * j];
            c[2 * (j - a) + 1] = X[2 * j + 1];
            band += X[2 * j] * X[2 * j] + X[2 * j + 1] * X[2 * j + 1];
        }
        gsl_fft_complex_radix2_backward(c, 1, m);
        double s2 = 0.0, s4 = 0.0;
        for (size_t k = 0; k < m; k++) {
            double e = c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
            s2 += e;
            s4 += e * e;
        }
        e2 += s2 / (double)m;
        e4 += s4 / (double)m;
    }
    *sk = (double)P * e4 / (e2 * e2) - 2.0;
    *share = band / all;
    free(X);
    free(c);
}

static void test_pieces(void)
{
    const size_t L = DS_KURTOGRAM_PIECE, n = 2 * L + L / 3; /* 3 pieces, overlapping */
    double *x = bursts(n, 0.3, 0.0, 11), df = FS / (double)L, sk, share;
    ds_error err;
    double K;
    check_int("band kurtosis of a record of 3 pieces succeeds",
              ds_band_kurtosis(x, n, FS, 2000.0, 4000.0, &K, &err), DS_OK);
    pieced_oracle(x, n, (size_t)ceil(2000.0 / df), (size_t)floor(4000.0 / df) + 1, &sk, &share);
    printf("      2-4 kHz over 3 pieces: K = %.6f, GSL %.6f\n", K, sk);
    check_rel("  its K is the pieced estimator's (GSL)", K, sk, 1e-9);
    check_true("  the bursts are impulsive there", K > 1.0);
    ds_kurtogram kg;
    ds_kurtogram_options o = {6, 0.0, DS_BAND_MIN_POWER_SHARE};
    check_int("kurtogram of a record of 3 pieces succeeds",
              ds_kurtogram_compute(&kg, x, n, FS, &o, &err), DS_OK);
    int bands = kg.bands[kg.best_row], i = kg.best_index;
    double per = (double)L / (2.0 * bands);
    size_t a = (size_t)ceil(i * per), b = i + 1 == bands ? L / 2 + 1 : (size_t)ceil((i + 1) * per);
    pieced_oracle(x, n, a ? a : 1, b, &sk, &share);
    printf("      best band %g-%g Hz, K = %.6f (GSL %.6f), share %.4f (GSL %.4f)\n",
           kg.best_lo_hz, kg.best_hi_hz, kg.best_kurtosis, sk, kg.best_power_share, share);
    check_true("  its band holds the 3 kHz resonance",
               kg.best_lo_hz <= F_RES && F_RES <= kg.best_hi_hz);
    check_rel("  its K is the pieced estimator's (GSL)", kg.best_kurtosis, sk, 1e-9);
    check_rel("  its power share is the pieced one (GSL)", kg.best_power_share, share, 1e-9);
    ds_kurtogram_free(&kg);
    free(x);
}

int main(void)
{
    test_am();
    test_bursts();
    test_power_floor();
    test_pieces();
    return check_summary();
}
