/* recording_mat.c — a signal from a MATLAB file (v5 or v7.3) through matio,
 * with the Case Western Reserve University naming recognised
 * (dentsim/recording.h). */
#include "dentsim/recording.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <matio.h>

#include <gsl/gsl_math.h> /* M_PI */

/* "XNNN_<ch>_time" -> true, with NNN copied to num. */
static bool cwru_signal_name(const char *name, const char *ch, char *num, size_t n)
{
    if (name[0] != 'X' || !isdigit((unsigned char)name[1]))
        return false;
    size_t k = 1;
    while (isdigit((unsigned char)name[k]))
        k++;
    char tail[32];
    snprintf(tail, sizeof tail, "_%s_time", ch);
    if (strcmp(name + k, tail) != 0 || k - 1 >= n)
        return false;
    memcpy(num, name + 1, k - 1);
    num[k - 1] = '\0';
    return true;
}

/* The record number at the end of the file name: ".../12k_..._0_130.mat" -> "130". */
static void file_number(const char *path, char *num, size_t n)
{
    const char *dot = strrchr(path, '.'), *p = dot ? dot : path + strlen(path);
    const char *q = p;
    while (q > path && isdigit((unsigned char)q[-1]))
        q--;
    size_t len = (size_t)(p - q);
    if (len >= n)
        len = n - 1;
    memcpy(num, q, len);
    num[len] = '\0';
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

/* Numeric value k of a real numeric variable. */
static double element(const matvar_t *v, size_t k)
{
    switch (v->class_type) {
    case MAT_C_DOUBLE: return ((const double *)v->data)[k];
    case MAT_C_SINGLE: return (double)((const float *)v->data)[k];
    case MAT_C_INT8: return (double)((const int8_t *)v->data)[k];
    case MAT_C_UINT8: return (double)((const uint8_t *)v->data)[k];
    case MAT_C_INT16: return (double)((const int16_t *)v->data)[k];
    case MAT_C_UINT16: return (double)((const uint16_t *)v->data)[k];
    case MAT_C_INT32: return (double)((const int32_t *)v->data)[k];
    case MAT_C_UINT32: return (double)((const uint32_t *)v->data)[k];
    case MAT_C_INT64: return (double)((const int64_t *)v->data)[k];
    case MAT_C_UINT64: return (double)((const uint64_t *)v->data)[k];
    default: return NAN;
    }
}

static bool is_numeric(const matvar_t *v)
{
    return v->class_type >= MAT_C_DOUBLE && v->class_type <= MAT_C_UINT64 && !v->isComplex;
}

/* Read the variable `name` as a double vector (owned by the caller). */
static int read_vector(mat_t *mat, const char *name, const char *path, double **x, size_t *n,
                       ds_error *err)
{
    matvar_t *v = Mat_VarRead(mat, name);
    if (!v)
        return ds_error_set(err, DS_ERR_INPUT, "%s: no variable '%s'", path, name);
    size_t len = 1;
    for (int d = 0; d < v->rank; d++)
        len *= v->dims[d];
    int st = DS_OK;
    if (!is_numeric(v) || !v->data || len < 2)
        st = ds_error_set(err, DS_ERR_INPUT, "%s: variable '%s' is not a real numeric vector",
                          path, name);
    else if (!(*x = malloc(len * sizeof **x)))
        st = ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory reading '%s'", path, name);
    else {
        for (size_t k = 0; k < len; k++)
            (*x)[k] = element(v, k);
        *n = len;
    }
    Mat_VarFree(v);
    return st;
}

/* A real numeric scalar variable, if present. */
static bool read_scalar(mat_t *mat, const char *name, double *value)
{
    matvar_t *v = Mat_VarRead(mat, name);
    bool ok = v && is_numeric(v) && v->data && Mat_VarGetSize(v) > 0;
    if (ok)
        *value = element(v, 0);
    Mat_VarFree(v);
    return ok && isfinite(*value);
}

static bool has_var(char **dir, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (dir[i] && !strcmp(dir[i], name))
            return true;
    return false;
}

/* Choose the variable: --var; CWRU XNNN_<ch>_time (NNN from the file name
 * preferred); `ax` (a dentsim signal.mat); else the first numeric vector. */
static int choose_variable(mat_t *mat, char **dir, size_t nd, const char *path,
                           const ds_recording_options *opt, char *var, size_t n, char *num,
                           size_t nn, ds_error *err)
{
    const char *ch = opt && opt->channel ? opt->channel : "DE";
    char want[32], got[32];
    file_number(path, want, sizeof want);
    num[0] = '\0';
    if (opt && opt->var) {
        snprintf(var, n, "%s", opt->var);
        return DS_OK;
    }
    for (size_t i = 0; i < nd; i++)
        if (dir[i] && cwru_signal_name(dir[i], ch, got, sizeof got) &&
            (!num[0] || !strcmp(got, want))) {
            snprintf(var, n, "%s", dir[i]);
            snprintf(num, nn, "%s", got);
        }
    if (num[0])
        return DS_OK;
    if (opt && opt->channel)
        return ds_error_set(err, DS_ERR_INPUT,
                            "%s: no variable XNNN_%s_time (channels: DE, FE, BA); use --var", path,
                            ch);
    if (has_var(dir, nd, "ax")) {
        snprintf(var, n, "ax");
        return DS_OK;
    }
    for (size_t i = 0; i < nd; i++) {
        matvar_t *v = dir[i] ? Mat_VarReadInfo(mat, dir[i]) : NULL;
        bool ok = v && is_numeric(v) && Mat_VarGetSize(v) / Mat_SizeOfClass(v->class_type) > 1;
        Mat_VarFree(v);
        if (ok) {
            snprintf(var, n, "%s", dir[i]);
            return DS_OK;
        }
    }
    return ds_error_set(err, DS_ERR_INPUT, "%s: holds no numeric vector", path);
}

/* Sample rate: given; a scalar fs in the file; the CWRU file name. */
static int sample_rate(mat_t *mat, const char *path, const ds_recording_options *opt,
                       double *fs, ds_error *err)
{
    const char *b = base_name(path);
    if (opt && opt->fs > 0)
        *fs = opt->fs;
    else if (read_scalar(mat, "fs", fs) && *fs > 0)
        ;
    else if (!strncmp(b, "12k_", 4))
        *fs = 12000.0;
    else if (!strncmp(b, "48k_", 4) || !strncmp(b, "normal_", 7))
        *fs = 48000.0; /* the CWRU baseline records are sampled at 48 kHz */
    else
        return ds_error_set(err, DS_ERR_INPUT,
                            "%s: sample rate unknown (no variable fs, name not 12k_*, 48k_* or "
                            "normal_*); give --fs",
                            path);
    return DS_OK;
}

int ds_recording_read_mat(ds_recording *rec, const char *path, const ds_recording_options *opt,
                          ds_error *err)
{
    memset(rec, 0, sizeof *rec);
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat)
        return ds_error_set(err, DS_ERR_IO, "cannot read %s as a MATLAB file", path);
    size_t nd = 0;
    char **dir = Mat_GetDir(mat, &nd); /* owned by mat */
    char var[128], num[32];
    int st = dir ? choose_variable(mat, dir, nd, path, opt, var, sizeof var, num, sizeof num, err)
                 : ds_error_set(err, DS_ERR_IO, "%s: cannot list its variables", path);
    if (!st)
        st = sample_rate(mat, path, opt, &rec->fs, err);
    if (!st)
        st = read_vector(mat, var, path, &rec->x, &rec->n, err);
    double rpm = 0.0;
    char rpm_name[48];
    snprintf(rpm_name, sizeof rpm_name, "X%sRPM", num);
    if (!st && num[0] && read_scalar(mat, rpm_name, &rpm) && rpm > 0)
        rec->shaft_speed = rpm * 2.0 * M_PI / 60.0;
    if (!st && num[0])
        snprintf(rec->units, sizeof rec->units, "g"); /* CWRU accelerometers */
    Mat_Close(mat);
    if (st) {
        ds_recording_free(rec);
        return st;
    }
    snprintf(rec->name, sizeof rec->name, "%s", var);
    snprintf(rec->source, sizeof rec->source, "%s", path);
    return DS_OK;
}
