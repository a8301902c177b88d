/* analysis_write.c — spectrum.csv and envelope.csv of an analysis, written
 * atomically (dentsim/outfile.h). */
#include "dentsim/signal.h"

#include <math.h>
#include <stdio.h>

#include "dentsim/outfile.h"
#include "dentsim/csv.h"

/* Write bins [0, last] of s as "f_hz,amplitude" to path. */
static int write_csv(const char *path, const ds_spectrum *s, size_t last, ds_error *err)
{
    ds_outfile f;
    int st = ds_outfile_open(&f, path, err);
    if (st)
        return st;
    size_t n = last < s->n_bins ? last + 1 : s->n_bins;
    if (fputs("f_hz,amplitude\n", f.fp) < 0 || ds_csv_series(f.fp, s->df, s->amplitude, n) < 0) {
        ds_outfile_abort(&f);
        return ds_error_set(err, DS_ERR_IO, "cannot write %s", path);
    }
    return ds_outfile_commit(&f, err);
}

int ds_analysis_write_spectra(const ds_analysis *a, const char *dir, ds_error *err)
{
    char path[DS_PATH_MAX + 64]; /* longer than any accepted path: a cut one is refused */
    snprintf(path, sizeof path, "%s/spectrum.csv", dir);
    int st = write_csv(path, &a->spectrum, a->spectrum.n_bins, err);
    if (st)
        return st;
    /* |z|^2 of a band B wide holds nothing above B. */
    double top = a->band_hi_hz - a->band_lo_hz;
    size_t last = a->envelope.df > 0 ? (size_t)ceil(top / a->envelope.df) : 0;
    snprintf(path, sizeof path, "%s/envelope.csv", dir);
    return write_csv(path, &a->envelope, last, err);
}

int ds_signal_write_spectra(const char *dir, const double *x, size_t n, double fs,
                            const ds_frequencies *freqs, const ds_analysis_options *opt,
                            ds_analysis *out, ds_error *err)
{
    ds_analysis a;
    int st = ds_analysis_run(&a, x, n, fs, freqs, opt, err);
    if (st)
        return st;
    st = ds_analysis_write_spectra(&a, dir, err);
    if (out && st == DS_OK)
        *out = a;
    else
        ds_analysis_free(&a);
    return st;
}
