/* dentsim/fit.h — how big is the dent: the defect's length along the rolling
 * direction from a recording (docs/model.md §14).
 *
 * The averaged passage.  The record x (any unit) is band-limited to an
 * envelope band [f_lo, f_hi] (see Bands below) and its envelope
 * E_k = |z_k| taken (dentsim/signal.h, ds_band_envelope).  The fault period
 * T (s) starts from the bearing's kinematics, T_0 = 1/BPFO (outer race) or
 * 1/BPFI (inner race), and is re-estimated as the period in
 * [0.98 T_0, 1.02 T_0] whose fold of E has the largest variance (speed
 * errors, nominal rpm): steps of 1e-4 T_0, then of 1e-6 T_0 about the
 * best.  E is cut into passages of P = T f_s samples, passage k at
 * floor(k P) + l, the lag l within +-6 % of P (slip jitter).  The lag is
 * not chosen but weighted: 8 rounds of expectation-maximisation give each
 * passage the posterior r_k(l) proportional to pi(l) exp(L_k(l) / (2 kappa
 * sigma^2)), L_k(l) the energy of the passage's envelope (mean-free over
 * the quarter period either side of the mean's peak) explained by its best
 * positive multiple of the mean of the OTHER passages, sigma^2 the residual
 * variance per sample, kappa = f_s / bandwidth the samples per independent
 * noise sample, pi(l) the lags' distribution shared by all passages (mean
 * of the r_k); the passage is the r_k-weighted mean of its cuts.  A strong
 * passage is aligned as by its best lag; one carrying little signal (noise,
 * the inner race out of the load zone) falls back on pi instead of locking
 * onto its noise.  On the inner race (the dent turning through the load
 * zone), where a slip of 1 % moves a passage by under a sample (0.01 P < 1:
 * 12 kHz, not 48 kHz), and where the bands' aligned fit sizes the dent at 4
 * samples or more (D f_s / v_d >= 4: shorter, the fold's smear is not
 * small), the bands are fitted again (the pass of lower misfit kept: where the
 * noise is weak the fold's slip smear fits worse) with the passages folded, each its cut at
 * floor(k P) (the posteriors give the slip only; at 0 dB they align the
 * passages partly onto their noise), and weighted by the load zone: passage
 * k's energy E_k (mean square of its envelope, noise included) is fitted
 * over all passages by a Fourier series F of order 3 in its shaft phase
 * phi_k = 2 pi frac(floor(k P) / P_s), P_s the samples of a shaft
 * revolution (at the speed the measured period implies, searched within
 * +-3 % for the phases that fit the energies best, the F test's level
 * divided by the periods it tells apart; the model's exact), and
 * w_k = max(0, F(phi_k) - F_5), F_5 the 5th percentile of the F(phi_k),
 * normalised to sum 1; uniform where the harmonics are not significant (F
 * test at 1 %).  Elsewhere (the outer race, the inner at 48 kHz, a
 * passage under 4 samples, or where the folded fit's misfit is not the
 * lower) the passages stay aligned and uniform.  The
 * (w_k-weighted) mean of the band-limited waveforms is
 * taken, and its envelope (over the same band, the passage taken as
 * periodic) is the averaged passage A_j, j = 0..M-1, M = round(P):
 * averaging before the envelope removes noise that the envelope's
 * rectification would turn into a floor.
 *
 * Stage (a), the events.  The significant peaks of A are its local maxima
 * above b + 0.3 (max A - b), b the median of A, within half a period either
 * side of its largest; the entry event is the earliest, the exit impulse the
 * latest; their separation dt (s) gives the length along the track
 * d_a = v_d dt, with the ball's surface speed over the race v_d (m/s; docs/model.md §5.7: R_o omega_c
 * outer, R_i (omega_s - omega_c) inner).  When the events merge (one rise),
 * d_a is the length of one sample, v_d / f_s.
 *
 * Stage (b), the model fit.  For a trial diameter D the library simulates
 * the same bearing (cfg: geometry, model, load, channel) at the measured
 * period (the shaft speed scaled by T_0/T), the recording's rate, no slip
 * (until the Slip stage below) and no noise, one dent of the chosen shape on the chosen race at the
 * load-zone centre, with a depth H_d (Depth below) and a shoulder height
 * H_s (Shoulder below), the
 * shoulder crest at the same distance outside the rim (s_s - a kept), over
 * 2 passages (outer race) or one revolution of the shaft (inner race), and
 * folds it as the recording (inner race: weighted by the same rule over its
 * own passages, no test, where the recording's are), its mean waveform
 * smeared (circularly) by the
 * recording's lag kernel K(d) = sum_k g_k r_k(mode_k + d) / sum_k g_k
 * (g_k = sqrt L_k at the mode: the passage's amplitude in the mean), the
 * spread the posteriors give the recording's passages and not the model's (a delta
 * on the inner race, folded):
 * B_j(D).  The misfit is
 *     S(D) = min over g, c, tau of
 *            sum_j (A_j - g B(j - tau; D) - c)^2 / sum_j (A_j - mean A)^2
 * (free gain g > 0 and floor c: the transfer path and the noise floor are
 * not known; tau circular, to a tenth of a sample, linear interpolation
 * between samples).  S is
 * evaluated on a log grid of 32 diameters across the whole admissible range,
 * from half a sample of travel v_d/(2 f_s) (at least 20 um) to 0.98 of half
 * the ball spacing arc pi R/Z, and of 12 more across [d_a/1.5, 1.5 d_a],
 * then minimised by GSL's Brent minimiser over ln D in the brackets of the
 * grid's three deepest local minima (S has narrow basins: an event's timing
 * within a sample), keeping the deepest result.  The dent envelope tables of
 * the trial diameters are built once each (ds_envelope_cache).
 *
 * The interval: a bootstrap over passages.  B resamples (with replacement)
 * of the passages as averaged (aligned or folded; drawn uniformly, each
 * draw counted in the mean by its weight w_k, so that the resamples'
 * spread N is the weighted mean's noise) give averaged passages A^b;
 * each is fitted over
 * the diameters already simulated (S^b at each, the minimum of the parabola
 * through the best three), and the interval is the 2.5 and 97.5 percentiles
 * of the D^b, their distances from D in ln D scaled by
 * sqrt(max(1, S(D) / N)), N the mean over resamples of
 * sum_j (A^b_j - A_j)^2 / sum_j (A_j - mean A)^2 (a residual beyond the
 * passages' noise: what the model misses, which the bootstrap does not
 * see), and widened to include D +- v_d / (2 f_s), half a sample of
 * travel (the recording's passages and the model's sample the events at
 * different phases within a sample, and the passages are aligned to whole
 * samples: the bootstrap sees the noise, not this).
 *
 * Bands.  The period is found in the given band, else in the one of [0, 1/2],
 * [0, 1/4], [1/8, 3/8], [1/4, 1/2], [0, 3/8], [1/8, 1/2] times f_s whose
 * envelope folded at T_0 has the largest contrast (std/mean of the fold);
 * the whole fit (passages, both stages, interval) is then made in the given
 * band, else in each of [1/32, 1/4], [1/8, 3/8], [1/4, 1/2], [1/8, 1/2]
 * times f_s (about f_s/4 wide or more: the envelope resolves times of about
 * 1/bandwidth; none reaches below f_s/32, where the structure's slow modes
 * respond to the neighbouring passages, which slip moves), and the band of
 * the narrowest relative interval (high - low)/D is kept.  Model runs are kept by diameter across the bands.
 *
 * Depth.  Unless opt->estimate_depth is false (then cfg's first dent's
 * depth is assumed) or the passage spans fewer than 4 samples (D f_s / v_d:
 * unresolved, a wider shallower dent and a narrower deeper one look alike;
 * the depth is then assumed too), the fit in the band kept is repeated at 7 depths
 * log-spaced over [DS_FIT_DEPTH_MIN, DS_FIT_DEPTH_MAX] and at the vertex of
 * the misfit's parabola in ln H about the least (and at cfg's depth H_0 when
 * off the grid); the intervals are those of the depth of least misfit, the
 * result is H_0's fit where H_0 lies inside the depth's interval (the data
 * cannot tell it from the best) and the least misfit's otherwise.  Every depth's bootstrap draws the same resamples; each
 * resample takes its depth of least misfit (vertex in ln H) and that
 * depth's diameter, so the diameter's interval carries the depth's
 * uncertainty.  The depth's interval is the hull of those draws'
 * percentiles (scaled as the diameter's), the depths whose misfit exceeds
 * the least, S, by less than max(0.1 S, N, S - N) (N the resamples' spread,
 * the passages' noise; S - N what the model misses; their diameters join
 * the diameter's interval), and
 * half a grid step either side of them; where those
 * depths reach DS_FIT_DEPTH_MAX the dent is deeper than the ball reaches
 * (deeper looks alike): the interval's low end is a lower bound; where the
 * interval is the whole grid the depth is not determined (cfg's assumed).
 * depth_source says which (ds_fit_source).
 *
 * Shoulder.  The shoulder height H_s (m; the raised rim z_s = H_s
 * exp(-||s| - s_s| / l_s), s_s and l_s cfg's, the crest kept s_s - a
 * outside the rim) is estimated in the same way and on the same passages
 * and resamples, after the depth (fitted at cfg's H_s), at the depth kept;
 * where the depth moved from cfg's (it may make up for a wrong assumed
 * H_s) the other order is tried too — H_s at cfg's depth, the depth at
 * the H_s kept, H_s again where the depth moved — and the order of least
 * misfit kept; unless
 * opt->estimate_shoulder is false (cfg's assumed), the shape is not "dent"
 * (no shoulder: DS_FIT_SOURCE_NO_SHOULDER) or the passage spans fewer than 4
 * samples: the grid is 0 (no shoulder) and DS_FIT_SHOULDER_MIN doubling to
 * DS_FIT_SHOULDER_MAX (0, 0.25 .. 8 um), the vertex taken in u =
 * asinh(H_s / 0.125 um) (linear through 0, logarithmic above: ln 2 a
 * step) and the interval widened by ln 2 / 2 in u either side, the draws' percentiles scaled in u as
 * the depth's in ln H, the indistinct set by the same rule; where that set
 * reaches 8 um higher shoulders look alike (shoulder_lower_bound), where the
 * interval is the whole grid the height is not determined (cfg's assumed).
 * A shoulder adds events at the rim and moves D (a higher shoulder, a
 * shorter fitted dent): the diameters of the heights not told apart join
 * D's interval, as the depths' do, and a stage after the first keeps the
 * D interval the stage before it gave (the hull).  shoulder_source says
 * where the model's H_s comes from.
 *
 * Slip.  Slip moves each passage by about s T (docs/model.md §8.3), and
 * the alignment takes that out of the passage's own events, not out of the
 * ringing of its neighbours, which lands at another offset in each passage
 * and averages out of A, while in a model without slip it adds up (a 1 mm
 * outer-race dent, 2-DOF, 48 kHz, 1 % slip, 20 dB: D 2.2 % long in
 * [f_s/32, f_s/4]).  The slip s is opt->slip where given (>= 0; 0: none),
 * else the least the bands' lags show, s = sqrt(max(0, V - 1/12)) / P, V
 * the variance of the passages' posterior modes weighted by g_k (the
 * rounding to whole lags taken out; noise only widens V, so the least of
 * the bands; slip_measured).  Where s P >= 1/2 sample, the fit in the band
 * kept, at the depth and shoulder kept, is repeated (grid, Brent,
 * bootstrap) with the model at slip s: FIT_SLIP_PASSAGES (32) passages
 * from a fixed seed (common random numbers: S(D) smooth in D), its
 * simulation.slip scaled so that its own passages' lags show s by the same
 * rule (in the band kept; one run at the diameter kept; capped at
 * DS_FIT_SLIP_MAX; unscaled where the model's lags show none), averaged
 * as without slip (aligned and smeared by the lag kernel, or folded and
 * weighted where the kept band's passages are).  A given slip > 0 is,
 * like the lags', what the model's lags are made to show (slip_target),
 * whatever the passage's span in samples (1 mm outer race, 2-DOF, 48 kHz,
 * 1 % slip, 20 dB, given 1 %: 0.998 mm so; 0.972 mm with 1 % as the
 * model's simulation.slip unscaled, whose 32 draws spread less).  That fit
 * is kept where s is given, or where its misfit is
 * less than the earlier one's by more than the passages' noise N (at 0 dB
 * noise inflates the lags' s, and a gain within N is no evidence); slip is
 * then the model's simulation.slip, else 0; slip_source says which.  Its
 * interval is the hull of its own and the earlier one moved by the ratio
 * of the diameters: the earlier one holds the depth's and the shoulder's
 * uncertainty, and also the widening the residual of the model without
 * slip gave it (conservative).  The depth and the shoulder height are
 * those of the model without slip: only the diameter is fitted again.
 *
 * Units: SI, lengths in m, times in s, rates in Hz.  Threads: ds_fit_run
 * holds no shared state; calls may run side by side.
 */
