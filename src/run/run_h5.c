/* run_h5.c — signal.h5, the run's HDF5 file (output.format = hdf5 or both).
 *
 * Layout (docs/model.md, "Outputs"):
 *   /t, /<column> ...   1-D, one per output column of the model (x, y, ax,
 *                       ay; 5dof: its ten), n samples, attribute `units`
 *   /forces             n x Z ball contact forces (output.forces), row k at
 *                       t[k], attribute `units` = "N"
 *   /config             an attribute per configuration key, named as in
 *                       summary.json's config ("operation.speed_rad_per_s";
 *                       dents: "dent.", "dent2.", ...), SI value, with
 *                       "<name>.units" (SI unit) beside each key that has one
 *   /summary            summary.json's values but the configuration, an
 *                       attribute each, named by their JSON path
 *                       ("stats.ax.rms"), three levels deep; arrays of
 *                       numbers as arrays (the rest: summary_json)
 *   / attributes        format = "dentsim signal 1", dentsim_version,
 *                       sample_rate (Hz, with sample_rate.units),
 *                       config_json and summary_json (the JSON texts;
 *                       summary_json is summary.json's text byte for byte)
 * The columns are streamed: gathered DS_RUN_H5_BLOCK samples at a time and
 * appended to row sets grown a chunk at a time, so the file costs constant
 * memory whatever the record's length. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "dentsim/alloc.h"
#include "dentsim/params.h"
#include "run_internal.h"

int ds_run_h5_open(ds_run_h5 *h, const char *dir, const ds_model *m, int balls, bool forces,
                   ds_error *err)
{
    memset(h, 0, sizeof *h);
    const ds_model_type *type = ds_model_get_type(m);
    h->n_cols = type->n_outputs;
    char path[1500];
    snprintf(path, sizeof path, "%s/signal.h5", dir);
    /* a chunk per column: 320 kB for the default model's 4 columns and t,
     * a huge page rather than 80 page faults */
    h->block = ds_large_alloc((size_t)(h->n_cols + 1) * DS_RUN_H5_BLOCK * sizeof *h->block);
    if (!h->block)
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for %s", path);
    int st = ds_h5_create(&h->file, path, err);
    if (!st)
        st = ds_h5_rows_create(h->file, "t", DS_H5_DOUBLE, 0, &h->col[0], err);
    for (int i = 0; i < h->n_cols && !st; i++)
        st = ds_h5_rows_create(h->file, type->output_names[i], DS_H5_DOUBLE, 0, &h->col[i + 1],
                               err);
    if (!st && forces)
        st = ds_h5_rows_create(h->file, "forces", DS_H5_DOUBLE, (size_t)balls, &h->forces, err);
    if (st)
        ds_run_h5_abort(h);
    return st;
}

/* Append the pending samples of every column. */
static int h5_drain(ds_run_h5 *h, ds_error *err)
{
    int st = DS_OK;
    for (int c = 0; c <= h->n_cols && !st; c++)
        st = ds_h5_rows_append(h->col[c], h->block + (size_t)c * DS_RUN_H5_BLOCK, h->pending, err);
    h->pending = 0;
    return st;
}

int ds_run_h5_sample(ds_run_h5 *h, double t, const double *out, ds_error *err)
{
    double *b = h->block + h->pending;
    b[0] = t;
    for (int i = 0; i < h->n_cols; i++)
        b[(size_t)(i + 1) * DS_RUN_H5_BLOCK] = out[i];
    return ++h->pending == DS_RUN_H5_BLOCK ? h5_drain(h, err) : DS_OK;
}

int ds_run_h5_forces(ds_run_h5 *h, const double *qb, ds_error *err)
{
    return h->forces ? ds_h5_rows_append(h->forces, qb, 1, err) : DS_OK;
}

/* Append each column's pending samples and close it, one column after
 * the other (a row set's buffer for its last, partial chunk is freed before
 * the next is made: the heap gives the next the same pages), and label each
 * with its unit. */
