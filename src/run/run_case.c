/* run_case.c — one case: model, integration, streamed outputs (see dentsim/run.h). */
#include "dentsim/names.h"
#include "dentsim/run.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "dentsim/contact.h"
#include "dentsim/outfile.h"
#include "run_internal.h"

void ds_run_options_default(ds_run_options *o)
{
    memset(o, 0, sizeof *o);
    o->write_signal = true;
}

static double run_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A streamed write failed: keep the file and errno for the message. */
static int run_write_failed(ds_run_sink *s, const char *path)
{
    if (!s->write_path) {
        s->write_path = path;
        s->write_errno = errno ? errno : EIO;
    }
    return DS_ERR_IO;
}

/* One output frame k at time t: statistics, signal.csv, analysed channel. */
static int run_output(void *ctx, long k, double t, const double *out)
{
    ds_run_sink *s = ctx;
    for (int i = 0; i < s->n_outputs; i++)
        ds_moments_add(&s->moments[i], out[i]);
    if (s->signal.fp && ds_csv_row(s->signal.fp, t, out, s->n_outputs) < 0)
        return run_write_failed(s, s->signal.path);
    if (s->h5.file) {
        int st = ds_run_h5_sample(&s->h5, t, out, s->err);
        if (st)
            return st;
    }
    if (s->observe) {
        int st = s->observe(s->observe_ctx, k, t, out, NULL);
        if (st)
            return st;
    }
    return ds_run_products_sample(s, t, out);
}

/* The continuous model's extremes at a time t of the record (s). */
static void run_continuous(ds_run_sink *s, double t, const double *out, const double *qb)
{
    if (t < s->rec_t0 || t > s->rec_t1)
        return;
    for (int i = 0; i < s->n_outputs; i++)
        if (fabs(out[i]) > s->cont_peak[i])
            s->cont_peak[i] = fabs(out[i]);
    for (int j = 0; qb && j < s->balls; j++)
        if (qb[j] > s->cont_max_force)
            s->cont_max_force = qb[j];
}

/* The largest ball force of the record so far (N). */
static void run_max_force(ds_run_sink *s, const double *qb)
{
    for (int j = 0; j < s->balls; j++)
        if (qb[j] > s->max_ball_force)
            s->max_ball_force = qb[j];
}

/* The end of an integration step (with its ball forces: point_forces), or
 * an integration sample instant: between the output samples. */
static int run_point(void *ctx, double t, const double *out, const double *qb)
{
    ds_run_sink *s = ctx;
    run_continuous(s, t, out, qb);
    if (!qb || t < s->rec_t0 || t > s->rec_t1)
        return DS_OK;
    run_max_force(s, qb);
    return ds_run_products_force(s, t, qb);
}

/* Whether integration sample k at t needs the ball forces: the output
 * instants of the record when they are written (forces.csv, signal.h5's
 * forces, observe_forces) and the force figure's passage; elsewhere the
 * run does not pay for them (the step ends give the largest). */
static bool run_forces_at(void *ctx, long k, double t)
{
    const ds_run_sink *s = ctx;
    if (s->pass_forces && fabs(t - s->pass_time) <= s->pass_half)
        return true;
    if (!s->forces_rows)
        return false;
    if (!s->decimate)
        return true;
    long rel = k - s->lead * s->rate_factor;
    return rel >= 0 && rel < s->count * s->rate_factor && rel % s->rate_factor == 0;
}

/* Ball forces at time t: the largest, the passage plot, and forces.csv when
 * t is an output instant (row_t; NAN: not one); qb NULL: not evaluated. */
static int run_forces(ds_run_sink *s, double t, double row_t, const double *qb)
{
    if (!qb)
        return DS_OK;
    run_max_force(s, qb);
    if (!isnan(row_t) && s->forces.fp && ds_csv_row(s->forces.fp, row_t, qb, s->balls) < 0)
        return run_write_failed(s, s->forces.path);
    if (!isnan(row_t) && s->h5.file) {
        int st = ds_run_h5_forces(&s->h5, qb, s->err);
        if (st)
            return st;
    }
    if (!isnan(row_t) && s->observe_forces) {
        long k = lround((row_t - s->t_settle) * s->fs);
        int st = s->observe_forces(s->observe_forces_ctx, k, row_t, qb, NULL);
        if (st)
            return st;
    }
    if (ds_run_products_force(s, t, qb) != DS_OK)
        return ds_error_set(s->err, DS_ERR_NOMEM, "out of memory for the force figure at "
                            "t = %.9g s", t);
    return DS_OK;
}

/* Output frame k, after decimation, before noise. */
static int run_frame(void *ctx, long k, double t, const double *out)
{
    ds_run_sink *s = ctx;
    return s->noisy ? ds_noise_push(&s->noise, k, t, out) : run_output(s, k, t, out);
}

