/* fft.h — internal: FFTW plans and transforms for src/signal/.
 *
 * FFTW's planner (fftw_plan_*, fftw_destroy_plan) is not thread-safe while
 * fftw_execute and the new-array fftw_execute_dft are.  Every plan in the
 * module is therefore made and destroyed through these wrappers, which hold
 * the library's one planner mutex (dentsim/fftwlock.h, shared with
 * src/contact).  Plans use FFTW_ESTIMATE: planning does not touch the
 * arrays and results do not depend on timing measurements.
 *
 * Cost model (callgrind, FFTW 3.3.10, n = 48 000): planning dominates a
 * single transform.  A first out-of-place complex plan costs ~3 M
 * instructions and executes in ~2.2 M; the real-to-complex plan of the same
 * length costs ~46 M (FFTW's rdft2 search) and an in-place complex one
 * 10-25 M.  Hence every transform here is complex and out-of-place, and one
 * caller (an analysis) keeps its plans in a ds_fft_work so that each length
 * is planned once: fftw_execute_dft lets one plan serve any pair of arrays
 * with the alignment of those it was planned with — all arrays passed below
 * come from ds_fft_alloc (64-byte aligned), which guarantees it.
 */
#ifndef DS_SIGNAL_FFT_H
#define DS_SIGNAL_FFT_H

#include <stddef.h>

#include <fftw3.h>

#include "dentsim/status.h"

/* An array of n complex values for the transforms, from the library's
 * large-buffer allocator (ds_large_alloc, dentsim/alloc.h: 64-byte aligned,
 * from 256 KiB on whole 2 MiB pages advised for transparent huge pages,
 * since each fresh 4 KiB page was a page fault: bench/README.md, "Page
 * faults").  Free with ds_fft_free (not fftw_free); NULL when out of
 * memory. */
fftw_complex *ds_fft_alloc(size_t n);
void ds_fft_free(fftw_complex *p); /* NULL is a no-op */

/* Complex plan of length n, sign FFTW_FORWARD or FFTW_BACKWARD
 * (unnormalised), in != out. NULL on failure. */
fftw_plan ds_fft_plan_c2c(size_t n, fftw_complex *in, fftw_complex *out, int sign);

/* Destroy a plan; NULL is a no-op. */
void ds_fft_destroy(fftw_plan p);

/* Check that an FFT length fits FFTW's int interface (n >= 2); else
 * DS_ERR_INPUT naming `what`. */
int ds_fft_check_length(size_t n, const char *what, ds_error *err);

/* The smallest FFT length >= n (n >= 1) among those FFTW runs fastest with
 * FFTW_ESTIMATE plans, for callers free to choose a length >= n (the
 * kurtogram's zero-padded bands): 2^k up to 2^18, 5 2^k, and 15 2^k above
 * 2^18; consecutive ones differ by at most 1.6x.  Measured (callgrind,
 * FFTW 3.3.10, out-of-place complex, instructions per point): 2^k 30-42 up
 * to 2^18 but 121-123 for 2^19 and 2^20 (the estimate picks a generic
 * buffered radix-512 step); 5 2^k 30-44 up to 655 360; 15 2^k 48-50 at
 * 491 520 and 983 040 (60-61 below 2^18); 3 2^k 37-62; 9 2^k up to 142. */
size_t ds_fft_fast_size(size_t n);

/* ---- a caller's plans and scratch -------------------------------------- */

/* Enough for the deepest kurtogram (DS_KURTOGRAM_MAX_ROWS band lengths, a
 * mix of 2^k and 5 2^k) run in an analysis's work set, its piece's forward
 * plan and the segments' forward and backward plans (kurtogram.c asserts
 * it): a full set re-plans on every call, in the segments' hot path. */
#define DS_FFT_PLANS_MAX 32

/* What one caller (an analysis) keeps for its transforms, used from one
 * thread at a time (the set itself is not locked; only planning and
 * destruction take the planner mutex):
 *  - out-of-place complex plans keyed by (length, sign), made on first use;
 *    invariant: slot[0 .. count-1] hold distinct keys and valid plans.  A
 *    full set still transforms, with a plan made and destroyed for the call;
 *  - two scratch arrays a, b of cap points each (one ds_fft_alloc block, b
 *    64-byte aligned after a), reused
 *    by the steps in turn: fresh pages cost a page fault each, which for the
 *    megabytes of an analysis is as much wall time as the arithmetic. */
typedef struct ds_fft_work {
    int count;
    struct ds_fft_slot {
        size_t n;       /* transform length, samples */
        int sign;       /* FFTW_FORWARD or FFTW_BACKWARD */
        fftw_plan plan; /* owned */
    } slot[DS_FFT_PLANS_MAX];
    fftw_complex *a, *b; /* scratch, cap values each, one block owned through
                            a; contents belong to whichever step is running */
    size_t cap;          /* points in a and in b */
    fftw_complex *piece; /* borrowed (not freed here), or NULL: a third array of
                            piece_cap points (64-byte aligned) that the
                            kurtogram may use for its pieces' DFTs instead of
                            allocating one (kurtogram.c) */
    size_t piece_cap;
} ds_fft_work;

/* An empty work set (no plans, no scratch). */
void ds_fft_work_init(ds_fft_work *w);

/* Destroy every plan, free the scratch and empty w. */
void ds_fft_work_free(ds_fft_work *w);

/* Make w->a and w->b hold at least m points each; their contents are lost
 * if they have to grow.  DS_ERR_NOMEM on failure. */
int ds_fft_work_reserve(ds_fft_work *w, size_t m, ds_error *err);

/* out[k] = sum_j in[j] exp(sign 2 pi i jk/n), k = 0..n-1 (unnormalised), with
 * w's plan for (n, sign), made on first use.  in and out: n values each,
 * from ds_fft_alloc (w->a, w->b or others), distinct; in is preserved.
 * DS_ERR_NOMEM if FFTW cannot plan. */
int ds_fft_c2c(ds_fft_work *w, size_t n, int sign, fftw_complex *in, fftw_complex *out,
               ds_error *err);

/* The DFT X_j = sum_k x_k e^{-2 pi i jk/n} of the real x[n], all n bins
 * (X_{n-j} = conj X_j up to round-off), into a new array *X (ds_fft_free it;
 * NULL on failure).  Uses w->a as input scratch (reserved here); `what`
 * names the caller in error messages. */
int ds_fft_real_forward(ds_fft_work *w, const double *x, size_t n, const char *what,
                        fftw_complex **X, ds_error *err);

#endif