static int h5_close_columns(ds_run_h5 *h, const ds_model_type *type, ds_error *err)
{
    int st = DS_OK;
    size_t n = ds_h5_rows_count(h->col[0]) + h->pending;
    for (int i = 0; i <= h->n_cols && !st; i++) {
        st = ds_h5_rows_append(h->col[i], h->block + (size_t)i * DS_RUN_H5_BLOCK, h->pending, err);
        if (st)
            break;
        if (ds_h5_rows_count(h->col[i]) != n)
            st = ds_error_set(err, DS_ERR_NUMERIC, "%s: column %d has %zu samples, t has %zu",
                              ds_h5_path(h->file), i, ds_h5_rows_count(h->col[i]), n);
        else
            st = ds_h5_rows_close(h->col[i], err);
        h->col[i] = NULL;
        const char *name = i ? type->output_names[i - 1] : "t";
        if (!st)
            st = ds_h5_attr_string(h->file, name, "units", i ? type->output_units[i - 1] : "s", err);
    }
    if (!st && h->forces) {
        if (ds_h5_rows_count(h->forces) != n)
            st = ds_error_set(err, DS_ERR_NUMERIC, "%s: %zu rows of forces for %zu samples",
                              ds_h5_path(h->file), ds_h5_rows_count(h->forces), n);
        if (!st)
            st = ds_h5_rows_close(h->forces, err);
        h->forces = NULL;
        if (!st)
            st = ds_h5_attr_string(h->file, "forces", "units", "N", err);
        if (!st)
            st = ds_h5_attr_string(h->file, "forces", "rows", "one per sample of t; column j is ball j", err);
    }
    return st;
}

/* A JSON value as an attribute `name` of obj (numbers as doubles, switches
 * as 0/1, words as strings, arrays of numbers as arrays; null: the word
 * "null", a key left at its special word).  *done = 0 for what is not a
 * leaf (objects, other arrays): the caller descends. */
static int h5_json_leaf(ds_h5file *f, const char *obj, const char *name, const cJSON *v,
                        int *done, ds_error *err)
{
    *done = 1;
    if (cJSON_IsNumber(v))
        return ds_h5_attr_double(f, obj, name, v->valuedouble, err);
    if (cJSON_IsBool(v))
        return ds_h5_attr_int64(f, obj, name, cJSON_IsTrue(v) ? 1 : 0, err);
    if (cJSON_IsString(v))
        return ds_h5_attr_string(f, obj, name, v->valuestring, err);
    if (cJSON_IsNull(v))
        return ds_h5_attr_string(f, obj, name, "null", err);
    int n = cJSON_GetArraySize(v), numeric = cJSON_IsArray(v) && n > 0;
    for (const cJSON *e = v->child; numeric && e; e = e->next)
        numeric = cJSON_IsNumber(e);
    if (!numeric) {
        *done = 0;
        return DS_OK;
    }
    double *a = malloc((size_t)n * sizeof *a);
    if (!a)
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for attribute %s", name);
    int k = 0;
    for (const cJSON *e = v->child; e; e = e->next)
        a[k++] = e->valuedouble;
    int st = ds_h5_attr_doubles(f, obj, name, a, (size_t)n, err);
    free(a);
    return st;
}

/* Every leaf under v down to `depth` levels as an attribute of obj named
 * prefix.key... (arrays of objects, the per-line detail of the analysis,
 * are left to summary_json), the subtree named `skip` at the top left out:
 * HDF5 attributes cost about 100 000 instructions each, the whole summary
 * flattened (330 of them) as much as the CSV text of a 1 s record. */
static int h5_json_attrs(ds_h5file *f, const char *obj, const char *prefix, const cJSON *v,
                         const char *skip, int depth, ds_error *err)
{
    int st = DS_OK;
    for (const cJSON *c = v->child; c && !st && depth > 0; c = c->next) {
        if ((skip && c->string && !strcmp(c->string, skip)) || !c->string)
            continue;
        char name[256];
        snprintf(name, sizeof name, "%s%s%s", prefix, prefix[0] ? "." : "", c->string);
        int done;
        st = h5_json_leaf(f, obj, name, c, &done, err);
        if (!st && !done && cJSON_IsObject(c))
            st = h5_json_attrs(f, obj, name, c, NULL, depth - 1, err);
    }
    return st;
}