static int run_decimated(void *ctx, long k, const double *frame)
{
    ds_run_sink *s = ctx;
    return run_frame(s, k, s->t_settle + (double)k / s->fs, frame);
}

/* One integration sample k at time t.  Without decimation it is output
 * sample k itself (forces and outputs at the same instant, as always); with
 * decimation by M, the outputs go through the resampler and the forces are
 * taken as they are (not filtered) at the internal rate, written to
 * forces.csv at the output instants (every M-th sample). */
static int run_sample(void *ctx, long k, double t, const double *out, const double *qb)
{
    ds_run_sink *s = ctx;
    if (!s->decimate) {
        run_continuous(s, t, out, qb); /* point samples: the model itself */
        int st = run_forces(s, t, t, qb);
        return st ? st : run_frame(s, k, t, out);
    }
    long rel = k - s->lead * s->rate_factor, end = s->count * s->rate_factor;
    if (rel >= 0 && rel < end) {
        long m = rel / s->rate_factor;
        double row_t = rel % s->rate_factor == 0 ? s->t_settle + (double)m / s->fs : NAN;
        int st = run_forces(s, t, row_t, qb);
        if (st)
            return st;
    }
    return ds_decim_push(&s->decim, out);
}

static int run_open(ds_run_sink *s, const ds_config *cfg, const ds_run_options *o, ds_error *err)
{
    if (cfg->output.format != DS_FORMAT_CSV) {
        int st = ds_run_h5_open(&s->h5, o->outdir, s->model, s->balls, cfg->output.forces, err);
        if (st || cfg->output.format == DS_FORMAT_HDF5)
            return st;
    }
    char p[1500];
    snprintf(p, sizeof p, "%s/signal.csv", o->outdir);
    int st = ds_outfile_open(&s->signal, p, err);
    if (st)
        return st;
    /* the header names each column with its unit: t_s,x_m,...,ax_m_per_s2 */
    const ds_model_type *mt = ds_model_get_type(s->model);
    char name[64];
    fputs("t_s", s->signal.fp);
    for (int i = 0; i < s->n_outputs; i++)
        fprintf(s->signal.fp, ",%s",
                ds_names_with_unit(name, sizeof name, mt->output_names[i], mt->output_units[i]));
    fputc('\n', s->signal.fp);
    if (!cfg->output.forces)
        return DS_OK;
    snprintf(p, sizeof p, "%s/forces.csv", o->outdir);
    st = ds_outfile_open(&s->forces, p, err);
    if (st)
        return st;
    fputs("t_s", s->forces.fp);
    for (int j = 0; j < s->balls; j++)
        fprintf(s->forces.fp, ",Q%d_N", j);
    fputc('\n', s->forces.fp);
    return DS_OK;
}

static void run_abort(ds_run_sink *s)
{
    ds_outfile_abort(&s->signal);
    ds_outfile_abort(&s->forces);
    ds_outfile_abort(&s->summary);
    ds_run_h5_abort(&s->h5);
}

static int run_commit(ds_run_sink *s, ds_error *err)
{
    int st = DS_OK;
    if (s->signal.fp)
        st = ds_outfile_commit(&s->signal, err);
    if (st == DS_OK && s->forces.fp)
        st = ds_outfile_commit(&s->forces, err);
    return st;
}

static void run_fill_result(ds_run_result *res, const ds_run_sink *s)
{
    res->n_outputs = s->n_outputs;
    res->channel_column = s->channel_col;
    for (int i = 0; i < s->n_outputs; i++) {
        res->output_names[i] = ds_model_get_type(s->model)->output_names[i];
        res->output_units[i] = ds_model_get_type(s->model)->output_units[i];
        ds_moments_stats(&s->moments[i], &res->stats[i]);
    }
    res->max_ball_force = s->max_ball_force;
    for (int i = 0; i < s->n_outputs; i++)
        res->continuous_peak[i] = s->cont_peak[i];
    res->continuous_max_ball_force = s->cont_max_force;
    res->stiffness = ds_system_stiffness(ds_model_system(s->model));
    ds_frequencies_compute(&res->frequencies, ds_system_geometry(ds_model_system(s->model)));
}

/* The stream between integrator and outputs: internal rate, decimator with
 * its lead-in and tail, noise stage. */
