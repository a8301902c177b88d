/* plot.c — a generic figure (dentsim/plot.h) drawn with PLplot to PNG and SVG.
 *
 * Steps of ds_plot_write():
 *   1. validate the figure and resolve automatic limits (no PLplot, no lock);
 *   2. prepare every series for drawing: drop non-finite points, keep the
 *      points inside the x limits (plus one neighbour each side, so lines
 *      run to the edge), decimate to min/max per pixel column, take log10
 *      for a log axis (no PLplot, no lock);
 *   3. for the PNG and the SVG (those fig->formats names): open a temporary file, and, under the plot
 *      lock, create a fresh PLplot stream, draw, end the stream; then rename
 *      the file into place.  The SVG stream ("svgcairo") writes the file
 *      itself; the PNG is drawn by "extcairo" (the same cairo rendering)
 *      onto an image surface of ours and encoded by png_write.c
 *      (libdeflate; cairo's own PNG writer, through zlib's default level,
 *      was 40 % of a run with its figures).
 *
 * The plot lock.  PLplot keeps process-wide state: the stream table and the
 * current stream (every pl* call acts on "the current stream"), the abort
 * handler, and the locale it switches while drawing.  Two threads drawing at
 * once would draw into each other's streams.  So all PLplot calls of the
 * library happen in render_file() while holding plot_lock; it and the abort
 * message it protects are the only mutable globals of the plotting code,
 * and the only lock.  Nothing else is done under it.
 *
 * PLplot failure modes and how they are kept out:
 *   - plexit() calls exit(): it is reached when a device cannot open its
 *     file or when the device is unknown (plinit then even prompts on
 *     stdin).  So the file is opened here (plsfile) and the device is looked
 *     up in plgDevs() first; a missing driver is DS_ERR_IO.
 *   - plabort() prints to stderr and continues: a handler (plsabort)
 *     captures the message instead, and the call returns DS_ERR_IO with it.
 *     Limits are validated beforehand so that it should not happen.
 */
#include "dentsim/plot.h"
#include "dentsim/alloc.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <plplot/plplot.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dentsim/outfile.h"
#include "plot_decimate.h"
#include "png_write.h"

static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;
static char plot_abort_msg[256]; /* guarded by plot_lock */

/* ---- palette: cmap0 index 0 is the background, 1..11 the ds_plot_colour
 * values, then the grid and the shaded band. */
