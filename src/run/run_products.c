/* run_products.c — what a run derives from its signal once integrated: the
 * envelope analysis of the analysed channel, spectra, the MAT file and the
 * plots (see dentsim/run.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/alloc.h"
#include "dentsim/constants.h"
#include "dentsim/matfile.h"
#include "dentsim/plot.h"
#include "dentsim/signal.h"
#include "dentsim/sim.h"
#include "run_internal.h"

/* The ball passage over the first defect that the force plot and the
 * waveform zoom show: among the passages inside the record (from `margin`
 * after its start), the one nearest the centre of the load zone (phi = 0),
 * the earliest on a tie, so that an inner-race dent is shown loaded.
 * Nominal (slip-free) times; the relative angle of ball j to the defect
 * moves at the constant rate w. */
static void products_passage(ds_run_sink *s, double t0, double duration, double margin)
{
    const ds_system *sys = ds_model_system(s->model);
    s->pass_ball = -1;
    if (ds_system_defect_count(sys) == 0)
        return;
    const ds_defect *d = ds_system_defect(sys, 0);
    const ds_geometry *geo = ds_system_geometry(sys);
    const double phi0 = ds_system_cage_angle(sys);
    double w = ds_defect_relative_rate(d), v = ds_defect_crossing_speed(d);
    if (w == 0.0 || v <= 0.0)
        return;
    s->pass_half = ds_defect_zone(d) / v + 2e-4;
    double ts = t0 + margin + s->pass_half, t_end = t0 + duration - s->pass_half;
    double period = 2.0 * DS_PI / fabs(w), best_load = INFINITY;
    for (int j = 0; j < geo->balls; j++) {
        double phi = ds_geometry_ball_angle(geo, phi0, j, ts);
        double psi = ds_angle_wrap(phi - ds_defect_angle(d, ts));
        double togo = w > 0 ? fmod(-psi + 4.0 * DS_PI, 2.0 * DS_PI) : fmod(psi + 4.0 * DS_PI, 2.0 * DS_PI);
        for (double tp = ts + togo / fabs(w); tp <= t_end; tp += period) {
            double off = fabs(ds_angle_wrap(ds_geometry_ball_angle(geo, phi0, j, tp)));
            if (off < best_load - 1e-9 || (fabs(off - best_load) <= 1e-9 && tp < s->pass_time)) {
                best_load = off;
                s->pass_ball = j;
                s->pass_time = tp;
            }
        }
    }
}

int ds_run_products_init(ds_run_sink *s, const ds_config *cfg, ds_error *err)
{
    s->channel_col = ds_model_get_type(s->model)->channel_column(cfg->output.channel);
    if (s->channel_col < 0)
        s->channel_col = 2;
    s->keep_all = cfg->output.mat;
    s->keep_channel = cfg->output.plots;
    products_passage(s, cfg->simulation.settle_time, cfg->simulation.duration, 1e-3);
    /* The analysis streams (bounded memory); the record is held only for
     * the waveform figure and the MAT file, whose length is known. */
    ds_analysis_options ao;
    ds_analysis_options_from_config(&ao, &cfg->analysis);
    ds_frequencies f; /* as run_fill_result's: the band choice needs them mid-run */
    ds_frequencies_compute(&f, ds_system_geometry(ds_model_system(s->model)));
    int st = ds_analyzer_alloc(&s->analyzer, cfg->simulation.sample_rate, &f, &ao, err);
    if (st)
        return st;
    long count = ds_sim_sample_count(cfg->simulation.duration, cfg->simulation.sample_rate);
    size_t len = count > 0 ? (size_t)count : 0;
    ds_analyzer_expect(s->analyzer, len);
    if (s->keep_channel)
        st = ds_vec_reserve(&s->channel, len);
    for (int i = 0; st == DS_OK && s->keep_all && i <= s->n_outputs; i++)
        st = ds_vec_reserve(&s->all[i], len);
    if (st)
        return ds_error_set(err, st, "out of memory for a record of %zu samples", len);
    return DS_OK;
}

int ds_run_products_sample(ds_run_sink *s, double t, const double *out)
{
    int st = ds_analyzer_add(s->analyzer, &out[s->channel_col], 1, s->err);
    if (st)
        return st;
    if (s->keep_channel)
        st = ds_vec_push(&s->channel, out[s->channel_col]);
    if (st == DS_OK && s->keep_all) {
        st = ds_vec_push(&s->all[0], t);
        for (int i = 0; i < s->n_outputs && st == DS_OK; i++)
            st = ds_vec_push(&s->all[i + 1], out[i]);
    }
    if (st)
        return ds_error_set(s->err, DS_ERR_NOMEM, "out of memory for the kept record at "
                            "t = %.9g s", t);
    return DS_OK;
}

