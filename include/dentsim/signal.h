/* dentsim/signal.h — signal analysis (docs/model.md §10, §11): amplitude spectra,
 * squared-envelope spectra, the fast kurtogram, statistics and bearing fault
 * lines.
 *
 * Amplitude spectrum.  A record (or each segment) x_k, k = 0..N-1, is
 * multiplied by the periodic Hann window w_k = 1/2 - 1/2 cos(2 pi k/N) and
 * transformed, X_j = sum_k w_k x_k e^{-2 pi i jk/N}.  The single-sided,
 * amplitude-corrected spectrum is A_j = c_j |X_j| / sum_k w_k with c_j = 2
 * for 0 < j < N/2 and 1 at DC and Nyquist, so a sine of amplitude A centred
 * on bin j shows A at bin j.  With segments of length L (Welch), the squared
 * amplitudes of the segments are averaged and the square root taken.
 *
 * Squared-envelope spectrum (Randall & Antoni, MSSP 25 (2011) 485-520).  The
 * analytic signal band-limited to [lo, hi] is z = IFFT(2 X 1_[lo,hi]) (negative
 * frequencies and everything outside the band set to zero); the squared
 * envelope |z|^2 minus its mean is transformed as above: over the whole
 * record, or per Welch segment (z from the segment's own DFT) with the
 * squared amplitudes averaged.
 *
 * Fast kurtogram (Antoni, MSSP 21 (2007) 108-124), 1/3-binary tree with
 * FFT-domain band filtering: a row of B bands (B = 1, 2, 3, 4, 6, 8, ...,
 * 2^K) splits [0, fs/2] into [i fs/(2B), (i+1) fs/(2B)]; each band's complex envelope c (shifted
 * to baseband, sampled at about twice its bandwidth) gives the spectral
 * kurtosis K = <|c|^4>/<|c|^2>^2 - 2 (0 for Gaussian noise, large for
 * repetitive impulses).  The band with the largest K is chosen.
 *
 * Statistics (dentsim/moments.h): kurtosis is the normalised fourth central
 * moment m4/m2^2, 3 for Gaussian noise (not the excess kurtosis), 1.5 for a
 * sine; skewness is m3/m2^{3/2}.
 *
 * FFTW plans are created per analysis (or call); plan creation and destruction are
 * serialised by the library's one planner mutex (dentsim/fftwlock.h; FFTW's planner is not
 * thread-safe, execution is), so all functions here may be called from
 * several threads at once.  FFTW_ESTIMATE planning: results do not depend on
 * timing.
 */
#ifndef DENTSIM_SIGNAL_H
#define DENTSIM_SIGNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "dentsim/bearing.h"
#include "dentsim/config.h"
#include "dentsim/moments.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- amplitude spectrum -------------------------------------------------- */

typedef struct ds_spectrum {
    size_t n_bins;     /* bins j = 0..n_bins-1 at f_j = j df */
    double df;         /* bin spacing, Hz */
    double *amplitude; /* amplitude of a sinusoid at bin j, signal units; owned:
                          released by ds_spectrum_free only (ds_large_alloc) */
} ds_spectrum;

/* Amplitude spectrum of x (n samples at fs Hz) into s (previous contents are
 * not freed).  segment = 0 or >= n: the whole record; otherwise segments of
 * `segment` samples (>= 16) overlapping by `overlap` (fraction in [0, 0.95])
 * are averaged.  On success s owns an array freed by ds_spectrum_free; on
 * failure s is empty. */
int ds_spectrum_amplitude(ds_spectrum *s, const double *x, size_t n, double fs, size_t segment,
                          double overlap, ds_error *err);

/* Release s's array and empty it; NULL or an empty spectrum is a no-op. */
void ds_spectrum_free(ds_spectrum *s);

/* Index of the largest bin with lo_hz <= f <= hi_hz (clipped to the
 * spectrum); returns n_bins if the range holds no bin. */
size_t ds_spectrum_peak(const ds_spectrum *s, double lo_hz, double hi_hz);

/* ---- squared-envelope spectrum ----------------------------------------- */

/* Squared-envelope spectrum of x over the band [lo_hz, hi_hz]
 * (0 <= lo < hi <= fs/2, the band must hold at least one bin) into s, as the
 * header explains.  Ownership as ds_spectrum_amplitude. */
int ds_envelope_spectrum(ds_spectrum *s, const double *x, size_t n, double fs, double lo_hz,
                         double hi_hz, ds_error *err);

