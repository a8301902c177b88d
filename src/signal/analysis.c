/* analysis.c — the steps of the analysis of one record (dentsim/signal.h)
 * that the streamed analyser (analyzer.c) calls: the band choice from a
 * held stretch of record (kurtogram or given band), the whole-record
 * spectra from one DFT, and what follows the spectra (strongest line, fault
 * lines).  ds_analysis_run is the analyser fed with one array. */
#include "signal/signal_internal.h"

#include <math.h>
#include <string.h>

#include "dentsim/params.h"

/* Lowest envelope frequency searched for the strongest line, Hz: below it
 * lie the record-length and speed-fluctuation components. */
#define DS_ENVELOPE_PEAK_MIN_HZ 5.0

void ds_analysis_free(ds_analysis *a)
{
    if (!a)
        return;
    ds_spectrum_free(&a->spectrum);
    ds_spectrum_free(&a->envelope);
}

void ds_analysis_options_from_config(ds_analysis_options *o, const ds_analysis_params *p)
{
    memset(o, 0, sizeof *o);
    o->segment_s = p->segment;
    o->overlap = p->overlap;
    o->window_s = p->kurtogram_window;
}

void ds_analysis_options_default(ds_analysis_options *o)
{
    ds_config cfg; /* the parameter table is the one place of the defaults */
    ds_config_default(&cfg);
    ds_analysis_options_from_config(o, &cfg.analysis);
}

/* The narrowest band worth choosing: the squared envelope of a band B wide
 * holds lines only below B, so it must pass 3 BPFI and the sidebands. */
static double min_bandwidth(const ds_analysis_options *opt, const ds_frequencies *f)
{
    if (opt && opt->min_bandwidth_hz > 0.0)
        return opt->min_bandwidth_hz;
    if (!f)
        return 0.0;
    double top = fmax(f->bpfi_hz, fmax(f->bpfo_hz, 2.0 * f->bsf_hz));
    return DS_FAULT_HARMONICS * top + 2.0 * f->shaft_hz;
}

/* The band of x[n] (X its DFT or NULL: kurtogram.c transforms it by pieces). */
static int choose_band(ds_analysis *a, ds_fft_work *w, const double *x, const fftw_complex *X,
                       size_t n, const ds_frequencies *f, const ds_analysis_options *opt,
                       ds_error *err)
{
    if (opt && (opt->band_lo_hz > 0.0 || opt->band_hi_hz > 0.0)) {
        a->band_lo_hz = opt->band_lo_hz;
        a->band_hi_hz = opt->band_hi_hz;
        a->band_level = -1.0;
        return ds_band_kurtosis_from_record(w, x, X, n, a->fs, a->band_lo_hz, a->band_hi_hz,
                                            &a->band_kurtosis, err);
    }
    ds_kurtogram_options ko = {opt ? opt->kurtogram_levels : 0, min_bandwidth(opt, f),
                             DS_BAND_MIN_POWER_SHARE};
    ds_kurtogram kg;
    int st = ds_kurtogram_from_record(&kg, w, x, X, n, a->fs, &ko, err);
    if (st)
        return st;
    a->band_from_kurtogram = true;
    a->band_lo_hz = kg.best_lo_hz;
    a->band_hi_hz = kg.best_hi_hz;
    a->band_level = kg.best_level;
    a->band_kurtosis = kg.best_kurtosis;
    ds_kurtogram_free(&kg);
    return DS_OK;
}

/* The DFT of x[n] and a work set reserved for every step on it (n points,
 * or the kurtogram's buffer of a one-piece record if longer).  On failure both are released. */
static int record_dft(ds_fft_work *w, const double *x, size_t n, fftw_complex **X,
                      ds_error *err)
{
    ds_fft_work_init(w);
    size_t need = ds_kurtogram_work_length(n);
    *X = NULL;
    int st = ds_fft_work_reserve(w, need > n ? need : n, err);
    if (!st)
        st = ds_fft_real_forward(w, x, n, "analysis", X, err);
    if (st)
        ds_fft_work_free(w);
    return st;
}

int ds_analysis_band(ds_analysis *a, ds_fft_work *w, const double *x, size_t n,
                     const ds_frequencies *freqs, const ds_analysis_options *opt, ds_error *err)
{
    /* no DFT of the whole window: the kurtogram works by pieces */
    return choose_band(a, w, x, NULL, n, freqs, opt, err);
}

int ds_analysis_whole(ds_analysis *a, const double *x, size_t n, const ds_frequencies *freqs,
                      const ds_analysis_options *opt, ds_error *err)
{
    ds_fft_work w;
    fftw_complex *X;
    int st = record_dft(&w, x, n, &X, err);
    if (st)
        return st;
    st = ds_spectrum_from_dft(&a->spectrum, X, n, a->fs, err);
    if (!st)
        st = choose_band(a, &w, x, X, n, freqs, opt, err);
    if (!st)
        st = ds_envelope_from_dft(&a->envelope, &w, X, n, a->fs, a->band_lo_hz, a->band_hi_hz,
                                  err);
    ds_fft_free(X);
    ds_fft_work_free(&w);
    return st;
}

int ds_analysis_lines(ds_analysis *a, const ds_frequencies *freqs, ds_error *err)
{
    size_t j = ds_spectrum_peak(&a->envelope, DS_ENVELOPE_PEAK_MIN_HZ, a->fs / 2.0);
    if (j < a->envelope.n_bins) {
        a->peak_hz = (double)j * a->envelope.df;
        a->peak_amplitude = a->envelope.amplitude[j];
    }
    if (!freqs)
        return DS_OK;
    a->freqs = *freqs;
    a->have_faults = true;
    int st = ds_fault_lines_find(&a->faults, &a->envelope, freqs, NULL, err);
    if (!st)
        ds_diagnose(&a->diagnosis, a, NULL);
    return st;
}

int ds_analysis_run_with_stats(ds_analysis *a, const double *x, size_t n, double fs,
                               const ds_frequencies *freqs, const ds_analysis_options *opt,
                               const ds_stats *stats, ds_error *err)
{
    memset(a, 0, sizeof *a);
    ds_analyzer *z;
    int st = ds_analyzer_alloc(&z, fs, freqs, opt, err);
    if (!st) {
        ds_analyzer_expect(z, n);
        st = ds_analyzer_add(z, x, n, err);
    }
    if (!st)
        st = ds_analyzer_finish(z, a, err);
    ds_analyzer_free(z);
    /* the caller's statistics of the same samples, if finite (a record
     * with a non-finite sample was refused above) */
    if (!st && stats && isfinite(stats->mean) && isfinite(stats->rms) && isfinite(stats->peak))
        a->stats = *stats;
    return st;
}

int ds_analysis_run(ds_analysis *a, const double *x, size_t n, double fs,
                    const ds_frequencies *freqs, const ds_analysis_options *opt, ds_error *err)
{
    return ds_analysis_run_with_stats(a, x, n, fs, freqs, opt, NULL, err);
}
