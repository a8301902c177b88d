/* dentsim/run.h — one simulated case from configuration to output directory.
 *
 * ds_run_case builds the model of a configuration, integrates it (sim.h) and
 * streams the outputs into a directory:
 *   signal.csv   t,x,y,ax,ay[,px,py,sensor]   (s, m, m/s^2), one row a sample
 *   forces.csv   t,Q0..Q{Z-1}                 (N), when output.forces = on
 *   summary.json the resolved configuration (SI), stiffness, characteristic
 *                frequencies, statistics of every acceleration channel,
 *                "continuous": peak_<channel> and max_ball_force of the
 *                continuous model (between the samples),
 *                integrator counters, samples, sample_rate, wall_seconds,
 *                and the envelope analysis of the output.channel signal
 *   spectrum.csv, envelope.csv  amplitude and squared-envelope spectra of
 *                the channel (f_hz, amplitude)
 *   signal.mat   t, x, y, ax, ay (...), fs and the parameters, when output.mat = on
 *   waveform, spectrum, envelope, force .png (.svg, or both, as
 *                output.plot_format says) when output.plots = on,
 *                with passage.csv (t_s, Q_N: the force figure's data)
 * Every file is written under a temporary name and renamed when complete;
 * summary.json comes last, so its presence marks a complete run, and its
 * wall_seconds covers every other output but signal.h5's attributes and
 * close (signal.h5's summary_json is the same text, built once).  On failure nothing of the run is
 * left behind: temporary files are removed, files already renamed are
 * removed again, and a directory the run created is removed.  Rows are
 * written as they
 * are computed, statistics and the envelope analysis are streamed
 * (ds_analyzer, dentsim/signal.h: bounded by analysis.kurtogram_window and
 * analysis.segment); the memory that grows with the duration is the
 * analysed channel only with output.plots = on (8 bytes a sample, for the
 * waveform figure) and every column only with output.mat = on (the MAT
 * writer needs them whole).
 */
#ifndef DENTSIM_RUN_H
#define DENTSIM_RUN_H

#include <stdbool.h>

#include "dentsim/bearing.h"
#include "dentsim/config.h"
#include "dentsim/moments.h"
#include "dentsim/model.h"
#include "dentsim/sim.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_run_options {
    const char *outdir;   /* directory to write; NULL: compute only, write nothing */
    bool force;           /* replace an existing run in outdir */
    bool write_signal;    /* write signal.csv (and forces.csv if configured) */
    ds_progress_fn progress; /* may be NULL */
    void *progress_ctx;
    const char *stepper;  /* GSL stepper name, NULL: default */
    const ds_stop_flag *stop; /* may be NULL */
    /* May be NULL: sees every recorded sample k at t = t_settle + k/f_s as
     * the outputs do (after decimation and noise), q_ball = NULL; a
     * non-zero return stops the run with that status. */
    ds_sample_fn observe;
    void *observe_ctx;
    /* May be NULL: sees every forces.csv row (the ball forces at the output
     * instants, out = Q_0..Q_{Z-1} in N) whether or not output.forces is on;
     * a non-zero return stops the run with that status. */
    ds_sample_fn observe_forces;
    void *observe_forces_ctx;
    /* May be NULL: receives summary.json's text (malloc'd; the caller frees
     * it), also when outdir is NULL and nothing is written. */
    char **summary_text;
    /* May be NULL: the dents' envelope tables come from (and go into) this
     * cache, shared with other runs (a sweep's); it must outlive the call. */
    ds_envelope_cache *envelope_cache;
} ds_run_options;

typedef struct ds_run_result {
    int n_outputs;
    const char *output_names[DS_MAX_OUTPUTS];
    const char *output_units[DS_MAX_OUTPUTS]; /* "m", "m/s^2" */
    ds_stats stats[DS_MAX_OUTPUTS]; /* per output column */
    int channel_column;             /* column of output.channel (analysed, printed) */
    ds_sim_stats integrator;
    ds_frequencies frequencies;
    double stiffness;               /* K, N/m^1.5 */
    double max_ball_force;          /* largest Q_j of the record where the run evaluates
                                     * them: every step end (the steps land on the
                                     * envelope's corners), the output instants when
                                     * forces are written, the force figure's passage, N */
    /* The continuous model between the samples: the largest |column| and
     * Q_j over the record's integration samples and step ends (the steps
     * land on the envelope's slope jumps, where the peaks are). */
    double continuous_peak[DS_MAX_OUTPUTS]; /* per output column, its unit */
    double continuous_max_ball_force;       /* N */
    double fault_hz;                /* the first dent's fault frequency (BPFO outer or
                                       healthy, BPFI inner), Hz */
    double fault_amplitude;         /* squared-envelope line there, (channel unit)^2 */
    double envelope_band[2];        /* band of the envelope analysis, Hz */
    double wall_seconds;            /* whole run, s */
    double internal_rate;           /* rate integrated at, Hz (= sample_rate: no
                                       decimation; else decimated through soxr) */
} ds_run_result;

/* Defaults: write everything, no progress bar. */
void ds_run_options_default(ds_run_options *o);

/* Run cfg.  Returns DS_ERR_INPUT if outdir holds a run and !force (nothing
 * touched), DS_ERR_NUMERIC on integration failure, DS_ERR_IO on write failure. */
int ds_run_case(const ds_config *cfg, const ds_run_options *o, ds_run_result *res,
                ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