/* The envelope |z_k| (x's unit) of the analytic signal of x band-limited to
 * [lo_hz, hi_hz] (as above: whole-record DFT, bins outside the band and
 * negative frequencies zero), k = 0..n-1, into env[n] (caller's array),
 * and the band-limited signal Re z_k into band[n] (may be NULL).  The
 * band is taken circularly: the record's ends meet. */
int ds_band_envelope(double *env, double *band, const double *x, size_t n, double fs,
                     double lo_hz, double hi_hz, ds_error *err);

/* ---- fast kurtogram ------------------------------------------------------ */

#define DS_KURTOGRAM_MAX_LEVEL 12

/* The kurtogram's piece, samples: a record of n > DS_KURTOGRAM_PIECE
 * samples is cut into P = ceil(n / DS_KURTOGRAM_PIECE) pieces of this
 * length, piece p from sample floor(p (n - DS_KURTOGRAM_PIECE) / (P - 1))
 * (the pieces cover the record and overlap by less than a piece between
 * them); each piece is transformed on its own, a band's complex envelope
 * c is taken within it, and K = <|c|^4>/<|c|^2>^2 - 2 is formed from the
 * moments averaged over the pieces.  A shorter record is one piece.
 * Transforms of this length fit a core's cache (1 MiB a complex array);
 * docs/model.md section 10. */
#define DS_KURTOGRAM_PIECE 65536
#define DS_KURTOGRAM_MAX_ROWS (2 * DS_KURTOGRAM_MAX_LEVEL)

typedef struct ds_kurtogram_options {
    int levels;              /* deepest level K, 1..DS_KURTOGRAM_MAX_LEVEL; 0: 6 */
    double min_bandwidth_hz; /* narrower bands are not candidates, Hz; 0: all */
    double min_power_share;  /* bands holding less of the record's power (bin 0
                                left out) are not candidates, 1; 0: all */
} ds_kurtogram_options;

/* The share of a record's power below which a band's impulsiveness is not
 * evidence of anything (dentsim's analysis passes it to the kurtogram, and
 * the diagnosis disregards a given band below it): the CWRU baseline 97's
 * top band (23-24 kHz, above the anti-alias filter, 3e-8 of the power) has
 * SK 1100 on 2 s, and the simulated healthy bearing at 30 dB SNR has its
 * load-zone jerks impulsive (SK 3.3) in a band of 1e-3 of the power;
 * every CWRU fault record's impulsive band holds more than 1e-2. */
#define DS_BAND_MIN_POWER_SHARE 1e-2

/* Rows of the 1/3-binary tree: 1, 2, 3, 4, 6, 8, 12, ... 2^K bands, i.e.
 * Antoni's levels 0, 1, 1.6, 2, 2.6, 3, ... K.  The thirds put band centres
 * on the binary tree's edges (fs/4 is an edge at every binary level). */
typedef struct ds_kurtogram {
    int rows;                              /* rows computed */
    int bands[DS_KURTOGRAM_MAX_ROWS];      /* bands in row r, each fs/(2 bands) wide */
    double level[DS_KURTOGRAM_MAX_ROWS];   /* Antoni's level label of row r */
    size_t offset[DS_KURTOGRAM_MAX_ROWS];  /* row r, band i at kurtosis[offset[r] + i] */
    double *kurtosis;   /* spectral kurtosis; NaN if not a candidate (too
                           narrow or empty); owned */
    double fs;          /* sample rate, Hz */
    int best_row;       /* row of the chosen band */
    int best_index;     /* band index within its row */
    double best_level;  /* its level label (0, 1, 1.6, ...) */
    double best_lo_hz;  /* chosen band, Hz */
    double best_hi_hz;
    double best_kurtosis; /* its spectral kurtosis, 1 */
    double best_power_share; /* its share of the record's power, 1 */
    double power;       /* the record's power, sum of |X_k|^2 over bins 1.. (each
                           piece's DFT, summed over the pieces), (units)^2 */
} ds_kurtogram;

/* Fast kurtogram of x (the mean is removed first), by pieces of
 * DS_KURTOGRAM_PIECE samples when x is longer.  opt may be NULL
 * (defaults).  On success kg owns an array freed by ds_kurtogram_free;
 * the largest K wins, a tie goes to the wider band. */
int ds_kurtogram_compute(ds_kurtogram *kg, const double *x, size_t n, double fs,
                         const ds_kurtogram_options *opt, ds_error *err);