int ds_run_products_force(ds_run_sink *s, double t, const double *qb)
{
    int st = DS_OK;
    bool later = s->pass_t.n == 0 || t > s->pass_t.data[s->pass_t.n - 1];
    if (s->pass_ball >= 0 && later && fabs(t - s->pass_time) <= s->pass_half) {
        st = ds_vec_push(&s->pass_t, t);
        if (st == DS_OK)
            st = ds_vec_push(&s->pass_q, qb[s->pass_ball]);
    }
    return st;
}

int ds_run_products_analyse(ds_run_sink *s, const ds_config *cfg, ds_run_result *res,
                            ds_error *err)
{
    (void)cfg;
    if (ds_analyzer_count(s->analyzer) < 64)
        return DS_OK; /* too short for spectra: statistics only */
    /* The analyser saw the same samples as s->moments[channel_col], in
     * order, so its statistics are those. */
    int st = ds_analyzer_finish(s->analyzer, &s->analysis, err);
    if (st)
        return st;
    s->have_analysis = true;
    bool inner = ds_system_defect_count(ds_model_system(s->model)) > 0 &&
                 ds_defect_race(ds_system_defect(ds_model_system(s->model), 0)) == DS_RACE_INNER;
    const ds_fault_family *fam = &s->analysis.faults.family[inner ? DS_FAULT_BPFI : DS_FAULT_BPFO];
    res->fault_hz = fam->base_hz;
    res->fault_amplitude = fam->harmonic[0].amplitude;
    res->envelope_band[0] = s->analysis.band_lo_hz;
    res->envelope_band[1] = s->analysis.band_hi_hz;
    return DS_OK;
}

static int products_mat(const ds_run_sink *s, const char *dir, const ds_config *cfg,
                        const ds_run_result *res, ds_error *err)
{
    ds_mat_column cols[DS_MAX_OUTPUTS + 1];
    cols[0] = (ds_mat_column){"t", s->all[0].data};
    for (int i = 0; i < s->n_outputs; i++)
        cols[i + 1] = (ds_mat_column){ds_model_get_type(s->model)->output_names[i], s->all[i + 1].data};
    const ds_geometry_params *b = &cfg->bearing;
    ds_mat_param p[] = {
        {"balls", b->balls}, {"ball_diameter_m", b->ball_diameter},
        {"pitch_diameter_m", b->pitch_diameter}, {"clearance_m", b->clearance},
        {"stiffness_N_per_m1p5", res->stiffness}, {"speed_rad_per_s", cfg->operation.speed},
        {"radial_load_N", cfg->operation.radial_load}, {"mass_kg", cfg->model.mass},
        {"damping_N_s_per_m", cfg->model.damping},
        {"dent_depth_m", cfg->n_dents ? cfg->dents[0].depth : 0.0},
        {"dent_diameter_m", cfg->n_dents ? cfg->dents[0].diameter : 0.0},
        {"shoulder_height_m", cfg->n_dents ? cfg->dents[0].shoulder_height : 0.0},
        {"shoulder_location_m", cfg->n_dents ? cfg->dents[0].shoulder_location : 0.0},
        {"shoulder_width_m", cfg->n_dents ? cfg->dents[0].shoulder_width : 0.0},
        {"bpfo_hz", res->frequencies.bpfo_hz}, {"bpfi_hz", res->frequencies.bpfi_hz},
        {"ftf_hz", res->frequencies.ftf_hz}, {"bsf_hz", res->frequencies.bsf_hz},
        {"shaft_hz", res->frequencies.shaft_hz},
    };
    char path[1100];
    snprintf(path, sizeof path, "%s/signal.mat", dir);
    return ds_mat_write_signal(path, cols, (size_t)s->n_outputs + 1, s->all[0].n,
                               cfg->simulation.sample_rate, p, sizeof p / sizeof p[0], err);
}

/* passage.csv: the force figure's data, t_s and Q_N of the plotted ball at
 * every integration sample and step end of its passage. */
static int products_passage_csv(const ds_run_sink *s, const char *dir, ds_error *err)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/passage.csv", dir);
    ds_outfile f;
    int st = ds_outfile_open(&f, path, err);
    if (st)
        return st;
    fprintf(f.fp, "t_s,Q%d_N\n", s->pass_ball);
    for (size_t i = 0; i < s->pass_t.n; i++)
        if (ds_csv_row(f.fp, s->pass_t.data[i], &s->pass_q.data[i], 1) < 0) {
            ds_outfile_abort(&f);
            return ds_error_set(err, DS_ERR_IO, "cannot write %s", path);
        }
    return ds_outfile_commit(&f, err);
}