enum { COL_GRID = DS_PLOT_NCOLOURS, COL_SPAN, NCOL0 };
static const unsigned char palette[NCOL0][3] = {
    {255, 255, 255},                                   /* background */
    {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
    {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
    {188, 189, 34}, {23, 190, 207}, {0, 0, 0},
    {215, 215, 215},                                   /* grid */
    {255, 226, 186},                                   /* shaded band */
};

/* ---- layout, in character heights (PLplot scales text with the page:
 * about 20 px at 1200×800) */
#define LAY_LEFT 7.0        /* y tick labels and y label */
#define LAY_RIGHT 2.6
#define LAY_TITLE 2.6       /* band for the figure title */
#define LAY_TOP 1.0         /* above each box */
#define LAY_PTITLE 1.5      /* panel title line */
#define LAY_ROW 1.35        /* one row of marker labels */
#define LAY_BOTTOM 4.4      /* x tick labels and x label */
#define LAY_CHAR_W 0.80     /* width of one character, generous (capitals) */
#define MAX_ROWS 3          /* rows of marker labels */
#define MAX_LABEL 512       /* bytes of one escaped label */

typedef struct prep_series {
    double *x, *y;          /* drawable points, plot coordinates (log10 y on a log axis) */
    size_t n;
    int band;               /* 1: x, y are a dense series' band (see band()), n/2
                               top vertices then n/2 bottom ones; 0: a line */
} prep_series;

typedef struct prep_panel {
    const ds_plot_panel *p;
    double x0, x1, y0, y1;  /* window, plot coordinates */
    prep_series *series;    /* p->nseries entries */
    int *row;               /* marker label row per marker, -1: not drawn */
    int nrows;              /* rows of marker labels in use */
} prep_panel;

typedef struct prep_figure {
    const ds_plot_figure *fig;
    const ds_plot_field *field; /* instead of fig: a colour map (ds_plot_field_write) */
    prep_panel panel[DS_PLOT_MAX_PANELS];
    int width, height;      /* px */
} prep_figure;

/* ---- step 1: limits */

static int finite_range(const double *v, size_t n, double *lo, double *hi)
{
    int any = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            continue;
        if (!any || v[i] < *lo) *lo = v[i];
        if (!any || v[i] > *hi) *hi = v[i];
        any = 1;
    }
    return any;
}

/* y range of the finite points of all series with x in [x0, x1]; on a log
 * axis only y > 0 counts. */
static int y_range(const ds_plot_panel *p, double x0, double x1, double *lo, double *hi)
{
    int any = 0;
    for (size_t k = 0; k < p->nseries; k++) {
        const ds_plot_series *s = &p->series[k];
        for (size_t i = 0; i < s->n; i++) {
            double x = s->x[i], y = s->y[i];
            if (!isfinite(x) || !isfinite(y) || x < x0 || x > x1 || (p->log_y && y <= 0))
                continue;
            if (!any || y < *lo) *lo = y;
            if (!any || y > *hi) *hi = y;
            any = 1;
        }
    }
    return any;
}

static void widen_if_flat(double *lo, double *hi)
{
    if (*hi > *lo)
        return;
    double d = fabs(*lo) > 0 ? 0.05 * fabs(*lo) : 0.5;
    *lo -= d;
    *hi += d;
}

/* x window: the given limits, else the data range of all series. */
static int resolve_x(prep_panel *pp, size_t k, ds_error *err)
{
    const ds_plot_panel *p = pp->p;
    double x0 = 0, x1 = 0;
    int any = 0;
    for (size_t i = 0; i < p->nseries; i++) {
        double lo = 0, hi = 0;
        if (!finite_range(p->series[i].x, p->series[i].n, &lo, &hi))
            continue;
        if (!any || lo < x0) x0 = lo;
        if (!any || hi > x1) x1 = hi;
        any = 1;
    }
    if ((isnan(p->xmin) || isnan(p->xmax)) && !any)
        return ds_error_set(err, DS_ERR_INPUT, "plot panel %zu has no finite x data and no x limits", k + 1);
    widen_if_flat(&x0, &x1);
    if (!isnan(p->xmin)) x0 = p->xmin;
    if (!isnan(p->xmax)) x1 = p->xmax;
    if (!(x0 < x1) || !isfinite(x0) || !isfinite(x1))
        return ds_error_set(err, DS_ERR_INPUT, "plot panel %zu: x limits [%g, %g] must be finite with min < max", k + 1, x0, x1);
    pp->x0 = x0;
    pp->x1 = x1;
    return DS_OK;
}

/* y window (log10 units on a log axis): the given limits, else the range
 * of the data inside the x window plus 5 % each side. */
static int resolve_y(prep_panel *pp, size_t k, ds_error *err)
{
    const ds_plot_panel *p = pp->p;
    double y0 = 0, y1 = 0;
    int any = y_range(p, pp->x0, pp->x1, &y0, &y1);
    if ((isnan(p->ymin) || isnan(p->ymax)) && !any)
        return ds_error_set(err, DS_ERR_INPUT, "plot panel %zu has no %sdata inside x in [%g, %g] and no y limits",
                            k + 1, p->log_y ? "positive " : "finite ", pp->x0, pp->x1);
    if (p->log_y && any) {
        y0 = log10(fmax(y0, y1 * 1e-6)); /* at most 6 decades below the top */
        y1 = log10(y1);
    }
    widen_if_flat(&y0, &y1);
    double m = 0.05 * (y1 - y0);
    y0 -= m;
    y1 += m;
    if (!isnan(p->ymin)) y0 = !p->log_y ? p->ymin : p->ymin > 0 ? log10(p->ymin) : NAN;
    if (!isnan(p->ymax)) y1 = !p->log_y ? p->ymax : p->ymax > 0 ? log10(p->ymax) : NAN;
    if (!(y0 < y1) || !isfinite(y0) || !isfinite(y1))
        return ds_error_set(err, DS_ERR_INPUT, "plot panel %zu: y limits [%g, %g] must be finite with min < max%s",
                            k + 1, p->ymin, p->ymax, p->log_y ? " and > 0 on a log axis" : "");
    pp->y0 = y0;
    pp->y1 = y1;
    return DS_OK;
}

static int resolve_limits(prep_panel *pp, size_t k, ds_error *err)
{
    int st = resolve_x(pp, k, err);
    return st ? st : resolve_y(pp, k, err);
}

/* ---- step 2: drawable points */

static void push(prep_series *o, double x, double y, int log_y, double ylog_floor)
{
    if (!isfinite(x) || !isfinite(y))
        return;
    if (log_y)
        y = y > 0 ? fmax(log10(y), ylog_floor) : ylog_floor;
    o->x[o->n] = x;
    o->y[o->n] = y;
    o->n++;
}

/* y as drawn: log10 on a log axis, floored at fl. */
static double plot_y(double y, int log_y, double fl)
{
    return !log_y ? y : y > 0 ? fmax(log10(y), fl) : fl;
}

/* Points i0..i1-1 of s (sorted x, inside the window) as a filled band, the
 * polygon that a 1.5 px line through all of them covers: over each pixel
 * column (ds_plot_columns) from its minimum to its maximum, widened to the
 * values where the line crosses into the neighbouring columns (the mean of
 * the two samples either side of the boundary), so that a steep edge stays
 * joined.  Vertices: the top edge left to right, 2 a column, then the
 * bottom edge right to left; draw_panel widens it by half the line width.
 * Filling it costs a fraction of stroking the min/max polyline (cairo
 * strokes a zigzag of 2 points a column slowly: 30 % of a run's figures). */
static int band(const ds_plot_series *s, size_t i0, size_t i1, const prep_panel *pp,
                size_t ncols, prep_series *o, double fl)
{
    ds_plot_column *col = ds_malloc(ncols * sizeof *col);
    double *lo = ds_malloc(2 * ncols * sizeof *lo), *hi = lo ? lo + ncols : NULL;
    size_t *at = ds_malloc(ncols * sizeof *at);
    if (!col || !lo || !at) {
        free(col);
        free(lo);
        free(at);
        return DS_ERR_NOMEM;
    }
    ds_plot_columns(s->x + i0, s->y + i0, i1 - i0, pp->x0, pp->x1, ncols, col);
    size_t k = 0; /* non-empty columns: at[0..k-1] */
    for (size_t c = 0; c < ncols; c++)
        if (col[c].count)
            at[k++] = c;
    const double *y = s->y + i0;
    for (size_t j = 0; j < k; j++) {
        const ds_plot_column *c = &col[at[j]];
        lo[j] = c->lo;
        hi[j] = c->hi;
        if (j > 0) {
            double mid = 0.5 * (y[col[at[j - 1]].last] + y[c->first]);
            lo[j] = fmin(lo[j], mid);
            hi[j] = fmax(hi[j], mid);
        }
        if (j + 1 < k) {
            double mid = 0.5 * (y[c->last] + y[col[at[j + 1]].first]);
            lo[j] = fmin(lo[j], mid);
            hi[j] = fmax(hi[j], mid);
        }
    }
    double w = (pp->x1 - pp->x0) / (double)ncols;
    int log_y = pp->p->log_y;
    for (size_t j = 0; j < k; j++) { /* top, left to right */
        o->x[2 * j] = pp->x0 + (double)at[j] * w;
        o->x[2 * j + 1] = pp->x0 + (double)(at[j] + 1) * w;
        o->y[2 * j] = o->y[2 * j + 1] = plot_y(hi[j], log_y, fl);
    }
    for (size_t j = 0; j < k; j++) { /* bottom, right to left */
        size_t r = k - 1 - j, v = 2 * k + 2 * j;
        o->x[v] = pp->x0 + (double)(at[r] + 1) * w;
        o->x[v + 1] = pp->x0 + (double)at[r] * w;
        o->y[v] = o->y[v + 1] = plot_y(lo[r], log_y, fl);
    }
    o->n = 4 * k;
    o->band = 1;
    free(col);
    free(lo);
    free(at);
    return DS_OK;
}

static int prepare_series(const ds_plot_series *s, const prep_panel *pp, size_t ncols,
                          prep_series *o, ds_error *err)
{
    int log_y = pp->p->log_y;
    size_t i0, i1; /* the window's points, when the series is sorted */
    int sorted = ds_plot_window(s->x, s->n, 1.0, pp->x0, pp->x1, &i0, &i1);
    int dec = sorted && i1 - i0 > 4 * ncols;
    size_t cap = (dec ? 4 * ncols : i1 - i0) + 2;
    o->x = ds_malloc(cap * sizeof *o->x);
    o->y = ds_malloc(cap * sizeof *o->y);
    o->n = 0;
    if (!o->x || !o->y)
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory preparing a plot series of %zu points", s->n);
    double fl = pp->y0 - 1.0; /* log axis: y <= 0 drawn just below the axis */
    if (dec)
        return band(s, i0, i1, pp, ncols, o, fl) == DS_OK
                   ? DS_OK
                   : ds_error_set(err, DS_ERR_NOMEM, "out of memory decimating a plot series");
    if (sorted && i0 > 0)
        push(o, s->x[i0 - 1], s->y[i0 - 1], log_y, fl);
    for (size_t i = i0; i < i1; i++)
            push(o, s->x[i], s->y[i], log_y, fl);
    if (sorted && i1 < s->n)
        push(o, s->x[i1], s->y[i1], log_y, fl);
    return DS_OK;
}

/* Number of characters (UTF-8 code points) of a label. */
static size_t label_chars(const char *t)
{
    size_t n = 0;
    for (; t && *t; t++)
        n += ((unsigned char)*t & 0xC0) != 0x80;
    return n;
}

/* Rows for marker labels: markers in x order, each in the lowest row where
 * it does not overlap the previous label of that row (estimated width). */
static int assign_rows(prep_panel *pp, double box_chars)
{
    const ds_plot_panel *p = pp->p;
    double right[MAX_ROWS];
    pp->nrows = 0;
    for (int r = 0; r < MAX_ROWS; r++) right[r] = -INFINITY;
    size_t *order = ds_malloc((p->nmarkers + 1) * sizeof *order);
    if (!order)
        return DS_ERR_NOMEM;
    for (size_t i = 0; i < p->nmarkers; i++) order[i] = i;
    /* insertion sort by x: marker lists are short */
    for (size_t i = 1; i < p->nmarkers; i++)
        for (size_t j = i; j > 0 && p->markers[order[j - 1]].x > p->markers[order[j]].x; j--) {
            size_t t = order[j]; order[j] = order[j - 1]; order[j - 1] = t;
        }
    for (size_t k = 0; k < p->nmarkers; k++) {
        size_t i = order[k];
        double x = p->markers[i].x;
        pp->row[i] = -1;
        if (!isfinite(x) || x < pp->x0 || x > pp->x1)
            continue;
        double c = (x - pp->x0) / (pp->x1 - pp->x0) * box_chars;
        double hw = 0.5 * LAY_CHAR_W * (double)label_chars(p->markers[i].label) + 0.6;
        int r = 0;
        while (r < MAX_ROWS - 1 && c - hw < right[r]) r++;
        right[r] = c + hw;
        pp->row[i] = r;
        if (r + 1 > pp->nrows && label_chars(p->markers[i].label) > 0) pp->nrows = r + 1;
    }
    free(order);
    return DS_OK;
}

static void prep_free(prep_figure *pf)
{
    for (size_t k = 0; k < DS_PLOT_MAX_PANELS; k++) {
        prep_panel *pp = &pf->panel[k];
        if (pp->series)
            for (size_t i = 0; i < pp->p->nseries; i++) {
                free(pp->series[i].x);
                free(pp->series[i].y);
            }
        free(pp->series);
        free(pp->row);
        pp->series = NULL;
        pp->row = NULL;
    }
}

static int validate(const ds_plot_figure *fig, const char *stem, int w, int h, ds_error *err)
{
    if (!fig || !stem || !*stem)
        return ds_error_set(err, DS_ERR_INPUT, "ds_plot_write: figure and path stem must be given");
    if (w < DS_PLOT_MIN_SIZE || w > DS_PLOT_MAX_SIZE || h < DS_PLOT_MIN_SIZE || h > DS_PLOT_MAX_SIZE)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s: size %d×%d px is outside %d..%d px", stem, w, h,
                            DS_PLOT_MIN_SIZE, DS_PLOT_MAX_SIZE);
    if (fig->npanels < 1 || fig->npanels > DS_PLOT_MAX_PANELS || !fig->panels)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s: %zu panels given, 1..%d accepted", stem, fig->npanels,
                            DS_PLOT_MAX_PANELS);
    for (size_t k = 0; k < fig->npanels; k++) {
        const ds_plot_panel *p = &fig->panels[k];
        if (p->nseries && !p->series)
            return ds_error_set(err, DS_ERR_INPUT, "plot %s panel %zu: series array is NULL", stem, k + 1);
        if (p->nmarkers && !p->markers)
            return ds_error_set(err, DS_ERR_INPUT, "plot %s panel %zu: marker array is NULL", stem, k + 1);
        for (size_t i = 0; i < p->nseries; i++)
            if (p->series[i].n && (!p->series[i].x || !p->series[i].y))
                return ds_error_set(err, DS_ERR_INPUT, "plot %s panel %zu series %zu: x or y is NULL", stem, k + 1, i + 1);
    }
    return DS_OK;
}

