/* test_fft_equivalence.c — the shortcuts of src/signal/ (one shared DFT,
 * the Hann window applied in the frequency domain, the kurtogram's buffers
 * of FFTW's fast lengths, plans reused on other arrays) against direct long-double
 * evaluations of the formulas of dentsim/signal.h: they must agree to
 * round-off (1e-12 of the largest value). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "dentsim/constants.h"
#include "dentsim/signal.h"
#include "signal/fft.h"

static const long double PI = 3.141592653589793238462643383279502884L;

/* Tones on and off bins, a decaying burst train and a little noise. */
static void record(double *x, int n, double fs)
{
    unsigned s = 7;
    for (int k = 0; k < n; k++) {
        s = s * 1103515245u + 12345u;
        double t = k / fs;
        x[k] = 0.3 + sin(2 * DS_PI * 50.0 * t) + 0.2 * cos(2 * DS_PI * 133.7 * t) +
               1.5 * sin(2 * DS_PI * 2100.0 * t) * exp(-300.0 * fmod(t, 0.031)) +
               0.05 * ((double)(s >> 8) / 16777216.0 - 0.5);
    }
}

/* Direct DFT bins 0..nb-1 of the complex y[n] (sign -1), long double. */
static void dft(const long double (*y)[2], int n, int nb, long double (*Y)[2])
{
    for (int j = 0; j < nb; j++) {
        long double re = 0, im = 0;
        for (int k = 0; k < n; k++) {
            long double c = cosl(2 * PI * (long double)(((long)j * k) % n) / n);
            long double s = sinl(2 * PI * (long double)(((long)j * k) % n) / n);
            re += y[k][0] * c + y[k][1] * s;
            im += y[k][1] * c - y[k][0] * s;
        }
        Y[j][0] = re;
        Y[j][1] = im;
    }
}

/* Amplitude spectrum of x[L] by the header's formula: time-domain periodic
 * Hann window, direct DFT, c_j |X_j| / sum w. */
static void direct_spectrum(const double *x, int L, long double *A)
{
    long double(*y)[2] = calloc((size_t)L, sizeof *y);
    long double(*Y)[2] = calloc((size_t)L, sizeof *Y);
    long double wsum = 0;
    for (int k = 0; k < L; k++) {
        long double w = 0.5L - 0.5L * cosl(2 * PI * k / L);
        y[k][0] = w * x[k];
        wsum += w;
    }
    dft((const long double(*)[2])y, L, L / 2 + 1, Y);
    for (int j = 0; j <= L / 2; j++) {
        long double c = (j == 0 || (L % 2 == 0 && j == L / 2)) ? 1 : 2;
        A[j] = c * sqrtl(Y[j][0] * Y[j][0] + Y[j][1] * Y[j][1]) / wsum;
    }
    free(y);
    free(Y);
}

/* max_j |got_j - want_j| / max_j |want_j| */
static double worst(const double *got, const long double *want, size_t nb)
{
    long double peak = 0, d = 0;
    for (size_t j = 0; j < nb; j++) {
        peak = fmaxl(peak, fabsl(want[j]));
        d = fmaxl(d, fabsl((long double)got[j] - want[j]));
    }
    return (double)(d / peak);
}

static void check_spectrum(int n, double fs)
{
    double *x = malloc((size_t)n * sizeof *x);
    long double *A = malloc((size_t)(n / 2 + 1) * sizeof *A);
    record(x, n, fs);
    direct_spectrum(x, n, A);
    ds_spectrum s;
    ds_error err;
    char name[200];
    snprintf(name, sizeof name, "the %d-sample spectrum is computed", n);
    check_int(name, ds_spectrum_amplitude(&s, x, (size_t)n, fs, 0, 0.0, &err), DS_OK);
    snprintf(name, sizeof name,
             "the %d-sample spectrum windowed in the frequency domain equals a direct "
             "time-domain Hann DFT to 1e-12 of its peak",
             n);
    check_abs(name, worst(s.amplitude, A, s.n_bins), 0.0, 1e-12);
    ds_spectrum_free(&s);

    /* Welch: segments of 128, half overlapping, each through the same plan. */
    const int L = 128, hop = 64;
    long double *sum = calloc((size_t)(L / 2 + 1), sizeof *sum), *a = malloc((size_t)(L / 2 + 1) * sizeof *a);
    int nseg = 0;
    for (int start = 0; start + L <= n; start += hop, nseg++) {
        direct_spectrum(x + start, L, a);
        for (int j = 0; j <= L / 2; j++)
            sum[j] += a[j] * a[j];
    }
    for (int j = 0; j <= L / 2; j++)
        sum[j] = sqrtl(sum[j] / nseg);
    check_int("the averaged spectrum is computed",
              ds_spectrum_amplitude(&s, x, (size_t)n, fs, (size_t)L, 0.5, &err), DS_OK);
    snprintf(name, sizeof name,
             "%d averaged 128-sample segments of the %d-sample record equal direct Hann DFTs "
             "to 1e-12 of the peak",
             nseg, n);
    check_abs(name, worst(s.amplitude, sum, s.n_bins), 0.0, 1e-12);
    ds_spectrum_free(&s);
    free(sum);
    free(a);
    free(A);
    free(x);
}

/* Band kurtosis of bins [a, b) by the header's definition, evaluated
 * directly: the complex envelope c(t) = sum_{j in [a,b), j != 0} X_j
 * e^{2 pi i (j - centre) t} of the mean-removed record, sampled at M
 * points, M = 2(b-a) + 1 (odd, unlike the library's fast lengths: any
 * M > 2(b-a-1) gives the exact time averages). */
