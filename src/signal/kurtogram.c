/* kurtogram.c — the fast kurtogram, 1/3-binary tree with FFT-domain band
 * filtering (Antoni, "Fast computation of the kurtogram for the detection
 * of transient faults", MSSP 21 (2007) 108-124).
 *
 * Antoni's filter bank is replaced by exact FFT masking: the bins of a band
 * are moved to baseband (centre bin -> 0) in a buffer of m >= 2 x (band
 * bins) points whose inverse FFT is the complex envelope c, sampled at
 * m/T (T the record length) — at least twice the band width, as |c|^2 has
 * twice the band's bandwidth.  K = <|c|^4>/<|c|^2>^2 - 2 is 0 for Gaussian
 * noise and grows with impulsiveness. */
#include "dentsim/signal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "signal/fft.h"

/* Spectral kurtosis of bins [a, b) of the half spectrum X using buffer
 * buf[m] and its backward plan p. */
static double band_kurtosis(const fftw_complex *X, size_t a, size_t b, fftw_complex *buf,
                            size_t m, fftw_plan p)
{
    memset(buf, 0, m * sizeof *buf);
    size_t centre = a + (b - a) / 2;
    for (size_t j = a; j < b; j++) {
        size_t idx = j >= centre ? j - centre : m - (centre - j);
        buf[idx][0] = X[j][0];
        buf[idx][1] = X[j][1];
    }
    fftw_execute(p);
    double s2 = 0.0, s4 = 0.0;
    for (size_t k = 0; k < m; k++) {
        double e = buf[k][0] * buf[k][0] + buf[k][1] * buf[k][1];
        s2 += e;
        s4 += e * e;
    }
    if (!(s2 > 0.0))
        return NAN;
    s2 /= (double)m;
    s4 /= (double)m;
    return s4 / (s2 * s2) - 2.0;
}

/* Bins [a, b) of band i of `bands`: f in [i W, (i+1) W), W = fs/(2 bands);
 * the last band also takes the Nyquist bin. */
static void band_bins(size_t nb, size_t n, int bands, int i, size_t *a, size_t *b)
{
    double per = (double)n / (2.0 * bands); /* bins per band (fractional) */
    *a = (size_t)ceil(i * per);
    *b = (size_t)ceil((i + 1) * per);
    if (i + 1 == bands || *b > nb)
        *b = nb;
}

/* The mean-removed half spectrum of x (n/2+1 bins). */
static fftw_complex *centred_spectrum(const double *x, size_t n, ds_error *err)
{
    double *y = malloc(n * sizeof *y);
    if (!y) {
        ds_error_set(err, DS_ERR_NOMEM, "kurtogram of %zu samples: out of memory", n);
        return NULL;
    }
    double mean = 0.0;
    for (size_t k = 0; k < n; k++)
        mean += x[k];
    mean /= (double)n;
    for (size_t k = 0; k < n; k++)
        y[k] = x[k] - mean;
    fftw_complex *X = ds_fft_real_forward(y, n, err);
    free(y);
    return X;
}

/* Kurtosis of bins [a, b) with a freshly planned buffer. */
static int kurtosis_of_bins(const fftw_complex *X, size_t a, size_t b, double *K,
                            ds_error *err)
{
    size_t m = ds_fft_good_size(2 * (b - a) + 2);
    fftw_complex *buf = fftw_alloc_complex(m);
    fftw_plan p = buf ? ds_fft_plan_c2c(m, buf, buf, FFTW_BACKWARD) : NULL;
    if (!p) {
        fftw_free(buf);
        return ds_error_set(err, DS_ERR_NOMEM, "kurtogram: out of memory");
    }
    *K = band_kurtosis(X, a, b, buf, m, p);
    ds_fft_destroy(p);
    fftw_free(buf);
    return DS_OK;
}

static int check_input(size_t n, double fs, ds_error *err)
{
    int st = ds_fft_check_length(n, "kurtogram", err);
    if (st)
        return st;
    if (!(fs > 0.0) || !isfinite(fs))
        return ds_error_set(err, DS_ERR_INPUT, "kurtogram: sample rate %g Hz; must be > 0", fs);
    return DS_OK;
}

void ds_kurtogram_free(ds_kurtogram *kg)
{
    if (!kg)
        return;
    free(kg->kurtosis);
    memset(kg, 0, sizeof *kg);
}