static int run_stream_init(ds_run_sink *s, const ds_config *cfg, ds_run_result *res,
                           ds_error *err)
{
    const ds_simulation_params *sim = &cfg->simulation;
    s->fs = sim->sample_rate;
    s->t_settle = sim->settle_time;
    s->count = ds_sim_sample_count(sim->duration, s->fs);
    s->rec_t0 = s->t_settle;
    s->rec_t1 = s->t_settle + (double)(s->count - 1) / s->fs;
    double fi = ds_run_internal_rate(s->model, sim);
    s->rate_factor = (int)lround(fi / s->fs);
    res->internal_rate = fi;
    s->decimate = s->rate_factor > 1;
    int st = DS_OK;
    if (s->decimate) {
        /* the lead-in cannot start before t = 0 */
        s->lead = (long)floor(s->t_settle * s->fs + 1e-9);
        if (s->lead > DS_DECIM_LEAD)
            s->lead = DS_DECIM_LEAD;
        st = ds_decim_init(&s->decim, fi, s->fs, s->n_outputs, s->lead, s->count, run_decimated,
                           s, err);
    }
    s->noisy = sim->noise_snr > DS_NOISE_OFF / 2;
    if (st == DS_OK && s->noisy)
        st = ds_noise_init(&s->noise, ds_model_get_type(s->model), sim->noise_snr, s->fs, sim->seed,
                           run_output, s, err);
    return st;
}

static int run_simulate(ds_run_sink *sink, const ds_config *cfg, const ds_run_options *o,
                        ds_run_result *res, ds_error *err)
{
    sink->forces_rows = sink->forces.fp || sink->h5.forces || sink->observe_forces;
    sink->pass_forces = cfg->output.plots && sink->pass_ball >= 0;
    ds_sim_request rq = {
        .model = sink->model,
        .settle_time = cfg->simulation.settle_time,
        .duration = cfg->simulation.duration,
        .sample_rate = cfg->simulation.sample_rate,
        .rtol = cfg->simulation.rtol,
        .atol = cfg->simulation.atol,
        .stepper = o->stepper,
        .want_ball_forces = false,
        .forces_at = run_forces_at,
        .sample = run_sample,
        .sample_ctx = sink,
        .point = run_point,
        .point_ctx = sink,
        .point_forces = true,
        .progress = o->progress,
        .progress_ctx = o->progress_ctx,
        .stop = o->stop,
    };
    if (sink->decimate) {
        /* lead-in before and tail after the record, whole output frames */
        rq.settle_time = sink->t_settle - (double)sink->lead / sink->fs;
        rq.duration = (double)(sink->lead + sink->count + DS_DECIM_LEAD) / sink->fs;
        rq.sample_rate = res->internal_rate;
        rq.cell_average = true; /* an integrating front end: see run_decimate.c */
    }
    int st = ds_simulate(&rq, &res->integrator, err);
    if (st != DS_OK && sink->write_path)
        st = ds_error_set(err, DS_ERR_IO, "cannot write %s: %s", sink->write_path,
                          strerror(sink->write_errno));
    if (st == DS_OK && sink->decimate)
        st = ds_decim_finish(&sink->decim, err);
    if (st == DS_OK && sink->noisy)
        st = ds_noise_finish(&sink->noise);
    if (st == DS_OK)
        res->integrator.samples = sink->count;
    else if (err && err->message[0] == '\0')
        ds_error_set(err, st, "the output stream failed");
    return st;
}

/* The work a run would do, checked before it starts (or creates its
 * directory): samples integrated and rows written against
 * simulation.max_samples, with the output size in the message. */
static int run_check_work(const ds_config *cfg, const ds_model *m, const ds_run_options *o,
                          ds_error *err)
{
    const ds_simulation_params *sim = &cfg->simulation;
    double fi = ds_run_internal_rate(m, sim);
    double integrated = (sim->settle_time + sim->duration) * fi;
    double rows = sim->duration * sim->sample_rate;
    /* bytes: about 16 characters a CSV value, 8 bytes a MAT value */
    double cols = 1.0 + ds_model_get_type(m)->n_outputs;
    double bytes = 0.0;
    if (o->outdir && o->write_signal)
        bytes = rows * (16.0 * cols + (cfg->output.forces ? 16.0 * (1.0 + ds_system_geometry(ds_model_system(m))->balls) : 0.0) +
                        (cfg->output.mat ? 8.0 * cols : 0.0));
    if (integrated > sim->max_samples || rows > sim->max_samples)
        return ds_error_set(err, DS_ERR_INPUT,
                            "%s: the run would integrate %.3g samples ((settle_time %g s + "
                            "duration %g s) x internal rate %g Hz) and write %.3g rows (about "
                            "%.3g GB), over simulation.max_samples = %.3g: shorten "
                            "simulation.duration, lower simulation.sample_rate or raise "
                            "simulation.max_samples",
                            cfg->source, integrated, sim->settle_time, sim->duration, fi, rows,
                            1e-9 * bytes, sim->max_samples);
    return DS_OK;
}

