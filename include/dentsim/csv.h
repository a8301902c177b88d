/* dentsim/csv.h — fast CSV number output (src/output/csv_format.c states
 * the accuracy contract: 9 significant digits, relative error < 1e-8). */
#ifndef DENTSIM_CSV_H
#define DENTSIM_CSV_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_CSV_MAX_COLUMNS 66 /* columns formatted per fwrite (a row may have more) */

/* Format x with 9 significant digits into buf (>= 24 bytes) and return the
 * length (at most 16).  No NUL is written; bytes of buf past the returned
 * length may be overwritten (scratch). */
int ds_csv_format(char *buf, double x);

/* One CSV row "t,v0,...,v{n-1}\n", built in a local buffer and written
 * with one fwrite per DS_CSV_MAX_COLUMNS columns; 0, or negative on write
 * error (errno as fwrite left it).  The abscissa t (a time or frequency,
 * 0 <= t < 1e9) is written in fixed point to 1e-12 (coarser only beyond
 * t = 9007, where 2^53 is reached), so a time column is exact to the
 * sample at any rate and duration; the values v in 9 digits as above. */
int ds_csv_row(FILE *fp, double t, const double *v, int n);

/* The rows "j·dt,v[j]\n" for j in [0, n) (a spectrum: dt its bin spacing),
 * each as ds_csv_row writes it, gathered into blocks of 64 KiB, one fwrite
 * each: 0, or negative on write error. */
int ds_csv_series(FILE *fp, double dt, const double *v, size_t n);

#ifdef __cplusplus
}
#endif
#endif
