/* envelope.c — squared-envelope spectrum by FFT masking of the analytic
 * signal (dentsim/signal.h; Randall & Antoni, MSSP 25 (2011) 485-520). */
#include "dentsim/signal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "signal/fft.h"

/* |z|^2 - mean, where z is the analytic signal of x limited to bins
 * [jlo, jhi]: positive-frequency bins doubled, DC (if in band) kept once,
 * everything else zero.  Writes n values to env. */
static int squared_envelope(double *env, const double *x, size_t n, size_t jlo, size_t jhi,
                            ds_error *err)
{
    fftw_complex *X = ds_fft_real_forward(x, n, err);
    if (!X)
        return err ? err->status : DS_ERR_NOMEM;
    fftw_complex *Z = fftw_alloc_complex(n);
    fftw_plan p = Z ? ds_fft_plan_c2c(n, Z, Z, FFTW_BACKWARD) : NULL;
    if (!p) {
        fftw_free(X);
        fftw_free(Z);
        return ds_error_set(err, DS_ERR_NOMEM, "envelope of %zu samples: out of memory", n);
    }
    memset(Z, 0, n * sizeof *Z);
    for (size_t j = jlo; j <= jhi; j++) {
        /* Nyquist (even n) and DC are their own conjugates: not doubled. */
        double c = (j == 0 || (n % 2 == 0 && j == n / 2)) ? 1.0 : 2.0;
        Z[j][0] = c * X[j][0];
        Z[j][1] = c * X[j][1];
    }
    fftw_execute(p);
    double mean = 0.0, scale = 1.0 / ((double)n * (double)n);
    for (size_t k = 0; k < n; k++) {
        env[k] = (Z[k][0] * Z[k][0] + Z[k][1] * Z[k][1]) * scale;
        mean += env[k];
    }
    mean /= (double)n;
    for (size_t k = 0; k < n; k++)
        env[k] -= mean;
    ds_fft_destroy(p);
    fftw_free(Z);
    fftw_free(X);
    return DS_OK;
}

int ds_envelope_spectrum(ds_spectrum *s, const double *x, size_t n, double fs, double lo_hz,
                         double hi_hz, ds_error *err)
{
    memset(s, 0, sizeof *s);
    int st = ds_fft_check_length(n, "envelope spectrum", err);
    if (st)
        return st;
    if (!(fs > 0.0) || !(lo_hz >= 0.0) || !(hi_hz > lo_hz) || hi_hz > fs / 2.0 * (1 + 1e-12))
        return ds_error_set(err, DS_ERR_INPUT,
                            "envelope band %g:%g Hz; need 0 <= lo < hi <= fs/2 = %g Hz", lo_hz,
                            hi_hz, fs / 2.0);
    double df = fs / (double)n;
    double a = ceil(lo_hz / df), b = floor(hi_hz / df);
    if (b > (double)(n / 2))
        b = (double)(n / 2);
    if (b < a)
        return ds_error_set(err, DS_ERR_INPUT,
                            "envelope band %g:%g Hz holds no frequency bin (bin spacing %g Hz)",
                            lo_hz, hi_hz, df);
    double *env = malloc(n * sizeof *env);
    if (!env)
        return ds_error_set(err, DS_ERR_NOMEM, "envelope of %zu samples: out of memory", n);
    st = squared_envelope(env, x, n, (size_t)a, (size_t)b, err);
    if (st == DS_OK)
        st = ds_spectrum_amplitude(s, env, n, fs, 0, 0.0, err);
    free(env);
    return st;
}
