/* case.c — one sweep case: run, metrics from the in-memory ax channel, and
 * its results row (dentsim/sweep.h). */
#include "dentsim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/run.h"
#include "dentsim/signal.h"

/* ax is output column 2 of every model ("t,x,y,ax,ay[,...]", run.h);
 * checked against the result's names after the run. */
enum { SWEEP_AX_COLUMN = 2 };

/* The dent's fault family: BPFI for an inner-race dent, BPFO for an outer
 * one and for a healthy bearing (no dent or shape "none"). */
static int case_fault_family(const ds_config *cfg)
{
    for (int i = 0; i < cfg->n_dents; i++)
        if (strcmp(cfg->dents[i].shape, "none"))
            return cfg->dents[i].race == DS_RACE_INNER ? DS_FAULT_BPFI : DS_FAULT_BPFO;
    return DS_FAULT_BPFO;
}

/* Envelope amplitude at the fault fundamental: the same analysis as
 * `dentsim analyze` (kurtogram band, squared-envelope spectrum, strongest
 * bin within the fault line's tolerance window). */
static int case_fault_amplitude(const ds_config *cfg, const ds_run_result *res,
                                const double *ax, long n, double *amp, ds_error *err)
{
    ds_analysis a;
    int st = ds_analysis_run(&a, ax, (size_t)n, cfg->simulation.sample_rate, &res->frequencies,
                             NULL, err);
    if (st)
        return st;
    *amp = a.faults.family[case_fault_family(cfg)].harmonic[0].amplitude;
    ds_analysis_free(&a);
    return DS_OK;
}

int ds_sweep_case_run(const ds_config *cfg, const char *dir, bool keep_signal,
                      const volatile sig_atomic_t *stop, ds_sweep_metrics *m, ds_error *err)
{
    ds_run_options ro;
    ds_run_options_default(&ro);
    double *ax = NULL;
    long n = 0;
    ro.outdir = dir;
    ro.force = true; /* a partial case left by an interrupted sweep is redone */
    ro.write_signal = keep_signal;
    ro.stop = stop;
    ro.capture_column = SWEEP_AX_COLUMN;
    ro.capture = &ax;
    ro.capture_n = &n;
    ds_run_result res;
    int st = ds_run_case(cfg, &ro, &res, err);
    if (st)
        return st;
    if (res.n_outputs <= SWEEP_AX_COLUMN || strcmp(res.output_names[SWEEP_AX_COLUMN], "ax")) {
        free(ax);
        return ds_error_set(err, DS_ERR_NUMERIC, "sweep: output column %d is not ax",
                            SWEEP_AX_COLUMN);
    }
    const ds_stats *s = &res.stats[SWEEP_AX_COLUMN];
    memset(m, 0, sizeof *m);
    m->rms = s->rms;
    m->peak = s->peak;
    m->p2p = s->p2p;
    m->crest = s->crest;
    m->kurtosis = s->kurtosis;
    m->max_ball_force = res.max_ball_force;
    st = case_fault_amplitude(cfg, &res, ax, n, &m->fault_amplitude, err);
    free(ax);
    m->wall_seconds = res.wall_seconds;
    return st;
}

static const double *metric_array(const ds_sweep_metrics *m)
{
    return &m->rms;
}

_Static_assert(sizeof(ds_sweep_metrics) == DS_SWEEP_N_METRICS * sizeof(double),
               "ds_sweep_metrics is DS_SWEEP_N_METRICS doubles in column order");

void ds_sweep_format_row(char *buf, size_t n, const ds_sweep_grid *g, long c,
                         const ds_sweep_metrics *m)
{
    int idx[DS_SWEEP_MAX_AXES];
    ds_sweep_grid_index(g, c, idx);
    size_t len = (size_t)snprintf(buf, n, "%ld", c);
    for (int k = 0; k < g->n_axes && len < n; k++)
        len += (size_t)snprintf(buf + len, n - len, ",%s", g->axes[k].texts[idx[k]]);
    const double *v = metric_array(m);
    for (int i = 0; i < DS_SWEEP_N_METRICS && len < n; i++)
        len += (size_t)snprintf(buf + len, n - len, ",%.17g", v[i]);
}

int ds_sweep_parse_row(const char *row, const ds_sweep_grid *g, long c, ds_sweep_metrics *m)
{
    char *end;
    long rc = strtol(row, &end, 10);
    if (end == row || rc != c)
        return DS_ERR_INPUT;
    const char *p = end;
    for (int k = 0; k < g->n_axes; k++) {
        if (*p != ',')
            return DS_ERR_INPUT;
        p = strchr(p + 1, ',');
        if (!p)
            return DS_ERR_INPUT;
    }
    double *v = &m->rms;
    for (int i = 0; i < DS_SWEEP_N_METRICS; i++) {
        if (*p != ',')
            return DS_ERR_INPUT;
        v[i] = strtod(p + 1, &end);
        if (end == p + 1)
            return DS_ERR_INPUT;
        p = end;
    }
    return (*p == '\0' || *p == '\n') ? DS_OK : DS_ERR_INPUT;
}
