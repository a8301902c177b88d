/* run_internal.h — pieces of ds_run_case shared by its files (internal). */
#ifndef DS_RUN_INTERNAL_H
#define DS_RUN_INTERNAL_H

#include <stdio.h>

#include <stdbool.h>
#include <stddef.h>

#include <gsl/gsl_rng.h>
#include <soxr.h>

#include "dentsim/outfile.h"
#include "dentsim/csv.h"
#include "dentsim/h5file.h"
#include "dentsim/run.h"
#include "dentsim/vec.h"
#include "dentsim/signal.h"


/* --- decimation (run_decimate.c) ------------------------------------- */

#define DS_DECIM_LEAD 160        /* output frames simulated before and after the
                                    record and dropped (soxr VHQ response: +-134) */
#define DS_DECIM_AUTO_FACTOR 8.0 /* automatic internal rate >= this x the highest
                                    frequency of the continuous signal: measured on the
                                    default case, 4 leaves a beat line at 24 Hz in the
                                    envelope spectrum 34x its local median (docs/model.md
                                    section 9) */

/* Receives output frame k (0-based within the record) of every column. */
typedef int (*ds_decim_fn)(void *ctx, long k, const double *frame);

/* Streamed low-pass resampler of `channels` interleaved columns, constant
 * memory.  Invariant: frames delivered so far = delivered; the first `skip`
 * output frames are dropped, at most `count` are delivered. */
typedef struct ds_decim {
    soxr_t soxr;          /* owned */
    int channels;
    size_t chunk;         /* input frames per soxr call */
    size_t out_cap;       /* output frames the buffer holds */
    double *in, *out;     /* interleaved buffers, column units; owned */
    size_t n_in;          /* input frames buffered */
    double cell[3][DS_MAX_OUTPUTS]; /* the last three cell means pushed, oldest first */
    long pushed;          /* cell means pushed so far */
    long skip;            /* output frames still to drop */
    long remaining;       /* output frames still to deliver */
    long delivered;
    ds_decim_fn emit;
    void *ctx;
} ds_decim;

/* Create a resampler from in_rate to out_rate (Hz).  On failure d is empty. */
int ds_decim_init(ds_decim *d, double in_rate, double out_rate, int channels, long skip,
                  long count, ds_decim_fn emit, void *ctx, ds_error *err);
/* Feed one input frame: the cell means of every column over one internal
 * sample interval (ds_sim_request.cell_average); the point values are
 * reconstructed to O(h^4) before the low-pass, so frames reach soxr one
 * push late; may deliver output frames. */
int ds_decim_push(ds_decim *d, const double *frame);
/* End of input: flush; DS_ERR_NUMERIC if fewer than count frames came out. */
int ds_decim_finish(ds_decim *d, ds_error *err);
/* Release; an empty (memset) d is a no-op. */
void ds_decim_free(ds_decim *d);

/* Highest undamped natural frequency of the model linearised about its
 * static stiffness k_xx (k_yy bounded by k_xx), Hz. */
double ds_run_highest_frequency(const ds_model *m);
/* Highest frequency the continuous signal carries, Hz: the larger of the
 * highest natural frequency and the defects' slope-jump content v_d/w_min
 * (a ball crossing the narrowest feature w_min at surface speed v_d). */
double ds_run_content_frequency(const ds_model *m);
/* Rate the run integrates at, Hz: an integer multiple M >= 1 of the output
 * rate, the smallest >= simulation.internal_rate, or when that is 0 >=
 * DS_DECIM_AUTO_FACTOR x ds_run_content_frequency (every model). */
double ds_run_internal_rate(const ds_model *m, const ds_simulation_params *sim);

/* --- measurement noise (run_noise.c) --------------------------------- */

#define DS_NOISE_CALIBRATION 0.1 /* s of record whose RMS sets the noise level */

typedef int (*ds_noise_fn)(void *ctx, long k, double t, const double *frame);

/* Adds Normal(0, sigma_i^2) to every m/s^2 column i, sigma_i = RMS_i
 * 10^(-SNR/20), RMS_i of the first DS_NOISE_CALIBRATION s (held back). */
