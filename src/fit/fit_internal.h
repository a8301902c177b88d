/* fit_internal.h — internal: the steps of ds_fit_run (dentsim/fit.h).
 *
 * An envelope record is cut into passages of m = round(P) samples, P the
 * fault period in samples (not an integer); passage k starts near k P,
 * within lags of +-6 % of P (slip), and is the mean of its cuts at those
 * lags weighted by their posterior (passage.c).  Invariant of
 * fit_passages: row k of p is a weighted mean (weights >= 0, sum 1) of m
 * consecutive envelope samples cut inside the record, row k of w the same
 * mean of the waveform; n_pass >= 1.
 */
#ifndef DS_FIT_INTERNAL_H
#define DS_FIT_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "dentsim/fit.h"
#include "dentsim/vec.h"

typedef struct fit_passages {
    double *p;     /* n_pass rows of m envelope samples; owned */
    double *w;     /* the same rows of the band-limited waveform, or NULL; owned */
    double *wt;    /* n_pass load-zone weights >= 0 (passage.c), or NULL: uniform; owned */
    size_t n_pass; /* passages kept */
    size_t m;      /* samples a passage */
    double *kernel; /* the lag kernel K(d), d = -kw..kw (index d + kw), sum 1; owned */
    long kw;        /* its half-width, samples: 2 w, w the lags' half-range */
    double slip;    /* the slip the lags show, fraction of P (docs/model.md §14.3), >= 0 */
    double shaft;   /* samples a shaft revolution the weights' phases used (searched on a
                       recording: ds_fit_load_shaft), or 0: not weighted */
} fit_passages;

/* The period (samples) in [0.98 p0, 1.02 p0] whose fold of env[n] has the
 * largest variance of its bin means. */
/* Fold env[n] at period P (samples) into bins of one sample: sum[k] and
 * cnt[k] of the samples whose phase falls in [k, k + 1) (the last bin takes
 * the rest). */
void ds_fit_fold(const double *env, size_t n, double P, double *sum, size_t *cnt, size_t bins);
double ds_fit_refine_period(const double *env, size_t n, double p0);

/* Cut env[n] into aligned passages of period P samples, and wave[n] (the
 * band-limited waveform whose envelope env is; may be NULL) alike: each row
 * the mean of the passage's cuts at lags within +-6 % of P weighted by the
 * lags' posterior (dentsim/fit.h, passage.c), kappa the samples per
 * independent noise sample of env.  shaft > 0 (samples a shaft revolution:
 * the inner race, docs/model.md §14.1) folds the passages as cut, at k P
 * (the lags' posteriors give the slip only: fp->slip; the kernel a delta),
 * and weights them by the load zone: fp->wt = ds_fit_load_weights of their
 * energies at the shaft phase of their start, at significance alpha (NULL,
 * uniform, where not modulated); where alpha < 1 (a recording) the shaft's
 * period is first searched about shaft (ds_fit_load_shaft) and alpha
 * divided by the periods the search could tell apart; shaft 0 aligns them
 * as above, uniform.
 * DS_ERR_INPUT if fewer than min_pass passages fit. */
int ds_fit_passages_cut(fit_passages *fp, const double *env, const double *wave, size_t n,
                        double P, double kappa, double shaft, double alpha, size_t min_pass,
                        ds_error *err);

/* The shaft's period for the load-zone weights of a recording (docs/model.md
 * §14.1 step 5): the passages' period is measured, but the shaft's is the
 * configured speed's scaled by it, which is right for an error in the rpm
 * and not where the period differs by the balls' slip (CWRU 3001: the
 * period 1.8 % above the nominal, the shaft 0.07 % below it; the phases
 * drift 5 revolutions over 10 s and the modulation washes out).  Of the
 * periods shaft (1 + d), |d| <= FIT_SHAFT_RANGE, on a grid whose step
 * moves the last passage's phase by FIT_SHAFT_STEP revolutions, *best the
 * one whose phases phi_k = 2 pi frac(start[k] / period) make the series of
 * ds_fit_load_weights fit E[k] with the least residual; *looks the periods
 * the search tells apart (the range in revolutions the order-H series'
 * highest harmonic drifts, 2 FIT_SHAFT_RANGE H revs, at least 1: the F
 * test's alpha is divided by it; infinite where the best lies at the
 * range's edge, the period not found: uniform weights).  Where every
 * period fits alike (np <= 2H + 1: exact fits), or on ties, the given one.
 * The step is about FIT_SHAFT_STEP (the grid is uniform in the period).
 * 0, or DS_ERR_NOMEM. */
