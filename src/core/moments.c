/* moments.c — streaming statistics (see dentsim/moments.h). */
#include "dentsim/moments.h"

#include <math.h>

void ds_moments_init(ds_moments *m)
{
    m->n = 0;
    m->mean = m->m2 = m->m3 = m->m4 = m->sumsq = 0.0;
    m->min = INFINITY;
    m->max = -INFINITY;
}

void ds_moments_add(ds_moments *m, double x)
{
    double n1 = (double)m->n;
    m->n++;
    double n = (double)m->n;
    double delta = x - m->mean;
    double dn = delta / n;
    double dn2 = dn * dn;
    double term1 = delta * dn * n1;
    m->mean += dn;
    m->m4 += term1 * dn2 * (n * n - 3.0 * n + 3.0) + 6.0 * dn2 * m->m2 - 4.0 * dn * m->m3;
    m->m3 += term1 * dn * (n - 2.0) - 3.0 * dn * m->m2;
    m->m2 += term1;
    m->sumsq += x * x;
    if (x < m->min)
        m->min = x;
    if (x > m->max)
        m->max = x;
}

void ds_moments_stats(const ds_moments *m, ds_stats *s)
{
    if (m->n == 0) {
        *s = (ds_stats){0, 0, 0, 0, 0, 0, 0};
        return;
    }
    double n = (double)m->n;
    s->mean = m->mean;
    s->rms = sqrt(m->sumsq / n);
    s->peak = fmax(fabs(m->min), fabs(m->max));
    s->p2p = m->max - m->min;
    s->crest = s->rms > 0 ? s->peak / s->rms : 0.0;
    double var = m->m2 / n;
    s->kurtosis = var > 0 ? (m->m4 / n) / (var * var) : 0.0;
    s->skewness = var > 0 ? (m->m3 / n) / pow(var, 1.5) : 0.0;
}