/* Compute every band of row r into the kurtogram; update the best band. */
static int kurtogram_row(ds_kurtogram *kg, const fftw_complex *X, size_t n, int r,
                         double min_bw, ds_error *err)
{
    size_t nb = n / 2 + 1;
    int bands = kg->bands[r];
    double width = kg->fs / (2.0 * bands);
    double *row = kg->kurtosis + kg->offset[r];
    for (int i = 0; i < bands; i++)
        row[i] = NAN;
    if (width < min_bw && r > 0)
        return DS_OK;
    size_t m = ds_fft_good_size(2 * ((size_t)ceil((double)n / (2.0 * bands)) + 1) + 2);
    fftw_complex *buf = fftw_alloc_complex(m);
    fftw_plan p = buf ? ds_fft_plan_c2c(m, buf, buf, FFTW_BACKWARD) : NULL;
    if (!p) {
        fftw_free(buf);
        return ds_error_set(err, DS_ERR_NOMEM, "kurtogram row of %d bands: out of memory", bands);
    }
    for (int i = 0; i < bands; i++) {
        size_t a, b;
        band_bins(nb, n, bands, i, &a, &b);
        if (b <= a)
            continue;
        row[i] = band_kurtosis(X, a, b, buf, m, p);
        /* Strictly larger: on a tie the wider (earlier) band wins. */
        if (isfinite(row[i]) && (kg->best_row < 0 || row[i] > kg->best_kurtosis)) {
            kg->best_row = r;
            kg->best_index = i;
            kg->best_level = kg->level[r];
            kg->best_kurtosis = row[i];
            kg->best_lo_hz = i * width;
            kg->best_hi_hz = (i + 1) * width;
        }
    }
    ds_fft_destroy(p);
    fftw_free(buf);
    return DS_OK;
}

/* Rows 1, 2, 3, 4, 6, ... 2^K bands with their level labels; returns the
 * number of kurtosis values. */
static size_t layout(ds_kurtogram *kg, int levels)
{
    size_t total = 0;
    int r = 0;
    for (int k = 0; k <= levels; k++) {
        kg->bands[r] = 1 << k;
        kg->level[r] = k;
        kg->offset[r] = total;
        total += (size_t)kg->bands[r++];
        if (k >= 1 && k < levels) { /* the third between 2^k and 2^(k+1) */
            kg->bands[r] = 3 << (k - 1);
            kg->level[r] = k + 0.6;
            kg->offset[r] = total;
            total += (size_t)kg->bands[r++];
        }
    }
    kg->rows = r;
    return total;
}

int ds_kurtogram_compute(ds_kurtogram *kg, const double *x, size_t n, double fs,
                         const ds_kurtogram_options *opt, ds_error *err)
{
    memset(kg, 0, sizeof *kg);
    int levels = opt && opt->levels > 0 ? opt->levels : 6;
    double min_bw = opt ? opt->min_bandwidth_hz : 0.0;
    int st = check_input(n, fs, err);
    if (st)
        return st;
    if (levels > DS_KURTOGRAM_MAX_LEVEL || (opt && opt->levels < 0))
        return ds_error_set(err, DS_ERR_INPUT, "kurtogram: %d levels; accepted 1 to %d",
                            opt ? opt->levels : levels, DS_KURTOGRAM_MAX_LEVEL);
    /* Levels whose bands would hold fewer than 4 bins carry no information. */
    while (levels > 1 && (double)n / (double)(2u << levels) < 4.0)
        levels--;
    fftw_complex *X = centred_spectrum(x, n, err);
    if (!X)
        return err ? err->status : DS_ERR_NOMEM;
    kg->kurtosis = malloc(layout(kg, levels) * sizeof *kg->kurtosis);
    if (!kg->kurtosis) {
        fftw_free(X);
        return ds_error_set(err, DS_ERR_NOMEM, "kurtogram: out of memory");
    }
    kg->fs = fs;
    kg->best_row = -1;
    for (int r = 0; r < kg->rows && st == DS_OK; r++)
        st = kurtogram_row(kg, X, n, r, min_bw, err);
    fftw_free(X);
    if (st == DS_OK && kg->best_row < 0)
        st = ds_error_set(err, DS_ERR_NUMERIC, "kurtogram: the signal has no energy in any band");
    if (st)
        ds_kurtogram_free(kg);
    return st;
}

int ds_band_kurtosis(const double *x, size_t n, double fs, double lo_hz, double hi_hz,
                     double *kurtosis, ds_error *err)
{
    int st = check_input(n, fs, err);
    if (st)
        return st;
    double df = fs / (double)n;
    size_t nb = n / 2 + 1;
    double a = ceil(lo_hz / df), b = floor(hi_hz / df) + 1.0;
    if (b > (double)nb)
        b = (double)nb;
    if (!(lo_hz >= 0.0) || !(hi_hz > lo_hz) || b <= a)
        return ds_error_set(err, DS_ERR_INPUT,
                            "band %g:%g Hz holds no frequency bin (0 <= lo < hi <= %g Hz)",
                            lo_hz, hi_hz, fs / 2.0);
    fftw_complex *X = centred_spectrum(x, n, err);
    if (!X)
        return err ? err->status : DS_ERR_NOMEM;
    st = kurtosis_of_bins(X, (size_t)a, (size_t)b, kurtosis, err);
    fftw_free(X);
    return st;
}