/* Character height in px.  PLplot's default character height is
 * 4 mm × (page width + page height in mm) / 400 mm (plP_subpInit), and the
 * cairo drivers map 72 px to the inch, which makes it (w + h) / 100 px:
 * 20 px at 1200×800 (checked with plgchr). */
static double char_px(int w, int h)
{
    return (double)(w + h) / 100.0;
}

static int prepare(const ds_plot_figure *fig, int w, int h, prep_figure *pf, ds_error *err)
{
    memset(pf, 0, sizeof *pf);
    pf->fig = fig;
    pf->width = w;
    pf->height = h;
    double ch = char_px(w, h);
    double box_chars = (double)w / ch - LAY_LEFT - LAY_RIGHT;
    /* the pixel columns of the plot box (1008 at 1200 px: the page less
     * the margins LAY_LEFT and LAY_RIGHT) */
    size_t ncols = (size_t)fmax(1.0, floor(box_chars * ch));
    for (size_t k = 0; k < fig->npanels; k++) {
        prep_panel *pp = &pf->panel[k];
        pp->p = &fig->panels[k];
        pp->series = ds_calloc(pp->p->nseries + 1, sizeof *pp->series);
        pp->row = ds_calloc(pp->p->nmarkers + 1, sizeof *pp->row);
        if (!pp->series || !pp->row)
            return ds_error_set(err, DS_ERR_NOMEM, "out of memory preparing plot panel %zu", k + 1);
        int st = resolve_limits(pp, k, err);
        for (size_t i = 0; !st && i < pp->p->nseries; i++)
            st = prepare_series(&pp->p->series[i], pp, ncols, &pp->series[i], err);
        if (!st && assign_rows(pp, box_chars))
            st = ds_error_set(err, DS_ERR_NOMEM, "out of memory placing marker labels");
        if (st)
            return st;
    }
    return DS_OK;
}

