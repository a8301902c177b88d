/* run_internal.h — pieces of ds_run_case shared by its files (internal). */
#ifndef DS_RUN_INTERNAL_H
#define DS_RUN_INTERNAL_H

#include <stdio.h>

#include "dentsim/outfile.h"
#include "dentsim/run.h"

typedef struct ds_run_sink {
    ds_model *model;        /* owned */
    int n_outputs, balls;
    ds_outfile signal;      /* signal.csv, open while streaming */
    ds_outfile forces;      /* forces.csv */
    ds_outfile summary;     /* summary.json */
    ds_moments moments[DS_MAX_OUTPUTS];
    double max_ball_force;  /* N */
    int capture_column;     /* column copied into capture (options.capture) */
    double *capture;        /* captured samples, owned until handed over; NULL: none */
    long capture_n, capture_cap; /* samples held, allocated */
} ds_run_sink;

/* Format x with 9 significant digits into buf (>= 24 bytes, no NUL
 * written); returns the length. */
int ds_csv_format(char *buf, double x);

/* One CSV row "t,v0,...,v{n-1}\n"; negative on write error. */
int ds_csv_row(FILE *fp, double t, const double *v, int n);

/* summary.json (see run.h) into the temporary file f (left open: the
 * caller commits it with the other outputs). */
int ds_run_write_summary(ds_outfile *f, const char *dir, const ds_config *cfg,
                         const ds_run_result *res, ds_error *err);

#endif
