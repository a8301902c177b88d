/* recording_dir.c — the signal of a `dentsim run` output directory:
 * DIR/signal.csv and DIR/summary.json (dentsim/recording.h). */
#include "dentsim/input_file.h"
#include "dentsim/alloc.h"
#include "dentsim/recording.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

static double number_at(const cJSON *o, const char *a, const char *b)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, a);
    if (b)
        v = cJSON_GetObjectItemCaseSensitive(v, b);
    return cJSON_IsNumber(v) ? v->valuedouble : 0.0;
}

/* Fill rec's speed and frequencies from summary.json; copy the configured
 * output channel to channel (size n). */
static int read_summary(ds_recording *rec, const char *path, char *channel, size_t n,
                        double *fs, double *samples, ds_error *err)
{
    int st = DS_OK;
    char *text = ds_input_read_text(path, "a summary", DS_SUMMARY_MAX_BYTES, &st, err);
    if (!text)
        return st;
    cJSON *j = cJSON_Parse(text);
    free(text);
    if (!j)
        return ds_error_set(err, DS_ERR_INPUT, "%s: not valid JSON", path);
    *fs = number_at(j, "sample_rate_hz", NULL);
    *samples = number_at(j, "samples", NULL);
    if (!(*fs >= 0.0 && *fs <= DS_RECORDING_MAX_RATE)) { /* 1e999 parses as +inf */
        ds_error_set(err, DS_ERR_INPUT, "%s: sample_rate_hz = %g is not a sample rate (0 to %g Hz)",
                     path, *fs, DS_RECORDING_MAX_RATE);
        cJSON_Delete(j);
        return DS_ERR_INPUT;
    }
    const cJSON *cfg = cJSON_GetObjectItemCaseSensitive(j, "config");
    const cJSON *op = cJSON_GetObjectItemCaseSensitive(cfg, "operation");
    rec->shaft_speed = number_at(op, "speed_rad_per_s", NULL);
    const cJSON *out = cJSON_GetObjectItemCaseSensitive(cfg, "output");
    const cJSON *chan = cJSON_GetObjectItemCaseSensitive(out, "channel");
    snprintf(channel, n, "%s", cJSON_IsString(chan) ? chan->valuestring : "ax");
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(j, "frequencies");
    rec->freqs.shaft_hz = number_at(f, "shaft_hz", NULL);
    rec->freqs.ftf_hz = number_at(f, "ftf_hz", NULL);
    rec->freqs.bpfo_hz = number_at(f, "bpfo_hz", NULL);
    rec->freqs.bpfi_hz = number_at(f, "bpfi_hz", NULL);
    rec->freqs.bsf_hz = number_at(f, "bsf_hz", NULL);
    rec->have_frequencies = rec->freqs.shaft_hz > 0 && rec->freqs.bpfo_hz > 0;
    cJSON_Delete(j);
    return DS_OK;
}

int ds_recording_read_dir(ds_recording *rec, const char *dir, const ds_recording_options *opt,
                          ds_error *err)
{
    memset(rec, 0, sizeof *rec);
    char path[1100], channel[64];
    ds_recording meta = {0};
    double fs = 0.0, samples = 0.0;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    int st = read_summary(&meta, path, channel, sizeof channel, &fs, &samples, err);
    if (st)
        return st;
    ds_recording_options o = {channel, NULL, fs};
    if (opt && opt->var)
        o.var = opt->var;
    else if (opt && opt->channel)
        o.var = opt->channel;
    if (opt && opt->fs > 0)
        o.fs = opt->fs;
    snprintf(path, sizeof path, "%s/signal.csv", dir);
    st = ds_recording_read_csv(rec, path, &o, err);
    if (st)
        return st;
    /* summary.json says how many rows signal.csv has: fewer is a truncated file */
    if (samples > 0 && (double)rec->n != samples) {
        ds_error_set(err, DS_ERR_INPUT, "%s: %zu data rows, but %s/summary.json says %.0f "
                     "(truncated or mixed run directory)", path, rec->n, dir, samples);
        ds_recording_free(rec);
        return DS_ERR_INPUT;
    }
    rec->shaft_speed = meta.shaft_speed;
    rec->have_frequencies = meta.have_frequencies;
    rec->freqs = meta.freqs;
    snprintf(rec->units, sizeof rec->units, "m/s^2");
    snprintf(rec->source, sizeof rec->source, "%s", dir);
    return DS_OK;
}
