/* dentsim/matfile.h — writing signal.mat (MATLAB v5, through matio).
 *
 * The file holds one double column vector (n x 1) per signal, named by the
 * caller (t, x, y, ax, ay, ...), the scalar `fs` (Hz) and a 1x1 struct
 * `params` whose fields are named scalars (e.g. speed_rad_s, radial_load_N).
 * It is written under a temporary name and renamed into place, so a reader
 * never sees a partial file.  Values are stored uncompressed and bit-exact.
 *
 *   const ds_mat_column cols[] = {{"t", t}, {"ax", ax}};
 *   const ds_mat_param  pars[] = {{"speed_rad_s", 188.2}};
 *   ds_mat_write_signal("out/signal.mat", cols, 2, n, 48000.0, pars, 1, &err);
 */
#ifndef DENTSIM_MATFILE_H
#define DENTSIM_MATFILE_H

#include <stddef.h>

#include "dentsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_mat_column {
    const char *name;   /* MATLAB name: a letter, then letters, digits, _ (<= 63) */
    const double *data; /* n samples; borrowed */
} ds_mat_column;

typedef struct ds_mat_param {
    const char *name; /* field name of `params`, same rules */
    double value;     /* SI value (put the unit in the name) */
} ds_mat_param;

/* Write path (see above).  Names are checked first (DS_ERR_INPUT, nothing
 * written); columns named "fs" or "params" are refused.  n_params may be 0
 * (an empty struct is still written).  Borrows every array. */
int ds_mat_write_signal(const char *path, const ds_mat_column *cols, size_t n_cols, size_t n,
                        double fs, const ds_mat_param *params, size_t n_params, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
