/* fft.c — FFTW plans behind one mutex (see fft.h). */
#include "signal/fft.h"

#include <limits.h>
#include <pthread.h>
#include <string.h>

/* Serialises FFTW's planner across threads; see fft.h. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

fftw_plan ds_fft_plan_r2c(size_t n, double *in, fftw_complex *out)
{
    pthread_mutex_lock(&planner_lock);
    fftw_plan p = fftw_plan_dft_r2c_1d((int)n, in, out, FFTW_ESTIMATE);
    pthread_mutex_unlock(&planner_lock);
    return p;
}

fftw_plan ds_fft_plan_c2c(size_t n, fftw_complex *in, fftw_complex *out, int sign)
{
    pthread_mutex_lock(&planner_lock);
    fftw_plan p = fftw_plan_dft_1d((int)n, in, out, sign, FFTW_ESTIMATE);
    pthread_mutex_unlock(&planner_lock);
    return p;
}

void ds_fft_destroy(fftw_plan p)
{
    if (!p)
        return;
    pthread_mutex_lock(&planner_lock);
    fftw_destroy_plan(p);
    pthread_mutex_unlock(&planner_lock);
}

int ds_fft_check_length(size_t n, const char *what, ds_error *err)
{
    if (n < 2 || n > (size_t)INT_MAX)
        return ds_error_set(err, DS_ERR_INPUT, "%s: %zu samples; accepted 2 to %d", what, n,
                            INT_MAX);
    return DS_OK;
}

size_t ds_fft_good_size(size_t n)
{
    for (size_t m = n < 1 ? 1 : n;; m++) {
        size_t r = m;
        while (r % 2 == 0)
            r /= 2;
        while (r % 3 == 0)
            r /= 3;
        while (r % 5 == 0)
            r /= 5;
        while (r % 7 == 0)
            r /= 7;
        if (r == 1)
            return m;
    }
}

fftw_complex *ds_fft_real_forward(const double *x, size_t n, ds_error *err)
{
    if (ds_fft_check_length(n, "FFT", err))
        return NULL;
    double *in = fftw_alloc_real(n);
    fftw_complex *out = fftw_alloc_complex(n / 2 + 1);
    fftw_plan p = (in && out) ? ds_fft_plan_r2c(n, in, out) : NULL;
    if (!p) {
        fftw_free(in);
        fftw_free(out);
        ds_error_set(err, DS_ERR_NOMEM, "FFT of %zu samples: out of memory", n);
        return NULL;
    }
    memcpy(in, x, n * sizeof *in);
    fftw_execute(p);
    ds_fft_destroy(p);
    fftw_free(in);
    return out;
}
