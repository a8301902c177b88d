/* figures.c — the dentsim figures (dentsim/plot.h) built on ds_plot_write().
 *
 * Each function takes plain arrays in SI units, converts to display units
 * (ms, kHz, mm, µm) in copies it owns, fills a ds_plot_figure and writes
 * dir/stem.png and/or dir/stem.svg at the default size.  Nothing here touches PLplot. */
#include "dentsim/alloc.h"
#include "dentsim/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dentsim/outfile.h"
#include "plot_decimate.h"

/* dir/stem into buf, creating dir. */
static int stem_path(const char *dir, const char *stem, char *buf, size_t n, ds_error *err)
{
    if (!dir || !*dir || !stem || !*stem)
        return ds_error_set(err, DS_ERR_INPUT, "plot: output directory and file stem must be given");
    int st = ds_mkdir_p(dir, err);
    if (st)
        return st;
    if (snprintf(buf, n, "%s/%s", dir, stem) >= (int)n)
        return ds_error_set(err, DS_ERR_IO, "plot path too long: %s/%s", dir, stem);
    return DS_OK;
}

/* A copy of v[0..n) times k, owned by the caller; NULL when out of memory. */
static double *scaled(const double *v, size_t n, double k)
{
    double *out = ds_malloc((n ? n : 1) * sizeof *out);
    if (out)
        for (size_t i = 0; i < n; i++)
            out[i] = v[i] * k;
    return out;
}

/* The zoom panel's x in ms: a copy of t[i0 - 1 .. i1] times k, where
 * [i0, i1) are the points that ds_plot_write keeps inside [x0, x1] of a
 * sorted series (the same comparisons on the same scaled values, so the
 * figure is the one the whole copy gives, pixel for pixel); *off is i0 - 1
 * (or 0) and *m the copy's length.  An unsorted t is copied whole.  The
 * whole copy of a 1 s record was 384 kB of fresh pages (94 page faults)
 * for the few hundred points drawn.  NULL when out of memory. */
static double *scaled_window(const double *t, size_t n, double k, double x0, double x1,
                             size_t *off, size_t *m)
{
    size_t i0, i1;
    (void)ds_plot_window(t, n, k, x0, x1, &i0, &i1);
    size_t a = i0 > 0 ? i0 - 1 : 0, b = i1 < n ? i1 + 1 : n;
    *off = a;
    *m = b - a;
    return scaled(t + a, b - a, k);
}

static int check_arrays(const char *what, const double *x, const double *y, size_t n, ds_error *err)
{
    if (!x || !y || n < 2)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s: needs two arrays of at least 2 points (got %zu)", what, n);
    return DS_OK;
}

static int write_default(const ds_plot_figure *fig, const char *dir, const char *stem, ds_error *err)
{
    char path[1024];
    int st = stem_path(dir, stem, path, sizeof path, err);
    return st ? st : ds_plot_write(fig, path, DS_PLOT_WIDTH, DS_PLOT_HEIGHT, err);
}

int ds_plot_waveform(const char *dir, const char *stem, const double *t, const double *a, size_t n,
                     double zoom_t0, double zoom_t1, const char *ylabel, unsigned formats,
                     ds_error *err)
{
    int st = check_arrays("waveform", t, a, n, err);
    if (st)
        return st;
    int zoom = zoom_t0 < zoom_t1; /* false for NaN too */
    ds_plot_series top_s = {.x = t, .y = a, .n = n, .colour = DS_PLOT_BLUE};
    ds_plot_panel p[2] = {ds_plot_panel_default(), ds_plot_panel_default()};
    char ztitle[128];
    p[0].title = zoom ? "whole record" : NULL;
    p[0].xlabel = "t (s)";
    p[0].ylabel = ylabel ? ylabel : "acceleration (m/s²)";
    p[0].series = &top_s;
    p[0].nseries = 1;
    double *tms = NULL;
    ds_plot_series zoom_s = {0};
    if (zoom) {
        p[0].span_x0 = zoom_t0;
        p[0].span_x1 = zoom_t1;
        size_t off, m;
        if (!(tms = scaled_window(t, n, 1e3, zoom_t0 * 1e3, zoom_t1 * 1e3, &off, &m)))
            return ds_error_set(err, DS_ERR_NOMEM, "out of memory plotting the waveform (%zu points)", n);
        zoom_s = (ds_plot_series){.x = tms, .y = a + off, .n = m, .colour = DS_PLOT_BLUE};
        snprintf(ztitle, sizeof ztitle, "zoom: %.4g – %.4g ms", zoom_t0 * 1e3, zoom_t1 * 1e3);
        p[1].title = ztitle;
        p[1].xlabel = "t (ms)";
        p[1].ylabel = p[0].ylabel;
        p[1].series = &zoom_s;
        p[1].nseries = 1;
        p[1].xmin = zoom_t0 * 1e3;
        p[1].xmax = zoom_t1 * 1e3;
    }
    ds_plot_figure fig = {.title = "Acceleration waveform", .panels = p, .npanels = zoom ? 2 : 1,
                          .formats = formats};
    st = write_default(&fig, dir, stem, err);
    free(tms);
    return st;
}