/* A message about a file of the work directory names it in the target
 * (the file the user asked for): "D/.x.tmp.7/signal.csv" -> "D/x/signal.csv". */
static void run_error_names_target(ds_error *err, const char *work, const char *target)
{
    char *at = err && work[0] ? strstr(err->message, work) : NULL;
    if (!at)
        return;
    char msg[2 * DS_ERROR_MESSAGE_MAX + 1024];
    snprintf(msg, sizeof msg, "%.*s%s%s", (int)(at - err->message), err->message, target,
             at + strlen(work));
    size_t n = strlen(msg) < sizeof err->message ? strlen(msg) : sizeof err->message - 1;
    memcpy(err->message, msg, n);
    err->message[n] = '\0';
}

int ds_run_case(const ds_config *cfg, const ds_run_options *o, ds_run_result *res, ds_error *err)
{
    double t0 = run_clock();
    memset(res, 0, sizeof *res);
    if (o->outdir) {
        int st1 = ds_outdir_check(o->outdir, err);
        if (st1)
            return st1;
    }
    ds_run_sink sink;
    memset(&sink, 0, sizeof sink);
    sink.err = err;
    int st0 = ds_model_alloc_cached(cfg, o->envelope_cache, &sink.model, err);
    if (st0)
        return st0;
    sink.n_outputs = ds_model_get_type(sink.model)->n_outputs;
    sink.balls = ds_system_geometry(ds_model_system(sink.model))->balls;
    for (int i = 0; i < sink.n_outputs; i++)
        ds_moments_init(&sink.moments[i]);
    sink.observe = o->observe;
    sink.observe_ctx = o->observe_ctx;
    sink.observe_forces = o->observe_forces;
    sink.observe_forces_ctx = o->observe_forces_ctx;
    /* every file goes into a fresh work directory, swapped in at the end */
    ds_run_dir dir;
    ds_run_options oo = *o;
    /* before anything is reserved for the record (the products hold it) */
    int st = run_check_work(cfg, sink.model, o, err);
    if (st == DS_OK)
        st = ds_run_products_init(&sink, cfg, err);
    if (st == DS_OK && o->outdir) {
        st = ds_run_dir_begin(&dir, o->outdir, o->force, err);
        oo.outdir = dir.work;
    }
    o = &oo;
    if (st == DS_OK)
        st = run_stream_init(&sink, cfg, res, err);
    if (st == DS_OK && o->outdir && o->write_signal)
        st = run_open(&sink, cfg, o, err);
    if (st == DS_OK)
        st = run_simulate(&sink, cfg, o, res, err);
    if (st == DS_OK) {
        run_fill_result(res, &sink);
        st = ds_run_products_analyse(&sink, cfg, res, err);
    }
    /* Order: the streamed files, then the products, then summary.json last,
     * so that its presence marks a complete run. */
    if (st == DS_OK)
        st = run_commit(&sink, err);
    if (st == DS_OK && o->outdir)
        st = ds_run_products_write(&sink, o->outdir, cfg, res, err);
    /* The summary is built once, for summary.json, signal.h5's attributes
     * and summary_text alike: its wall_seconds covers every output but
     * signal.h5's attributes and close and summary.json itself. */
    ds_run_summary sum = {0};
    if (st == DS_OK && o->outdir) {
        res->wall_seconds = run_clock() - t0;
        st = ds_run_summary_make(&sum, cfg, res, sink.have_analysis ? &sink.analysis : NULL, err);
    }
    if (st == DS_OK && sink.h5.file)
        st = ds_run_h5_finish(&sink.h5, sink.model, cfg, &sum, err);
    if (st == DS_OK && o->outdir) {
        st = ds_run_write_summary(&sink.summary, o->outdir, sum.text, err);
        if (st == DS_OK)
            st = ds_outfile_commit(&sink.summary, err);
        if (st == DS_OK)
            st = ds_run_dir_commit(&dir, err);
    }
    if (st != DS_OK) {
        run_abort(&sink);
        if (o->outdir && o->outdir[0]) {
            ds_run_dir_abort(&dir);
            run_error_names_target(err, dir.work_name, dir.target);
        }
    }
    res->wall_seconds = run_clock() - t0;
    if (st == DS_OK && o->summary_text && !sum.text)
        st = ds_run_summary_make(&sum, cfg, res, sink.have_analysis ? &sink.analysis : NULL, err);
    if (st == DS_OK && o->summary_text) {
        *o->summary_text = sum.text; /* handed over */
        sum.text = NULL;
    }
    ds_run_summary_free(&sum);
    ds_run_products_free(&sink);
    ds_decim_free(&sink.decim);
    ds_noise_free(&sink.noise);
    ds_model_free(sink.model);
    return st;
}