/* ---- step 3: drawing (called with plot_lock held, stream initialised) */

/* Copy t into buf with PLplot's escape character doubled. */
static const char *esc(const char *t, char *buf, size_t n)
{
    size_t j = 0;
    for (; t && *t && j + 2 < n; t++) {
        if (*t == '#')
            buf[j++] = '#';
        buf[j++] = *t;
    }
    buf[j] = '\0';
    return buf;
}

static PLINT colour_index(ds_plot_colour c, size_t auto_pos, ds_plot_colour auto_default)
{
    if (c <= DS_PLOT_AUTO || c >= DS_PLOT_NCOLOURS)
        c = auto_default != DS_PLOT_AUTO ? auto_default
                                         : (ds_plot_colour)(1 + auto_pos % (DS_PLOT_OLIVE));
    return (PLINT)c;
}

/* Dashes long enough to read as dashes at a glance: mark and gap in µm of
 * the page (423 mm wide at 1200 px, so 1 mm ≈ 2.8 px). */
static void dashed(int on)
{
    PLINT mark = 5000, space = 3500;
    if (on)
        plstyl(1, &mark, &space);
    else
        plstyl(0, NULL, NULL);
}

/* The corner for the legend: the one of top-right, top-left, bottom-right,
 * bottom-left whose quarter-box region holds the fewest drawn points. */
static PLINT legend_corner(const prep_panel *pp)
{
    static const PLINT pos[4] = {PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
                                 PL_POSITION_BOTTOM | PL_POSITION_RIGHT, PL_POSITION_BOTTOM | PL_POSITION_LEFT};
    size_t cnt[4] = {0, 0, 0, 0};
    for (size_t k = 0; k < pp->p->nseries; k++) {
        const prep_series *s = &pp->series[k];
        for (size_t i = 0; i < s->n; i++) {
            double u = (s->x[i] - pp->x0) / (pp->x1 - pp->x0), v = (s->y[i] - pp->y0) / (pp->y1 - pp->y0);
            int right = u >= 0.55 && u <= 1.0, left = u >= 0.0 && u <= 0.45;
            int top = v >= 0.72 && v <= 1.0, bottom = v >= 0.0 && v <= 0.28;
            cnt[0] += (size_t)(top && right);
            cnt[1] += (size_t)(top && left);
            cnt[2] += (size_t)(bottom && right);
            cnt[3] += (size_t)(bottom && left);
        }
    }
    int best = 0;
    for (int c = 1; c < 4; c++)
        if (cnt[c] < cnt[best]) best = c;
    return pos[best];
}

static void draw_legend(const prep_panel *pp)
{
    const ds_plot_panel *p = pp->p;
    PLINT opt[16], tcol[16], lcol[16], lsty[16];
    PLFLT lw[16];
    const char *text[16];
    char buf[16][MAX_LABEL];
    PLINT n = 0;
    for (size_t i = 0; i < p->nseries && n < 16; i++) {
        const ds_plot_series *s = &p->series[i];
        if (!s->label || !*s->label)
            continue;
        opt[n] = PL_LEGEND_LINE;
        tcol[n] = (PLINT)DS_PLOT_BLACK;
        lcol[n] = colour_index(s->colour, i, DS_PLOT_AUTO);
        lsty[n] = s->dashed ? 3 : 1;
        lw[n] = 2.0;
        text[n] = esc(s->label, buf[n], MAX_LABEL);
        n++;
    }
    if (n == 0)
        return;
    PLFLT lw_out, lh_out;
    plschr(0.0, 0.9);
    pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             legend_corner(pp) | PL_POSITION_INSIDE, 0.012, 0.025, 0.06,
             0, (PLINT)DS_PLOT_GREY, 1, 0, 0, n, opt, 0.8, 1.0, 1.8, 0.0, tcol, text,
             NULL, NULL, NULL, NULL, lcol, lsty, lw, NULL, NULL, NULL, NULL);
    plschr(0.0, 1.0);
}

static void draw_markers(const prep_panel *pp)
{
    const ds_plot_panel *p = pp->p;
    char buf[MAX_LABEL];
    for (size_t i = 0; i < p->nmarkers; i++) {
        if (pp->row[i] < 0)
            continue;
        const ds_plot_marker *m = &p->markers[i];
        PLFLT x[2] = {m->x, m->x}, y[2] = {pp->y0, pp->y1};
        plcol0(colour_index(m->colour, 0, DS_PLOT_RED));
        dashed(1);
        plwidth(1.5);
        plline(2, x, y);
        dashed(0);
        if (m->label && *m->label) {
            double pos = (m->x - pp->x0) / (pp->x1 - pp->x0);
            double disp = LAY_TOP * 0.5 + LAY_ROW * (double)pp->row[i] + 0.3;
            plmtex("t", disp, pos, 0.5, esc(m->label, buf, sizeof buf));
        }
    }
}

