/* system.c — the contact system: balls, Hertz law, dents (MODEL.md §5). */
#include "dentsim/model.h"

#include <math.h>
#include <string.h>

#include "dentsim/contact.h"
#include "dentsim/loaddist.h"
#include "slip.h"

int ds_system_init(ds_system *s, const ds_config *cfg, ds_error *err)
{
    memset(s, 0, sizeof *s);
    ds_geometry_init(&s->geo, cfg);
    s->half_clearance = 0.5 * cfg->bearing.clearance;
    s->phi0 = cfg->operation.cage_angle;
    s->radial_load = cfg->operation.radial_load;
    int st = ds_contact_stiffness(&s->stiffness, &cfg->bearing, err);
    if (st)
        return st;
    int z = s->geo.balls;
    for (int j = 0; j < z; j++) {
        double a = 2.0 * M_PI * j / z;
        s->cos_j[j] = cos(a);
        s->sin_j[j] = sin(a);
    }
    for (int i = 0; i < cfg->n_dents; i++) {
        ds_defect *d = ds_defect_alloc(&cfg->dents[i], &s->geo, err);
        if (!d) {
            ds_system_free(s);
            return err ? err->status : DS_ERR_INPUT;
        }
        if (ds_defect_is_none(d)) {
            ds_defect_free(d); /* a healthy "defect" changes nothing */
            continue;
        }
        s->defect_radius[s->n_defects] = ds_defect_race_radius(d);
        s->defect_alpha[s->n_defects] = ds_defect_zone(d) / ds_defect_race_radius(d);
        s->defects[s->n_defects++] = d;
    }
    st = ds_slip_table_init(&s->slip, &s->geo, &cfg->simulation, err);
    if (st)
        ds_system_free(s);
    return st;
}

void ds_system_free(ds_system *s)
{
    for (int i = 0; i < s->n_defects; i++)
        ds_defect_free(s->defects[i]);
    s->n_defects = 0;
    ds_slip_table_free(&s->slip);
}

double ds_system_static_stiffness(const ds_system *s)
{
    ds_loaddist ld;
    if (ds_loaddist_solve(&ld, s->geo.balls, s->phi0, s->stiffness, s->radial_load,
                          2.0 * s->half_clearance, NULL) != DS_OK)
        return 0.0;
    return ld.stiffness_xx;
}

double ds_system_ball_angle(const ds_system *s, int j, double t)
{
    double phi = s->phi0 + s->geo.cage_speed * t + 2.0 * M_PI * j / s->geo.balls;
    return phi + ds_slip_offset(&s->slip, &s->geo, s->phi0, j, t);
}

/* Relative angle of ball j to defect k, wrapped to (-pi, pi], from the
 * wrapped angle `base` of ball 0 (slip-free) and the ball's slip offset. */
static inline double system_psi(const ds_system *s, double base, int j, double slip)
{
    double psi = base + 2.0 * M_PI * j / s->geo.balls + slip;
    if (psi > M_PI)
        psi -= 2.0 * M_PI;
    if (psi <= -M_PI) /* only reachable with slip */
        psi += 2.0 * M_PI;
    return psi;
}

/* The hot path of every simulation (about 10^6 calls per simulated
 * second): one sincos per call, each ball by rotation, and an fmod per
 * defect rather than per ball; the envelope is looked up only for balls
 * inside a defect zone. */
void ds_system_forces(const ds_system *s, double t, double x, double y, double *fx,
                      double *fy, double *q)
{
    const int z = s->geo.balls;
    double cage = s->phi0 + s->geo.cage_speed * t;
    double cc = cos(cage), sc = sin(cage);
    double base[DS_MAX_DENTS];
    for (int k = 0; k < s->n_defects; k++)
        base[k] = ds_angle_wrap(cage - ds_defect_angle(s->defects[k], t));
    double sx = 0.0, sy = 0.0;
    for (int j = 0; j < z; j++) {
        double c = cc * s->cos_j[j] - sc * s->sin_j[j];
        double sn = sc * s->cos_j[j] + cc * s->sin_j[j];
        double slip = 0.0;
        if (s->slip.offset) {
            slip = ds_slip_offset(&s->slip, &s->geo, s->phi0, j, t);
            double cs = cos(slip), ss = sin(slip), c0 = c;
            c = c0 * cs - sn * ss;
            sn = sn * cs + c0 * ss;
        }
        double delta = x * c + y * sn - s->half_clearance;
        for (int k = 0; k < s->n_defects; k++) {
            double psi = system_psi(s, base[k], j, slip);
            if (fabs(psi) <= s->defect_alpha[k])
                delta += ds_defect_eval(s->defects[k], s->defect_radius[k] * psi);
        }
        double qj = delta > 0.0 ? s->stiffness * delta * sqrt(delta) : 0.0;
        if (q)
            q[j] = qj;
        sx += qj * c;
        sy += qj * sn;
    }
    *fx = sx;
    *fy = sy;
}