#ifndef DENTSIM_FIT_H
#define DENTSIM_FIT_H

#include <stdbool.h>
#include <stddef.h>

#include "dentsim/config.h"
#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DS_FIT_DEPTH_MIN 0.5e-6 /* the depth grid's ends, m (header, Depth) */
#define DS_FIT_DEPTH_MAX 50e-6
#define DS_FIT_SHOULDER_MIN 0.25e-6 /* the shoulder grid: 0, then MIN doubling to MAX, m */
#define DS_FIT_SHOULDER_MAX 8e-6

/* Where the model's depth (or shoulder height) comes from (header, Depth,
 * Shoulder). */
#define DS_FIT_SLIP_MAX 0.1 /* the model's largest slip, 1 (simulation.slip's range) */

/* How the kept band's passages were averaged (header, above). */
typedef enum ds_fit_averaging {
    DS_FIT_ALIGNED,        /* aligned by their lags' posteriors, uniform */
    DS_FIT_FOLDED,         /* the inner race folded, uniform (no load-zone modulation found) */
    DS_FIT_FOLDED_WEIGHTED /* the inner race folded and weighted by the load zone */
} ds_fit_averaging;

/* Where the model's slip comes from (header, Slip). */
typedef enum ds_fit_slip_source {
    DS_FIT_SLIP_NONE,      /* the lags show under half a sample: no slip stage */
    DS_FIT_SLIP_ESTIMATED, /* the lags' slip, its fit kept */
    DS_FIT_SLIP_NOT_KEPT,  /* the lags' slip fitted no better within the noise */
    DS_FIT_SLIP_GIVEN,     /* opt->slip (0: none) */
    DS_FIT_SLIP_FAILED     /* the model could not run with the slip: none */
} ds_fit_slip_source;