/* A band (see band()) on the PNG's cairo context cr: a pixel column's
 * extent as a rectangle of the line's width, from its bottom to its top
 * edge, each end extended by the line's width (the pad of half a width that
 * joined neighbouring columns, and the half width a round cap reaches),
 * each filled on its own, clipped to the viewport as PLplot clips, in
 * pixels of the page (w x h px; PLplot's viewport and window give the
 * mapping).  Cairo fills a thousand rectangles one at a time for about 25 M
 * instructions a panel; as one path, 34 M (it tessellates the overlaps of
 * neighbouring columns: the union's anti-aliased edges differ from those of
 * the rectangles painted over each other by at most 21/255 in a channel, on
 * 0.2 % of a waveform's pixels); a thousand strokes of two points (pljoin
 * each) 44 M, one stroke of a thousand segments 133 M, and a filled polygon
 * through PLplot more (its cairo driver strokes the outline too). */
static void draw_band(const prep_series *s, cairo_t *cr, int w, int h, double width_px,
                      PLINT colour)
{
    PLFLT nx0, nx1, ny0, ny1, wx0, wx1, wy0, wy1;
    plgvpd(&nx0, &nx1, &ny0, &ny1);
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    double sx = (nx1 - nx0) * w / (wx1 - wx0), sy = (ny1 - ny0) * h / (wy1 - wy0);
    double pad = 0.5 * width_px;
    cairo_save(cr);
    cairo_identity_matrix(cr);
    cairo_rectangle(cr, nx0 * w, h - ny1 * h, (nx1 - nx0) * w, (ny1 - ny0) * h);
    cairo_clip(cr); /* as PLplot clips its own lines to the viewport */
    cairo_set_source_rgb(cr, palette[colour][0] / 255.0, palette[colour][1] / 255.0,
                         palette[colour][2] / 255.0);
    cairo_new_path(cr);
    size_t k = s->n / 4; /* columns */
    for (size_t j = 0; j < k; j++) {
        double x = 0.5 * (s->x[2 * j] + s->x[2 * j + 1]);
        double hi = s->y[2 * j], lo = s->y[s->n - 1 - 2 * j];
        double px = nx0 * w + (x - wx0) * sx;
        double top = h - (ny0 * h + (hi - wy0) * sy) - 2.0 * pad;
        double bottom = h - (ny0 * h + (lo - wy0) * sy) + 2.0 * pad;
        cairo_rectangle(cr, px - pad, top, 2.0 * pad, bottom - top);
        cairo_fill(cr);
    }
    cairo_restore(cr);
}

/* A band as one polyline for a vector file: up column j's extent, down
 * the next one's, so each link runs between two columns' tops or bottoms
 * (inside their extents).  A path of 2 points a column is a fraction of
 * the size and the time of a stroke per column in an SVG. */
static void draw_band_path(const prep_series *s, double pad)
{
    size_t k = s->n / 4;
    PLFLT *x = malloc(2 * k * sizeof *x), *y = malloc(2 * k * sizeof *y);
    for (size_t j = 0; x && y && j < k; j++) {
        double xc = 0.5 * (s->x[2 * j] + s->x[2 * j + 1]);
        double hi = s->y[2 * j] + pad, lo = s->y[s->n - 1 - 2 * j] - pad;
        x[2 * j] = x[2 * j + 1] = xc;
        y[2 * j] = j % 2 ? hi : lo;
        y[2 * j + 1] = j % 2 ? lo : hi;
    }
    if (x && y)
        plline((PLINT)(2 * k), x, y);
    for (size_t j = 0; !(x && y) && j < k; j++) /* out of memory: a stroke a column */
        pljoin(0.5 * (s->x[2 * j] + s->x[2 * j + 1]), s->y[s->n - 1 - 2 * j] - pad,
               0.5 * (s->x[2 * j] + s->x[2 * j + 1]), s->y[2 * j] + pad);
    free(x);
    free(y);
}

/* cr: the PNG's cairo context (NULL for the SVG), of a w x h px page. */
static void draw_panel(const prep_panel *pp, double vx0, double vx1, double vy0, double vy1,
                       cairo_t *cr, int w, int h)
{
    const ds_plot_panel *p = pp->p;
    char buf[MAX_LABEL];
    const char *yopt = p->log_y ? "bcnstvl" : "bcnstv";
    plvpor(vx0, vx1, vy0, vy1);
    plwind(pp->x0, pp->x1, pp->y0, pp->y1);
    if (p->span_x0 < p->span_x1) {
        PLFLT x[4] = {p->span_x0, p->span_x1, p->span_x1, p->span_x0};
        PLFLT y[4] = {pp->y0, pp->y0, pp->y1, pp->y1};
        plcol0(COL_SPAN);
        plfill(4, x, y);
    }
    plcol0(COL_GRID);
    plwidth(1.0);
    plbox("g", 0, 0, p->log_y ? "gl" : "g", 0, 0);
    draw_markers(pp); /* behind the data, so a peak at a marker stays whole */
    for (size_t i = 0; i < p->nseries; i++) {
        const prep_series *s = &pp->series[i];
        if (s->n < 2)
            continue;
        plcol0(colour_index(p->series[i].colour, i, DS_PLOT_AUTO));
        if (s->band) {
            plwidth(1.5);
            PLINT c = colour_index(p->series[i].colour, i, DS_PLOT_AUTO);
            if (cr)
                draw_band(s, cr, w, h, 1.5, c);
            else /* its joins reach beyond the vertices as a line's do */
                draw_band_path(s, 0.0);
            continue;
        }
        dashed(p->series[i].dashed);
        plwidth(p->series[i].dashed ? 2.0 : 1.5);
        plline((PLINT)s->n, s->x, s->y);
        dashed(0);
    }
    plcol0(DS_PLOT_BLACK);
    plwidth(1.2);
    plbox("bcnst", 0, 0, yopt, 0, 0);
    if (p->xlabel) plmtex("b", 3.0, 0.5, 0.5, esc(p->xlabel, buf, sizeof buf));
    if (p->ylabel) plmtex("l", 5.4, 0.5, 0.5, esc(p->ylabel, buf, sizeof buf));
    if (p->title && *p->title)
        plmtex("t", LAY_TOP * 0.5 + LAY_ROW * (double)pp->nrows + 0.3, 0.0, 0.0, esc(p->title, buf, sizeof buf));
    draw_legend(pp);
}

