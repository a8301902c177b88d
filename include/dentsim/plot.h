/* dentsim/plot.h — figures written as PNG and SVG with PLplot.
 *
 * Why PLplot rather than drawing with cairo directly: PLplot gives axes,
 * tick placement and tick labels (linear and logarithmic), axis labels,
 * grids, line styles and legends for free, and its cairo drivers
 * ("extcairo" for the PNG, onto a cairo image surface encoded with libpng
 * and libdeflate; "svgcairo"; package plplot-driver-cairo) still render with
 * cairo and pango (anti-aliased lines, UTF-8 text such as "µm", "m/s²",
 * "2×BPFO").  Hand-writing tick selection and label layout on raw cairo
 * would be more code to get right than the rest of this module.
 *
 * Two layers:
 *   - ds_plot_write() draws a generic ds_plot_figure (one or two stacked
 *     panels of x-y series, vertical marker lines with labels, optional log
 *     y axis, fixed or automatic limits) to path_stem.png and path_stem.svg;
 *   - ds_plot_waveform/_spectrum/_envelope/_profile/_force draw the specific
 *     dentsim figures from plain arrays (SI units in, display units such as
 *     ms, mm, µm chosen here), so this module depends on no other module
 *     except outfile.h and status.h.
 *
 * Files: each is written under a temporary name in the same directory and
 * renamed into place when complete (dentsim/outfile.h); on any failure no
 * file of that call is left behind under its final name or the temporary
 * one (a PNG already renamed into place before the SVG failed is removed
 * too).  The SVG's width/height attributes are the requested pixel size
 * (unitless, i.e. CSS px), its viewBox the same.
 *
 * Text is literal: PLplot's escape character '#' is escaped, so labels
 * cannot use PLplot's #u/#d sequences; use Unicode (a_x, m/s², µm) instead.
 * The cairo SVG driver draws text as glyph outlines (<symbol>/<use>, one
 * <use> per character), not as <text> elements, so the SVG cannot
 * be searched for its labels.
 *
 * Thread safety: PLplot keeps global state (its stream table, the current
 * stream, the abort handler, the C locale it switches while drawing), so
 * every PLplot call in the library runs under one mutex inside
 * src/plot/plot.c.  It is the only lock in dentsim's plotting code; figures
 * from parallel cases are drawn one at a time, which costs little next to
 * a simulation.  Data arrays are borrowed for the duration of the call.
 * (PLplot also sets LC_NUMERIC to "C" while drawing and restores it; dentsim
 * never leaves the "C" locale, so other threads see no change.)
 *
 * Large series (more points than 2 per pixel column) are decimated for
 * drawing to the minimum and maximum of each pixel column, in the order they
 * occur, so peaks (impacts) survive and files stay small.  This requires x
 * to be non-decreasing; other series are drawn point by point.  Non-finite
 * points are skipped.
 */
#ifndef DENTSIM_PLOT_H
#define DENTSIM_PLOT_H

#include <stddef.h>
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DS_PLOT_WIDTH 1200      /* default figure width, px */
#define DS_PLOT_HEIGHT 800      /* default figure height, px */
#define DS_PLOT_MIN_SIZE 200    /* smallest accepted width/height, px */
#define DS_PLOT_MAX_SIZE 8000   /* largest accepted width/height, px */
#define DS_PLOT_MAX_PANELS 2

/* Colours.  DS_PLOT_AUTO (0, so a zeroed struct gets it) means "the
 * element's default": series i of a panel takes palette colour i+1 in
 * turn, markers are red. */
typedef enum ds_plot_colour {
    DS_PLOT_AUTO = 0,
    DS_PLOT_BLUE, DS_PLOT_ORANGE, DS_PLOT_GREEN, DS_PLOT_RED,
    DS_PLOT_PURPLE, DS_PLOT_BROWN, DS_PLOT_PINK, DS_PLOT_GREY,
    DS_PLOT_OLIVE, DS_PLOT_CYAN, DS_PLOT_BLACK,
    DS_PLOT_NCOLOURS
} ds_plot_colour;