typedef enum ds_fit_source {
    DS_FIT_SOURCE_GIVEN,        /* opt->estimate_depth (_shoulder) false: cfg's */
    DS_FIT_SOURCE_ESTIMATED,    /* the least misfit's */
    DS_FIT_SOURCE_PRIOR,        /* cfg's, kept: inside the estimated interval */
    DS_FIT_SOURCE_FEW_SAMPLES,  /* cfg's: the passage spans under 4 samples */
    DS_FIT_SOURCE_UNDETERMINED, /* cfg's: every value of the grid fits alike */
    DS_FIT_SOURCE_NO_SHOULDER   /* shoulder only: the shape has none (rectangular) */
} ds_fit_source;

typedef struct ds_fit_options {
    ds_race race;          /* race the defect is on */
    const char *shape;     /* defect type of the model: "dent" or "rectangular" */
    double band_lo_hz;     /* envelope band, Hz; band_hi_hz = 0: chosen (header) */
    double band_hi_hz;
    int bootstrap;         /* resamples for the interval (0: 200) */
    unsigned long seed;    /* of the bootstrap's draws */
    bool estimate_depth;   /* fit H_d too (header, Depth); false: cfg's dent depth */
    bool estimate_shoulder; /* fit H_s too (header, Shoulder); false: cfg's */
    double slip;           /* the model's slip (header, Slip), 1: < 0 (the default) the
                              lags', in [0, DS_FIT_SLIP_MAX] as given (0: none) */
} ds_fit_options;