static double panel_pad_top(const prep_panel *pp)
{
    return LAY_TOP + LAY_ROW * (double)pp->nrows + (pp->p->title && *pp->p->title ? LAY_PTITLE : 0.0);
}

static void draw_field(const ds_plot_field *f);

static void draw_figure(const prep_figure *pf, cairo_t *cr)
{
    if (pf->field) {
        draw_field(pf->field);
        return;
    }
    const ds_plot_figure *fig = pf->fig;
    double ch = char_px(pf->width, pf->height);
    double W = (double)pf->width / ch, H = (double)pf->height / ch; /* page in char heights */
    double top = fig->title && *fig->title ? LAY_TITLE : 0.6;
    double pads = top;
    for (size_t k = 0; k < fig->npanels; k++)
        pads += panel_pad_top(&pf->panel[k]) + LAY_BOTTOM;
    double box_h = (H - pads) / (double)fig->npanels;
    if (box_h < 2.0) box_h = 2.0;
    pladv(0);
    double y = H - top; /* running top edge, char heights from the bottom */
    for (size_t k = 0; k < fig->npanels; k++) {
        const prep_panel *pp = &pf->panel[k];
        double ytop = y - panel_pad_top(pp);
        double ybot = ytop - box_h;
        double vy0 = fmax(ybot / H, 0.0), vy1 = fmin(ytop / H, 1.0);
        draw_panel(pp, LAY_LEFT / W, 1.0 - LAY_RIGHT / W, vy0, vy1,
                   cr, pf->width, pf->height);
        if (k == 0 && fig->title && *fig->title) {
            char buf[MAX_LABEL];
            plschr(0.0, 1.2);
            double disp = (H - ytop - 1.0) / 1.2 - 0.1; /* title's baseline near the page top */
            plcol0(DS_PLOT_BLACK);
            plmtex("t", disp - 0.2, 0.5, 0.5, esc(fig->title, buf, sizeof buf));
            plschr(0.0, 1.0);
        }
        y = ybot - LAY_BOTTOM;
    }
}

static void abort_handler(PLCHAR_VECTOR msg)
{
    snprintf(plot_abort_msg, sizeof plot_abort_msg, "%s", msg ? msg : "");
}

static int device_available(const char *dev)
{
    const char *menu_arr[128], *name_arr[128];
    const char **menu = menu_arr, **name = name_arr;
    int n = 128;
    plgDevs(&menu, &name, &n);
    for (int i = 0; i < n && i < 128; i++)
        if (name[i] && strcmp(name[i], dev) == 0)
            return 1;
    return 0;
}

/* With plot_lock held: a fresh stream drawing pf, into fp (a file device,
 * which closes fp at plend1) or, with fp NULL, onto the cairo context cr
 * ("extcairo": the PNG's image surface).  Returns 0, or -1 if the device is
 * missing (fp is then still open), or 1 if PLplot aborted (message in
 * plot_abort_msg). */
static int render_locked(const prep_figure *pf, const char *dev, FILE *fp, cairo_t *cr)
{
    if (!device_available(dev))
        return -1;
    PLINT strm = 0;
    plot_abort_msg[0] = '\0';
    plsabort(abort_handler);
    plmkstrm(&strm);
    plsdev(dev);
    if (fp)
        plsfile(fp);
    plspage(0.0, 0.0, (PLINT)pf->width, (PLINT)pf->height, 0, 0);
    plscmap0n(NCOL0);
    for (PLINT i = 0; i < NCOL0; i++)
        plscol0(i, palette[i][0], palette[i][1], palette[i][2]);
    plscolbg(255, 255, 255);
    plinit();
    if (cr)
        pl_cmd(PLESC_DEVINIT, cr);
    plschr(0.0, 1.0);
    draw_figure(pf, cr);
    plend1();
    plsabort(NULL);
    return plot_abort_msg[0] ? 1 : 0;
}

/* Bytes to allocate for an image of `bytes` bytes of pixels: from
 * DS_LARGE_HUGE_BYTES on, whole 2 MiB pages (ds_large_alloc maps them for
 * transparent huge pages: a default figure's 3.84 MB of pixels are then 2
 * page faults, not 940; cairo's own surfaces were 1 850 of the 5 100 page
 * faults of a default run, at about 9 us each on the machine measured),
 * the rest of the last page room for the PNG's zlib stream (png_write.h);
 * below, the pixels only. */
static size_t pixels_bytes(size_t bytes)
{
    const size_t huge = (size_t)2 << 20;
    return bytes >= DS_LARGE_HUGE_BYTES && bytes <= SIZE_MAX - huge ? (bytes + huge - 1) / huge * huge
                                                                   : bytes;
}

/* The PNG: PLplot's extcairo device draws onto an image surface of ours,
 * painted white first (the same cairo rendering as pngcairo), under the
 * lock; png_write.c encodes its pixels outside the lock.  (memcairo, the
 * device used before, copied a buffer of ours into its surface and back,
 * pixel by pixel: 115 M instructions for a run's 4 figures.)  Same returns
 * as render_locked, and 2 if out of memory; fp is closed here in every
 * case but -1. */
static int render_png(const prep_figure *pf, FILE *fp, char *msg, size_t cap)
{
    int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, pf->width);
    size_t bytes = stride > 0 ? (size_t)stride * (size_t)pf->height : 0;
    size_t held = pixels_bytes(bytes); /* px's length */
    unsigned char *px = bytes ? ds_large_alloc(held) : NULL;
    cairo_surface_t *s = px ? cairo_image_surface_create_for_data(px, CAIRO_FORMAT_RGB24,
                                                                  pf->width, pf->height, stride)
                            : NULL;
    cairo_t *cr = s ? cairo_create(s) : NULL;
    if (!cr || cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
        if (cr)
            cairo_destroy(cr);
        cairo_surface_destroy(s);
        ds_large_free(px);
        snprintf(msg, cap, "out of memory for a %d x %d image", pf->width, pf->height);
        fclose(fp);
        return 2;
    }
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    pthread_mutex_lock(&plot_lock);
    int r = render_locked(pf, "extcairo", NULL, cr);
    snprintf(msg, cap, "%s", plot_abort_msg);
    pthread_mutex_unlock(&plot_lock);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    int enc = r == 0 ? ds_png_write_rgb24(fp, px, (size_t)stride, held, pf->width, pf->height)
                     : 0;
    if (enc == -2)
        snprintf(msg, cap, "out of memory encoding a %d x %d PNG", pf->width, pf->height);
    else if (enc != 0)
        snprintf(msg, cap, "the PNG could not be encoded");
    if (enc != 0)
        r = enc == -2 ? 2 : 1;
    cairo_surface_destroy(s);
    ds_large_free(px);
    if (r < 0)
        return r;
    if (fclose(fp) != 0 && r == 0) {
        snprintf(msg, cap, "the PNG could not be written");
        r = 1;
    }
    return r;
}