void ds_kurtogram_free(ds_kurtogram *kg);

/* Spectral kurtosis K = <|c|^4>/<|c|^2>^2 - 2 of the complex envelope of x in
 * [lo_hz, hi_hz] (same estimator as the kurtogram, by the same pieces), for a
 * band given by hand. */
int ds_band_kurtosis(const double *x, size_t n, double fs, double lo_hz, double hi_hz,
                     double *kurtosis, ds_error *err);

/* ---- statistics ---------------------------------------------------------- */

/* Statistics of x into s (the ds_stats of dentsim/moments.h, computed by
 * its streaming moments, so a record analysed here and a run's summary
 * agree): n >= 2 finite samples; a constant signal gives kurtosis and
 * skewness 0. */
int ds_stats_compute(ds_stats *s, const double *x, size_t n, ds_error *err);

/* ---- fault lines ---------------------------------------------------------- */

#define DS_FAULT_HARMONICS 3

typedef enum ds_fault_family_id {
    DS_FAULT_FTF = 0, /* cage */
    DS_FAULT_BPFO,    /* outer race */
    DS_FAULT_BPFI,    /* inner race (with shaft-speed sidebands) */
    DS_FAULT_BSF,     /* ball, once per spin */
    DS_FAULT_2BSF,    /* ball, twice per spin (hits both races) */
    DS_FAULT_FAMILIES
} ds_fault_family_id;

typedef struct ds_fault_line {
    double expected_hz; /* where the line should be at the nominal speed, h f, Hz */
    double fitted_hz;   /* at the family's fitted speed factor, h f s, Hz */
    double window_lo_hz; /* search window fitted_hz +- max(tolerance h f, min_bins df), */
    double window_hi_hz; /*   clipped to the spectrum's bins, Hz */
    double hz;          /* frequency of the strongest bin in the window, Hz */
    double amplitude;   /* its envelope-spectrum amplitude, signal units^2 */
    double median;      /* median of the spectrum within +-median_window around it,
                           excluding the tolerance window, signal units^2 */
    double ratio;       /* amplitude / median, 1 (0 if out of the spectrum) */
    bool ambiguous;     /* another component's harmonic lies in the window: the
                           line is reported but counts for no family */
    int shared_family;  /* that family (the first found), -1 if none */
    int shared_order;   /* and its harmonic order, 0 if none */
} ds_fault_line;

typedef struct ds_fault_family {
    double base_hz;                              /* fundamental at the nominal speed, Hz */
    double speed_factor; /* s in [1 - slip, 1 + slip] that best fits the whole
                            harmonic series (largest sum of ln amplitude), 1 */
    ds_fault_line harmonic[DS_FAULT_HARMONICS];  /* h = 1..3 times base_hz */
    bool has_sidebands;  /* BPFI (+- f_shaft), BSF and 2 BSF (+- FTF) */
    double sideband_hz;  /* the modulation frequency of the sidebands, nominal, Hz */
    ds_fault_line lower[DS_FAULT_HARMONICS];     /* h base_hz - sideband_hz */
    ds_fault_line upper[DS_FAULT_HARMONICS];     /* h base_hz + sideband_hz */
    double score;       /* mean over unambiguous harmonics of ln(ratio), 1 */
    double support;     /* largest ratio among unambiguous harmonics 2..3 and
                           sidebands, 1 */
    bool stands_out;    /* unambiguous fundamental ratio >= threshold and
                           support >= support_threshold */
} ds_fault_family;

typedef struct ds_fault_options {
    double tolerance;         /* search window, fraction of the expected frequency; default 0.01 */
    int min_bins;             /* window at least +- this many bins; default 2 */
    double median_window;     /* median window, fraction; default 0.10 */
    double threshold;         /* fundamental ratio that can stand out; default 4 */
    double support_threshold; /* a harmonic or sideband must reach this; default 3 */
    double slip;              /* speed factor searched, +- fraction; 0: default 0.02,
                                 < 0: none (nominal speed) */
} ds_fault_options;

typedef struct ds_fault_report {
    ds_fault_family family[DS_FAULT_FAMILIES];
    double shaft_hz; /* Hz */
    double speed_factor; /* common speed factor, that of the series (within
                            +-slip) with the most prominent fundamental, 1 */
    int strongest;   /* family whose fundamental has the largest ratio */
    int verdict;     /* the family that stands out with the best score, or -1 (none) */
} ds_fault_report;

