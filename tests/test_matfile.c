/* test_matfile.c — signal.mat written by dentsim reads back through matio
 * (an independent reader of the MATLAB v5 format) equal to the source
 * arrays sample for sample, with fs and the params struct; a CSV written
 * with %.17g holds the same doubles; bad names are refused before anything
 * is written. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <matio.h>

#include "check.h"
#include "dentsim/matfile.h"
#include "dentsim/recording.h"

#define N 5000
#define FS 48000.0

/* Number of entries in dir other than . and .. */
static int count_files(const char *dir)
{
    DIR *d = opendir(dir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d)
        closedir(d);
    return n;
}

static long mismatches(const double *a, const double *b, size_t n)
{
    long bad = 0;
    for (size_t k = 0; k < n; k++)
        bad += memcmp(&a[k], &b[k], sizeof a[k]) != 0;
    return bad;
}

/* Read variable name of file with matio and count differing samples. */
static long mat_mismatches(const char *path, const char *name, const double *want, size_t n)
{
    mat_t *m = Mat_Open(path, MAT_ACC_RDONLY);
    matvar_t *v = m ? Mat_VarRead(m, name) : NULL;
    long bad = -1;
    if (v && v->class_type == MAT_C_DOUBLE && v->rank == 2 && v->dims[0] == n && v->dims[1] == 1)
        bad = mismatches(v->data, want, n);
    Mat_VarFree(v);
    if (m)
        Mat_Close(m);
    return bad;
}

static double mat_param(const char *path, const char *field)
{
    mat_t *m = Mat_Open(path, MAT_ACC_RDONLY);
    matvar_t *v = m ? Mat_VarRead(m, "params") : NULL;
    double out = NAN;
    matvar_t *f = v && v->class_type == MAT_C_STRUCT ? Mat_VarGetStructFieldByName(v, field, 0)
                                                       : NULL;
    if (f && f->class_type == MAT_C_DOUBLE)
        out = *(const double *)f->data;
    Mat_VarFree(v);
    if (m)
        Mat_Close(m);
    return out;
}

int main(void)
{
    char dir[] = "/tmp/ds_test_matfile.XXXXXX";
    if (!check_true("a temporary directory is made", mkdtemp(dir) != NULL))
        return check_summary();
    static double t[N], x[N], ax[N], ay[N];
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 2024);
    for (int k = 0; k < N; k++) {
        t[k] = 0.05 + k / FS;
        x[k] = 1e-5 * gsl_ran_gaussian(r, 1.0);                   /* metres */
        ax[k] = ldexp(gsl_ran_gaussian(r, 1.0), (k % 200) - 100); /* all exponents */
        ay[k] = k == 7 ? 4.9e-324 : gsl_rng_uniform(r) - 0.5;      /* one subnormal */
    }
    gsl_rng_free(r);
    const ds_mat_column cols[] = {{"t", t}, {"x", x}, {"ax", ax}, {"ay", ay}};
    const ds_mat_param pars[] = {{"speed_rad_s", 188.18139995002861}, {"radial_load_N", 500.0}};
    char path[512];
    snprintf(path, sizeof path, "%s/signal.mat", dir);
    ds_error err;
    check_int("signal.mat is written",
              ds_mat_write_signal(path, cols, 4, N, FS, pars, 2, &err), DS_OK);
    check_int("only signal.mat is left (no temporary file)", count_files(dir), 1);
    check_int("t reads back through matio sample for sample", mat_mismatches(path, "t", t, N), 0);
    check_int("x reads back sample for sample", mat_mismatches(path, "x", x, N), 0);
    check_int("ax (exponents -100..99) reads back sample for sample",
              mat_mismatches(path, "ax", ax, N), 0);
    check_int("ay (with a subnormal) reads back sample for sample",
              mat_mismatches(path, "ay", ay, N), 0);
    const double fs_want = FS;
    check_int("fs is the 1x1 scalar 48000", mat_mismatches(path, "fs", &fs_want, 1), 0);
    check_rel("params.speed_rad_s", mat_param(path, "speed_rad_s"), 188.18139995002861, 0.0);
    check_rel("params.radial_load_N", mat_param(path, "radial_load_N"), 500.0, 0.0);

    /* dentsim's own reader: the fs variable gives the rate, ax is the default. */
    ds_recording rec;
    check_int("ds_recording_read reads signal.mat", ds_recording_read(&rec, path, NULL, &err),
              DS_OK);
    check_rel("  its sample rate is fs", rec.fs, FS, 0.0);
    check_contains("  the default variable is ax", rec.name, "ax");
    check_int("  ax equals the source", rec.n == N ? mismatches(rec.x, ax, N) : -1, 0);
    ds_recording_free(&rec);

    /* The same doubles through a CSV written with %.17g. */
    char csv[512];
    snprintf(csv, sizeof csv, "%s/signal.csv", dir);
    FILE *fp = fopen(csv, "w");
    fprintf(fp, "t,x,ax,ay\n");
    for (int k = 0; k < N; k++)
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g\n", t[k], x[k], ax[k], ay[k]);
    fclose(fp);
    const char *names[] = {"t", "x", "ax", "ay"};
    const double *src[] = {t, x, ax, ay};
    for (int c = 1; c < 4; c++) {
        ds_recording_options o = {names[c], NULL, 0.0};
        char name[128];
        snprintf(name, sizeof name, "CSV column %s equals the .mat variable sample for sample",
                 names[c]);
        int st = ds_recording_read(&rec, csv, &o, &err);
        check_int(name, st == DS_OK && rec.n == N ? mismatches(rec.x, src[c], N) : -1, 0);
        if (c == 1)
            check_rel("the CSV's rate comes from its t column", rec.fs, FS, 1e-9);
        ds_recording_free(&rec);
    }
    ds_recording_options missing = {"az", NULL, 0.0};
    check_int("a missing CSV column is refused", ds_recording_read(&rec, csv, &missing, &err),
              DS_ERR_INPUT);
    check_contains("  the error lists the columns", err.message, "t, x, ax, ay");
    remove(csv);

    /* Bad names: nothing is written. */
    char bad_path[512];
    snprintf(bad_path, sizeof bad_path, "%s/bad.mat", dir);
    const ds_mat_column bad[] = {{"2ax", ax}};
    check_int("a column name starting with a digit is refused",
              ds_mat_write_signal(bad_path, bad, 1, N, FS, NULL, 0, &err), DS_ERR_INPUT);
    const ds_mat_column fsname[] = {{"fs", ax}};
    check_int("a column named fs is refused",
              ds_mat_write_signal(bad_path, fsname, 1, N, FS, NULL, 0, &err), DS_ERR_INPUT);
    const ds_mat_param badp[] = {{"speed rpm", 1.0}};
    check_int("a params field with a blank is refused",
              ds_mat_write_signal(bad_path, cols, 1, N, FS, badp, 1, &err), DS_ERR_INPUT);
    check_int("nothing was written for the refused files", count_files(dir), 1);
    snprintf(bad_path, sizeof bad_path, "%s/no/such/dir/signal.mat", dir);
    check_int("an unwritable path is an I/O error",
              ds_mat_write_signal(bad_path, cols, 1, N, FS, NULL, 0, &err), DS_ERR_IO);
    remove(path);
    rmdir(dir);
    return check_summary();
}