/* One x-y line.  x, y are in display units (whatever the axis labels say). */
typedef struct ds_plot_series {
    const double *x;       /* n abscissae, borrowed; non-decreasing to be decimated */
    const double *y;       /* n ordinates, borrowed */
    size_t n;              /* number of points (a series with n < 2 draws nothing) */
    const char *label;     /* legend text; NULL or "" keeps it out of the legend */
    ds_plot_colour colour; /* DS_PLOT_AUTO: by position in the panel */
    int dashed;            /* non-zero: dashed line (e.g. a reference level) */
} ds_plot_series;

/* A vertical line across a panel at x with a text label near its top
 * (characteristic frequencies).  Markers outside the x range are not drawn. */
typedef struct ds_plot_marker {
    double x;              /* position, x display units */
    const char *label;     /* text, may be NULL */
    ds_plot_colour colour; /* DS_PLOT_AUTO: red */
} ds_plot_marker;

/* One panel: a box with axes, grid, series, markers and a legend of the
 * labelled series (top right). */
typedef struct ds_plot_panel {
    const char *title;     /* small left-aligned title above the box; may be NULL */
    const char *xlabel;    /* with units, e.g. "t (ms)" */
    const char *ylabel;    /* with units, e.g. "a_x (m/s²)" */
    const ds_plot_series *series; /* nseries series, borrowed */
    size_t nseries;
    const ds_plot_marker *markers; /* nmarkers markers, borrowed; may be NULL */
    size_t nmarkers;
    int log_y;             /* non-zero: logarithmic y axis; y <= 0 is floored
                              to the axis minimum (auto: max y * 1e-6 or the
                              smallest positive y, whichever is larger) */
    /* Axis limits in display units; NaN: automatic (x: data range of all
     * series; y: range of the data inside the x limits plus 5 %). */
    double xmin, xmax, ymin, ymax;
    /* A lightly shaded band span_x0 <= x <= span_x1 behind the data (e.g.
     * the window shown zoomed in the next panel); none if !(x0 < x1). */
    double span_x0, span_x1;
} ds_plot_panel;

/* The files a figure is written to (bits; 0 means both). */
#define DS_PLOT_PNG 1u  /* path_stem.png */
#define DS_PLOT_SVG 2u  /* path_stem.svg */

/* A figure: a title over 1 or 2 panels stacked top to bottom. */
typedef struct ds_plot_figure {
    const char *title;     /* figure title; may be NULL */
    const ds_plot_panel *panels; /* npanels panels, borrowed */
    size_t npanels;        /* 1 .. DS_PLOT_MAX_PANELS */
    unsigned formats;      /* DS_PLOT_PNG | DS_PLOT_SVG; 0: both */
} ds_plot_figure;

/* A panel with all limits automatic and everything else empty. */
ds_plot_panel ds_plot_panel_default(void);

/* Draw fig to path_stem.png and path_stem.svg, or the one fig->formats
 * names (width_px × height_px each,
 * within DS_PLOT_MIN_SIZE..DS_PLOT_MAX_SIZE).  The directory must exist.
 * Returns DS_OK; DS_ERR_INPUT for a malformed figure (no panels, too many,
 * NULL arrays, limits with min >= max, size out of range, no finite data
 * and no limits); DS_ERR_IO if a file cannot be written or the PLplot cairo
 * driver is not installed; DS_ERR_NOMEM.  On failure neither file exists
 * afterwards.  Thread-safe (serialised, see above). */
int ds_plot_write(const ds_plot_figure *fig, const char *path_stem,
                  int width_px, int height_px, ds_error *err);

/* A scalar field on a uniform grid of cells, drawn as a colour map with a
 * colour bar (a perceptually uniform dark-blue-to-yellow scale, white
 * where v <= vmin when floor_white) and, optionally, the contour where v
 * first exceeds outline_level (e.g. the edge of a contact patch). */
