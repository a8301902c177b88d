/* model.c — stage (b)'s model passage: the bearing of the recording
 * simulated by the library with one trial dent, band-limited, enveloped and
 * folded as the recording is (dentsim/fit.h). */
#include "fit/fit_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/defect.h"
#include "dentsim/model.h"
#include "dentsim/params.h"
#include "dentsim/run.h"
#include "dentsim/signal.h"
#include "dentsim/vec.h"

typedef struct capture {
    int column;
    ds_vec v;
} capture;

static int observe(void *ctx, long k, double t, const double *out, const double *q_ball)
{
    (void)k, (void)t, (void)q_ball;
    capture *c = ctx;
    return ds_vec_push(&c->v, out[c->column]);
}

int ds_fit_model_init(fit_model *fm, const ds_config *cfg, const ds_fit_options *opt, double fs,
                      double P, double nominal_P, const double band[2], size_t m, ds_error *err)
{
    memset(fm, 0, sizeof *fm);
    if (cfg->n_dents < 1)
        return ds_error_set(err, DS_ERR_INPUT, "fit: the configuration has no [dent] to take "
                            "the depth and shoulder from");
    const ds_model_type *mt = ds_model_type_find(cfg->model.type);
    fm->column = mt ? mt->channel_column(cfg->output.channel) : -1;
    if (fm->column < 0)
        return ds_error_set(err, DS_ERR_INPUT, "output.channel: the %s model has no such channel",
                            cfg->model.type);
    fm->cfg = cfg;
    fm->opt = opt;
    fm->fs = fs;
    fm->P = P;
    fm->speed = cfg->operation.speed * nominal_P / P; /* the measured period */
    fm->band[0] = band[0];
    fm->band[1] = band[1];
    fm->m = m;
    fm->depth = cfg->dents[0].depth;
    fm->shoulder = cfg->dents[0].shoulder_height;
    fm->cache = ds_envelope_cache_alloc(64);
    if (!fm->cache)
        return ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    return DS_OK;
}

double ds_fit_model_shaft(const fit_model *fm)
{
    bool fold = fm->fold && fm->opt->race == DS_RACE_INNER && fm->speed > 0.0 &&
                FIT_FOLD_SLIP * fm->P < 1.0;
    return fold ? 2.0 * M_PI * fm->fs / fm->speed : 0.0;
}

double ds_fit_model_max_diameter(const fit_model *fm)
{
    ds_geometry g;
    ds_config_geometry(fm->cfg, &g);
    double R = fm->opt->race == DS_RACE_OUTER ? g.outer_radius : g.inner_radius;
    return M_PI * R / g.balls;
}

/* The configuration of a trial diameter D. */
static void trial_config(const fit_model *fm, double D, ds_config *c)
{
    const ds_config *cfg = fm->cfg;
    *c = *cfg;
    c->n_dents = 1;
    ds_dent_params *d = &c->dents[0];
    *d = cfg->dents[0];
    snprintf(d->shape, sizeof d->shape, "%s", fm->opt->shape);
    d->race = fm->opt->race;
    d->position = 0.0;
    double gap = cfg->dents[0].shoulder_location - 0.5 * cfg->dents[0].diameter;
    d->diameter = D;
    d->depth = fm->depth;
    d->shoulder_height = fm->shoulder;
    d->shoulder_location = 0.5 * D + (gap > 0.0 ? gap : 0.0);
    c->operation.speed = fm->speed;
    c->operation.cage_angle = 0.0;
    /* slip as the recording's (§14.3), drawn from a fixed seed */
    c->simulation.slip = fm->slip;
    c->simulation.seed = FIT_SLIP_SEED;
    c->simulation.noise_snr = DS_NOISE_OFF;
    c->simulation.sample_rate = fm->fs;
    double T = fm->P / fm->fs;
    /* outer race: every passage alike; inner race: one revolution of the
     * dent through the load zone; plus two passages at each end for the
     * band filter's wrap-around and the alignment's lags.  With slip,
     * FIT_SLIP_PASSAGES (inner race: the whole revolutions holding as many),
     * so that the neighbours' ringing averages as it does in the recording */
    double rev = 2.0 * M_PI / fm->speed;
    double passages;
    if (fm->opt->race == DS_RACE_OUTER)
        passages = (fm->slip > 0.0 ? FIT_SLIP_PASSAGES : 2.0) + 4.0;
    else
        passages = ceil((fm->slip > 0.0 ? ceil(FIT_SLIP_PASSAGES * T / rev) : 1.0) * rev / T) + 4.0;
    c->simulation.duration = passages * T;
    c->output.plots = false;
    c->output.mat = false;
    c->output.forces = false;
}

