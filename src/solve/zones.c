/* zones.c — see zones.h. */
#include "zones.h"

#include <math.h>

void ds_zones_init(ds_zones *z, const ds_system *s, double fraction)
{
    z->n = s->n_defects;
    for (int i = 0; i < z->n; i++) {
        const ds_defect *d = s->defects[i];
        z->rate[i] = ds_defect_relative_rate(d);
        z->half_angle[i] = s->defect_alpha[i] + s->slip.max_offset;
        double v = ds_defect_crossing_speed(d);
        z->hcap[i] = v > 0.0 ? fraction * ds_defect_narrowest(d) / v : INFINITY;
    }
}

/* Called once per integrator step: one fmod per defect, then each ball by
 * adding its spacing (the balls are equally spaced in their nominal,
 * slip-free positions; slip is covered by the widened half-angle). */
bool ds_zones_query(const ds_zones *z, const ds_system *s, double t, double *t_next,
                    double *hcap)
{
    bool inside = false;
    double next = INFINITY, cap = INFINITY;
    const double two_pi = 2.0 * M_PI, spacing = two_pi / s->geo.balls;
    double cage = s->phi0 + s->geo.cage_speed * t;
    for (int i = 0; i < z->n; i++) {
        double a = z->half_angle[i], w = z->rate[i];
        double base = ds_angle_wrap(cage - ds_defect_angle(s->defects[i], t));
        for (int j = 0; j < s->geo.balls; j++) {
            double psi = base + j * spacing; /* in (-pi, 3 pi) */
            if (psi > M_PI)
                psi -= two_pi;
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
            double togo = w > 0.0 ? -a - psi : psi - a;
            if (togo < 0.0)
                togo += two_pi;
            double dt = togo / fabs(w);
            if (dt < next)
                next = dt;
        }
    }
    *t_next = t + next;
    *hcap = cap;
    return inside;
}