#define FIT_SHAFT_RANGE 0.03
#define FIT_SHAFT_STEP 0.05
int ds_fit_load_shaft(const double *E, const long *start, size_t np, double shaft, double *best,
                      double *looks);

/* Load-zone weights (docs/model.md §14.1): w[k] = max(0, F(phi[k]) - F_5),
 * F the Fourier series in phi of order H = min(FIT_LOAD_ORDER, (np - 1) / 2)
 * fitted by least squares to the passages' energies E[k] (mean square of
 * the envelope over the passage, noise included), phi[k] their shaft
 * phases (rad), F_5 the 5th percentile of F(phi[k]) (the noise floor and
 * the load's least).  The series is fitted over all passages, few
 * parameters, so a passage's weight owes little to its own noise.  Sum 1.
 * *modulated: F's spread (max - min) exceeds FIT_LOAD_SPREAD_MIN of E's
 * mean and the harmonics are significant at level alpha (F test of the 2H
 * harmonics against a constant, np > 2H + 1 passages: p < alpha; alpha >=
 * 1: wherever E varies, a noiseless record's, any np; alpha <= 0: never);
 * where not, or np < 3, or every w is 0, w is uniform (equal loads, or
 * noise alone).  0, or DS_ERR_NOMEM. */
#define FIT_LOAD_ORDER 3
#define FIT_LOAD_SPREAD_MIN 1e-6 /* of the mean energy: below, rounding's */
#define FIT_LOAD_SIGNIFICANCE 0.01 /* the recording's alpha */
int ds_fit_load_weights(const double *E, const double *phi, size_t np, double alpha, double *w,
                        bool *modulated);

/* Samples per independent sample of an envelope over band (Hz) at fs:
 * fs / (band width), the envelope's correlation time 1/width. */
static inline double ds_fit_noise_kappa(double fs, const double band[2])
{
    double bw = band[1] - band[0];
    return bw > 0.0 && fs > bw ? fs / bw : 1.0;
}

/* The averaged passage out[m] of rows pick[0..count-1] (NULL: all): the
 * envelope over band of the mean waveform when fp holds the waveform, else
 * the mean envelope; with kernel (NULL: none, else 2 kw + 1 values) that
 * mean smeared by it first (ds_fit_smear).  scratch: 2 m values (m
 * without kernel). */
int ds_fit_average(const fit_passages *fp, const size_t *pick, size_t count, double fs,
                   const double band[2], const double *kernel, long kw, double *scratch,
                   double *out, ds_error *err);

/* x[j] <- sum_d K(d) x[(j + d) mod m], d = -kw..kw (K indexed d + kw): the
 * periodic passage x[m] smeared as the alignment's lag posteriors smear the
 * recording's (dentsim/fit.h).  scratch: m values. */
void ds_fit_smear(double *x, size_t m, const double *K, long kw, double *scratch);

/* out[m] = mean of the rows pick[0..count-1] (pick NULL: all rows),
 * weighted by fp->wt (a row drawn twice counts twice; uniform when the
 * picked weights sum to 0). */
void ds_fit_passages_mean(const fit_passages *fp, const size_t *pick, size_t count, double *out);

void ds_fit_passages_free(fit_passages *fp);

/* Stage (a): the entry-to-exit separation (samples) of the averaged passage
 * a[m] (0 when the events merge) and the exit impulse's index. */
double ds_fit_event_separation(const double *a, size_t m, size_t *exit_index);

/* How a model passage best matches the averaged one. */
typedef struct ds_fit_match {
    double shift;      /* out: tau, samples */
    double gain;       /* out: g */
    double floor;      /* out: c */
    double *curve;     /* in: NULL, or m values to receive g B(j - tau) + c */
} ds_fit_match;

