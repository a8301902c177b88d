/* run_internal.h — pieces of ds_run_case shared by its files (internal). */
#ifndef DS_RUN_INTERNAL_H
#define DS_RUN_INTERNAL_H

#include <stdio.h>

#include <stdbool.h>
#include <stddef.h>

#include "dentsim/outfile.h"
#include "io/csv_format.h"
#include "dentsim/run.h"
#include "dentsim/signal.h"

typedef struct ds_vec {
    double *data;
    size_t n, cap;
} ds_vec;
void ds_vec_free(ds_vec *v);

typedef struct ds_run_sink {
    ds_model *model;        /* owned */
    int n_outputs, balls;
    ds_outfile signal;      /* signal.csv, open while streaming */
    ds_outfile forces;      /* forces.csv */
    ds_outfile summary;     /* summary.json */
    ds_moments moments[DS_MAX_OUTPUTS];
    double max_ball_force;  /* N */
    /* products (run_products.c) */
    int channel_col;        /* output column analysed */
    ds_vec channel;         /* that column, m/s^2 */
    bool keep_all;          /* output.mat: keep t and every column */
    ds_vec all[DS_MAX_OUTPUTS + 1];
    int pass_ball;          /* ball whose force is plotted through a passage, -1: none */
    double pass_time, pass_half; /* centre and half-width of that passage, s */
    ds_vec pass_t, pass_q;  /* s, N */
    ds_analysis analysis;
    bool have_analysis;
} ds_run_sink;

void ds_run_products_init(ds_run_sink *s, const ds_config *cfg);
int ds_run_products_sample(ds_run_sink *s, double t, const double *out, const double *qb);
/* Envelope analysis of the channel; fills res->fault_*. */
int ds_run_products_analyse(ds_run_sink *s, const ds_config *cfg, ds_run_result *res,
                            ds_error *err);
/* spectrum.csv, envelope.csv, signal.mat, plots into dir. */
int ds_run_products_write(const ds_run_sink *s, const char *dir, const ds_config *cfg,
                          const ds_run_result *res, ds_error *err);
void ds_run_products_free(ds_run_sink *s);


/* summary.json (see run.h) into the temporary file f (left open: the
 * caller commits it with the other outputs). */
int ds_run_write_summary(ds_outfile *f, const char *dir, const ds_config *cfg,
                         const ds_run_result *res, const ds_analysis *a, ds_error *err);

#endif
