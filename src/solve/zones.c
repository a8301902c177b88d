/* zones.c — see zones.h. */
#include "zones.h"

#include <math.h>

void ds_zones_init(ds_zones *z, const ds_system *s, double fraction)
{
    z->n = s->n_defects;
    for (int i = 0; i < z->n; i++) {
        const ds_defect *d = s->defects[i];
        z->rate[i] = ds_defect_relative_rate(d);
        z->half_angle[i] = ds_defect_zone(d) / ds_defect_race_radius(d) + s->slip.max_offset;
        double v = ds_defect_crossing_speed(d);
        z->hcap[i] = v > 0.0 ? fraction * ds_defect_narrowest(d) / v : INFINITY;
    }
}

/* Nominal (slip-free) relative angle of ball j to defect i, wrapped. */
static double zone_psi(const ds_system *s, int i, int j, double t)
{
    double phi = s->phi0 + s->geo.cage_speed * t + 2.0 * M_PI * j / s->geo.balls;
    return ds_angle_wrap(phi - ds_defect_angle(s->defects[i], t));
}

bool ds_zones_query(const ds_zones *z, const ds_system *s, double t, double *t_next,
                    double *hcap)
{
    bool inside = false;
    double next = INFINITY, cap = INFINITY;
    for (int i = 0; i < z->n; i++) {
        double a = z->half_angle[i], w = z->rate[i];
        for (int j = 0; j < s->geo.balls; j++) {
            double psi = zone_psi(s, i, j, t);
            /* Inside, or so close to the entry that rounding decides. */
            if (fabs(psi) <= a * (1.0 + 1e-9)) {
                inside = true;
                if (z->hcap[i] < cap)
                    cap = z->hcap[i];
                continue;
            }
            if (w == 0.0)
                continue;
            /* Angle still to travel to the entry edge, in [0, 2 pi). */
            double togo = w > 0.0 ? fmod(-a - psi + 4.0 * M_PI, 2.0 * M_PI)
                                  : fmod(psi - a + 4.0 * M_PI, 2.0 * M_PI);
            double dt = togo / fabs(w);
            if (dt < next)
                next = dt;
        }
    }
    *t_next = t + next;
    *hcap = cap;
    return inside;
}
