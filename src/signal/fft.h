/* fft.h — internal: FFTW plan creation for src/signal/.
 *
 * FFTW's planner (fftw_plan_*, fftw_destroy_plan) is not thread-safe while
 * fftw_execute is.  Every plan in the library is therefore made and
 * destroyed through these wrappers, which hold one process-wide mutex
 * (src/signal/fft.c, the only mutable shared state of the signal module).
 * Plans use FFTW_ESTIMATE: planning does not touch the arrays and results do
 * not depend on timing measurements.
 */
#ifndef DS_SIGNAL_FFT_H
#define DS_SIGNAL_FFT_H

#include <stddef.h>

#include <fftw3.h>

#include "dentsim/status.h"

/* Real-to-complex forward plan of length n: in[n] -> out[n/2+1].
 * NULL on failure. */
fftw_plan ds_fft_plan_r2c(size_t n, double *in, fftw_complex *out);

/* Complex plan of length n, sign FFTW_FORWARD or FFTW_BACKWARD (unnormalised). */
fftw_plan ds_fft_plan_c2c(size_t n, fftw_complex *in, fftw_complex *out, int sign);

/* Destroy a plan; NULL is a no-op. */
void ds_fft_destroy(fftw_plan p);

/* Check that an FFT length fits FFTW's int interface (n >= 2); else
 * DS_ERR_INPUT naming `what`. */
int ds_fft_check_length(size_t n, const char *what, ds_error *err);

/* Smallest m >= n whose only prime factors are 2, 3, 5 and 7 (fast in FFTW). */
size_t ds_fft_good_size(size_t n);

/* Forward transform of the real x[n] into a new array of n/2+1 bins
 * (fftw_free it).  NULL with err filled on failure. */
fftw_complex *ds_fft_real_forward(const double *x, size_t n, ds_error *err);

#endif