/* Spectrum-like panel: f in Hz shown in kHz above 5 kHz. */
static int write_spectrum(const char *dir, const char *stem, const char *title, const double *f,
                          const double *amp, size_t n, double fmax, int log_y, const char *ylabel,
                          const ds_plot_marker *markers, size_t nmarkers, unsigned formats,
                          ds_error *err)
{
    int st = check_arrays(stem, f, amp, n, err);
    if (st)
        return st;
    double top = fmax > 0 ? fmax : f[n - 1];
    double k = top > 5000.0 ? 1e-3 : 1.0;
    double *fx = scaled(f, n, k);
    ds_plot_marker *mk = nmarkers ? ds_malloc(nmarkers * sizeof *mk) : NULL;
    if (!fx || (nmarkers && !mk)) {
        free(fx);
        free(mk);
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory plotting %s (%zu points)", stem, n);
    }
    for (size_t i = 0; i < nmarkers; i++) {
        mk[i] = markers[i];
        mk[i].x *= k;
    }
    ds_plot_series s = {.x = fx, .y = amp, .n = n, .colour = DS_PLOT_BLUE};
    ds_plot_panel p = ds_plot_panel_default();
    p.xlabel = k == 1.0 ? "f (Hz)" : "f (kHz)";
    p.ylabel = ylabel;
    p.series = &s;
    p.nseries = 1;
    p.markers = mk;
    p.nmarkers = nmarkers;
    p.log_y = log_y;
    p.xmin = 0.0;
    if (fmax > 0)
        p.xmax = fmax * k;
    if (!log_y)
        p.ymin = 0.0;
    ds_plot_figure fig = {.title = title, .panels = &p, .npanels = 1, .formats = formats};
    st = write_default(&fig, dir, stem, err);
    free(fx);
    free(mk);
    return st;
}

int ds_plot_spectrum(const char *dir, const char *stem, const double *f, const double *amp, size_t n,
                     double fmax, int log_y, const char *ylabel, unsigned formats, ds_error *err)
{
    return write_spectrum(dir, stem, "Amplitude spectrum", f, amp, n, fmax, log_y,
                          ylabel ? ylabel : "amplitude (m/s²)", NULL, 0, formats, err);
}

int ds_plot_envelope(const char *dir, const char *stem, const double *f, const double *amp, size_t n,
                     double fmax, const ds_plot_marker *markers, size_t nmarkers, const char *ylabel,
                     unsigned formats, ds_error *err)
{
    if (nmarkers && !markers)
        return ds_error_set(err, DS_ERR_INPUT, "plot envelope: %zu markers but the array is NULL", nmarkers);
    return write_spectrum(dir, stem, "Envelope spectrum", f, amp, n, fmax, 0,
                          ylabel ? ylabel : "squared envelope (m²/s⁴)", markers, nmarkers, formats,
                          err);
}

int ds_plot_profile(const char *dir, const char *stem, const double *s, const double *z, const double *e,
                    size_t n, ds_error *err)
{
    int st = check_arrays("profile", s, z, n, err);
    if (st)
        return st;
    double *smm = scaled(s, n, 1e3), *zum = scaled(z, n, 1e6), *eum = e ? scaled(e, n, 1e6) : NULL;
    if (!smm || !zum || (e && !eum)) {
        st = ds_error_set(err, DS_ERR_NOMEM, "out of memory plotting the profile (%zu points)", n);
    } else {
        ds_plot_series ser[2] = {
            {.x = smm, .y = zum, .n = n, .label = "race profile z(s)", .colour = DS_PLOT_GREY},
            {.x = smm, .y = eum, .n = n, .label = "ball-centre envelope e(s)", .colour = DS_PLOT_RED},
        };
        ds_plot_panel p = ds_plot_panel_default();
        p.xlabel = "s (mm)";
        p.ylabel = "radial deviation (µm)";
        p.series = ser;
        p.nseries = e ? 2 : 1;
        ds_plot_figure fig = {.title = "Dent profile", .panels = &p, .npanels = 1};
        st = write_default(&fig, dir, stem, err);
    }
    free(smm);
    free(zum);
    free(eum);
    return st;
}

int ds_plot_force(const char *dir, const char *stem, const double *t, const double *q, size_t n,
                  double q_healthy, unsigned formats, ds_error *err)
{
    int st = check_arrays("force", t, q, n, err);
    if (st)
        return st;
    double *tms = scaled(t, n, 1e3);
    if (!tms)
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory plotting the force (%zu points)", n);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(tms[i])) {
            lo = fmin(lo, tms[i]);
            hi = fmax(hi, tms[i]);
        }
    double hx[2] = {lo, hi}, hy[2] = {q_healthy, q_healthy};
    ds_plot_series ser[2] = {
        {.x = tms, .y = q, .n = n, .label = "contact force Q", .colour = DS_PLOT_BLUE},
        {.x = hx, .y = hy, .n = 2, .label = "healthy load", .colour = DS_PLOT_BLACK, .dashed = 1},
    };
    ds_plot_panel p = ds_plot_panel_default();
    p.xlabel = "t (ms)";
    p.ylabel = "Q (N)";
    p.series = ser;
    p.nseries = isfinite(q_healthy) && lo < hi ? 2 : 1;
    p.ymin = 0.0; /* a contact force is >= 0: show loss of contact against zero */
    ds_plot_figure fig = {.title = "Ball contact force through the dent", .panels = &p, .npanels = 1,
                          .formats = formats};
    st = write_default(&fig, dir, stem, err);
    free(tms);
    return st;
}
