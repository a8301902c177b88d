/* sim_fixture.h — run a model in memory for physics tests. */
#ifndef DS_TEST_SIM_FIXTURE_H
#define DS_TEST_SIM_FIXTURE_H

#include "dentsim/model.h"
#include "dentsim/params.h"
#include "dentsim/sim.h"

typedef struct sim_trace {
    long n;          /* samples */
    int n_out, balls;
    double fs;       /* Hz */
    double *t;       /* s */
    double *out;     /* [k * n_out + i] */
    double *q;       /* [k * balls + j], N */
    ds_sim_stats stats;
} sim_trace;

/* Simulate cfg (already loaded) into memory; exits the test on failure.
 * `initial` may be NULL (equilibrium). */
void sim_trace_run(sim_trace *tr, const ds_config *cfg, const double *initial);
void sim_trace_free(sim_trace *tr);
/* Column i of the outputs as a new array (caller frees). */
double *sim_trace_column(const sim_trace *tr, int i);
/* Single-sided Hann amplitude spectrum of x (n samples at fs): amp[k] at
 * k fs / n for k in [0, n/2]; caller frees. */
double *sim_amplitude_spectrum(const double *x, long n);
/* Bin of the largest amplitude in [f0, f1]. */
long sim_peak_bin(const double *amp, long n, double fs, double f0, double f1);
/* Median amplitude in [f0, f1]. */
double sim_median(const double *amp, long n, double fs, double f0, double f1);

#endif