/* Search the envelope spectrum env for the fault families of f (harmonics
 * 1..3; for BPFI the +-f_shaft sidebands, for BSF and 2 BSF the +-FTF ones).
 * Each family's speed factor s is searched within +-opt->slip (a real
 * bearing slips, and recorded speeds are nominal) for the best fit of its
 * whole harmonic series; the factor of the family with the most prominent
 * fundamental is the common one
 * (r->speed_factor) and each family's own stays within +-0.5 % of it; each
 * line is then the strongest bin within +-max(tolerance h f, min_bins df)
 * of h f s.  A line is ambiguous when a harmonic of another component's
 * family (cage, outer race, inner race, ball = BSF and 2 BSF) lies in its
 * window at the common factor: it is reported, and the family does not
 * count it.  A family stands out when its
 * unambiguous fundamental reaches opt->threshold times the local median
 * *and* an unambiguous harmonic or sideband reaches opt->support_threshold
 * — a single line is not evidence (CWRU records all hold a fixed tone near
 * BPFI).  The verdict is the standing-out family with the best score.  opt
 * may be NULL. */
int ds_fault_lines_find(ds_fault_report *r, const ds_spectrum *env, const ds_frequencies *f,
                        const ds_fault_options *opt, ds_error *err);

/* "ftf", "bpfo", "bpfi", "bsf", "2bsf"; "none" for -1. */
const char *ds_fault_family_key(int id);
/* "cage", "outer race", "inner race", "ball", "ball (2x spin)"; "none" for -1. */
const char *ds_fault_family_label(int id);

/* ---- detection and diagnosis (src/signal/diagnosis.c) --------------------- */

/* Detection answers "is the bearing damaged?", diagnosis "which component?".
 * Detection: a record is impulsive when its kurtosis >= 4.5 (3 for Gaussian
 * noise; 4.25 for the simulated healthy bearing without noise, whose
 * varying compliance is periodic, not impacts) or the spectral kurtosis of
 * its demodulation band >= 2 (0 for Gaussian noise) while that band holds at
 * least DS_BAND_MIN_POWER_SHARE (1 %) of the record's power; strongly impulsive at 5
 * and 5.  damaged: impulsive and a component stands out, or strongly
 * impulsive; healthy: not impulsive (lines without impacts are periodic
 * forcing, not a defect); undetermined: impulsive, no component.  A
 * baseline of the same machine overrides: a record changed from it (RMS
 * x2, kurtosis +1, band SK +2 or the family's line x4) is damaged, an
 * unchanged one (RMS < x1.5, kurtosis < +0.5, SK < +1, line < x2) healthy.
 * Diagnosis: the standing-out component with the best score (outer race
 * BPFO, inner race BPFI, ball BSF or 2 BSF — one component, their shared
 * line counted once —, cage FTF); `undetermined` when damaged or
 * undetermined without one; `none` when healthy.  Confidence
 * 1 - exp(-(score of the diagnosis - best score of another component)),
 * scores in ln(ratio to median). */
typedef enum ds_detection_state {
    DS_DETECT_HEALTHY = 0,
    DS_DETECT_DAMAGED,
    DS_DETECT_UNDETERMINED
} ds_detection_state;

typedef enum ds_component {
    DS_COMPONENT_NONE = 0,
    DS_COMPONENT_OUTER,
    DS_COMPONENT_INNER,
    DS_COMPONENT_BALL,
    DS_COMPONENT_CAGE,
    DS_COMPONENT_UNDETERMINED
} ds_component;

#define DS_DIAGNOSIS_MAX_LINES (2 * 3 * DS_FAULT_HARMONICS)

typedef struct ds_support_line {
    int family;  /* ds_fault_family_id */
    int order;   /* harmonic h, 1..DS_FAULT_HARMONICS */
    int side;    /* 0 the harmonic, -1 lower, +1 upper sideband */
    double hz;   /* where it was found, Hz */
    double ratio; /* to the local median, 1 */
} ds_support_line;

