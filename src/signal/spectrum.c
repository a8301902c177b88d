/* spectrum.c — Hann-windowed, amplitude-corrected single-sided spectra,
 * whole record or Welch-averaged segments (formulas in dentsim/signal.h).
 *
 * The periodic Hann window w_k = 1/2 - 1/2 cos(2 pi k/L) is
 * 1/2 - (e^{2 pi i k/L} + e^{-2 pi i k/L})/4, so the DFT of the windowed
 * segment is exactly W_j = X_j/2 - (X_{j-1} + X_{j+1})/4 (indices mod L)
 * with X the DFT of the bare segment, and sum_k w_k = L/2.  Windowing in the
 * frequency domain lets the whole-record spectrum reuse the DFT that an
 * analysis computes anyway (signal_internal.h) and needs no cosines; it
 * differs from multiplying in the time domain by round-off only. */
#include "signal/signal_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dentsim/alloc.h"

void ds_spectrum_free(ds_spectrum *s)
{
    if (!s)
        return;
    ds_large_free(s->amplitude);
    memset(s, 0, sizeof *s);
}

/* pow[j] += |W_j|^2, j = 0..L/2, W the DFT of the Hann-windowed segment
 * whose bare DFT is X[L] (see the file comment). */
static void add_hann_power(double *pow, const fftw_complex *X, size_t L)
{
    for (size_t j = 0; j <= L / 2; j++) {
        size_t jm = j == 0 ? L - 1 : j - 1, jp = j + 1 == L ? 0 : j + 1;
        double re = 0.5 * X[j][0] - 0.25 * (X[jm][0] + X[jp][0]);
        double im = 0.5 * X[j][1] - 0.25 * (X[jm][1] + X[jp][1]);
        pow[j] += re * re + im * im;
    }
}

int ds_welch_init(ds_welch *acc, size_t L, ds_error *err)
{
    acc->L = L;
    acc->count = 0;
    /* the spectrum's own array once finished (ds_spectrum_free releases it):
     * from the large-buffer allocator, whose huge pages spare a fault for
     * each 4 KiB of a 4 s segment's 770 kB of bins */
    acc->pow = ds_large_alloc((L / 2 + 1) * sizeof *acc->pow);
    if (!acc->pow)
        return ds_error_set(err, DS_ERR_NOMEM, "spectrum of %zu bins: out of memory", L / 2 + 1);
    memset(acc->pow, 0, (L / 2 + 1) * sizeof *acc->pow);
    return DS_OK;
}

void ds_welch_add(ds_welch *acc, const fftw_complex *X)
{
    add_hann_power(acc->pow, X, acc->L);
    acc->count++;
}

/* Turn the summed |W_j|^2 of the segments into amplitudes and hand the
 * array to s (acc is left empty). */
void ds_welch_finish(ds_welch *acc, ds_spectrum *s, double fs)
{
    size_t L = acc->L, nb = L / 2 + 1;
    double wsum = 0.5 * (double)L, *pow = acc->pow;
    double nseg = acc->count ? (double)acc->count : 1.0;
    for (size_t j = 0; j < nb; j++) {
        double c = (j == 0 || (L % 2 == 0 && j == L / 2)) ? 1.0 : 2.0;
        pow[j] = c * sqrt(pow[j] / nseg) / wsum;
    }
    s->n_bins = nb;
    s->df = fs / (double)L;
    s->amplitude = pow;
    acc->pow = NULL;
}

void ds_welch_free(ds_welch *acc)
{
    ds_large_free(acc->pow);
    memset(acc, 0, sizeof *acc);
}

static int check_rate(double fs, ds_error *err)
{
    if (!(fs > 0.0) || !isfinite(fs))
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: sample rate %g Hz; must be > 0", fs);
    return DS_OK;
}

int ds_spectrum_from_dft(ds_spectrum *s, const fftw_complex *X, size_t n, double fs,
                         ds_error *err)
{
    memset(s, 0, sizeof *s);
    int st = check_rate(fs, err);
    if (!st)
        st = ds_fft_check_length(n, "spectrum", err);
    if (st)
        return st;
    ds_welch acc;
    st = ds_welch_init(&acc, n, err);
    if (st)
        return st;
    ds_welch_add(&acc, X);
    ds_welch_finish(&acc, s, fs);
    return DS_OK;
}

/* Sum |W_j|^2 over the segments of length acc->L, hop apart. */
static int accumulate(ds_welch *acc, ds_fft_work *w, const double *x, size_t n, size_t hop,
                      ds_error *err)
{
    size_t L = acc->L;
    int st = ds_fft_work_reserve(w, L, err);
    for (size_t start = 0; st == DS_OK && start + L <= n; start += hop) {
        for (size_t k = 0; k < L; k++) {
            w->a[k][0] = x[start + k];
            w->a[k][1] = 0.0;
        }
        st = ds_fft_c2c(w, L, FFTW_FORWARD, w->a, w->b, err);
        if (st == DS_OK)
            ds_welch_add(acc, w->b);
    }
    return st;
}

int ds_spectrum_compute(ds_spectrum *s, ds_fft_work *w, const double *x, size_t n, double fs,
                        size_t segment, double overlap, ds_error *err)
{
    memset(s, 0, sizeof *s);
    int st = check_rate(fs, err);
    if (st)
        return st;
    if (!(overlap >= 0.0 && overlap <= 0.95))
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: overlap %g; accepted 0 to 0.95",
                            overlap);
    size_t L = (segment == 0 || segment >= n) ? n : segment;
    if (segment != 0 && segment < 16)
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: segment of %zu samples; at least 16",
                            segment);
    st = ds_fft_check_length(L, "spectrum", err);
    if (st)
        return st;
    size_t hop = (size_t)floor((double)L * (1.0 - overlap));
    if (hop < 1)
        hop = 1;
    ds_welch acc;
    st = ds_welch_init(&acc, L, err);
    if (!st)
        st = accumulate(&acc, w, x, n, hop, err);
    if (st) {
        ds_welch_free(&acc);
        return st;
    }
    ds_welch_finish(&acc, s, fs);
    return DS_OK;
}

int ds_spectrum_amplitude(ds_spectrum *s, const double *x, size_t n, double fs, size_t segment,
                          double overlap, ds_error *err)
{
    ds_fft_work w;
    ds_fft_work_init(&w);
    int st = ds_spectrum_compute(s, &w, x, n, fs, segment, overlap, err);
    ds_fft_work_free(&w);
    return st;
}

size_t ds_spectrum_peak(const ds_spectrum *s, double lo_hz, double hi_hz)
{
    if (!s->n_bins || hi_hz < lo_hz)
        return s->n_bins;
    double jlo = ceil(lo_hz / s->df), jhi = floor(hi_hz / s->df);
    if (jlo < 0)
        jlo = 0;
    if (jhi > (double)(s->n_bins - 1))
        jhi = (double)(s->n_bins - 1);
    if (jhi < jlo)
        return s->n_bins;
    size_t best = (size_t)jlo;
    for (size_t j = (size_t)jlo; j <= (size_t)jhi; j++)
        if (s->amplitude[j] > s->amplitude[best])
            best = j;
    return best;
}