/* The SI unit of the configuration key that JSON name `name` (section.key,
 * with the unit appended as summary.json spells it: "operation.speed_rad_per_s")
 * stands for: the longest prefix ending before a '_' that is a key; "" if
 * none or the key has no unit. */
static const char *h5_key_unit(const char *name)
{
    char key[256];
    snprintf(key, sizeof key, "%s", name);
    const char *dot = strchr(key, '.');
    ds_unit_kind kind;
    while (ds_params_key_kind(key, &kind) != DS_OK) {
        char *u = strrchr(key, '_');
        if (!u || !dot || u < dot)
            return "";
        *u = '\0';
    }
    return ds_units_si_name(kind);
}

/* /config: the value of each key of the section object sec (JSON), named
 * `prefix.key`, with its SI unit as `prefix.key.units`. */
static int h5_config_section(ds_h5file *f, const char *prefix, const cJSON *sec, ds_error *err)
{
    int st = DS_OK;
    for (const cJSON *c = sec->child; c && !st; c = c->next) {
        char name[256], uname[300];
        snprintf(name, sizeof name, "%s.%s", prefix, c->string);
        int done;
        st = h5_json_leaf(f, "config", name, c, &done, err);
        const char *unit = h5_key_unit(name);
        snprintf(uname, sizeof uname, "%s.units", name);
        if (!st && unit[0])
            st = ds_h5_attr_string(f, "config", uname, unit, err);
    }
    return st;
}

/* /config from the summary's "config" object (the configuration's JSON). */
static int h5_config(ds_h5file *f, const cJSON *root, ds_error *err)
{
    int st = ds_h5_group(f, "config", err);
    for (const cJSON *s = root->child; s && !st; s = s->next) {
        if (!strcmp(s->string, "dents")) {
            int d = 0;
            for (const cJSON *e = s->child; e && !st; e = e->next, d++) {
                char pre[16];
                snprintf(pre, sizeof pre, d ? "dent%d" : "dent", d + 1);
                st = h5_config_section(f, pre, e, err);
            }
        } else if (cJSON_IsObject(s)) {
            st = h5_config_section(f, s->string, s, err);
        } else if (cJSON_IsString(s)) {
            st = ds_h5_attr_string(f, "config", s->string, s->valuestring, err);
        }
    }
    return st;
}

int ds_run_h5_finish(ds_run_h5 *h, const ds_model *m, const ds_config *cfg,
                     const ds_run_summary *sum, ds_error *err)
{
    if (!h->file)
        return DS_OK;
    int st = h5_close_columns(h, ds_model_get_type(m), err);
    ds_h5file *f = h->file;
    if (!st) st = ds_h5_attr_string(f, "/", "format", "dentsim signal 1", err);
    if (!st) st = ds_h5_attr_string(f, "/", "dentsim_version", DENTSIM_VERSION, err);
    if (!st) st = ds_h5_attr_double(f, "/", "sample_rate", cfg->simulation.sample_rate, err);
    if (!st) st = ds_h5_attr_string(f, "/", "sample_rate.units", "Hz", err);
    if (!st) st = ds_h5_attr_string(f, "/", "config_json", sum->config_json, err);
    if (!st) st = ds_h5_attr_string(f, "/", "summary_json", sum->text, err);
    if (!st) st = h5_config(f, cJSON_GetObjectItemCaseSensitive(sum->root, "config"), err);
    if (!st) st = ds_h5_group(f, "summary", err);
    if (!st) st = h5_json_attrs(f, "summary", "", sum->root, "config", 3, err);
    if (st) {
        ds_run_h5_abort(h);
        return st;
    }
    ds_large_free(h->block);
    memset(h, 0, sizeof *h);
    return ds_h5_commit(f, err);
}

void ds_run_h5_abort(ds_run_h5 *h)
{
    ds_h5_abort(h->file); /* closes the row sets too */
    ds_large_free(h->block);
    memset(h, 0, sizeof *h);
}