/* The misfit S of dentsim/fit.h of the model passage b[m] against a[m] over
 * the shifts s0 - w .. s0 + w (w >= m/2: all), refined to a tenth of a
 * sample; fit in/out as above. */
double ds_fit_misfit(const double *a, const double *b, size_t m, long s0, long w,
                     ds_fit_match *fit);

#define FIT_MODEL_STORE 256 /* model runs kept for the other bands and depths */
/* The model with slip (docs/model.md §14.3): its draws' seed, fixed (common
 * random numbers: every trial D and every call sees the same offsets, so
 * S(D) stays smooth in D), and the passages it averages (outer race; the
 * inner race: whole shaft revolutions holding at least as many). */
#define FIT_SLIP_SEED 2UL
#define FIT_SLIP_PASSAGES 32

/* The model passage B(D) (dentsim/fit.h) into b[m], with dents fm->depth
 * deep and shoulders fm->shoulder high, at slip fm->slip.  The model's runs
 * are kept by diameter, depth, shoulder height and slip (up to
 * FIT_MODEL_STORE), so a trial made in another band is not simulated
 * again; band and depth may change between calls. */
typedef struct fit_model {
    const ds_config *cfg;      /* the bearing as configured; borrowed */
    const ds_fit_options *opt; /* borrowed */
    double fs;                 /* Hz */
    double P;                  /* measured period, samples */
    double speed;              /* shaft speed of the model, rad/s */
    double band[2];            /* Hz */
    size_t m;
    int column;                /* output column of cfg's channel */
    bool coherent;             /* average the waveform, then take its envelope */
    bool fold;                 /* ds_fit_model_shaft's rule applied (ds_fit_run sets it
                                * where the aligned fit resolves the passage, §14.1) */
    bool weighted;             /* the recording's passages load-weighted (fp->wt): the
                                * model's alike (alpha 1), else uniform (alpha 0) */
    const double *kernel;      /* the recording's lag kernel in band, or NULL; borrowed */
    long kw;                   /* its half-width, samples */
    double depth;              /* H_d of the trial dents, m (cfg's first dent's at init) */
    double shoulder;           /* their H_s, m (likewise) */
    double slip;               /* the model's simulation.slip (0 at init: none) */
    double shown_slip;         /* out: the slip the last model passage's lags show */
    ds_envelope_cache *cache;  /* owned */
    int runs;                  /* simulations made */
    int n_sig;                 /* runs kept */
    double sig_d[FIT_MODEL_STORE]; /* their diameters, m */
    double sig_h[FIT_MODEL_STORE]; /* depths, m */
    double sig_s[FIT_MODEL_STORE]; /* shoulder heights, m */
    double sig_p[FIT_MODEL_STORE]; /* and slips */
    ds_vec sig[FIT_MODEL_STORE];   /* their channel, owned */
} fit_model;

int ds_fit_model_init(fit_model *fm, const ds_config *cfg, const ds_fit_options *opt, double fs,
                      double P, double nominal_P, const double band[2], size_t m, ds_error *err);
/* 0, or DS_ERR_INPUT when D is outside what the model admits (b untouched),
 * or the simulation's status. */
int ds_fit_model_passage(fit_model *fm, double D, double *b, ds_error *err);
/* The passages' fold and load-zone weighting (ds_fit_passages_cut's
 * shaft, docs/model.md §14.1), where fm->fold: the samples a shaft revolution at the
 * measured period on the inner race (the dent turns through the load zone)
 * where a slip of FIT_FOLD_SLIP moves a passage by under a sample
 * (FIT_FOLD_SLIP P < 1: the fold's smear; 12 kHz, P = 74, not 48 kHz,
 * P = 296); else 0: aligned, uniform (the outer race: the load at the dent
 * is constant). */
#define FIT_FOLD_SLIP 0.01
double ds_fit_model_shaft(const fit_model *fm);
/* The largest diameter the model admits (half the ball spacing arc), m. */
double ds_fit_model_max_diameter(const fit_model *fm);
void ds_fit_model_free(fit_model *fm);

#endif