typedef struct ds_plot_field {
    const char *title;     /* may be NULL */
    const char *xlabel, *ylabel; /* with units, e.g. "x, rolling (mm)" */
    const char *barlabel;  /* the colour bar's, with units, e.g. "p (GPa)" */
    const double *v;       /* nx * ny values, x fastest (v[j nx + i]), display units, borrowed */
    int nx, ny;            /* >= 2 each */
    double x0, x1;         /* centres of the first and last column, display units, x0 < x1 */
    double y0, y1;         /* centres of the first and last row, y0 < y1 */
    double vmin, vmax;     /* colour range; NaN: the finite data range */
    int floor_white;       /* non-zero: cells with v <= vmin are white (p = 0 outside a patch) */
    int outline;           /* non-zero: draw the contour v = outline_level in black */
    double outline_level;
} ds_plot_field;

/* Draw f to path_stem.png and path_stem.svg as ds_plot_write does (same
 * sizes, errors, atomicity and thread safety). */
int ds_plot_field_write(const ds_plot_field *f, const char *path_stem, int width_px,
                        int height_px, ds_error *err);

/* ---- The dentsim figures.  Each writes dir/stem.png and dir/stem.svg (the
 * ones `formats` names, DS_PLOT_PNG | DS_PLOT_SVG, where it takes one; 0:
 * both) at DS_PLOT_WIDTH × DS_PLOT_HEIGHT, creating dir if missing.  Arrays
 * are borrowed, in SI units; errors as ds_plot_write(). */

/* Acceleration waveform: the whole record on top (t in s), and below a zoom
 * on [zoom_t0, zoom_t1] (s, shown in ms; y scaled to the zoomed data), e.g.
 * one dent passage; the zoom window is shaded on the top panel.  If
 * zoom_t1 <= zoom_t0 (or either is NaN) only the top panel is drawn.
 * ylabel e.g. "a_x (m/s²)"; NULL: "acceleration (m/s²)". */
int ds_plot_waveform(const char *dir, const char *stem, const double *t,
                     const double *a, size_t n, double zoom_t0, double zoom_t1,
                     const char *ylabel, unsigned formats, ds_error *err);

/* Amplitude spectrum amp(f), f in Hz, shown on 0..fmax (fmax <= 0 or NaN:
 * the whole f range); log_y non-zero: logarithmic amplitude axis.
 * ylabel NULL: "amplitude (m/s²)". */
int ds_plot_spectrum(const char *dir, const char *stem, const double *f,
                     const double *amp, size_t n, double fmax, int log_y,
                     const char *ylabel, unsigned formats, ds_error *err);

/* Envelope spectrum amp(f) on 0..fmax Hz with the characteristic
 * frequencies markers[i].x (Hz) drawn as dashed vertical lines labelled
 * markers[i].label ("BPFO", "2×BPFO", "BPFI", "FTF", "BSF"); markers beyond
 * fmax are left out.  ylabel NULL: "squared envelope (m²/s⁴)". */
int ds_plot_envelope(const char *dir, const char *stem, const double *f,
                     const double *amp, size_t n, double fmax,
                     const ds_plot_marker *markers, size_t nmarkers,
                     const char *ylabel, unsigned formats, ds_error *err);

/* Dent profile z(s) and finite-ball envelope e(s) (s, z, e in m; shown as
 * s in mm, z and e in µm).  e may be NULL (only z is drawn). */
int ds_plot_profile(const char *dir, const char *stem, const double *s,
                    const double *z, const double *e, size_t n, ds_error *err);

/* One ball's contact force Q(t) through a dent passage (t in s shown in ms,
 * Q in N) with the healthy load q_healthy (N) as a dashed horizontal line
 * (left out if NaN). */
int ds_plot_force(const char *dir, const char *stem, const double *t,
                  const double *q, size_t n, double q_healthy, unsigned formats,
                  ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