/* cairo's SVG surface writes width="1200pt" height="800pt" with a viewBox of
 * the same numbers; make them px (same length, so patched in place), which
 * is the size that was asked for.  No fsync, as in ds_outfile_commit: the
 * rename after a complete write is atomic for every reader (8 fsyncs were
 * ~10 % of a default run with its figures). */
static int finish_tmp(const char *tmp, int svg)
{
    FILE *fp = fopen(tmp, svg ? "r+b" : "rb");
    if (!fp)
        return -1;
    int bad = 0;
    if (svg) {
        char head[1024];
        size_t n = fread(head, 1, sizeof head - 1, fp);
        head[n] = '\0';
        const char *attr[2] = {" width=\"", " height=\""};
        for (int a = 0; a < 2 && !bad; a++) {
            char *p = strstr(head, attr[a]);
            char *q = p ? strchr(p + strlen(attr[a]), '"') : NULL;
            if (q && q - p > 2 && q[-2] == 'p' && q[-1] == 't') {
                bad |= fseek(fp, (long)(q - 2 - head), SEEK_SET) != 0;
                bad |= fwrite("px", 1, 2, fp) != 2;
            }
        }
        bad |= fflush(fp) != 0;
    }
    struct stat st;
    bad |= fstat(fileno(fp), &st) != 0 || st.st_size == 0;
    bad |= fclose(fp) != 0;
    return bad ? -1 : 0;
}

static int render_file(const prep_figure *pf, const char *dev, const char *path, ds_error *err)
{
    char tmp[DS_PATH_MAX + 64];
    ds_outfile_tmpname(tmp, sizeof tmp, path);
    FILE *fp = fopen(tmp, "wb");
    if (!fp)
        return ds_error_set(err, DS_ERR_IO, "cannot write plot %s: %s", path, strerror(errno));
    char msg[sizeof plot_abort_msg];
    int r;
    if (strcmp(dev, "extcairo") == 0) {
        r = render_png(pf, fp, msg, sizeof msg);
    } else {
        pthread_mutex_lock(&plot_lock);
        r = render_locked(pf, dev, fp, NULL);
        memcpy(msg, plot_abort_msg, sizeof msg);
        pthread_mutex_unlock(&plot_lock);
    }
    if (r < 0) {
        fclose(fp);
        remove(tmp);
        return ds_error_set(err, DS_ERR_IO, "cannot write plot %s: PLplot driver \"%s\" is not installed (package plplot-driver-cairo)", path, dev);
    }
    if (r > 0) {
        remove(tmp);
        return ds_error_set(err, r == 2 ? DS_ERR_NOMEM : DS_ERR_IO, "cannot write plot %s: %s%s",
                            path, r == 2 ? "" : "PLplot: ", msg);
    }
    if (finish_tmp(tmp, strcmp(dev, "svgcairo") == 0) != 0) {
        remove(tmp);
        return ds_error_set(err, DS_ERR_IO, "cannot write plot %s: the %s driver produced an empty or unwritable file", path, dev);
    }
    return ds_outfile_rename(tmp, path, err);
}

ds_plot_panel ds_plot_panel_default(void)
{
    ds_plot_panel p;
    memset(&p, 0, sizeof p);
    p.xmin = p.xmax = p.ymin = p.ymax = NAN;
    p.span_x0 = p.span_x1 = NAN;
    return p;
}

int ds_plot_write(const ds_plot_figure *fig, const char *path_stem, int width_px, int height_px, ds_error *err)
{
    int st = validate(fig, path_stem, width_px, height_px, err);
    if (st)
        return st;
    char png[DS_PATH_MAX], svg[DS_PATH_MAX];
    if (snprintf(png, sizeof png, "%s.png", path_stem) >= (int)sizeof png ||
        snprintf(svg, sizeof svg, "%s.svg", path_stem) >= (int)sizeof svg)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s.png is longer than the %d-byte limit",
                            path_stem, DS_PATH_MAX - 1);
    unsigned want = fig->formats & (DS_PLOT_PNG | DS_PLOT_SVG);
    if (!want)
        want = DS_PLOT_PNG | DS_PLOT_SVG;
    prep_figure pf;
    st = prepare(fig, width_px, height_px, &pf, err);
    if (!st && (want & DS_PLOT_PNG))
        st = render_file(&pf, "extcairo", png, err);
    if (!st && (want & DS_PLOT_SVG)) {
        st = render_file(&pf, "svgcairo", svg, err);
        if (st && (want & DS_PLOT_PNG))
            remove(png); /* both or neither */
    }
    prep_free(&pf);
    return st;
}

/* ---- colour maps of fields */

#define FIELD_LEVELS 128 /* colours of the scale */

/* Finite range of the field, or NaN if it has no finite value. */
static void field_range(const ds_plot_field *f, double *lo, double *hi)
{
    *lo = f->vmin;
    *hi = f->vmax;
    if (isnan(*lo) || isnan(*hi)) {
        double a, b;
        if (!finite_range(f->v, (size_t)f->nx * (size_t)f->ny, &a, &b))
            a = b = NAN;
        if (isnan(*lo))
            *lo = a;
        if (isnan(*hi))
            *hi = b;
    }
    if (*lo == *hi) {
        *lo -= 0.5;
        *hi += 0.5;
    }
}

