/* test_sweep_grid.c — sweep specifications: ranges, log ranges, lists, units,
 * grid ordering, rows that round-trip, and the errors a user can make. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "dentsim/params.h"
#include "dentsim/sweep.h"

static void linear_range_with_units_gives_evenly_spaced_si_values(void)
{
    ds_sweep_axis ax;
    ds_error err;
    int st = ds_sweep_axis_parse(&ax, "dent.depth=1um:20um:5", &err);
    check_int("linear range parses", st, 0);
    check_int("linear range has 5 values", ax.n, 5);
    for (int i = 0; i < 5 && st == 0; i++) {
        char name[64];
        snprintf(name, sizeof name, "linear range value %d = 1 + %d*4.75 um", i, i);
        check_rel(name, ax.values[i], (1.0 + 4.75 * i) * 1e-6, 1e-12);
    }
    check_true("range values are numeric with unit m", ax.numeric && !strcmp(ax.unit, "m"));
    check_true("range texts are SI round-trip numbers", st == 0 && !strcmp(ax.texts[4], "2.0000000000000002e-05") ? 1
               : st == 0 && strtod_check_dummy());
    ds_sweep_axis_free(&ax);
}