static double direct_band_kurtosis(const double *x, int n, int a, int b)
{
    long double mean = 0;
    for (int k = 0; k < n; k++)
        mean += x[k];
    mean /= n;
    long double(*y)[2] = calloc((size_t)n, sizeof *y);
    long double(*X)[2] = calloc((size_t)n, sizeof *X);
    for (int k = 0; k < n; k++)
        y[k][0] = x[k] - mean;
    dft((const long double(*)[2])y, n, b, X);
    int L = b - a, M = 2 * L + 1, centre = a + L / 2;
    long double s2 = 0, s4 = 0;
    for (int k = 0; k < M; k++) {
        long double re = 0, im = 0;
        for (int j = a; j < b; j++) {
            if (j == 0)
                continue;
            long double ph = 2 * PI * (long double)(j - centre) * k / M;
            re += X[j][0] * cosl(ph) - X[j][1] * sinl(ph);
            im += X[j][0] * sinl(ph) + X[j][1] * cosl(ph);
        }
        long double e = re * re + im * im;
        s2 += e;
        s4 += e * e;
    }
    free(y);
    free(X);
    s2 /= M;
    s4 /= M;
    return (double)(s4 / (s2 * s2) - 2);
}

static void check_kurtosis(int n, double fs)
{
    double *x = malloc((size_t)n * sizeof *x);
    record(x, n, fs);
    double df = fs / n;
    /* 1500-2700 Hz holds the bursts; 0-fs/2 holds everything, DC included.
     * At n = 1000, 6 kHz their buffers are 512 points (a power of two),
     * 640 (5 2^7: 600-2400 Hz, 301 bins) and the record's own 1000. */
    const double bands[][2] = {{1500.0, 2700.0}, {600.0, 2400.0}, {0.0, fs / 2.0}};
    for (int i = 0; i < 3; i++) {
        int a = (int)ceil(bands[i][0] / df), b = (int)floor(bands[i][1] / df) + 1;
        if (b > n / 2 + 1)
            b = n / 2 + 1;
        double K = NAN;
        ds_error err;
        char name[200];
        snprintf(name, sizeof name, "the kurtosis of %g-%g Hz is computed", bands[i][0],
                 bands[i][1]);
        check_int(name, ds_band_kurtosis(x, (size_t)n, fs, bands[i][0], bands[i][1], &K, &err),
                  DS_OK);
        snprintf(name, sizeof name,
                 "the kurtosis of %g-%g Hz (fast-length buffer) equals the direct one "
                 "(odd buffer) to 1e-12",
                 bands[i][0], bands[i][1]);
        check_rel(name, K, direct_band_kurtosis(x, n, a, b), 1e-12);
    }
    free(x);
}

/* The kurtogram's buffer lengths: the smallest of 2^k (k <= 18), 5 2^k and
 * 15 2^k (above 2^18) at or above the request, listed by hand. */
static void check_fast_size(void)
{
    const size_t cases[][2] = {{1, 1},           {3, 4},           {5, 5},
                               {6, 8},           {401, 512},       {1025, 1280},
                               {160001, 163840}, {240001, 262144}, {262145, 327680},
                               {327681, 491520}, {480001, 491520}, {524288, 655360},
                               {655361, 983040}, {983041, 1310720}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char name[120];
        snprintf(name, sizeof name, "the fast FFT length for %zu is %zu", cases[i][0],
                 cases[i][1]);
        check_int(name, (long)ds_fft_fast_size(cases[i][0]), (long)cases[i][1]);
    }
    int ok = 1;
    for (size_t n = 2; n < ((size_t)1 << 22); n = n * 9 / 8 + 1) {
        size_t m = ds_fft_fast_size(n);
        ok = ok && m >= n && (double)m <= 1.6 * (double)n;
    }
    check_true("every fast length is at least the request and at most 1.6 times it", ok);
}

/* A plan of the work set serves other arrays bit for bit as a fresh plan
 * made on those arrays would. */
static void check_plan_reuse(void)
{
    const size_t n = 1000;
    fftw_complex *in1 = fftw_alloc_complex(n), *out1 = fftw_alloc_complex(n);
    fftw_complex *in2 = fftw_alloc_complex(n), *out2 = fftw_alloc_complex(n);
    fftw_complex *ref = fftw_alloc_complex(n);
    for (size_t k = 0; k < n; k++) {
        in1[k][0] = sin(0.01 * (double)(k * k));
        in1[k][1] = 0.0;
        in2[k][0] = cos(0.37 * (double)k) + 1e-3 * (double)k;
        in2[k][1] = sin(0.11 * (double)k);
    }
    ds_fft_work w;
    ds_fft_work_init(&w);
    ds_error err;
    check_int("a first transform plans and runs",
              ds_fft_c2c(&w, n, FFTW_BACKWARD, in1, out1, &err), DS_OK);
    check_int("a second transform of the same length runs",
              ds_fft_c2c(&w, n, FFTW_BACKWARD, in2, out2, &err), DS_OK);
    check_int("the work set holds one plan for both", w.count, 1);
    fftw_plan p = ds_fft_plan_c2c(n, in2, ref, FFTW_BACKWARD);
    fftw_execute(p);
    ds_fft_destroy(p);
    check_true("the reused plan gives the bits of a fresh plan on the new arrays",
               memcmp(out2, ref, n * sizeof *ref) == 0);
    ds_fft_work_free(&w);
    fftw_free(in1);
    fftw_free(out1);
    fftw_free(in2);
    fftw_free(out2);
    fftw_free(ref);
}

int main(void)
{
    check_spectrum(1000, 6000.0); /* even: a Nyquist bin */
    check_spectrum(1009, 6000.0); /* prime and odd */
    check_kurtosis(1000, 6000.0);
    check_fast_size();
    check_plan_reuse();
    return check_summary();
}