typedef struct ds_diagnosis {
    bool done;               /* fault lines were searched: the rest is filled */
    ds_detection_state state;
    double kurtosis;         /* of the record, 1 (3 for Gaussian) */
    double crest;            /* of the record, 1 */
    double band_kurtosis;    /* spectral kurtosis of the demodulation band, 1 */
    double band_power_fraction; /* share of the record's power in that band, 1 */
    bool impulsive, strongly_impulsive;
    int family;              /* the standing-out family of the diagnosis, -1 none */
    bool have_baseline;
    double baseline_rms_ratio;      /* standard deviation / the baseline's, 1 */
    double baseline_kurtosis_step;  /* kurtosis - the baseline's, 1 */
    double baseline_band_kurtosis_step; /* band SK - the baseline's (same band), 1 */
    double baseline_line_gain;      /* the diagnosed (else strongest) family's
                                       fundamental amplitude / the baseline's, 1 */
    ds_component component;
    double score;            /* the component's mean ln(ratio) over its lines, 1 */
    double confidence;       /* 0..1, see above */
    size_t n_support;
    ds_support_line support[DS_DIAGNOSIS_MAX_LINES]; /* lines >= the support
                                threshold that the diagnosis rests on */
    char reason[256];        /* one sentence, the evidence */
} ds_diagnosis;

/* "healthy", "damaged", "undetermined". */
const char *ds_detection_state_name(ds_detection_state state);
/* "none", "outer race", "inner race", "ball", "cage", "undetermined". */
const char *ds_component_name(ds_component component);

/* ---- whole analysis -------------------------------------------------------- */

typedef struct ds_analysis_options {
    double band_lo_hz;        /* envelope band, Hz; lo = hi = 0: chosen by the kurtogram */
    double band_hi_hz;
    int kurtogram_levels;     /* 0: 6 */
    double min_bandwidth_hz;  /* kurtogram candidates at least this wide, Hz;
                                 0: 3 BPFI + 2 f_shaft when frequencies are known
                                 (the squared envelope of a band B wide holds
                                 only lines below B) */
    double segment_s;         /* Welch segment of both spectra, s; 0: the whole
                                 record (as is a record no longer than it) */
    double overlap;           /* fraction of a segment shared with the next, 0..0.95 */
    double window_s;          /* the kurtogram (or the given band's kurtosis)
                                 looks at this much of the record's start, s;
                                 0: the whole record.  At least segment_s. */
} ds_analysis_options;

/* The defaults: band from the kurtogram of 6 levels, segment, overlap and
 * window from the analysis.* rows of the parameter table (docs/config.md).
 * A NULL ds_analysis_options means these.  A zeroed struct is the
 * whole-record analysis (one DFT of the whole record, memory 60 bytes a
 * sample). */
void ds_analysis_options_default(ds_analysis_options *o);
/* The defaults with the segment, overlap and window of a configuration's
 * analysis.* keys (dentsim/config.h). */
void ds_analysis_options_from_config(ds_analysis_options *o, const ds_analysis_params *p);

typedef struct ds_analysis {
    double fs;                 /* Hz */
    size_t n;                  /* samples analysed */
    ds_stats stats;
    ds_spectrum spectrum;      /* amplitude spectrum; owned */
    ds_spectrum envelope;      /* squared-envelope spectrum; owned */
    double band_lo_hz;         /* envelope band used, Hz */
    double band_hi_hz;
    bool band_from_kurtogram;
    double band_level;         /* kurtogram level of the band (0, 1, 1.6, ...), -1 if given */
    double band_kurtosis;      /* spectral kurtosis of the band, 1 */
    double peak_hz;            /* strongest envelope line above 5 Hz, Hz */
    double peak_amplitude;     /* signal units^2 */
    bool have_faults;          /* frequencies were given: `faults` is filled */
    ds_frequencies freqs;      /* Hz */
    ds_fault_report faults;
    ds_diagnosis diagnosis;    /* filled when have_faults (no baseline) */
} ds_analysis;

/* Statistics, amplitude spectrum, band choice (kurtogram unless opt gives a
 * band), squared-envelope spectrum and, if freqs is not NULL, fault lines,
 * of the record x[n]: the streamed analysis below fed with the whole array.
 * opt may be NULL (defaults).  On success a owns two spectra:
 * ds_analysis_free. */
int ds_analysis_run(ds_analysis *a, const double *x, size_t n, double fs,
                    const ds_frequencies *freqs, const ds_analysis_options *opt, ds_error *err);
/* ds_analysis_run with the statistics of x already known (from the same
 * samples in the same order through dentsim/moments.h, so they are the ones
 * ds_stats_compute would return); NULL or non-finite ones are computed. */
int ds_analysis_run_with_stats(ds_analysis *a, const double *x, size_t n, double fs,
                               const ds_frequencies *freqs, const ds_analysis_options *opt,
                               const ds_stats *stats, ds_error *err);

