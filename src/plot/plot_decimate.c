/* plot_decimate.c — min/max per pixel column (see plot_decimate.h). */
#include "plot_decimate.h"

#include <math.h>
#include <string.h>

void ds_plot_columns(const double *x, const double *y, size_t n, double x0, double x1,
                     size_t ncols, ds_plot_column *col)
{
    memset(col, 0, ncols * sizeof *col);
    double scale = (double)ncols / (x1 - x0);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i]) || x[i] < x0 || x[i] > x1)
            continue;
        double f = floor((x[i] - x0) * scale);
        size_t c = f >= (double)ncols ? ncols - 1 : (size_t)f;
        ds_plot_column *k = &col[c];
        if (k->count == 0) {
            k->lo = k->hi = y[i];
            k->first = i;
        } else {
            if (y[i] < k->lo) k->lo = y[i];
            if (y[i] > k->hi) k->hi = y[i];
        }
        k->last = i;
        k->count++;
    }
}

int ds_plot_window(const double *t, size_t n, double k, double x0, double x1, size_t *i0,
                   size_t *i1)
{
    double last = -INFINITY;
    int sorted = 1;
    for (size_t i = 0; i < n && sorted; i++)
        if (!isnan(t[i])) {
            sorted = !(t[i] < last);
            last = t[i];
        }
    *i0 = 0, *i1 = n;
    if (sorted) {
        while (*i0 < n && !(t[*i0] * k >= x0))
            ++*i0;
        while (*i1 > *i0 && !(t[*i1 - 1] * k <= x1))
            --*i1;
    }
    return sorted;
}