static int products_plots(const ds_run_sink *s, const char *dir, const ds_config *cfg,
                          const ds_run_result *res, ds_error *err)
{
    const ds_analysis *a = &s->analysis;
    size_t n = s->channel.n;
    double fs = cfg->simulation.sample_rate;
    ds_plot_format pf = cfg->output.plot_format;
    unsigned fmt = pf == DS_PLOT_FORMAT_SVG    ? DS_PLOT_SVG
                   : pf == DS_PLOT_FORMAT_BOTH ? DS_PLOT_PNG | DS_PLOT_SVG
                                               : DS_PLOT_PNG;
    /* the waveform's times: 384 kB for 1 s at 48 kHz, a huge page (1 page
     * fault, not 94) from ds_large_alloc */
    double *t = ds_large_alloc(n * sizeof *t), *f = NULL;
    if (!t)
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for plots");
    for (size_t k = 0; k < n; k++)
        t[k] = cfg->simulation.settle_time + (double)k / fs;
    /* Zoom on the passage whose window we know, else on the largest sample. */
    double z0, z1;
    if (s->pass_t.n > 1) {
        z0 = s->pass_t.data[0];
        z1 = s->pass_t.data[s->pass_t.n - 1];
    } else {
        size_t kmax = 0;
        for (size_t k = 0; k < n; k++)
            if (fabs(s->channel.data[k]) > fabs(s->channel.data[kmax]))
                kmax = k;
        z0 = t[kmax] - 1e-3;
        z1 = t[kmax] + 1e-3;
    }
    char ylabel[64];
    snprintf(ylabel, sizeof ylabel, "%s (m/s²)", ds_model_get_type(s->model)->output_names[s->channel_col]);
    int st = ds_plot_waveform(dir, "waveform", t, s->channel.data, n, z0, z1, ylabel, fmt, err);
    size_t m = a->spectrum.n_bins > a->envelope.n_bins ? a->spectrum.n_bins : a->envelope.n_bins;
    if (st == DS_OK && !(f = ds_malloc(m * sizeof *f)))
        st = ds_error_set(err, DS_ERR_NOMEM, "out of memory for plots");
    if (st == DS_OK) {
        for (size_t k = 0; k < a->spectrum.n_bins; k++)
            f[k] = (double)k * a->spectrum.df;
        st = ds_plot_spectrum(dir, "spectrum", f, a->spectrum.amplitude, a->spectrum.n_bins,
                              fs / 2.0, 1, NULL, fmt, err);
    }
    if (st == DS_OK) {
        const ds_frequencies *q = &res->frequencies;
        ds_plot_marker mk[] = {{q->shaft_hz, "shaft", DS_PLOT_AUTO}, {q->ftf_hz, "FTF", DS_PLOT_AUTO},
                               {q->bsf_hz, "BSF", DS_PLOT_AUTO},     {q->bpfo_hz, "BPFO", DS_PLOT_AUTO},
                               {2 * q->bpfo_hz, "2×BPFO", DS_PLOT_AUTO}, {q->bpfi_hz, "BPFI", DS_PLOT_AUTO},
                               {2 * q->bpfi_hz, "2×BPFI", DS_PLOT_AUTO}, {3 * q->bpfo_hz, "3×BPFO", DS_PLOT_AUTO}};
        for (size_t k = 0; k < a->envelope.n_bins; k++)
            f[k] = (double)k * a->envelope.df;
        double fmax = 4.0 * q->bpfi_hz;
        st = ds_plot_envelope(dir, "envelope", f, a->envelope.amplitude, a->envelope.n_bins, fmax,
                              mk, sizeof mk / sizeof mk[0], NULL, fmt, err);
    }
    if (st == DS_OK && s->pass_t.n > 1)
        st = ds_plot_force(dir, "force", s->pass_t.data, s->pass_q.data, s->pass_t.n,
                           s->pass_q.data[0], fmt, err);
    if (st == DS_OK && s->pass_t.n > 1)
        st = products_passage_csv(s, dir, err);
    ds_large_free(t);
    free(f);
    return st;
}

int ds_run_products_write(const ds_run_sink *s, const char *dir, const ds_config *cfg,
                          const ds_run_result *res, ds_error *err)
{
    int st = DS_OK;
    if (s->have_analysis)
        st = ds_analysis_write_spectra(&s->analysis, dir, err);
    if (st == DS_OK && cfg->output.mat && s->all[0].n > 0)
        st = products_mat(s, dir, cfg, res, err);
    if (st == DS_OK && cfg->output.plots && s->have_analysis)
        st = products_plots(s, dir, cfg, res, err);
    return st;
}

void ds_run_products_free(ds_run_sink *s)
{
    ds_analyzer_free(s->analyzer);
    s->analyzer = NULL;
    ds_vec_free(&s->channel);
    for (int i = 0; i <= DS_MAX_OUTPUTS; i++)
        ds_vec_free(&s->all[i]);
    ds_vec_free(&s->pass_t);
    ds_vec_free(&s->pass_q);
    if (s->have_analysis)
        ds_analysis_free(&s->analysis);
    s->have_analysis = false;
}
