/* signal_internal.h — internal: the steps of an analysis (src/signal/)
 * that share one forward DFT of a record (or of a segment) and one
 * ds_fft_work (plans and scratch, fft.h).
 *
 * The whole-record analysis transforms its record x once, X = DFT(x) (all n
 * bins), and hands X to the amplitude spectrum (the Hann window is applied in the
 * frequency domain), the kurtogram (bin 0 left out: the DFT of x - mean; a
 * record longer than DS_KURTOGRAM_PIECE is transformed again by pieces) and
 * the envelope (masking).  The kurtogram's window is not transformed whole:
 * kurtogram.c transforms its pieces.  The public functions of dentsim/signal.h are
 * these with a DFT and a work set of their own.  X is only read; the
 * scratch arrays of w belong to the step running and hold nothing between
 * steps. */
#ifndef DS_SIGNAL_INTERNAL_H
#define DS_SIGNAL_INTERNAL_H

#include "dentsim/signal.h"
#include "signal/fft.h"

/* ds_spectrum_amplitude with the caller's work set. */
int ds_spectrum_compute(ds_spectrum *s, ds_fft_work *w, const double *x, size_t n, double fs,
                        size_t segment, double overlap, ds_error *err);

/* Whole-record amplitude spectrum of a record of n samples at fs Hz from its
 * DFT X[n]; ownership as ds_spectrum_amplitude. */
int ds_spectrum_from_dft(ds_spectrum *s, const fftw_complex *X, size_t n, double fs,
                         ds_error *err);

/* Welch accumulator of Hann-windowed power: segments of L samples are added
 * by their bare DFT (the window is applied in the frequency domain,
 * spectrum.c); finish turns the mean power into the amplitude spectrum of
 * dentsim/signal.h and hands its array to s.  Invariant: pow holds L/2 + 1
 * sums of |W_j|^2 over `count` segments. */
typedef struct ds_welch {
    double *pow;  /* summed |W_j|^2, j = 0..L/2; owned */
    size_t L;     /* segment length, samples */
    size_t count; /* segments added */
} ds_welch;
int ds_welch_init(ds_welch *acc, size_t L, ds_error *err);
void ds_welch_add(ds_welch *acc, const fftw_complex *X);
void ds_welch_finish(ds_welch *acc, ds_spectrum *s, double fs);
void ds_welch_free(ds_welch *acc);

/* The envelope band [lo_hz, hi_hz] as bins [*a, *b] of an n-sample record
 * (or segment) at fs; DS_ERR_INPUT if it holds none. */
int ds_envelope_band_bins(size_t n, double fs, double lo_hz, double hi_hz, size_t *a, size_t *b,
                          ds_error *err);

/* The bare DFT of the mean-removed squared envelope of bins [jlo, jhi] of
 * the record (or segment) whose DFT is X[n], into w->b (w->a is used). */
int ds_envelope_dft(ds_fft_work *w, const fftw_complex *X, size_t n, size_t jlo, size_t jhi,
                    ds_error *err);

/* ds_envelope_spectrum of the record whose DFT is X[n]. */
int ds_envelope_from_dft(ds_spectrum *s, ds_fft_work *w, const fftw_complex *X, size_t n,
                         double fs, double lo_hz, double hi_hz, ds_error *err);

/* Scratch points (ds_fft_work_reserve) the kurtogram of an n-sample record
 * uses, so that a caller can reserve once for every step. */
size_t ds_kurtogram_work_length(size_t n);

/* ds_kurtogram_compute of the record x[n] with the caller's work set; X, the
 * DFT of x (or NULL), spares the transform of a record of one piece
 * (n <= DS_KURTOGRAM_PIECE); longer records are transformed piece by piece
 * whatever X. */
int ds_kurtogram_from_record(ds_kurtogram *kg, ds_fft_work *w, const double *x,
                             const fftw_complex *X, size_t n, double fs,
                             const ds_kurtogram_options *opt, ds_error *err);

/* ds_band_kurtosis of x[n] with the caller's work set, X as above. */
int ds_band_kurtosis_from_record(ds_fft_work *w, const double *x, const fftw_complex *X,
                                 size_t n, double fs, double lo_hz, double hi_hz,
                                 double *kurtosis, ds_error *err);

/* ---- steps of an analysis (analysis.c), called by the analyser ---- */

/* The envelope band from the held record x[n] (kurtogram, or the given
 * band's kurtosis) into a->band_* (a->fs set), in the caller's work set
 * (its scratch and piece buffer, fft.h; reserved here if too small). */
int ds_analysis_band(ds_analysis *a, ds_fft_work *w, const double *x, size_t n,
                     const ds_frequencies *freqs, const ds_analysis_options *opt, ds_error *err);

/* The whole-record spectra of x[n] from its one DFT: a->spectrum, the band,
 * a->envelope (a->fs set). */
int ds_analysis_whole(ds_analysis *a, const double *x, size_t n, const ds_frequencies *freqs,
                      const ds_analysis_options *opt, ds_error *err);

/* After the spectra: the strongest envelope line and, if freqs, the fault
 * lines. */
int ds_analysis_lines(ds_analysis *a, const ds_frequencies *freqs, ds_error *err);

#endif
