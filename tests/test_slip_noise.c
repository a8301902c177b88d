/* test_slip_noise.c — reproducibility of slip and measurement noise
 * (src/model/slip.c, src/run/run_noise.c), on examples/cwru/or007.ini cut to
 * 1 s (5-DOF, slip 1 %, noise 10 dB, 12 kHz):
 *  - the same seed gives the same signal, bit for bit (every column);
 *  - another seed gives another signal, whose BPFO envelope line lies within
 *    one bin of the first seed's;
 *  - the noise is what was asked: (noisy - clean) has standard deviation
 *    RMS(clean, first 0.1 s) 10^(-SNR/20) within 5 % (10 dB and 20 dB), is
 *    added to acceleration columns only, and slip on changes the signal. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "dentsim/params.h"
#include "dentsim/run.h"
#include "dentsim/signal.h"

typedef struct trace {
    double *x; /* [k * cols + i] */
    long n, cap;
    int cols;
    ds_frequencies f;
    double fs;
} trace;

static int trace_sample(void *ctx, long k, double t, const double *out, const double *qb)
{
    (void)t;
    (void)qb;
    trace *c = ctx;
    if (k < c->cap)
        memcpy(c->x + k * c->cols, out, sizeof(double) * (size_t)c->cols);
    c->n = k + 1;
    return 0;
}

static void load(ds_config *cfg)
{
    ds_error err;
    if (ds_config_load(cfg, DS_SOURCE_DIR "/examples/cwru/or007.ini", NULL, 0, &err) != DS_OK) {
        printf("FAIL  or007.ini: %s\n", err.message);
        exit(1);
    }
    cfg->simulation.duration = 1.0;
    cfg->output.plots = false;
}

static trace run(const ds_config *cfg)
{
    trace c = {0};
    c.cols = 7;
    c.fs = cfg->simulation.sample_rate;
    c.cap = ds_sim_sample_count(cfg->simulation.duration, c.fs);
    c.x = calloc((size_t)(c.cap * c.cols), sizeof(double));
    ds_run_options o;
    ds_run_options_default(&o);
    o.observe = trace_sample;
    o.observe_ctx = &c;
    ds_run_result res;
    ds_error err;
    if (ds_run_case(cfg, &o, &res, &err) != DS_OK) {
        printf("FAIL  run: %s\n", err.message);
        exit(1);
    }
    c.f = res.frequencies;
    return c;
}

static double bpfo_line(const trace *c, double *df)
{
    double *x = malloc(sizeof(double) * (size_t)c->n);
    for (long k = 0; k < c->n; k++)
        x[k] = c->x[k * c->cols + 6];
    ds_analysis a;
    ds_error err;
    double hz = NAN;
    if (ds_analysis_run(&a, x, (size_t)c->n, c->fs, &c->f, NULL, &err) == DS_OK) {
        hz = a.faults.family[DS_FAULT_BPFO].harmonic[0].hz;
        *df = a.envelope.df;
        ds_analysis_free(&a);
    }
    free(x);
    return hz;
}

/* Noise of column col: std of (noisy - clean) against the clean RMS of the
 * first 0.1 s times 10^(-snr/20). */
static void check_noise(const trace *noisy, const trace *clean, int col, double snr)
{
    long hold = (long)ceil(0.1 * clean->fs);
    double s0 = 0, s1 = 0, s2 = 0;
    for (long k = 0; k < hold; k++)
        s0 += clean->x[k * 7 + col] * clean->x[k * 7 + col];
    for (long k = 0; k < clean->n; k++) {
        double d = noisy->x[k * 7 + col] - clean->x[k * 7 + col];
        s1 += d;
        s2 += d * d;
    }
    double n = (double)clean->n, mean = s1 / n, sd = sqrt(s2 / n - mean * mean);
    double want = sqrt(s0 / (double)hold) * pow(10.0, -snr / 20.0);
    char name[160];
    snprintf(name, sizeof name, "column %d at %g dB: the added noise has sigma = RMS(first 0.1 s) "
             "10^(-SNR/20) within 5 %%", col, snr);
    check_rel(name, sd, want, 0.05);
}

int main(void)
{
    ds_config cfg;
    load(&cfg);
    trace a = run(&cfg), b = run(&cfg);
    check_true("the same seed gives the same signal, bit for bit",
               a.n == b.n && memcmp(a.x, b.x, sizeof(double) * (size_t)(a.n * a.cols)) == 0);
    ds_config c2 = cfg;
    c2.simulation.seed = 2;
    trace o = run(&c2);
    double diff = 0;
    for (long k = 0; k < a.n; k++)
        diff = fmax(diff, fabs(a.x[k * 7 + 6] - o.x[k * 7 + 6]));
    printf("      largest sensor difference between seeds 1 and 2: %.3g m/s^2\n", diff);
    check_true("another seed gives another signal", diff > 1e-3);
    double df = 0, f1 = bpfo_line(&a, &df), f2 = bpfo_line(&o, &df);
    printf("      BPFO line: seed 1 %.2f Hz, seed 2 %.2f Hz (bin %.2f Hz)\n", f1, f2, df);
    check_true("another seed gives the same BPFO line within one bin", fabs(f1 - f2) <= df * 1.0001);

    ds_config q = cfg;
    q.simulation.noise_snr = DS_NOISE_OFF;
    trace clean = run(&q);
    check_noise(&a, &clean, 6, 10.0);
    check_noise(&a, &clean, 2, 10.0);
    q.simulation.noise_snr = 20.0;
    trace n20 = run(&q);
    check_noise(&n20, &clean, 6, 20.0);
    bool pos_same = true;
    for (long k = 0; k < a.n; k++)
        pos_same = pos_same && a.x[k * 7] == clean.x[k * 7] && a.x[k * 7 + 1] == clean.x[k * 7 + 1];
    check_true("displacement columns x, y carry no noise", pos_same);
    q.simulation.noise_snr = DS_NOISE_OFF;
    q.simulation.slip = 0.0;
    trace pure = run(&q);
    diff = 0;
    for (long k = 0; k < a.n; k++)
        diff = fmax(diff, fabs(pure.x[k * 7 + 6] - clean.x[k * 7 + 6]));
    check_true("slip on changes the signal", diff > 1e-3);
    free(a.x);
    free(b.x);
    free(o.x);
    free(clean.x);
    free(n20.x);
    free(pure.x);
    return check_summary();
}
