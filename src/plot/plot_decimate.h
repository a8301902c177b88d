/* plot_decimate.h — internal: a dense series reduced to its pixel columns.
 *
 * The window [x0, x1] is cut into ncols equal pixel columns; sample i lies
 * in column c = floor((x_i - x0) / (x1 - x0) * ncols) (the last column
 * also takes x_i == x1).  Of each column the minimum and maximum of its
 * finite samples are kept, exactly (no interpolation), with the indices of
 * its first and last sample, so that a figure drawn from them shows every
 * extreme (an impact's peak) that a drawing of all points would, at the
 * cost of ncols columns whatever the record's length. */
#ifndef DS_PLOT_DECIMATE_H
#define DS_PLOT_DECIMATE_H

#include <stddef.h>

typedef struct ds_plot_column {
    double lo, hi;       /* min and max of the column's finite y */
    size_t first, last;  /* indices of its first and last finite sample */
    size_t count;        /* finite samples in it; 0: lo, hi, first, last unset */
} ds_plot_column;

/* Fill col[0..ncols-1] from the n samples (x non-decreasing where finite;
 * samples with a non-finite x or y, or x outside [x0, x1], are skipped).
 * Requires x0 < x1 and ncols >= 1. */
void ds_plot_columns(const double *x, const double *y, size_t n, double x0, double x1,
                     size_t ncols, ds_plot_column *col);

/* The points of a series inside the window [x0, x1] of x = k t (k > 0):
 * [*i0, *i1), those with x_i0 >= x0 up to the last with x <= x1, when t is
 * non-decreasing where it is not NaN; else [0, n).  Returns whether t is
 * sorted.  One rule for the figure that draws the series and for a caller
 * that copies only its window (the same comparisons on the same values). */
int ds_plot_window(const double *t, size_t n, double k, double x0, double x1, size_t *i0,
                   size_t *i1);

#endif