/* ---- streamed analysis ----------------------------------------------------
 *
 * The same analysis of a record that arrives in pieces, in memory bounded by
 * the window and the segment, not by the record (docs/model.md section 10):
 *  - statistics: streamed moments (dentsim/moments.h);
 *  - the envelope band: the kurtogram of the first window_s of the record
 *    (the whole record if shorter), held until then, by pieces of
 *    DS_KURTOGRAM_PIECE samples; the kurtogram's buffers are freed once
 *    the band is chosen;
 *  - both spectra: Welch averages over segments of L = round(segment_s fs)
 *    samples, hop = floor(L (1 - overlap)) apart (the window's segments are
 *    processed from the held samples once the band is known, later ones as
 *    they fill); each segment's one DFT gives its amplitude spectrum and, by
 *    masking to the band, its squared envelope, whose Hann-windowed DFT is
 *    averaged as |.|^2.  Resolution df = fs/L = 1/T_seg; the last partial
 *    segment is left out of the spectra (not of the statistics);
 *  - a record of at most L samples (or segment_s = 0) is analysed whole,
 *    exactly as ds_analysis_run always did.
 * Memory: 8 bytes a sample of the window while it is held, then in
 * addition about 56 bytes a sample of a segment (large buffers in whole
 * 2 MiB pages, dentsim/alloc.h).  One analyser is used from one
 * thread at a time; several may run at once. */
typedef struct ds_analyzer ds_analyzer;

/* A new analyser for a record at fs Hz into *z (freqs and opt as
 * ds_analysis_run; both are copied).  On failure *z is NULL. */
int ds_analyzer_alloc(ds_analyzer **z, double fs, const ds_frequencies *freqs,
                      const ds_analysis_options *opt, ds_error *err);
/* The next n samples of the record.  A non-finite sample is DS_ERR_INPUT
 * naming its index; an error is sticky (later calls return it). */
int ds_analyzer_add(ds_analyzer *z, const double *x, size_t n, ds_error *err);
/* Samples added so far. */
size_t ds_analyzer_count(const ds_analyzer *z);
/* The record will have about n samples (0: unknown), announced before the
 * first: the window is then held in one buffer of min(n, window) samples
 * instead of one grown by doubling (a record longer than announced still
 * grows it).  Results do not depend on it. */
void ds_analyzer_expect(ds_analyzer *z, size_t n);
/* End of the record: the analysis into a, as ds_analysis_run (a owns its
 * spectra; on failure a is empty).  The analyser can only be freed after. */
int ds_analyzer_finish(ds_analyzer *z, ds_analysis *a, ds_error *err);
/* Free an analyser; NULL is a no-op. */
void ds_analyzer_free(ds_analyzer *z);

void ds_analysis_free(ds_analysis *a);

/* Detection and diagnosis of a (have_faults) into d, as explained above;
 * baseline (may be NULL) is the analysis of a recording of the same machine
 * in good order over the same band and frequencies. */
void ds_diagnose(ds_diagnosis *d, const ds_analysis *a, const ds_analysis *baseline);

/* The analysis as a JSON object text: "stats", "spectrum" {df_hz},
 * "envelope" {band_hz [lo,hi], band_source, level, kurtosis, peak_hz,
 * peak_amplitude, lines {family: {hz, expected_hz, amplitude,
 * ratio_to_median, ambiguous, harmonics [...], sidebands}}}, "frequencies",
 * "detection" {state, evidence}, "diagnosis" {component, confidence,
 * supporting_lines}, "verdict" (the diagnosed family's key, "none") and
 * "verdict_label".  Caller frees with free(); NULL if out of memory. */
char *ds_analysis_to_json(const ds_analysis *a);

/* Write DIR/spectrum.csv and DIR/envelope.csv (header f_hz,amplitude; the
 * envelope up to the band width, above which it holds nothing), each
 * atomically.  DIR must exist. */
int ds_analysis_write_spectra(const ds_analysis *a, const char *dir, ds_error *err);

/* For `run`: analyse x and write DIR/spectrum.csv and DIR/envelope.csv.
 * freqs and opt may be NULL; if `out` is not NULL the analysis is returned
 * there (caller frees with ds_analysis_free), else it is freed. */
int ds_signal_write_spectra(const char *dir, const double *x, size_t n, double fs,
                            const ds_frequencies *freqs, const ds_analysis_options *opt,
                            ds_analysis *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
