/* integrate.c — the GSL integrator loop (see dentsim/sim.h). */
#include "dentsim/sim.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <string.h>

#include "zones.h"

typedef struct rhs_ctx {
    const ds_model *m;
    unsigned long evals;
} rhs_ctx;

/* dy/dt = [v, a(t, q, v)]; a non-finite acceleration is reported to GSL as
 * a bad function value, which stops the step with the state untouched. */
static int sim_rhs(double t, const double y[], double dydt[], void *params)
{
    rhs_ctx *c = params;
    const int n = c->m->type->dofs;
    c->evals++;
    memcpy(dydt, y + n, sizeof(double) * (size_t)n);
    c->m->type->accel(c->m, t, y, y + n, dydt + n, NULL);
    for (int i = n; i < 2 * n; i++)
        if (!isfinite(dydt[i]))
            return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

static const gsl_odeiv2_step_type *sim_stepper(const char *name)
{
    /* Default: Cash–Karp 4(5), chosen by measurement (bench/steppers.sh):
     * steps are bounded by the output rate and the defect cap, not by the
     * error estimate, so the cheapest adequate stepper wins: 6 evaluations
     * a step against rk8pd's 13, with RMS/peak/kurtosis within 2e-6 of a
     * rtol 1e-11 reference. */
    if (!name || !strcmp(name, "rkck"))
        return gsl_odeiv2_step_rkck;
    if (!strcmp(name, "rk8pd"))
        return gsl_odeiv2_step_rk8pd;
    if (!strcmp(name, "rkf45"))
        return gsl_odeiv2_step_rkf45;
    if (!strcmp(name, "rk4"))
        return gsl_odeiv2_step_rk4;
    if (!strcmp(name, "rk2"))
        return gsl_odeiv2_step_rk2;
    return NULL;
}

long ds_sim_sample_count(double duration, double rate) { return lround(duration * rate); }

/* The GSL objects of one run; all owned here. */
typedef struct sim_work {
    gsl_odeiv2_step *step;
    gsl_odeiv2_control *control;
    gsl_odeiv2_evolve *evolve;
    double scale[2 * DS_MAX_DOFS];
} sim_work;

static void sim_work_free(sim_work *w)
{
    if (w->evolve)
        gsl_odeiv2_evolve_free(w->evolve);
    if (w->control)
        gsl_odeiv2_control_free(w->control);
    if (w->step)
        gsl_odeiv2_step_free(w->step);
}

static int sim_work_alloc(sim_work *w, const ds_sim_request *rq, const gsl_odeiv2_step_type *T,
                          ds_error *err)
{
    const ds_model *m = rq->model;
    size_t dim = (size_t)(2 * m->type->dofs);
    memset(w, 0, sizeof *w);
    int n = m->type->dofs;
    for (int i = 0; i < n; i++)
        w->scale[i] = 1.0;
    m->type->velocity_scales(m, w->scale + n);
    w->step = gsl_odeiv2_step_alloc(T, dim);
    w->control = gsl_odeiv2_control_scaled_new(rq->atol, rq->rtol, 1.0, 0.0, w->scale, dim);
    w->evolve = gsl_odeiv2_evolve_alloc(dim);
    if (!w->step || !w->control || !w->evolve) {
        sim_work_free(w);
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for the integrator");
    }
    return DS_OK;
}

/* Advance y from *t to exactly t_target, never stepping over a zone entry. */
static int sim_advance(sim_work *w, gsl_odeiv2_system *sys, const ds_zones *zones,
                       const ds_system *s, double *t, double t_target, double *h, double *y,
                       const ds_sim_request *rq, ds_error *err)
{
    const int dim = (int)sys->dimension;
    while (*t < t_target) {
        if (rq->stop && *rq->stop)
            return ds_error_set(err, DS_ERR_INTERRUPTED, "interrupted at t = %.9g s", *t);
        double t_next, cap, t1 = t_target;
        if (ds_zones_query(zones, s, *t, &t_next, &cap)) {
            if (*h > cap)
                *h = cap;
        } else if (t_next < t1) {
            t1 = t_next;
        }
        int st = gsl_odeiv2_evolve_apply(w->evolve, w->control, w->step, sys, t, t1, h, y);
        if (st == GSL_EBADFUNC)
            return ds_error_set(err, DS_ERR_NUMERIC,
                                "non-finite acceleration at t = %.9g s: the state diverged "
                                "(check stiffness, mass and tolerances)", *t);
        if (st != GSL_SUCCESS)
            return ds_error_set(err, DS_ERR_NUMERIC,
                                "integrator failure at t = %.9g s: %s (step size %.3g s)", *t,
                                gsl_strerror(st), *h);
        for (int i = 0; i < dim; i++)
            if (!isfinite(y[i]))
                return ds_error_set(err, DS_ERR_NUMERIC, "non-finite state at t = %.9g s", *t);
        if (*h < 1e-14 * (1.0 + *t) && *t < t1)
            return ds_error_set(err, DS_ERR_NUMERIC,
                                "step size collapsed to %.3g s at t = %.9g s: the tolerances "
                                "cannot be met", *h, *t);
    }
    return DS_OK;
}

static int sim_emit(const ds_sim_request *rq, long k, double t, const double *y)
{
    const ds_model *m = rq->model;
    const int n = m->type->dofs;
    double a[DS_MAX_DOFS], out[DS_MAX_OUTPUTS], qb[DS_MAX_BALLS];
    m->type->accel(m, t, y, y + n, a, rq->want_ball_forces ? qb : NULL);
    m->type->outputs(y, a, out);
    return rq->sample(rq->sample_ctx, k, t, out, rq->want_ball_forces ? qb : NULL);
}

int ds_simulate(const ds_sim_request *rq, ds_sim_stats *stats, ds_error *err)
{
    ds_gsl_quiet();
    const ds_model *m = rq->model;
    const gsl_odeiv2_step_type *T = sim_stepper(rq->stepper);
    if (!T)
        return ds_error_set(err, DS_ERR_INPUT, "unknown stepper '%s': accepted rk8pd, rkck, rkf45, rk4, rk2",
                            rq->stepper);
    memset(stats, 0, sizeof *stats);
    snprintf(stats->method, sizeof stats->method, "%s", T->name ? T->name : "?");
    const int n = m->type->dofs;
    double y[2 * DS_MAX_DOFS] = {0};
    if (rq->initial) {
        memcpy(y, rq->initial, sizeof(double) * (size_t)(2 * n));
    } else {
        int st = ds_model_equilibrium(m, 0.0, y, err);
        if (st)
            return st;
    }
    sim_work w;
    int st = sim_work_alloc(&w, rq, T, err);
    if (st)
        return st;
    rhs_ctx ctx = {m, 0};
    gsl_odeiv2_system sys = {sim_rhs, NULL, (size_t)(2 * n), &ctx};
    ds_zones zones;
    ds_zones_init(&zones, &m->sys, DS_SIM_STEP_FRACTION);
    long count = ds_sim_sample_count(rq->duration, rq->sample_rate);
    double t = 0.0, h = 1e-7, total = rq->settle_time + rq->duration;
    long report_every = count / 200 + 1;
    for (long k = 0; k < count && st == DS_OK; k++) {
        double tk = rq->settle_time + (double)k / rq->sample_rate;
        st = sim_advance(&w, &sys, &zones, &m->sys, &t, tk, &h, y, rq, err);
        if (st == DS_OK) {
            st = sim_emit(rq, k, t, y);
            if (st && err && err->message[0] == '\0')
                ds_error_set(err, st, "the output sink failed at t = %.9g s", t);
        }
        if (st == DS_OK)
            stats->samples = k + 1;
        if (rq->progress && k % report_every == 0)
            rq->progress(rq->progress_ctx, total > 0 ? t / total : 1.0);
    }
    if (rq->progress && st == DS_OK)
        rq->progress(rq->progress_ctx, 1.0);
    stats->steps = (unsigned long)w.evolve->count;
    stats->rejected = (unsigned long)w.evolve->failed_steps;
    stats->rhs_evaluations = ctx.evals;
    sim_work_free(&w);
    return st;
}
