/* csv_format.h — fast CSV number output (internal; see csv_format.c for
 * the accuracy contract: 9 significant digits, relative error < 1e-8). */
#ifndef DS_CSV_FORMAT_H
#define DS_CSV_FORMAT_H

#include <stdio.h>

#define DS_CSV_MAX_COLUMNS 66 /* a time column and up to 64 balls, with room */

/* Format x with 9 significant digits into buf (>= 24 bytes) and return the
 * length (at most 16).  No NUL is written; bytes of buf past the returned
 * length may be overwritten (scratch). */
int ds_csv_format(char *buf, double x);

/* One CSV row "t,v0,...,v{n-1}\n" (n <= DS_CSV_MAX_COLUMNS; more are
 * dropped), built in a local buffer and written with one fwrite; 0, or
 * negative on write error. */
int ds_csv_row(FILE *fp, double t, const double *v, int n);

#endif