typedef struct ds_fit_result {
    ds_race race;
    double diameter;             /* D, length along the rolling direction, m (stage b) */
    double diameter_interval[2]; /* m, low, high */
    double signal_diameter;      /* d_a, stage (a), m */
    double event_separation;     /* dt of stage (a), s */
    double surface_speed;        /* v_d, m/s */
    double period;               /* T, measured fault period, s */
    double nominal_period;       /* T_0, from the kinematics, s */
    double band_hz[2];           /* envelope band, Hz */
    size_t passages;             /* passages averaged */
    double misfit;               /* S(D), 1 (0: perfect) */
    double depth;                /* H_d of the model fitted (D, misfit, model), m */
    ds_fit_source depth_source;
    double depth_interval[2];    /* m, low, high (ESTIMATED and PRIOR only) */
    double depth_best;           /* depth of least misfit, m (ESTIMATED and PRIOR only) */
    bool depth_lower_bound;      /* deeper dents look alike: depth_interval[0] is a lower
                                    bound, [1] is DS_FIT_DEPTH_MAX */
    double depth_samples;        /* samples the passage spans, D f_s / v_d, when the depth
                                    or the shoulder was to be estimated (under 4: neither
                                    was, header) */
    double shoulder_height;      /* H_s of the model fitted, m */
    ds_fit_source shoulder_source;
    double shoulder_interval[2]; /* m, low, high (ESTIMATED and PRIOR only) */
    double shoulder_best;        /* H_s of least misfit, m (ESTIMATED and PRIOR only) */
    bool shoulder_lower_bound;   /* higher shoulders look alike: shoulder_interval[0] is a
                                    lower bound, [1] is DS_FIT_SHOULDER_MAX */
    double slip;                 /* simulation.slip of the model fitted, 1 (0: none;
                                    header, Slip) */
    double slip_measured;        /* the least slip the bands' lags show, 1 (header, Slip) */
    ds_fit_slip_source slip_source; /* where slip comes from (header, Slip) */
    ds_fit_averaging averaging;  /* how the passages were averaged (header) */
    double slip_target;          /* the slip the model's lags were made to show, 1 (0:
                                    no slip stage) */
    int simulations;             /* model runs made */
    double *averaged;            /* A_j, M values (envelope, x's unit); owned */
    double *model;               /* g B(j - tau; D) + c, M values; owned */
    size_t m;                    /* M, samples of a passage */
    double fs;                   /* Hz */
} ds_fit_result;

/* Defaults: outer race, shape dent, kurtogram band, 200 resamples, seed 1,
 * depth and shoulder height estimated. */
void ds_fit_options_default(ds_fit_options *o);

/* Fit the defect size of the recording x[n] at fs Hz from a bearing
 * configured as cfg (geometry, model, load, output.channel, its first dent's
 * depth and shoulder; operation.speed the recording's shaft speed) as the
 * header explains.  On success r owns its arrays (ds_fit_result_free); on
 * failure r is empty: DS_ERR_INPUT for a record shorter than 8 passages or a
 * bad option, DS_ERR_NUMERIC when a simulation fails. */
int ds_fit_run(ds_fit_result *r, const double *x, size_t n, double fs, const ds_config *cfg,
               const ds_fit_options *opt, ds_error *err);

void ds_fit_result_free(ds_fit_result *r); /* NULL is a no-op */

#ifdef __cplusplus
}
#endif
#endif