typedef struct ds_noise {
    gsl_rng *rng;         /* owned */
    int channels;
    bool noisy[DS_MAX_OUTPUTS];
    double gain;          /* 10^(-SNR/20), 1 */
    double sigma[DS_MAX_OUTPUTS]; /* column unit */
    size_t hold, n_held;  /* frames to hold for the RMS, held so far */
    double *buf;          /* held frames [t, columns...]; owned */
    bool calibrated;
    ds_noise_fn emit;
    void *ctx;
} ds_noise;

int ds_noise_init(ds_noise *nz, const ds_model_type *type, double snr_db, double fs,
                  unsigned long seed, ds_noise_fn emit, void *ctx, ds_error *err);
int ds_noise_push(ds_noise *nz, long k, double t, const double *frame);
/* End of the record: releases held frames if the record was short. */
int ds_noise_finish(ds_noise *nz);
void ds_noise_free(ds_noise *nz);


/* --- signal.h5 (run_h5.c) ------------------------------------------- */

/* The run's HDF5 file while it is written: a row set per column (t first)
 * and the forces'.  An all-zero (memset) value is "not written". */
/* Samples a column of signal.h5 gathers before it is appended: a call per
 * block, not per sample and column (that cost 16 M instructions a recorded
 * second at 48 kHz).  One chunk of a column (DS_H5_CHUNK_BYTES of doubles):
 * a full block is encoded from here as it is, with no copy into a row
 * set's buffer (which is then only made for the last, partial chunk). */
#define DS_RUN_H5_BLOCK (DS_H5_CHUNK_BYTES / sizeof(double))

typedef struct ds_run_h5 {
    ds_h5file *file;                    /* owned; NULL: not written */
    int n_cols;                         /* output columns of the model */
    ds_h5rows *col[DS_MAX_OUTPUTS + 1]; /* t, then each column; owned by file */
    ds_h5rows *forces;                  /* n x Z, NULL without output.forces */
    double *block;                      /* owned (ds_large_alloc):
                                           (n_cols + 1) x DS_RUN_H5_BLOCK,
                                           column c's pending samples at
                                           block + c * DS_RUN_H5_BLOCK (t: s,
                                           columns: their units) */
    size_t pending;                     /* samples in block */
} ds_run_h5;

/* Create DIR/signal.h5 (temporary name) with its empty columns. */
int ds_run_h5_open(ds_run_h5 *h, const char *dir, const ds_model *m, int balls, bool forces,
                   ds_error *err);
/* Append output sample (t s, out[] column units) / one row of ball forces (N). */
int ds_run_h5_sample(ds_run_h5 *h, double t, const double *out, ds_error *err);
int ds_run_h5_forces(ds_run_h5 *h, const double *qb, ds_error *err);
struct ds_run_summary;
/* Close the columns, write units, the configuration and the summary (the
 * run's, built once: its tree and texts) as attributes, rename into place. */
int ds_run_h5_finish(ds_run_h5 *h, const ds_model *m, const ds_config *cfg,
                     const struct ds_run_summary *sum, ds_error *err);
/* Remove the unfinished file; a no-op on an all-zero h. */
void ds_run_h5_abort(ds_run_h5 *h);

