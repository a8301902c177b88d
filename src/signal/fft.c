/* fft.c — FFTW plans behind one mutex, and a caller's set of plans (see
 * fft.h). */
#include "signal/fft.h"

#include <limits.h>
#include <stdint.h>
#include <string.h>

#include "dentsim/alloc.h"
#include "dentsim/fftwlock.h"

fftw_complex *ds_fft_alloc(size_t n)
{
    return n > SIZE_MAX / sizeof(fftw_complex) ? NULL : ds_large_alloc(n * sizeof(fftw_complex));
}

void ds_fft_free(fftw_complex *p) { ds_large_free(p); }

fftw_plan ds_fft_plan_c2c(size_t n, fftw_complex *in, fftw_complex *out, int sign)
{
    ds_fftw_lock();
    fftw_plan p = fftw_plan_dft_1d((int)n, in, out, sign, FFTW_ESTIMATE);
    ds_fftw_unlock();
    return p;
}

void ds_fft_destroy(fftw_plan p)
{
    if (!p)
        return;
    ds_fftw_lock();
    fftw_destroy_plan(p);
    ds_fftw_unlock();
}

int ds_fft_check_length(size_t n, const char *what, ds_error *err)
{
    if (n < 2 || n > (size_t)INT_MAX)
        return ds_error_set(err, DS_ERR_INPUT, "%s: %zu samples; accepted 2 to %d", what, n,
                            INT_MAX);
    return DS_OK;
}

size_t ds_fft_fast_size(size_t n)
{
    const size_t big = (size_t)1 << 18; /* above it FFTW's estimate plans 2^k badly */
    size_t best = SIZE_MAX;
    for (size_t p = 1; p <= SIZE_MAX / 16; p *= 2) {
        size_t c[3] = {p <= big ? p : SIZE_MAX, 5 * p, 15 * p > big ? 15 * p : SIZE_MAX};
        for (int i = 0; i < 3; i++)
            if (c[i] >= n && c[i] < best)
                best = c[i];
        if (p >= n)
            break;
    }
    return best;
}

void ds_fft_work_init(ds_fft_work *w)
{
    memset(w, 0, sizeof *w);
}

void ds_fft_work_free(ds_fft_work *w)
{
    for (int i = 0; i < w->count; i++)
        ds_fft_destroy(w->slot[i].plan);
    ds_fft_free(w->a); /* b lies in the same block */
    ds_fft_work_init(w);
}

int ds_fft_work_reserve(ds_fft_work *w, size_t m, ds_error *err)
{
    if (m <= w->cap)
        return DS_OK;
    /* a and b in one block, b from a multiple of 4 points (64 bytes: the
     * alignment of every array a plan is made on, fft.h); one allocation
     * rounds up to whole huge pages once, not twice */
    size_t off = (m + 3) / 4 * 4;
    ds_fft_free(w->a);
    w->a = m <= SIZE_MAX / 64 ? ds_fft_alloc(off + m) : NULL;
    w->b = w->a ? w->a + off : NULL;
    w->cap = w->a ? m : 0;
    if (!w->cap)
        return ds_error_set(err, DS_ERR_NOMEM, "FFT buffers of %zu points: out of memory", m);
    return DS_OK;
}

int ds_fft_c2c(ds_fft_work *w, size_t n, int sign, fftw_complex *in, fftw_complex *out,
               ds_error *err)
{
    int st = ds_fft_check_length(n, "FFT", err);
    if (st)
        return st;
    for (int i = 0; i < w->count; i++)
        if (w->slot[i].n == n && w->slot[i].sign == sign) {
            fftw_execute_dft(w->slot[i].plan, in, out);
            return DS_OK;
        }
    /* FFTW_ESTIMATE planning leaves in and out untouched. */
    fftw_plan p = ds_fft_plan_c2c(n, in, out, sign);
    if (!p)
        return ds_error_set(err, DS_ERR_NOMEM, "FFT of %zu samples: FFTW cannot plan it", n);
    fftw_execute(p);
    if (w->count < DS_FFT_PLANS_MAX)
        w->slot[w->count++] = (struct ds_fft_slot){n, sign, p};
    else
        ds_fft_destroy(p);
    return DS_OK;
}

int ds_fft_real_forward(ds_fft_work *w, const double *x, size_t n, const char *what,
                        fftw_complex **X, ds_error *err)
{
    *X = NULL;
    int st = ds_fft_check_length(n, what, err);
    if (!st)
        st = ds_fft_work_reserve(w, n, err);
    if (st)
        return st;
    fftw_complex *out = ds_fft_alloc(n);
    if (!out)
        return ds_error_set(err, DS_ERR_NOMEM, "%s of %zu samples: out of memory", what, n);
    for (size_t k = 0; k < n; k++) {
        w->a[k][0] = x[k];
        w->a[k][1] = 0.0;
    }
    st = ds_fft_c2c(w, n, FFTW_FORWARD, w->a, out, err);
    if (st)
        ds_fft_free(out);
    else
        *X = out;
    return st;
}