/* A dark-blue -> teal -> yellow scale (close to viridis). */
static void field_colours(void)
{
    static const PLFLT pos[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
    static const PLFLT r[5] = {0.267, 0.231, 0.129, 0.369, 0.993};
    static const PLFLT g[5] = {0.005, 0.322, 0.569, 0.788, 0.906};
    static const PLFLT b[5] = {0.329, 0.546, 0.553, 0.383, 0.144};
    plscmap1n(FIELD_LEVELS);
    plscmap1l(1, 5, pos, r, g, b, NULL);
}

static void draw_field(const ds_plot_field *f)
{
    char buf[MAX_LABEL];
    double lo, hi;
    field_range(f, &lo, &hi);
    const double hx = (f->x1 - f->x0) / (f->nx - 1), hy = (f->y1 - f->y0) / (f->ny - 1);
    const double xa = f->x0 - 0.5 * hx, xb = f->x1 + 0.5 * hx;
    const double ya = f->y0 - 0.5 * hy, yb = f->y1 + 0.5 * hy;
    pladv(0);
    plvpor(0.10, 0.80, 0.12, 0.88);
    plwind(xa, xb, ya, yb);
    field_colours();
    /* PLplot's matrix is [x][y]; plimagefr leaves out values outside
     * [lo, hi], so cells at or below the floor show the white page when
     * floor_white. */
    PLFLT **m = NULL;
    plAlloc2dGrid(&m, f->nx, f->ny);
    for (int i = 0; i < f->nx; i++)
        for (int j = 0; j < f->ny; j++) {
            const double v = f->v[(size_t)j * (size_t)f->nx + (size_t)i];
            m[i][j] = (f->floor_white && !(v > lo)) || !isfinite(v) ? lo - (hi - lo) : v;
        }
    /* plimagefr spreads the nx values over [xmin, xmax] as nx - 1 steps
     * between corners: the cell centres' range, drawn exactly. */
    plimagefr((PLFLT_MATRIX)m, f->nx, f->ny, f->x0, f->x1, f->y0, f->y1, lo, hi, lo, hi, NULL,
              NULL);
    if (f->outline) {
        PLFLT *xg = ds_calloc((size_t)f->nx, sizeof(PLFLT)), *yg = ds_calloc((size_t)f->ny, sizeof(PLFLT));
        if (xg && yg) {
            for (int i = 0; i < f->nx; i++) {
                xg[i] = f->x0 + hx * i;
                for (int j = 0; j < f->ny; j++)
                    m[i][j] = f->v[(size_t)j * (size_t)f->nx + (size_t)i];
            }
            for (int j = 0; j < f->ny; j++)
                yg[j] = f->y0 + hy * j;
            PLcGrid grid = {xg, yg, NULL, f->nx, f->ny, 0};
            PLFLT level = f->outline_level;
            plcol0(DS_PLOT_BLACK);
            plwidth(1.5);
            plcont((PLFLT_MATRIX)m, f->nx, f->ny, 1, f->nx, 1, f->ny, &level, 1, pltr1, &grid);
        }
        free(xg);
        free(yg);
    }
    plFree2dGrid(m, f->nx, f->ny);
    plcol0(DS_PLOT_BLACK);
    plwidth(1.2);
    plbox("bcnst", 0, 0, "bcnstv", 0, 0);
    if (f->xlabel) plmtex("b", 3.0, 0.5, 0.5, esc(f->xlabel, buf, sizeof buf));
    if (f->ylabel) plmtex("l", 4.4, 0.5, 0.5, esc(f->ylabel, buf, sizeof buf));
    if (f->title) {
        plschr(0.0, 0.9);
        plmtex("t", 1.5, 0.5, 0.5, esc(f->title, buf, sizeof buf));
        plschr(0.0, 1.0);
    }
    /* the colour bar, right of the box */
    PLFLT bw, bh;
    const PLINT label_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
    char lab[MAX_LABEL];
    esc(f->barlabel ? f->barlabel : "", lab, sizeof lab);
    const char *labels[1] = {lab};
    const char *axis_opts[1] = {"bcvtm"};
    const PLFLT ticks[1] = {0.0};
    const PLINT sub_ticks[1] = {0};
    const PLINT n_values[1] = {2};
    const PLFLT range[2] = {lo, hi};
    const PLFLT *values[1] = {range};
    plcolorbar(&bw, &bh, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.03, 0.0,
               0.04, 1.0, 0, DS_PLOT_BLACK, 1, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1,
               axis_opts, ticks, sub_ticks, n_values, values);
}

int ds_plot_field_write(const ds_plot_field *f, const char *path_stem, int width_px,
                        int height_px, ds_error *err)
{
    if (!f || !f->v || !path_stem || !*path_stem || f->nx < 2 || f->ny < 2 ||
        !(f->x0 < f->x1) || !(f->y0 < f->y1))
        return ds_error_set(err, DS_ERR_INPUT,
                            "ds_plot_field_write: a field of at least 2 x 2 values on increasing "
                            "axes and a path stem must be given");
    if (width_px < DS_PLOT_MIN_SIZE || width_px > DS_PLOT_MAX_SIZE || height_px < DS_PLOT_MIN_SIZE ||
        height_px > DS_PLOT_MAX_SIZE)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s: size %d×%d px is outside %d..%d px",
                            path_stem, width_px, height_px, DS_PLOT_MIN_SIZE, DS_PLOT_MAX_SIZE);
    double lo, hi;
    field_range(f, &lo, &hi);
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi))
        return ds_error_set(err, DS_ERR_INPUT, "plot %s: the field has no finite range", path_stem);
    char png[DS_PATH_MAX], svg[DS_PATH_MAX];
    if (snprintf(png, sizeof png, "%s.png", path_stem) >= (int)sizeof png ||
        snprintf(svg, sizeof svg, "%s.svg", path_stem) >= (int)sizeof svg)
        return ds_error_set(err, DS_ERR_INPUT, "plot %s.png is longer than the %d-byte limit",
                            path_stem, DS_PATH_MAX - 1);
    prep_figure pf;
    memset(&pf, 0, sizeof pf);
    pf.field = f;
    pf.width = width_px;
    pf.height = height_px;
    int st = render_file(&pf, "extcairo", png, err);
    if (!st) {
        st = render_file(&pf, "svgcairo", svg, err);
        if (st)
            remove(png); /* both or neither */
    }
    return st;
}