typedef struct ds_run_sink {
    ds_model *model;        /* owned */
    ds_error *err;          /* the run's error record (may be NULL): the sample
                               callbacks, which return a bare status, name the
                               file and errno here */
    int n_outputs, balls;
    ds_outfile signal;      /* signal.csv, open while streaming */
    ds_outfile forces;      /* forces.csv */
    ds_outfile summary;     /* summary.json */
    ds_run_h5 h5;           /* signal.h5 (output.format hdf5, both) */
    const char *write_path; /* the streamed file whose write failed, NULL if none */
    int write_errno;        /* its errno */
    ds_moments moments[DS_MAX_OUTPUTS];
    double max_ball_force;  /* largest Q_j of the record where evaluated (every step
                               end; the output instants with forces.csv; the
                               passage of the force figure), N */
    bool forces_rows;       /* the output instants need the ball forces */
    bool pass_forces;       /* the force figure's passage needs them at every sample */
    /* The continuous model over the record [rec_t0, rec_t1] (s): integration
     * samples and step ends (run_case.c, run_step_end). */
    double rec_t0, rec_t1;
    double cont_peak[DS_MAX_OUTPUTS]; /* max |column|, column unit */
    double cont_max_force;  /* largest Q_j, N */
    /* products (run_products.c) */
    int channel_col;        /* output column analysed */
    ds_analyzer *analyzer;  /* streamed analysis of that column; owned */
    bool keep_channel;      /* output.plots: the waveform figure needs the column */
    ds_vec channel;         /* that column when kept, m/s^2 */
    bool keep_all;          /* output.mat: keep t and every column */
    ds_vec all[DS_MAX_OUTPUTS + 1];
    int pass_ball;          /* ball whose force is plotted through a passage, -1: none */
    double pass_time, pass_half; /* centre and half-width of that passage, s */
    ds_vec pass_t, pass_q;  /* s, N */
    ds_analysis analysis;
    bool have_analysis;
    /* stream between the integrator and the outputs (run_case.c) */
    int rate_factor;        /* M = internal rate / output rate; 1: no decimation */
    long lead;              /* output frames simulated before the record (dropped) */
    long count;             /* output frames in the record */
    double t_settle, fs;    /* record start (s) and output rate (Hz) */
    bool decimate, noisy;
    ds_sample_fn observe;   /* ds_run_options.observe, may be NULL */
    void *observe_ctx;
    ds_sample_fn observe_forces; /* ds_run_options.observe_forces, may be NULL */
    void *observe_forces_ctx;
    ds_decim decim;
    ds_noise noise;
} ds_run_sink;

int ds_run_products_init(ds_run_sink *s, const ds_config *cfg, ds_error *err);
/* One output sample of every column (channel, MAT columns). */
int ds_run_products_sample(ds_run_sink *s, double t, const double *out);
/* Ball forces at time t (N): the force plot's passage.  Called for every
 * integration sample and every step end inside a zone, in time order (a
 * repeated time is dropped), so the plot resolves the corners the steps
 * land on. */
int ds_run_products_force(ds_run_sink *s, double t, const double *qb);
/* End of the channel's streamed analysis; fills res->fault_*. */
int ds_run_products_analyse(ds_run_sink *s, const ds_config *cfg, ds_run_result *res,
                            ds_error *err);
/* spectrum.csv, envelope.csv, signal.mat, plots into dir. */
int ds_run_products_write(const ds_run_sink *s, const char *dir, const ds_config *cfg,
                          const ds_run_result *res, ds_error *err);
void ds_run_products_free(ds_run_sink *s);


/* summary.json of a run (see run.h), built once: its tree, whose "config"
 * object is the configuration's JSON (config_json's text parsed), and the
 * text printed from it.  All owned; all NULL after ds_run_summary_free. */
typedef struct ds_run_summary {
    struct cJSON *root;  /* the summary's tree */
    char *config_json;   /* ds_config_to_json's text */
    char *text;          /* the tree printed: summary.json's bytes */
} ds_run_summary;

/* Build s from the run's configuration, result and analysis (a may be
 * NULL); res->wall_seconds is taken as it stands. */
int ds_run_summary_make(ds_run_summary *s, const ds_config *cfg, const ds_run_result *res,
                        const ds_analysis *a, ds_error *err);
void ds_run_summary_free(ds_run_summary *s);
/* DIR/summary.json holding text, into the temporary file f, left open: the
 * caller commits it after every other output. */
int ds_run_write_summary(ds_outfile *f, const char *dir, const char *text, ds_error *err);

/* The run directory, all new or all old (run_dir.c): begin checks the
 * target (a directory holding only a run's files, replaced only with
 * force), removes stale siblings of dead runs and makes the work directory
 * the run writes into; commit fsyncs and swaps it in; abort removes it. */
typedef struct ds_run_dir {
    char target[1024]; /* the directory asked for */
    char work[1400];   /* .BASE.tmp.PID beside it; "" once committed or aborted */
    char old[1400];    /* .BASE.old.PID: the old run while it steps aside */
    char work_name[1400]; /* the work directory's name, kept for messages */
    bool exists;       /* target existed */
} ds_run_dir;
int ds_run_dir_begin(ds_run_dir *d, const char *target, bool force, ds_error *err);
int ds_run_dir_commit(ds_run_dir *d, ds_error *err);
void ds_run_dir_abort(ds_run_dir *d);

#endif
