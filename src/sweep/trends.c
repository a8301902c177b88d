/* trends.c — trend plots of a finished sweep: each metric against each
 * numeric axis, one line per value of a second axis (dentsim/sweep.h). */
#include "dentsim/sweep.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/alloc.h"
#include "dentsim/plot.h"

#define TREND_LABEL_MAX (DS_SWEEP_KEY_MAX + DS_SWEEP_TEXT_MAX + 8)

static const char *const metric_labels[DS_SWEEP_N_METRICS] = {
    "rms of a_x (m/s²)", "peak |a_x| (m/s²)", "peak-to-peak a_x (m/s²)", "crest factor of a_x",
    "kurtosis of a_x", "largest ball force (N)", "envelope amplitude at fault line ((m/s²)²)",
    "wall time (s)"};

/* Case index with idx[] (first axis slowest). */
static long trend_case(const ds_sweep_grid *g, const int *idx)
{
    long c = 0;
    for (int k = 0; k < g->n_axes; k++)
        c = c * g->axes[k].n + idx[k];
    return c;
}

/* Figure of metric mi against axis kx, lines over axis kl (-1: one line). */
static int trend_plot(const char *dir, const ds_sweep_grid *g, const ds_sweep_metrics *metrics,
                      int mi, int kx, int kl, ds_error *err)
{
    const ds_sweep_axis *ax = &g->axes[kx];
    int nl = kl < 0 ? 1 : g->axes[kl].n; /* a line for every value of the second axis */
    double *y = ds_malloc((size_t)(nl * ax->n) * sizeof *y);
    ds_plot_series *series = ds_calloc((size_t)nl, sizeof *series);
    char (*labels)[TREND_LABEL_MAX] = ds_calloc((size_t)nl, sizeof *labels);
    if (!y || !series || !labels) {
        ds_free(y);
        ds_free(series);
        ds_free(labels);
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for a trend plot");
    }
    int idx[DS_SWEEP_MAX_AXES] = {0};
    for (int l = 0; l < nl; l++) {
        if (kl >= 0)
            idx[kl] = l;
        for (int i = 0; i < ax->n; i++) {
            idx[kx] = i;
            y[l * ax->n + i] = ds_sweep_metric_get(&metrics[trend_case(g, idx)], mi);
        }
        memset(&series[l], 0, sizeof series[l]);
        series[l].x = ax->values;
        series[l].y = y + l * ax->n;
        series[l].n = (size_t)ax->n;
        if (kl >= 0) {
            const ds_sweep_axis *la = &g->axes[kl];
            if (la->numeric) /* 6 digits read better in a legend than the exact text */
                snprintf(labels[l], sizeof labels[l], "%s = %.6g%s%s", la->key, la->values[l],
                         la->unit[0] ? " " : "", la->unit);
            else
                snprintf(labels[l], sizeof labels[l], "%s = %s", la->key, la->texts[l]);
            series[l].label = labels[l];
        }
    }
    char xlabel[DS_SWEEP_KEY_MAX + 24], title[160];
    snprintf(xlabel, sizeof xlabel, "%s%s%s%s", ax->key, ax->unit[0] ? " (" : "", ax->unit,
             ax->unit[0] ? ")" : "");
    snprintf(title, sizeof title, "%s vs %s", ds_sweep_metric_names[mi], ax->key);
    char *stem = NULL;
    int st = ds_path_format(&stem, err, "%s/trend_%s_vs_%s", dir, ds_sweep_metric_names[mi],
                            ax->key);
    if (st) {
        ds_free(y);
        ds_free(series);
        ds_free(labels);
        return st;
    }
    ds_plot_panel panel = ds_plot_panel_default();
    panel.xlabel = xlabel;
    panel.ylabel = metric_labels[mi];
    panel.series = series;
    panel.nseries = (size_t)nl;
    ds_plot_figure fig = {.title = title, .panels = &panel, .npanels = 1}; /* PNG and SVG */
    st = ds_plot_write(&fig, stem, DS_PLOT_WIDTH, DS_PLOT_HEIGHT, err);
    ds_free(stem);
    ds_free(y);
    ds_free(series);
    ds_free(labels);
    return st;
}

int ds_sweep_plot_trends(const char *dir, const ds_sweep_grid *g,
                         const ds_sweep_metrics *metrics, ds_error *err)
{
    for (int kx = 0; kx < g->n_axes; kx++) {
        if (!g->axes[kx].numeric || g->axes[kx].n < 2)
            continue; /* a line needs two numeric abscissae */
        int kl = -1;
        for (int k = 0; k < g->n_axes && kl < 0; k++)
            if (k != kx)
                kl = k;
        for (int mi = 0; mi < DS_SWEEP_N_METRICS - 1; mi++) { /* not wall_seconds */
            int st = trend_plot(dir, g, metrics, mi, kx, kl, err);
            if (st)
                return st;
        }
    }
    return DS_OK;
}
