/* run_summary.c — summary.json of a run, built once (ds_run_summary_make):
 * the same text goes to summary.json, to signal.h5's summary_json and to
 * ds_run_options.summary_text, and signal.h5's attributes are read from the
 * same tree (a second build and two parses cost about 9 M instructions, a
 * sixth of what signal.h5 cost: bench/README.md, output costs). */
#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dentsim/json.h"
#include "dentsim/names.h"
#include "dentsim/outfile.h"
#include "dentsim/params.h"
#include "run_internal.h"

/* The tree of summary.json; cj is the configuration's JSON text. */
static cJSON *summary_build(const char *cj, const ds_config *cfg, const ds_run_result *res,
                            const ds_analysis *a)
{
    cJSON *root = cJSON_CreateObject();
    if (!root)
        return NULL;
    cJSON_AddItemToObject(root, "config", cJSON_Parse(cj));
    /* every number's key names its unit (dentsim/names.h); a channel's
     * statistics carry theirs as "units" */
    cJSON_AddNumberToObject(root, "stiffness_N_per_m1p5", res->stiffness);
    cJSON_AddItemToObject(root, "frequencies", ds_json_frequencies(&res->frequencies));
    cJSON *stats = cJSON_AddObjectToObject(root, "stats");
    char key[64];
    for (int i = 0; i < res->n_outputs; i++)
        if (res->output_names[i][0] != 'x' && res->output_names[i][0] != 'y') {
            cJSON *o = ds_json_stats(&res->stats[i]);
            cJSON_AddStringToObject(o, "units", res->output_units[i]);
            cJSON_AddItemToObject(stats, res->output_names[i], o);
        }
    cJSON_AddNumberToObject(root, "max_ball_force_N", res->max_ball_force);
    /* The continuous model between the samples: a sampled peak is at most
     * this (docs/model.md section 9). */
    cJSON *cont = cJSON_AddObjectToObject(root, "continuous");
    for (int i = 0; i < res->n_outputs; i++)
        if (res->output_names[i][0] != 'x' && res->output_names[i][0] != 'y') {
            char peak[48];
            snprintf(peak, sizeof peak, "peak_%s", res->output_names[i]);
            cJSON_AddNumberToObject(cont, ds_names_with_unit(key, sizeof key, peak, res->output_units[i]),
                                    res->continuous_peak[i]);
        }
    cJSON_AddNumberToObject(cont, "max_ball_force_N", res->continuous_max_ball_force);
    cJSON *in = cJSON_AddObjectToObject(root, "integrator");
    cJSON_AddStringToObject(in, "method", res->integrator.method);
    cJSON_AddNumberToObject(in, "steps", (double)res->integrator.steps);
    cJSON_AddNumberToObject(in, "rejected", (double)res->integrator.rejected);
    cJSON_AddNumberToObject(in, "rhs_evaluations", (double)res->integrator.rhs_evaluations);
    /* force evaluations beside the stepper's: samples whose accelerations or
     * ball forces the dense output does not give (sim.h) */
    cJSON_AddNumberToObject(in, "sample_evaluations",
                            (double)res->integrator.sample_evaluations);
    cJSON_AddNumberToObject(root, "samples", (double)res->integrator.samples);
    cJSON_AddNumberToObject(root, "sample_rate_hz", cfg->simulation.sample_rate);
    cJSON_AddNumberToObject(root, "internal_rate_hz", res->internal_rate);
    cJSON_AddNumberToObject(root, "fault_hz", res->fault_hz);
    /* the squared envelope's line: the channel's unit squared */
    char sq[48];
    snprintf(sq, sizeof sq, "(%s)^2", res->output_units[res->channel_column]);
    cJSON_AddNumberToObject(root, "fault_amplitude", res->fault_amplitude);
    cJSON_AddStringToObject(root, "fault_amplitude_units", sq);
    if (a) {
        char *aj = ds_analysis_to_json(a);
        cJSON *ao = aj ? cJSON_Parse(aj) : NULL;
        free(aj);
        if (ao) {
            cJSON_AddStringToObject(ao, "channel", res->output_names[res->channel_column]);
            cJSON_AddItemToObject(root, "analysis", ao);
        }
    }
    cJSON_AddNumberToObject(root, "wall_seconds", res->wall_seconds);
    return root;
}

int ds_run_summary_make(ds_run_summary *s, const ds_config *cfg, const ds_run_result *res,
                        const ds_analysis *a, ds_error *err)
{
    memset(s, 0, sizeof *s);
    s->config_json = ds_config_to_json(cfg);
    s->root = s->config_json ? summary_build(s->config_json, cfg, res, a) : NULL;
    s->text = s->root ? cJSON_Print(s->root) : NULL;
    if (!s->text || !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(s->root, "config"))) {
        ds_run_summary_free(s);
        return ds_error_set(err, DS_ERR_NOMEM, "out of memory for summary.json");
    }
    return DS_OK;
}

void ds_run_summary_free(ds_run_summary *s)
{
    cJSON_Delete(s->root);
    free(s->config_json);
    free(s->text);
    memset(s, 0, sizeof *s);
}

int ds_run_write_summary(ds_outfile *f, const char *dir, const char *text, ds_error *err)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    int st = ds_outfile_open(f, path, err);
    if (st == DS_OK && fputs(text, f->fp) < 0) {
        int e = errno;
        ds_outfile_abort(f);
        st = ds_error_set(err, DS_ERR_IO, "cannot write %s: %s", path, strerror(e));
    }
    return st;
}
