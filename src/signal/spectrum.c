/* spectrum.c — Hann-windowed, amplitude-corrected single-sided spectra,
 * whole record or Welch-averaged segments (formulas in dentsim/signal.h). */
#include "dentsim/signal.h"

#include <math.h>

#include <gsl/gsl_math.h> /* M_PI */
#include <stdlib.h>
#include <string.h>

#include "signal/fft.h"

void ds_spectrum_free(ds_spectrum *s)
{
    if (!s)
        return;
    free(s->amplitude);
    memset(s, 0, sizeof *s);
}

/* Periodic Hann window of length L: its sum is exactly L/2, and a sine on a
 * bin centre leaks only into the two neighbouring bins. */
static void hann(double *w, size_t L)
{
    for (size_t k = 0; k < L; k++)
        w[k] = 0.5 - 0.5 * cos(2.0 * M_PI * (double)k / (double)L);
}

/* Accumulate |X_j|^2 of each windowed segment into pow[], count in *nseg. */
static int accumulate(double *pow, const double *x, size_t n, size_t L, size_t hop,
                      size_t *nseg, double *wsum, ds_error *err)
{
    double *w = malloc(L * sizeof *w);
    double *in = fftw_alloc_real(L);
    fftw_complex *out = fftw_alloc_complex(L / 2 + 1);
    fftw_plan p = (w && in && out) ? ds_fft_plan_r2c(L, in, out) : NULL;
    int st = DS_OK;
    if (!p) {
        st = ds_error_set(err, DS_ERR_NOMEM, "spectrum of %zu-sample segments: out of memory", L);
        goto done;
    }
    hann(w, L);
    *wsum = 0.0;
    for (size_t k = 0; k < L; k++)
        *wsum += w[k];
    *nseg = 0;
    for (size_t start = 0; start + L <= n; start += hop) {
        for (size_t k = 0; k < L; k++)
            in[k] = w[k] * x[start + k];
        fftw_execute(p);
        for (size_t j = 0; j <= L / 2; j++)
            pow[j] += out[j][0] * out[j][0] + out[j][1] * out[j][1];
        ++*nseg;
    }
done:
    ds_fft_destroy(p);
    fftw_free(in);
    fftw_free(out);
    free(w);
    return st;
}

int ds_spectrum_amplitude(ds_spectrum *s, const double *x, size_t n, double fs, size_t segment,
                          double overlap, ds_error *err)
{
    memset(s, 0, sizeof *s);
    if (!(fs > 0.0) || !isfinite(fs))
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: sample rate %g Hz; must be > 0", fs);
    if (!(overlap >= 0.0 && overlap <= 0.95))
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: overlap %g; accepted 0 to 0.95",
                            overlap);
    size_t L = (segment == 0 || segment >= n) ? n : segment;
    if (segment != 0 && segment < 16)
        return ds_error_set(err, DS_ERR_INPUT, "spectrum: segment of %zu samples; at least 16",
                            segment);
    int st = ds_fft_check_length(L, "spectrum", err);
    if (st)
        return st;
    size_t hop = (size_t)floor((double)L * (1.0 - overlap));
    if (hop < 1)
        hop = 1;
    size_t nb = L / 2 + 1;
    double *pow = calloc(nb, sizeof *pow);
    if (!pow)
        return ds_error_set(err, DS_ERR_NOMEM, "spectrum of %zu bins: out of memory", nb);
    size_t nseg = 0;
    double wsum = 0.0;
    st = accumulate(pow, x, n, L, hop, &nseg, &wsum, err);
    if (st) {
        free(pow);
        return st;
    }
    for (size_t j = 0; j < nb; j++) {
        double c = (j == 0 || (L % 2 == 0 && j == L / 2)) ? 1.0 : 2.0;
        pow[j] = c * sqrt(pow[j] / (double)nseg) / wsum;
    }
    s->n_bins = nb;
    s->df = fs / (double)L;
    s->amplitude = pow;
    return DS_OK;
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
