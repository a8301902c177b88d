/* trig.c — the table of dentsim/trig.h. */
#include "dentsim/trig.h"

#include <math.h>

void ds_trig_init(ds_trig_table *t)
{
    const double d = 6.283185307179586476925286766559 / DS_TRIG_N;
    for (int k = 0; k <= DS_TRIG_N; k++) {
        /* the same double node as ds_trig_sincos subtracts */
        double x = (double)k * d - 3.14159265358979323846264338327950;
        t->c[k] = cos(x);
        t->s[k] = sin(x);
    }
}