/* The channel of the model run with diameter D: from fm's store, else
 * simulated (and stored while there is room). */
static int model_signal(fit_model *fm, double D, const ds_vec **out, ds_vec *own,
                        ds_error *err)
{
    for (int i = 0; i < fm->n_sig; i++)
        if (fm->sig_d[i] == D && fm->sig_h[i] == fm->depth && fm->sig_s[i] == fm->shoulder &&
            fm->sig_p[i] == fm->slip) {
            *out = &fm->sig[i];
            return DS_OK;
        }
    ds_config c;
    trial_config(fm, D, &c);
    ds_error verr;
    if (ds_config_validate(&c, &verr))
        return ds_error_set(err, DS_ERR_INPUT, "fit: diameter %g m: %s", D, verr.message);
    capture cap = {fm->column, {0}};
    ds_run_options ro;
    ds_run_options_default(&ro);
    ro.outdir = NULL;
    ro.write_signal = false;
    ro.observe = observe;
    ro.observe_ctx = &cap;
    ro.envelope_cache = fm->cache;
    ds_run_result res;
    int st = ds_run_case(&c, &ro, &res, err);
    fm->runs++;
    if (st) {
        ds_vec_free(&cap.v);
        return st;
    }
    if (fm->n_sig < FIT_MODEL_STORE) {
        int i = fm->n_sig++;
        fm->sig_d[i] = D;
        fm->sig_h[i] = fm->depth;
        fm->sig_s[i] = fm->shoulder;
        fm->sig_p[i] = fm->slip;
        fm->sig[i] = cap.v;
        *out = &fm->sig[i];
    } else {
        *own = cap.v;
        *out = own;
    }
    return DS_OK;
}

int ds_fit_model_passage(fit_model *fm, double D, double *b, ds_error *err)
{
    const ds_vec *sig = NULL;
    ds_vec own = {0};
    int st = model_signal(fm, D, &sig, &own, err);
    if (st)
        return st;
    size_t n = sig->n;
    double *env = malloc(2 * n * sizeof *env), *wave = env ? env + n : NULL;
    if (!env)
        st = ds_error_set(err, DS_ERR_NOMEM, "fit: out of memory");
    if (!st)
        st = ds_band_envelope(env, wave, sig->data, n, fm->fs, fm->band[0], fm->band[1], err);
    size_t skip = (size_t)ceil(fm->P);
    fit_passages fp = {0};
    if (!st && n > 2 * skip)
        st = ds_fit_passages_cut(&fp, env + skip, fm->coherent ? wave + skip : NULL, n - 2 * skip,
                                 fm->P, ds_fit_noise_kappa(fm->fs, fm->band),
                                 ds_fit_model_shaft(fm), fm->weighted ? 1.0 : 0.0, 1, err);
    else if (!st)
        st = ds_error_set(err, DS_ERR_NUMERIC, "fit: the model run is too short");
    if (!st)
        fm->shown_slip = fp.slip;
    if (!st && fp.m != fm->m)
        st = ds_error_set(err, DS_ERR_NUMERIC, "fit: model passage of %zu samples, not %zu",
                          fp.m, fm->m);
    if (!st)
        st = ds_fit_average(&fp, NULL, fp.n_pass, fm->fs, fm->band, fm->kernel, fm->kw, env, b,
                            err);
    ds_fit_passages_free(&fp);
    free(env);
    ds_vec_free(&own);
    return st;
}

void ds_fit_model_free(fit_model *fm)
{
    if (!fm)
        return;
    ds_envelope_cache_free(fm->cache);
    fm->cache = NULL;
    for (int i = 0; i < fm->n_sig; i++)
        ds_vec_free(&fm->sig[i]);
    fm->n_sig = 0;
}
